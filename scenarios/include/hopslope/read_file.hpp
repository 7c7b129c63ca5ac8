#pragma once
// Reading a whole file that a user or another process may have planted: opened with
// O_NONBLOCK (a FIFO or a device opens at once instead of hanging), checked with fstat and
// read only if it is a regular file, optionally without following a symbolic link, and
// bounded in size. The one reader behind scenario files, sweep specs, sweep and result
// folders and plugin hashes.
#include <cstddef>
#include <limits>
#include <string>

namespace hopslope {

struct ReadFailure {
  enum Kind { none, open, not_regular, too_large, read } kind = none;
  int err = 0;  // errno of the failing call (open, read); 0 for not_regular and too_large
  explicit operator bool() const { return kind != none; }
};

struct ReadLimits {
  bool follow_links = true;  // false: O_NOFOLLOW, a link is an open failure (ELOOP)
  std::size_t max_bytes = std::numeric_limits<std::size_t>::max();
};

// The bytes of `path` in `out` (cleared first when the file opens), or why not.
ReadFailure read_regular_file(const std::string& path, std::string& out, ReadLimits limits = {});

}  // namespace hopslope
