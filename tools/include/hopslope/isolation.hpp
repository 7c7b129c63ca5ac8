#pragma once
// Case isolation: a piece of work (one sweep case, or a whole run/compare/paper command)
// run in a forked worker process, the way test runners isolate tests, so that an engine
// that segfaults, aborts, calls exit() or hangs in step() costs that piece of work, not
// the process (docs/sweeps.md, "Isolation").
//
// The worker is fork()ed: it inherits the loaded plugins and the parsed case, so nothing
// is loaded or parsed twice and no command line is rebuilt. It runs `work`, writes the
// returned bytes to a pipe behind a length prefix, and _exit()s without running atexit
// handlers or flushing the parent's buffers. The parent reads the pipe, polls the stop
// flag (SIGINT/SIGTERM) and the wall-time limit every 20 ms and kills the worker
// (SIGKILL) when either fires; so a worker that hangs in step() is stopped within 0.1 s.
#include <atomic>
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "hopslope/batch.hpp"

namespace hopslope {

enum class WorkerStatus {
  ok,           // the worker returned its bytes and exited 0
  failed,       // the work threw: `detail` is the exception's message
  crashed,      // killed by a signal it raised or received (`signal`)
  exited,       // exited (`exit_status`, 0 included) before returning its bytes
  timed_out,    // no result within the time limit: killed
  interrupted,  // the stop flag was raised (SIGINT/SIGTERM): killed
};

const char* to_string(WorkerStatus s);

struct WorkerResult {
  WorkerStatus status = WorkerStatus::ok;
  int signal = 0;        // crashed: the signal
  int exit_status = 0;   // exited: the status
  double timeout_s = 0;  // timed_out: the limit
  std::string bytes;     // ok: what `work` returned; failed: the exception's message
  // One phrase for a status other than ok, e.g. "crashed (signal 11, Segmentation fault)".
  std::string describe() const;
};

// Which engines run in worker processes (--isolate).
enum class IsolateMode { plugins, all, none };
// "plugins" | "all" | "none"; throws ParamError(key, ...) for anything else.
IsolateMode parse_isolate_mode(const std::string& text, const std::string& key);

// The default per-case wall-time limit for a run of `samples` samples: 60 s plus 1 ms a
// sample (a 3-s run at 200 kHz: 660 s), far above any engine's time today (the slowest,
// MuJoCo in compare, steps about 2e5 samples/s) so that only a hang reaches it.
double default_case_timeout_s(long long samples);
// --case-timeout SECONDS: a finite number >= 0 (0: no limit); throws ParamError(key, ...).
double parse_case_timeout(const std::string& text, const std::string& key);

// Runs work(i) for every i in [0, count), each in a forked worker of its own, at most `jobs`
// at a time, and calls done(i, result) on the calling thread as each one ends (in the order
// they end). Every worker is forked from the calling thread, and no other thread of the
// process may be running anything meanwhile: fork copies the locks that other threads hold
// at that moment, and one held by an allocator without fork handlers (AddressSanitizer's)
// is never released in the worker, which then hangs at its first allocation. timeout_of(i)
// <= 0 (or no timeout_of): no limit. `grace_s`: on a stop, how long each running worker is
// given to exit by itself after `on_stop(pid)` (which may forward the signal) before it is
// killed; 0 kills it at once; its result is `interrupted`, and no worker is started after a
// stop (those are never passed to `done`). Throws std::system_error when a worker cannot be
// started (pipe or fork fails), and rethrows what `done` throws, after killing the workers
// still running.
void run_in_workers(std::size_t count, int jobs, const std::function<std::string(std::size_t)>& work,
                    const std::function<double(std::size_t)>& timeout_of, const std::atomic<int>* stop,
                    const std::function<void(std::size_t, WorkerResult&&)>& done, double grace_s = 0.0,
                    const std::function<void(int)>& on_stop = {});

// One piece of work in one worker (run_in_workers with count 1); `interrupted` if the stop
// flag was up before it could start.
WorkerResult run_in_worker(const std::function<std::string()>& work, double timeout_s, const std::atomic<int>* stop,
                           double grace_s = 0.0, const std::function<void(int)>& on_stop = {});

// The runs of a command that runs whole in one worker (an isolated compare): which run a
// crashed worker was in, so that the command can be run again with that run recorded as
// crashed (RunStatus::crashed) and the others made, as a sweep records a crashed case.
// The run states live in memory shared with the worker (mapped before the fork); in the
// worker, arm() installs handlers for the signals of a crash (SIGSEGV, SIGBUS, SIGILL,
// SIGFPE, SIGABRT) that mark the run of the thread that raised it, then die of it.
class RunSupervisor : public RunHooks {
 public:
  RunSupervisor();
  ~RunSupervisor() override;
  RunSupervisor(const RunSupervisor&) = delete;
  RunSupervisor& operator=(const RunSupervisor&) = delete;

  void arm() const;  // in the worker, before it runs anything
  // After a worker crashed: the run it crashed in (marked by the handler), or -1. Clears
  // the marks of this attempt.
  long crashed_run();
  // Run i is recorded as crashed (with the worker's phrase, e.g. "crashed (signal 11, ...)")
  // in the next attempts, without running it.
  void record_crash(std::size_t i, const std::string& why);
  struct Crash {
    std::size_t run;
    std::string why;    // e.g. "crashed (signal 11, Segmentation fault)"
    std::string label;  // the run's engine and label, as the worker named it
  };
  const std::vector<Crash>& crashes() const { return crashes_; }

  bool skip(std::size_t i, const RunRequest& r, RunResult& out) const override;
  void begin(std::size_t i, const RunRequest& r) const override;
  void end(std::size_t i) const override;

  struct Slot {
    std::atomic<int> state;  // 0 idle, 1 running, 2 done, 3 crashed in it
    char label[120];         // the run's engine and label (written by begin)
  };
  static constexpr std::size_t kSlots = 1024;  // runs beyond these are not supervised

 private:
  Slot* slots_ = nullptr;
  std::vector<Crash> crashes_;
};

}  // namespace hopslope
