// Case isolation (isolation.hpp): fork, a pipe with a length-prefixed result, and a parent
// that polls the pipe, the stop flag and the deadline.
#include "hopslope/isolation.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <exception>
#include <new>
#include <system_error>
#include <utility>

#include "hopslope/params.hpp"

namespace hopslope {
namespace {

// Writes all of `s` (the worker's side); false if the pipe broke.
bool write_all(int fd, const char* p, std::size_t n) {
  while (n > 0) {
    const ssize_t w = ::write(fd, p, n);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return false;
    p += w;
    n -= static_cast<std::size_t>(w);
  }
  return true;
}

// The worker: runs `work`, sends 'R' or 'E', an 8-byte length and the bytes, and exits.
[[noreturn]] void worker_main(int fd, const std::function<std::string()>& work) {
  // Dies with the parent (a parent killed by SIGKILL leaves no worker behind).
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  char tag = 'R';
  std::string bytes;
  try {
    bytes = work();
  } catch (const std::exception& e) {
    tag = 'E';
    bytes = e.what();
  } catch (...) {
    tag = 'E';
    bytes = "an exception that is not a std::exception";
  }
  char head[9];
  head[0] = tag;
  const std::uint64_t n = bytes.size();
  std::memcpy(head + 1, &n, sizeof n);
  const bool ok = write_all(fd, head, sizeof head) && write_all(fd, bytes.data(), bytes.size());
  ::_exit(ok ? 0 : 1);
}

using Clock = std::chrono::steady_clock;

}  // namespace

const char* to_string(WorkerStatus s) {
  switch (s) {
    case WorkerStatus::ok: return "ok";
    case WorkerStatus::failed: return "failed";
    case WorkerStatus::crashed: return "crashed";
    case WorkerStatus::exited: return "exited";
    case WorkerStatus::timed_out: return "timed_out";
    case WorkerStatus::interrupted: return "interrupted";
  }
  return "?";
}

std::string WorkerResult::describe() const {
  switch (status) {
    case WorkerStatus::ok: return "ok";
    case WorkerStatus::failed: return "failed: " + bytes;
    case WorkerStatus::crashed: {
      const char* name = ::strsignal(signal);
      return "crashed (signal " + std::to_string(signal) + ", " + (name != nullptr ? name : "unknown") + ")";
    }
    case WorkerStatus::exited:
      return "exited (status " + std::to_string(exit_status) + ") before it returned a result";
    case WorkerStatus::timed_out: return "timed_out (no result within " + format_double(timeout_s) + " s; killed)";
    case WorkerStatus::interrupted: return "interrupted";
  }
  return "?";
}

IsolateMode parse_isolate_mode(const std::string& text, const std::string& key) {
  if (text == "plugins") return IsolateMode::plugins;
  if (text == "all") return IsolateMode::all;
  if (text == "none") return IsolateMode::none;
  throw ParamError(key, "must be plugins, all or none (got '" + text + "')");
}

double default_case_timeout_s(long long samples) { return 60.0 + 1e-3 * static_cast<double>(samples); }

double parse_case_timeout(const std::string& text, const std::string& key) {
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || errno != 0 || !std::isfinite(v) || v < 0)
    throw ParamError(key, "must be a number of seconds >= 0 (0: no limit); got '" + text + "'");
  return v;
}

namespace {

// One worker between its fork and its end, as the calling thread watches it.
struct Running {
  std::size_t index = 0;
  pid_t pid = -1;
  int fd = -1;
  double timeout_s = 0;
  std::string got;  // head and bytes as read
  bool complete = false;
  bool stopping = false;
  bool reaped = false;
  int wstatus = 0;
  Clock::time_point t0{};
  Clock::time_point stop_at{};
  WorkerResult r;
};

// Forks the worker of work(index); throws std::system_error when pipe or fork fails.
Running start_worker(std::size_t index, double timeout_s, const std::function<std::string(std::size_t)>& work) {
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) throw std::system_error(errno, std::generic_category(), "worker pipe");
  const pid_t pid = ::fork();
  if (pid < 0) {
    const int err = errno;
    ::close(fds[0]);
    ::close(fds[1]);
    throw std::system_error(err, std::generic_category(), "fork of a worker process");
  }
  if (pid == 0) {
    ::close(fds[0]);
    worker_main(fds[1], [&] { return work(index); });
  }
  ::close(fds[1]);
  ::fcntl(fds[0], F_SETFL, ::fcntl(fds[0], F_GETFL) | O_NONBLOCK);
  Running w;
  w.index = index;
  w.pid = pid;
  w.fd = fds[0];
  w.timeout_s = timeout_s;
  w.t0 = Clock::now();
  return w;
}

// A later worker inherits the read ends of the pipes of those before it (fork copies every
// descriptor), never a write end; still EOF does not mark the end: the length prefix does,
// and waitpid the death.
bool parsed(const Running& w) {
  if (w.got.size() < 9) return false;
  std::uint64_t n = 0;
  std::memcpy(&n, w.got.data() + 1, sizeof n);
  return w.got.size() - 9 >= n;
}

void drain(Running& w) {
  char buf[1 << 16];
  for (;;) {
    const ssize_t n = ::read(w.fd, buf, sizeof buf);
    if (n > 0) {
      w.got.append(buf, static_cast<std::size_t>(n));
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    return;
  }
}

void reap(Running& w) {
  while (::waitpid(w.pid, &w.wstatus, 0) < 0 && errno == EINTR) {
  }
  w.reaped = true;
}

// One look at a worker after a poll: true once it has ended (reaped, its bytes read).
bool service(Running& w, const std::atomic<int>* stop, double grace_s, const std::function<void(int)>& on_stop) {
  drain(w);
  if (!w.complete && parsed(w)) w.complete = true;
  if (::waitpid(w.pid, &w.wstatus, WNOHANG) == w.pid) {
    w.reaped = true;
    drain(w);
    w.complete = w.complete || parsed(w);
    return true;
  }
  if (w.complete) {  // the bytes are in; the worker is between its write and _exit
    reap(w);
    return true;
  }
  const Clock::time_point now = Clock::now();
  if (stop != nullptr && stop->load() != 0 && w.r.status != WorkerStatus::interrupted) {
    w.r.status = WorkerStatus::interrupted;
    w.stopping = true;
    if (on_stop && grace_s > 0) on_stop(static_cast<int>(w.pid));
    w.stop_at = now + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(grace_s));
  }
  if (!w.stopping && w.timeout_s > 0 && std::chrono::duration<double>(now - w.t0).count() > w.timeout_s) {
    w.r.status = WorkerStatus::timed_out;
    w.r.timeout_s = w.timeout_s;
    w.stopping = true;
    w.stop_at = now;
  }
  if (w.stopping && now >= w.stop_at) {
    ::kill(w.pid, SIGKILL);
    reap(w);
    drain(w);
    w.complete = parsed(w);
    return true;
  }
  return false;
}

// What an ended worker gives.
WorkerResult finish(Running& w) {
  ::close(w.fd);
  w.fd = -1;
  WorkerResult r = std::move(w.r);
  const int ws = w.wstatus;
  if (r.status == WorkerStatus::interrupted || r.status == WorkerStatus::timed_out) {
    // A worker that finished in its grace time still counts: its bytes are whole.
    if (!(w.complete && WIFEXITED(ws) && WEXITSTATUS(ws) == 0)) return r;
    r.status = WorkerStatus::ok;
  }
  if (w.complete && WIFEXITED(ws) && WEXITSTATUS(ws) == 0) {
    r.status = w.got[0] == 'E' ? WorkerStatus::failed : WorkerStatus::ok;
    r.bytes = w.got.substr(9);
    return r;
  }
  if (WIFSIGNALED(ws)) {
    r.status = WorkerStatus::crashed;
    r.signal = WTERMSIG(ws);
  } else {
    r.status = WorkerStatus::exited;
    r.exit_status = WIFEXITED(ws) ? WEXITSTATUS(ws) : -1;
  }
  return r;
}

// Kills and reaps what is still running (a failed fork, a `done` that threw).
void kill_all(std::vector<Running>& running) {
  for (Running& w : running) {
    ::kill(w.pid, SIGKILL);
    reap(w);
    ::close(w.fd);
  }
  running.clear();
}

}  // namespace

void run_in_workers(std::size_t count, int jobs, const std::function<std::string(std::size_t)>& work,
                    const std::function<double(std::size_t)>& timeout_of, const std::atomic<int>* stop,
                    const std::function<void(std::size_t, WorkerResult&&)>& done, double grace_s,
                    const std::function<void(int)>& on_stop) {
  const std::size_t most = static_cast<std::size_t>(std::max(1, jobs));
  std::vector<Running> running;
  running.reserve(most);
  std::vector<pollfd> fds;
  fds.reserve(most);
  std::size_t next = 0;
  try {
    for (;;) {
      while (next < count && running.size() < most && (stop == nullptr || stop->load() == 0)) {
        running.push_back(start_worker(next, timeout_of ? timeout_of(next) : 0.0, work));
        ++next;
      }
      if (running.empty()) return;  // all done, or stopped before the rest were started
      fds.clear();
      for (const Running& w : running) fds.push_back(pollfd{w.fd, POLLIN, 0});
      ::poll(fds.data(), fds.size(), 20);
      for (std::size_t k = 0; k < running.size();) {
        if (!service(running[k], stop, grace_s, on_stop)) {
          ++k;
          continue;
        }
        Running w = std::move(running[k]);
        running.erase(running.begin() + static_cast<std::ptrdiff_t>(k));
        WorkerResult r = finish(w);
        done(w.index, std::move(r));
      }
    }
  } catch (...) {
    kill_all(running);
    throw;
  }
}

WorkerResult run_in_worker(const std::function<std::string()>& work, double timeout_s, const std::atomic<int>* stop,
                           double grace_s, const std::function<void(int)>& on_stop) {
  WorkerResult out;
  out.status = WorkerStatus::interrupted;  // stopped before the worker was started
  run_in_workers(
      1, 1, [&](std::size_t) { return work(); }, [&](std::size_t) { return timeout_s; }, stop,
      [&](std::size_t, WorkerResult&& r) { out = std::move(r); }, grace_s, on_stop);
  return out;
}

// ---- RunSupervisor ----

namespace {
// What a crash-signal handler can reach: the slots of the armed supervisor and, per thread,
// the run that thread is in. (A handler reaches no state but a static one.)
std::atomic<RunSupervisor::Slot*> crash_slots{nullptr};
thread_local long current_run = -1;

extern "C" void mark_crashed_run(int sig) {
  const long i = current_run;
  RunSupervisor::Slot* slots = crash_slots.load();
  if (slots != nullptr && i >= 0 && static_cast<std::size_t>(i) < RunSupervisor::kSlots) slots[i].state.store(3);
  ::signal(sig, SIG_DFL);
  ::raise(sig);
}
}  // namespace

RunSupervisor::RunSupervisor() {
  void* p = ::mmap(nullptr, sizeof(Slot) * kSlots, PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
  if (p == MAP_FAILED) throw std::system_error(errno, std::generic_category(), "shared memory of the run supervisor");
  slots_ = static_cast<Slot*>(p);
  for (std::size_t i = 0; i < kSlots; ++i) {
    new (&slots_[i].state) std::atomic<int>(0);
    slots_[i].label[0] = '\0';
  }
}

RunSupervisor::~RunSupervisor() {
  if (crash_slots.load() == slots_) crash_slots.store(nullptr);
  ::munmap(slots_, sizeof(Slot) * kSlots);
}

void RunSupervisor::arm() const {
  crash_slots.store(slots_);
  struct sigaction sa {};
  sa.sa_handler = mark_crashed_run;
  sigemptyset(&sa.sa_mask);
  // Not SA_RESETHAND: with it, a second thread that crashes while the first is in the
  // handler meets the default action and can end the process before the first has marked its
  // run (then no run is found and the whole command is reported failed). Without it, every
  // crashing thread marks its run first, and only then resets the action and re-raises, so a
  // mark always precedes the process's end.
  sa.sa_flags = SA_NODEFER;
  for (const int sig : {SIGSEGV, SIGBUS, SIGILL, SIGFPE, SIGABRT}) ::sigaction(sig, &sa, nullptr);
}

long RunSupervisor::crashed_run() {
  long found = -1;
  for (std::size_t i = 0; i < kSlots; ++i) {
    if (slots_[i].state.load() == 3 && found < 0) found = static_cast<long>(i);
    slots_[i].state.store(0);
  }
  return found;
}

void RunSupervisor::record_crash(std::size_t i, const std::string& why) {
  const std::string label(slots_[i].label, ::strnlen(slots_[i].label, sizeof slots_[i].label));
  crashes_.push_back({i, why, label});
}

bool RunSupervisor::skip(std::size_t i, const RunRequest& r, RunResult& out) const {
  for (const Crash& c : crashes_) {
    if (c.run != i) continue;
    out = RunResult{};
    out.engine = r.engine;
    out.scenario = r.scenario;
    out.status = RunStatus::crashed;
    out.status_sample = 0;
    out.status_reason = "its worker process " + c.why + " in this run (an earlier attempt); no result";
    return true;
  }
  return false;
}

void RunSupervisor::begin(std::size_t i, const RunRequest& r) const {
  current_run = static_cast<long>(i);
  if (i >= kSlots) return;
  const std::string& label = r.label;  // the run's key: engine, mode, alpha0
  const std::size_t n = std::min(label.size(), sizeof slots_[i].label - 1);
  std::memcpy(slots_[i].label, label.data(), n);
  slots_[i].label[n] = '\0';
  slots_[i].state.store(1);
}

void RunSupervisor::end(std::size_t i) const {
  if (i < kSlots) slots_[i].state.store(2);
  current_run = -1;
}

}  // namespace hopslope
