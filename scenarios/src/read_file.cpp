#include "hopslope/read_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>

namespace hopslope {

ReadFailure read_regular_file(const std::string& path, std::string& out, ReadLimits limits) {
  const int flags = O_RDONLY | O_CLOEXEC | O_NONBLOCK | O_NOCTTY | (limits.follow_links ? 0 : O_NOFOLLOW);
  const int fd = ::open(path.c_str(), flags);
  if (fd < 0) return {ReadFailure::open, errno};
  const auto fail = [fd](ReadFailure f) {
    ::close(fd);
    return f;
  };
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) return fail({ReadFailure::not_regular, 0});
  if (st.st_size > 0 && static_cast<unsigned long long>(st.st_size) > limits.max_bytes)
    return fail({ReadFailure::too_large, 0});
  out.clear();
  char buf[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return fail({ReadFailure::read, errno});
    if (n == 0) break;
    out.append(buf, static_cast<std::size_t>(n));
    if (out.size() > limits.max_bytes) return fail({ReadFailure::too_large, 0});  // it grew while read
  }
  ::close(fd);
  return {};
}

}  // namespace hopslope
