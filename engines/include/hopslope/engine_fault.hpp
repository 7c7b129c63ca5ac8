#pragma once
// Calls into an engine library that reports errors through a process-wide callback and
// aborts unless that callback never returns. The adapter's callback records the report in
// the calling thread's current fault record and, for an error, jumps back to
// guarded_call(), which then returns false: the run ends with status engine_error instead
// of the process dying. Engine-agnostic; used by the adapters that need it.
#include <csetjmp>

namespace hopslope {

struct EngineFault {
  char message[256] = {};
  bool raised = false;           // the library reported something (the first report is kept)
  bool broken = false;           // an error: the library's call was left by a jump
  std::jmp_buf* jump = nullptr;  // set while a guarded call runs
};

// The calling thread's current fault record for one library; `Tag` keeps libraries apart.
template <class Tag>
EngineFault*& current_engine_fault() {
  thread_local EngineFault* f = nullptr;
  return f;
}

// Runs `call` with `fault` as this thread's record for library `Tag`; false if the library
// reported anything. After a jump (fault.broken) the objects the call touched must not be
// used again.
template <class Tag, class Call>
bool guarded_call(EngineFault& fault, Call&& call) {
  EngineFault*& current = current_engine_fault<Tag>();
  EngineFault* const outer = current;
  current = &fault;
  std::jmp_buf jump;
  if (setjmp(jump) != 0) {
    fault.broken = true;
    fault.jump = nullptr;
    current = outer;
    return false;
  }
  fault.jump = &jump;
  try {
    call();
  } catch (...) {
    fault.jump = nullptr;
    current = outer;
    throw;
  }
  fault.jump = nullptr;
  current = outer;
  return !fault.raised;
}

}  // namespace hopslope
