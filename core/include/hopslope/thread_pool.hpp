#pragma once
// The one thread pool: runs task(0) … task(count − 1), each index exactly once, on up to
// `jobs` threads, the calling thread among them. Indices are handed out in order, one at
// a time, to whichever thread is free (an atomic counter), so a result that each task
// writes to its own slot does not depend on `jobs` or on the order threads finish in.
//
//  - jobs <= 1 or count <= 1: every task on the calling thread, in order; no thread is
//    started and nothing is allocated.
//  - The first exception a task throws stops the handing out (the tasks other threads
//    have already taken finish; no index is handed out after it) and is rethrown on the
//    calling thread once every thread has joined. Later exceptions are dropped.
//  - A thread that cannot be started (std::system_error) is not an error: the threads
//    already running, the calling thread among them, take its share.
//  - Anything else a caller needs (a stop flag, a lock around shared output) is the task's
//    own business: the pool does not look at signals.
#include <cstddef>
#include <type_traits>

namespace hopslope {

// The number of hardware threads (1 when the system does not say).
int hardware_jobs();

namespace detail {
void parallel_for_impl(std::size_t count, int jobs, void (*call)(void* task, std::size_t index), void* task);
}  // namespace detail

// Runs task(i) for every i in [0, count) as described above. `task` is called
// concurrently from several threads when jobs > 1.
template <class Task>
void parallel_for(std::size_t count, int jobs, Task&& task) {
  if (jobs <= 1 || count <= 1) {  // inline, for callers on a hot path (CoreBatch::run per sample)
    for (std::size_t i = 0; i < count; ++i) task(i);
    return;
  }
  using T = std::remove_reference_t<Task>;
  detail::parallel_for_impl(
      count, jobs, [](void* t, std::size_t i) { (*static_cast<T*>(t))(i); },
      const_cast<void*>(static_cast<const void*>(&task)));
}

}  // namespace hopslope
