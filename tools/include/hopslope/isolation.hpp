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
#include <functional>
#include <string>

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

// Runs `work` in a forked worker and waits for it. `timeout_s` <= 0: no limit. `grace_s`:
// on a stop, how long the worker is given to exit by itself after `on_stop(pid)` (which may
// forward the signal) before it is killed; 0 kills it at once. Throws std::system_error when
// no worker can be started (pipe or fork fails).
WorkerResult run_in_worker(const std::function<std::string()>& work, double timeout_s, const std::atomic<int>* stop,
                           double grace_s = 0.0, const std::function<void(int)>& on_stop = {});

}  // namespace hopslope
