#pragma once
// Text built in a std::ostringstream, taken out only if it is whole.
//
// A std::ostringstream that runs out of memory does not throw: libstdc++'s string buffer
// catches the failed allocation in overflow(), the stream sets badbit, and every later `<<`
// is a no-op. The text it then holds is a complete-looking prefix (a trajectory.csv with 92
// of its 102 rows, under a 42.5 MB address-space limit). Every text the tools publish is
// taken out through text_of(), so that a cut-short text becomes the out-of-memory error it
// is (std::bad_alloc: one message, exit 1, nothing published).

#include <new>
#include <sstream>
#include <string>

namespace hopslope {

inline std::string text_of(const std::ostringstream& o) {
  if (!o) throw std::bad_alloc();
  return o.str();
}

}  // namespace hopslope
