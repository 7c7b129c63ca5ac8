// hopslope: run the paper's hopper on the core model and on every built engine.
#include <fcntl.h>
#include <poll.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <functional>
#include <iostream>
#include <memory>
#include <new>
#include <string>
#include <system_error>
#include <thread>

#include "hopslope/commands.hpp"
#include "hopslope/controller_plugin.hpp"
#include "hopslope/export_cli.hpp"
#include "hopslope/trajectory_file.hpp"
#include "hopslope/isolation.hpp"
#include "hopslope/runner.hpp"
#include "hopslope/scenario_io.hpp"
#include "hopslope/output.hpp"
#include "hopslope/params.hpp"
#include "hopslope/sweep_cli.hpp"
#include "hopslope/tolerance.hpp"

namespace {

// SIGINT and SIGTERM are blocked in every thread and taken by one thread with sigwait();
// it stores the signal number in `stop`, which the runs poll (every kStopCheckSamples
// samples), the plot helper's wait loop polls, and the publishing step checks. The
// command then unwinds: the temporary result folder is removed and the exit status is
// 128 + signal. (A second signal changes nothing: cleanup is short.)
//
// Threads that a shared library starts before main() (OpenBLAS starts its thread pool in
// its constructor; the opt-in Siconos and Simbody engines link it) do not have the signals blocked, and the kernel may
// deliver a process-directed SIGINT to one of them: with the default action that ends the
// process at once, without cleanup. So SIGINT and SIGTERM also get a handler, which does
// what the sigwait thread does (stores the signal number in the same flag); it runs only
// in such foreign threads, since every thread of hopslope's own has the signals blocked.
// A handler can reach no state but a static one: `signal_target` is that one pointer.
std::atomic<std::atomic<int>*> signal_target{nullptr};
static_assert(std::atomic<std::atomic<int>*>::is_always_lock_free && std::atomic<int>::is_always_lock_free,
              "the signal handler needs lock-free atomics");

extern "C" void store_stop_signal(int sig) {
  if (std::atomic<int>* flag = signal_target.load()) {
    int expected = 0;
    flag->compare_exchange_strong(expected, sig);
  }
}
class SignalStop {
 public:
  SignalStop() {
    sigemptyset(&set_);
    sigaddset(&set_, SIGINT);
    sigaddset(&set_, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &set_, nullptr);
    signal_target.store(&stop_);
    struct sigaction sa {};
    sa.sa_handler = store_stop_signal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESTART;
    sigaction(SIGINT, &sa, nullptr);
    sigaction(SIGTERM, &sa, nullptr);
    try {
      thread_ = std::thread([this] {
        for (;;) {
          int sig = 0;
          if (sigwait(&set_, &sig) != 0) continue;
          if (done_.load()) return;
          int expected = 0;
          stop_.compare_exchange_strong(expected, sig);
        }
      });
    } catch (const std::system_error&) {
      // No thread to spare (a memory limit): the signals are unblocked and the handler
      // stores them in the flag in whichever thread they reach.
      pthread_sigmask(SIG_UNBLOCK, &set_, nullptr);
    }
  }
  ~SignalStop() {
    signal_target.store(nullptr);
    struct sigaction sa {};
    sa.sa_handler = SIG_DFL;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, nullptr);
    sigaction(SIGTERM, &sa, nullptr);
    if (!thread_.joinable()) return;
    done_.store(true);
    pthread_kill(thread_.native_handle(), SIGTERM);
    thread_.join();
  }
  SignalStop(const SignalStop&) = delete;
  SignalStop& operator=(const SignalStop&) = delete;
  const std::atomic<int>* flag() const { return &stop_; }
  // In a forked worker (isolation.hpp), which has no signal thread: one that turns the
  // SIGINT/SIGTERM the parent forwards into the same stop flag, so the worker unwinds
  // (its temporary result folder removed) as the whole command would.
  void start_in_worker() {
    try {
      std::thread([this] {
        for (;;) {
          int sig = 0;
          if (sigwait(&set_, &sig) != 0) continue;
          int expected = 0;
          stop_.compare_exchange_strong(expected, sig);
        }
      }).detach();
    } catch (const std::system_error&) {
      pthread_sigmask(SIG_UNBLOCK, &set_, nullptr);
    }
  }

 private:
  sigset_t set_{};
  std::atomic<int> stop_{0};
  std::atomic<bool> done_{false};
  std::thread thread_;
};

// Error messages are one line: a line break in a path or a value is shown as '?'.
std::string one_line(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r') c = '?';
  return s;
}

// Our standard output, kept apart from fd 1: at start the real stdout is moved to a private
// descriptor and fd 1 is pointed at stderr, so that whatever an engine library prints with
// printf (Bullet, ODE and MuJoCo all can) goes to stderr and never into the table or the
// --json value. std::cout writes to the private descriptor.
class PrivateStdout {
 public:
  PrivateStdout() {
    const int fd = ::fcntl(STDOUT_FILENO, F_DUPFD_CLOEXEC, 3);
    if (fd < 0) return;  // then std::cout stays on fd 1
    file_ = ::fdopen(fd, "w");
    if (file_ == nullptr) {
      ::close(fd);
      return;
    }
    ::dup2(STDERR_FILENO, STDOUT_FILENO);
    buf_.file = file_;
    old_ = std::cout.rdbuf(&buf_);
  }
  ~PrivateStdout() {
    if (old_ != nullptr) std::cout.rdbuf(old_);
  }
  PrivateStdout(const PrivateStdout&) = delete;
  PrivateStdout& operator=(const PrivateStdout&) = delete;

  // Whether our stdout can take the output, as far as can be known before writing: a pipe
  // whose reader is gone (EPIPE) or /dev/full (ENOSPC) cannot. Checked before a command
  // runs, so that it fails before it publishes anything rather than after.
  int known_unwritable() const {
    const int fd = file_ != nullptr ? ::fileno(file_) : STDOUT_FILENO;
    struct stat st {};
    if (::fstat(fd, &st) != 0) return errno;
    if (S_ISCHR(st.st_mode) && major(st.st_rdev) == 1 && minor(st.st_rdev) == 7) return ENOSPC;
    if (S_ISFIFO(st.st_mode) || S_ISSOCK(st.st_mode)) {
      pollfd p{fd, POLLOUT, 0};
      if (::poll(&p, 1, 0) == 1 && (p.revents & (POLLERR | POLLHUP)) != 0) return EPIPE;
    }
    return 0;
  }

  // Flushes and closes our stdout; false (errno set) if any byte was not written.
  bool close() {
    std::cout.flush();
    bool ok = !std::cout.fail();
    if (file_ == nullptr) return ok && std::fflush(stdout) == 0 && std::ferror(stdout) == 0;
    errno = 0;
    ok = std::fflush(file_) == 0 && std::ferror(file_) == 0 && ok;
    const int err = buf_.error != 0 ? buf_.error : (errno != 0 ? errno : EIO);
    std::cout.rdbuf(old_);
    old_ = nullptr;
    const bool closed = std::fclose(file_) == 0;
    file_ = nullptr;
    if (ok && !closed) return false;
    errno = err;
    return ok;
  }

 private:
  // Keeps the errno of the first failed write: by the time the failure is reported, later
  // calls have overwritten errno (a message ending "failed: Success").
  struct FileBuf : std::streambuf {
    FILE* file = nullptr;
    int error = 0;
    void note() {
      if (error == 0) error = errno != 0 ? errno : EIO;
    }
    int_type overflow(int_type c) override {
      if (traits_type::eq_int_type(c, traits_type::eof())) return traits_type::not_eof(c);
      if (std::fputc(traits_type::to_char_type(c), file) != EOF) return c;
      note();
      return traits_type::eof();
    }
    std::streamsize xsputn(const char* s, std::streamsize n) override {
      const std::size_t w = std::fwrite(s, 1, static_cast<std::size_t>(n), file);
      if (w != static_cast<std::size_t>(n)) note();
      return static_cast<std::streamsize>(w);
    }
    int sync() override {
      if (std::fflush(file) == 0) return 0;
      note();
      return -1;
    }
  };
  FILE* file_ = nullptr;
  FileBuf buf_;
  std::streambuf* old_ = nullptr;
};

// The exit status when our stdout is a pipe whose reader went away and no --out was given
// (`hopslope run --json | head -1`): 141, what a filter killed by SIGPIPE exits with, and no
// message: the reader chose to stop reading. With --out it is an error like any other write
// failure (exit 1, a message), since the folder's fate must be told.
constexpr int kReaderGone = 128 + SIGPIPE;

// Every byte for stdout and stderr is flushed and checked before exit: a full disk, a
// closed or broken pipe, /dev/full all exit 1 with a message (on stderr, if it works); a
// pipe whose reader left, without --out, exits kReaderGone in silence.
int finish(int rc, PrivateStdout& out, bool published = false) {
  if (!out.close()) {
    const int err = errno != 0 ? errno : EIO;
    if (err == EPIPE && !published) return rc == 0 ? kReaderGone : rc;
    std::fprintf(stderr, "hopslope: error: writing standard output failed: %s%s\n", std::strerror(err),
                 rc == 0 && published ? " (the --out folder was published whole before)" : "");
    rc = rc == 0 ? 1 : rc;
  }
  std::cerr.flush();
  if (std::cerr.fail() || std::fflush(stderr) != 0 || std::ferror(stderr) != 0) rc = rc == 0 ? 1 : rc;
  return rc;
}

// fds 0-2 must be open before anything else is: a file opened later must never land on
// fd 1 and receive the table. A closed stdout is an error (everything prints there).
bool standard_fds_open() {
  bool stdout_open = true;
  for (int fd = 0; fd <= 2; ++fd) {
    if (::fcntl(fd, F_GETFD) != -1) continue;
    if (fd == STDOUT_FILENO) stdout_open = false;
    const int n = ::open("/dev/null", fd == 0 ? O_RDONLY : O_WRONLY);
    if (n != fd && n >= 0) ::close(n);
  }
  return stdout_open;
}

void add_plugin_option(CLI::App* app, hopslope::cli::CommonArgs& c) {
  app->add_option("--plugin", c.plugins,
                  "load a plugin (a shared library built against an installed hopslope) that provides engines, controllers or both: a path, which must contain a /, e.g. ./x.so, "
                  "or a bare name "
                  "looked up as libhopslope_<name>.so in $HOPSLOPE_PLUGIN_PATH, then <prefix>/lib/hopslope/plugins "
                  "(repeatable). An engine named with --engine(s) that is not built in is looked up there too.");
}

// --plot-format of every command that draws: png, svg or pdf.
void add_plot_format(CLI::App* app, std::string& format, const std::string& help) {
  app->add_option("--plot-format", format, help)->check(CLI::IsMember({"png", "svg", "pdf"}))->capture_default_str();
}

// --trajectory-format of the commands that write trajectories (run, paper, compare).
void add_trajectory_format(CLI::App* app, hopslope::cli::CommonArgs& c) {
  app->add_option("--trajectory-format", c.trajectory_format,
                  std::string("with --out: each run's trajectory as csv (traj_*.csv, text) or hdf5 (traj_*.h5: one "
                              "dataset per CSV column, the same values as float64 (stance int8), the unit as its "
                              "attribute 'unit', the run's provenance as file attributes; h5py reads it; the plots "
                              "and report.html read it with python3-h5py)") +
                      (hopslope::hdf5_available() ? "" : "; this build has no HDF5, so only csv"))
      ->check(CLI::IsMember({"csv", "hdf5"}))
      ->capture_default_str();
}

void add_common(CLI::App* app, hopslope::cli::CommonArgs& c, bool with_scenario = true, bool with_jobs = true) {
  app->add_flag("--yes", c.yes, "run even when a run has more than 1e8 samples (duration_s / dt_s)");
  if (with_scenario)
    app->add_option("--scenario", c.scenario, "built-in scenario name or path to a scenario .json")
        ->capture_default_str();
  app->add_option("--set", c.sets,
                  "override a parameter, key=value (repeatable; 'hopslope params' lists every key; "
                  "engine settings are <engine>.<key>=value, controller settings <controller>.<key>=value: "
                  "'hopslope controllers' lists them)");
  app->add_flag("--json", c.json, "print machine-readable JSON on stdout instead of the table");
  add_plugin_option(app, c);
  app->add_option("--out", c.out, "directory for JSON, CSV, Markdown and PNG output (created if missing)");
  app->add_flag("!--no-plots", c.plots, "with --out: do not run the plotting script (no plots, no report.html)");
  add_plot_format(app, c.plot_format, "with --out: the plots' file format (report.html inlines png and svg)");
  if (with_jobs)
    app->add_option("--jobs", c.jobs, "parallel runs (default: all cores); results do not depend on it")
        ->check(hopslope::sweep::whole_number(0));
}

// What a forked worker needs of main(): its signal thread restarted, its stdout closed.
struct WorkerHooks {
  SignalStop* signals = nullptr;
  PrivateStdout* out = nullptr;
  bool* out_given = nullptr;  // set by run_main: the command has --out (a folder it publishes)
};

int run_main(int argc, char** argv, const std::atomic<int>* stop, const WorkerHooks& hooks);

}  // namespace

int main(int argc, char** argv) {
  if (!standard_fds_open()) {
    std::fputs("hopslope: error: standard output is closed\n", stderr);
    return 1;
  }
  ::signal(SIGPIPE, SIG_IGN);  // a closed pipe is a write error we report, not a silent death
  PrivateStdout out;
  int rc = 1;
  bool out_given = false;
  {
    SignalStop signals;
    rc = run_main(argc, argv, signals.flag(), WorkerHooks{&signals, &out, &out_given});
    if (rc == 0 && signals.flag()->load() != 0) {
      std::fprintf(stderr, "hopslope: interrupted by signal %d after the result was complete\n", signals.flag()->load());
      rc = 128 + signals.flag()->load();
    }
  }
  return finish(rc, out, out_given);
}

namespace {

// --isolate and --case-timeout of run, compare and paper.
struct IsolationArgs {
  std::string mode;     // "" = plugins
  std::string timeout;  // "" = the default
};

void add_isolation(CLI::App* app, IsolationArgs& a) {
  app->add_option("--isolate", a.mode,
                  "plugins | all | none: run the command's runs in a worker process when it uses an engine plugin "
                  "(default), always, or never; a worker that crashes, exits or hangs is reported in one line, exit 1");
  app->add_option("--case-timeout", a.timeout,
                  "seconds: with isolation, the worker's wall-time limit (default for run: 60 s + 1 ms per sample; for "
                  "compare and paper: none); 0: no limit");
}

// The first option of the selected (sub)commands given an empty value ("" if none).
std::string empty_option(const CLI::App& app) {
  for (const CLI::Option* o : app.get_options()) {
    if (o->count() == 0 || o->get_type_size() == 0) continue;  // not given, or a flag
    for (const std::string& r : o->results())
      if (r.empty()) return o->get_name();
  }
  for (const CLI::App* sub : app.get_subcommands()) {
    const std::string e = empty_option(*sub);
    if (!e.empty()) return e;
  }
  return "";
}

// Error handling shared by the command and its worker: one line, the exit status.
template <class F>
int guarded(F&& f) {
  try {
    return f();
  } catch (const hopslope::ParamError& e) {
    std::cerr << "hopslope: bad input: " << one_line(e.what()) << "\n";
    return 2;
  } catch (const hopslope::Interrupted& e) {
    std::cerr << "hopslope: " << e.what() << "; nothing written\n";
    return 128 + e.signal();
  } catch (const std::bad_alloc&) {
    std::fputs("hopslope: error: out of memory; nothing written\n", stderr);
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "hopslope: error: " << one_line(e.what()) << "\n";
    return 1;
  }
}

// The command in a worker process (isolation.hpp): the worker prints and publishes
// everything itself and returns its exit status; a worker that dies, exits early or
// hangs is reported here in one line with exit status 1.
// With a supervisor (compare): a worker that crashed in one of its runs is started again
// with that run recorded as crashed, until an attempt ends; that row's status is crashed.
int run_isolated(const char* command, const std::function<int()>& body, double timeout_s,
                 const std::atomic<int>* stop, const WorkerHooks& hooks, hopslope::RunSupervisor* sup = nullptr) {
  hopslope::WorkerResult w;
  for (;;) {
    w = hopslope::run_in_worker(
        [&] {
          hooks.signals->start_in_worker();
          if (sup != nullptr) sup->arm();
          int rc = guarded(body);
          rc = finish(rc, *hooks.out, *hooks.out_given);
          return std::to_string(rc);
        },
        timeout_s, stop, 0.5, [stop](int pid) { ::kill(pid, stop->load()); });
    if (sup == nullptr || w.status != hopslope::WorkerStatus::crashed) break;
    const long run = sup->crashed_run();
    if (run < 0) break;  // not in a run: the whole command failed
    sup->record_crash(static_cast<std::size_t>(run), w.describe());
  }
  switch (w.status) {
    case hopslope::WorkerStatus::ok: {
      const int rc = std::stoi(w.bytes);
      if (sup == nullptr || sup->crashes().empty() || rc >= 2) return rc;
      std::string runs;
      // In run order, not in the order the attempts met them (with --jobs > 1 two runs may
      // crash in either order): the same line for the same command.
      std::vector<hopslope::RunSupervisor::Crash> crashed = sup->crashes();
      std::sort(crashed.begin(), crashed.end(), [](const auto& a, const auto& b) { return a.run < b.run; });
      for (const auto& c : crashed)
        runs += (runs.empty() ? "'" : ", '") + one_line(c.label) + "' " + c.why;
      std::fprintf(stderr, "hopslope: %s: run%s %s in the %s worker process; every other run was made, and the "
                   "result %s with status crashed for %s\n",
                   command, sup->crashes().size() > 1 ? "s" : "", runs.c_str(), command,
                   *hooks.out_given ? "published" : "printed", sup->crashes().size() > 1 ? "those rows" : "that row");
      return 1;
    }
    case hopslope::WorkerStatus::interrupted:
      std::fprintf(stderr, "hopslope: interrupted by signal %d (the %s worker was killed); nothing written\n",
                   stop->load(), command);
      return 128 + stop->load();
    default:
      std::fprintf(stderr, "hopslope: %s: %s; its worker process %s; nothing written\n", command,
                   hopslope::to_string(w.status), one_line(w.describe()).c_str());
      return 1;
  }
}

int run_main(int argc, char** argv, const std::atomic<int>* stop, const WorkerHooks& hooks) {
  namespace cli = hopslope::cli;
  CLI::App app{
      "hopslope: the slope-hopping spring-mass robot of Roberts et al., on the paper's own discrete-time model "
      "(engine 'core') and rebuilt in rigid-body engines, with the paper's two-step slope compensator.\n"
      "Exit status (every subcommand): 0 done; 1 it ran but something failed, and the message says what was and was "
      "not published (nothing, for a failure before publishing: a read-only or full destination, an "
      "isolated engine that crashed, exited or timed out, except a compare run whose worker crashed, which is a row "
      "with status crashed, the others published; for 'run' also a run that did not end healthy, published "
      "with its status; a plot or report.html that failed, the data published with PLOTS-FAILED.txt; 'conformance': a check failed; 'sweep merge': missing cases or conflicting records); 2 bad "
      "input, one line, nothing written (--out \"\" and other empty values, a run shorter than one sample, "
      "denormals, malformed scenario files and sweep specs, edited sweep records); 130/143 stopped by SIGINT/SIGTERM "
      "(worker processes too); 141, no message, standard output a pipe whose reader went away (`| head`) and no "
      "--out (with --out: 1 and a message)."};
  app.require_subcommand(1);
  app.set_version_flag("--version", "hopslope 0.1.0");

  cli::RunArgs run;
  CLI::App* run_cmd = app.add_subcommand("run", "simulate one scenario on one engine and print its metrics");
  run_cmd->add_option("--engine", run.engine, "engine to run ('hopslope engines' lists them)")->capture_default_str();
  run_cmd->add_option("--control", run.control, "compensator mode: " + hopslope::control_mode_names() + " (default: the scenario's)");
  run_cmd->add_option("--controller", run.controller,
                      "the controller that runs the hopper ('hopslope controllers' lists them; default: the scenario's "
                      "'controller', paper = the paper's compensator)");
  add_common(run_cmd, run.common, true, false);
  add_trajectory_format(run_cmd, run.common);
  IsolationArgs run_iso, paper_iso, compare_iso;
  add_isolation(run_cmd, run_iso);
  run_cmd->footer(
      "With --out DIR: DIR/run.json (the JSON of --json), DIR/trajectory.csv (every <decimation>-th sample; "
      "--set decimation=N; trajectory.h5 with --trajectory-format hdf5), DIR/paths.png (x-z paths) and DIR/drift.png (drift against time); for a run in space "
      "also DIR/top.png (x-y paths seen from above); DIR/report.html (the tables, the plots and the hops animated, "
      "offline).");

  cli::PaperArgs paper;
  CLI::App* paper_cmd = app.add_subcommand(
      "paper", "the paper's section V runs (a), (b), (c) and the compensator modes none/step1/both, beside the "
               "paper's 79 cm / 2.25 cm / 13 um, each with its sensitivity to alpha0");
  paper_cmd->add_option("--engine", paper.engine, "engine to run")->capture_default_str();
  paper_cmd->add_option("--tilts", paper.tilts_deg, "alpha0 values (deg) for the sensitivity sweep")
      ->delimiter(',')
      ->capture_default_str();
  add_common(paper_cmd, paper.common, false);
  add_trajectory_format(paper_cmd, paper.common);
  add_isolation(paper_cmd, paper_iso);

  cli::CompareArgs compare;
  CLI::App* compare_cmd = app.add_subcommand(
      "compare",
      "every engine x {none, step1, both} on one scenario, plus each engine's no-control drift over alpha0; "
      "table, JSON, CSV, Markdown report and plots");
  compare_cmd->add_option("--engines", compare.engines, "comma-separated engines (default: every built engine; in space, every one with a 3-D scene)")
      ->delimiter(',');
  compare_cmd->add_option("--tilts", compare.tilts_deg, "alpha0 values (deg) for the no-control sweep")
      ->delimiter(',')
      ->capture_default_str();
  compare_cmd->add_option("--controllers", compare.controllers,
                          "comma-separated controllers ('hopslope controllers'): instead of the engine x mode table, the "
                          "controller x engine x slope table, one run each (paper in mode both unless --set control=...)")
      ->delimiter(',');
  compare_cmd->add_option("--controller", compare.controller, "one controller: --controllers with one name");
  compare_cmd->add_option("--slopes", compare.slopes_deg,
                          "with --controllers: the slopes (deg) of the table (default: the scenario's slope_deg)")
      ->delimiter(',');
  add_common(compare_cmd, compare.common);
  add_trajectory_format(compare_cmd, compare.common);
  add_isolation(compare_cmd, compare_iso);
  compare_cmd->footer(
      "With --out DIR: runs.json, summary.csv, report.md, traj_<engine>_<mode>.csv (.h5 with --trajectory-format hdf5), paths.png (x-z paths per engine "
      "and mode, like the paper's Figs. 2-4) and drift.png (drift against time, all engines); for a scenario in space "
      "(slope30_3d, cross_slope, or slope_heading_deg / tilt_azimuth_deg / scene_3d set) also top.png (x-y paths); "
      "report.html (the tables, the plots and every run animated side by side, offline). With --controllers: "
      "runs.json, summary.csv, compare.txt and traj_<controller>_<engine>_s<slope>.csv (and the plots for one slope).");

  cli::BenchArgs bench;
  CLI::App* bench_cmd = app.add_subcommand(
      "bench", "step throughput (steps/s, real-time factor) of every engine on slope30, compensator off and on, "
               "flight only and whole run; --accuracy adds the dt sweep from 5 us to 1 ms");
  bench_cmd->add_option("--engines", bench.engines, "comma-separated engines (default: every built engine)")
      ->delimiter(',');
  bench_cmd->add_flag("--accuracy", bench.accuracy, "also sweep dt: error against the finest dt and against core");
  bench_cmd->add_option("--dts", bench.dts_s, "dt values (s) for --accuracy")->delimiter(',')->capture_default_str();
  bench_cmd->add_flag("--quick", bench.quick,
                      "a first look in seconds: 0.5 s runs (a --set duration_s still wins) and a tenth of core's batch "
                      "steps; numbers are noisier than the default's");
  bench_cmd->add_option("--repeat", bench.repeat,
                        "time each case N times, keep the fastest; with N > 1 also the spread (min / median / max "
                        "steps/s; in throughput.csv and --json always)")
      ->check(hopslope::sweep::whole_number(1))
      ->capture_default_str();
  add_common(bench_cmd, bench.common, true, false);  // one case at a time: --jobs would change nothing
  bench_cmd->footer("With --out DIR: throughput.csv, machine.csv, bench.txt and, with --accuracy, accuracy.csv and "
                    "accuracy.png (bench/plot_accuracy.py).");

  cli::ConformanceArgs conf;
  CLI::App* conf_cmd = app.add_subcommand(
      "conformance",
      "run the engine conformance suite (the checks the ctest tests run: free flight, flat drop, the foot on the "
      "slope, the match with core before touchdown, save/restore, determinism, declared capabilities; in space, for "
      "an engine with a 3-D scene: free flight, sticking in every direction, sliding at an angle to the fall line) on one "
      "engine, built in or from --plugin, with the tolerances the engine declares; exit 1 if a check fails");
  conf_cmd->add_option("--engine", conf.engine, "engine to check (default: the engine of the one --plugin)");
  conf_cmd->add_option("--check", conf.checks, "run only this check (repeatable; default: all)");
  conf_cmd->add_option("--set", conf.common.sets,
                       "an engine setting of the engine checked, <engine>.<key>=value (repeatable), put into every "
                       "run of that engine; the tolerances stay those declared for its defaults");
  conf_cmd->add_flag("--json", conf.common.json, "print one JSON object on stdout instead of the table");
  add_plugin_option(conf_cmd, conf.common);
  conf_cmd->footer("Each check prints its measures, each with its tolerance: a measure passes when |value| <= tolerance; a "
                   "check that does not apply to the engine (in space, on an engine without a 3-D scene) prints SKIP and why. "
                   "Exit status: 0 every check passed, 1 a check failed, 2 bad input (an unknown engine, a plugin "
                   "that cannot be loaded).");

  cli::PlotArgs plot_args;
  CLI::App* plot_cmd = app.add_subcommand(
      "plot", "draw the plots and report.html of a result folder (run, compare, paper or sweep) again from its data; "
              "the folder is published again whole, its data unchanged");
  plot_cmd->add_option("dir", plot_args.dir, "a hopslope result folder")->required();
  add_plot_format(plot_cmd, plot_args.plot_format, "the plots' file format");
  plot_cmd->footer("Exit status: 0 drawn, 2 not a hopslope result folder, 1 a plot failed (the folder is published with "
                   "its data and PLOTS-FAILED.txt).");

  CLI::App* params_cmd = app.add_subcommand(
      "params", "list every scenario parameter with its unit and slope30 value, then every engine's settings "
                "(<engine>.<key>) with default, bounds, unit and meaning");
  cli::CommonArgs params_args;
  add_plugin_option(params_cmd, params_args);
  cli::CommonArgs engines_args;
  CLI::App* engines_cmd = app.add_subcommand(
      "engines", "list the engines built into this binary (and those of --plugin): name, '3-D' or 'planar' (whether it "
                 "has a 3-D scene), description");
  add_plugin_option(engines_cmd, engines_args);
  bool engines_all = false;
  engines_cmd->add_flag("--all", engines_all,
                        "also every plugin in the plugin search path ($HOPSLOPE_PLUGIN_PATH, then the install's "
                        "lib/hopslope/plugins), loaded to read its name: among them the engines built as plugins, "
                        "which a command loads when it names them");
  cli::CommonArgs controllers_args;
  CLI::App* controllers_cmd = app.add_subcommand(
      "controllers", "list the controllers built into this binary (and those of --plugin) with their settings "
                     "(<controller>.<key>): default, bounds, unit and meaning");
  add_plugin_option(controllers_cmd, controllers_args);
  const auto sweep_cli = hopslope::sweep::add_sweep_command(app);
  const auto tolerance_cli = hopslope::tolerance::add_tolerance_command(app);
  const auto export_cli = hopslope::scene_export::add_export_command(app);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // CLI11's own errors in the one-line form of every other refusal.
    std::cerr << "hopslope: bad input: " << one_line(e.what()) << " (--help lists the options)\n";
    return 2;
  }
  for (const CLI::App* sub = &app; sub != nullptr;) {
    const CLI::Option* o = sub->get_option_no_throw("--out");
    if (o != nullptr && o->count() > 0) *hooks.out_given = true;
    const auto subs = sub->get_subcommands();
    sub = subs.empty() ? nullptr : subs.front();
  }
  // Standard output that is known not to take the output fails the command before it runs
  // (and publishes) anything.
  if (const int err = hooks.out->known_unwritable(); err != 0) {
    if (err == EPIPE && !*hooks.out_given) return kReaderGone;  // nobody reads: nothing to run, nothing to say
    std::fprintf(stderr, "hopslope: error: writing standard output failed: %s (known before the command ran); nothing run\n", std::strerror(err));
    return 1;
  }
  // An option given an empty value is refused, never taken as not given (--out "" is not
  // "no --out").
  if (const std::string empty = empty_option(app); !empty.empty()) {
    std::cerr << "hopslope: bad input: " << empty << ": empty value\n";
    return 2;
  }
  for (cli::CommonArgs* c : {&run.common, &paper.common, &compare.common, &bench.common, &conf.common}) {
    c->stop = stop;
    c->argv.assign(argv, argv + argc);  // the command line, for the provenance of what it writes
  }
  // The engines of this command: the built-in ones and the plugins it names, owned here
  // and passed down (CommonArgs::engines); plugin libraries stay loaded until exit.
  hopslope::EngineSet engines = hopslope::EngineSet::builtin();
  hopslope::ControllerSet controllers = hopslope::ControllerSet::builtin();
  hopslope::PluginSet plugins;
  plugins.set_install_plugin_dir(cli::install_plugin_dir());
  const auto dispatch = [&]() -> int {
    if (*run_cmd) return cli::cmd_run(run);
    if (*paper_cmd) return cli::cmd_paper(paper);
    if (*compare_cmd) return cli::cmd_compare(compare);
    if (*bench_cmd) return cli::cmd_bench(bench);
    if (*params_cmd) return cli::cmd_params(params_args);
    if (*plot_cmd) {
      plot_args.stop = stop;
      return cli::cmd_plot(plot_args);
    }
    if (*conf_cmd) return cli::cmd_conformance(conf);
    if (*engines_cmd) return cli::cmd_engines(engines_args);
    if (*controllers_cmd) return cli::cmd_controllers(controllers_args);
    if (int rc = 0; hopslope::sweep::run_sweep_command(*sweep_cli, stop, engines, plugins, rc, &controllers)) return rc;
    if (int rc = 0; hopslope::tolerance::run_tolerance_command(*tolerance_cli, stop, engines, plugins,
                                                                     std::vector<std::string>(argv, argv + argc), rc)) return rc;
    if (int rc = 0; hopslope::scene_export::run_export_command(*export_cli, std::vector<std::string>(argv, argv + argc), rc))
      return rc;
    return 1;
  };
  bool any_plugin = false;
  const int rc = guarded([&]() -> int {
    struct Use {
      CLI::App* cmd;
      cli::CommonArgs* common;
      std::vector<std::string> wanted;  // engines named on the command line
    };
    for (const Use& u : {Use{run_cmd, &run.common, {run.engine}}, Use{paper_cmd, &paper.common, {paper.engine}},
                         Use{compare_cmd, &compare.common, compare.engines}, Use{bench_cmd, &bench.common, bench.engines},
                         Use{conf_cmd, &conf.common, {conf.engine}}, Use{engines_cmd, &engines_args, {}},
                         Use{params_cmd, &params_args, {}}, Use{controllers_cmd, &controllers_args, {}}}) {
      if (!*u.cmd) continue;
      const std::vector<std::string> loaded = cli::load_plugins(u.common->plugins, u.wanted, plugins, engines, &controllers);
      if (u.cmd == engines_cmd && engines_all)
        for (const std::string& name : plugins.names_in_search_path()) {
          // A plugin may give an engine, a controller or both (listed by `hopslope controllers --plugin`).
          const std::string file = std::filesystem::absolute(plugins.find_in_search_path(name)).lexically_normal().string();
          if (std::find(plugins.loaded().begin(), plugins.loaded().end(), file) == plugins.loaded().end())
            hopslope::load_plugin(plugins, name, engines, controllers, "--all");
        }
      any_plugin = any_plugin || !loaded.empty();
      u.common->engines = &engines;
      controllers.check_disjoint(engines, "--plugin");
      u.common->controllers = &controllers;
      if (u.cmd == conf_cmd && conf.engine.empty()) {
        if (conf.common.plugins.size() != 1)
          throw hopslope::ParamError("--engine", "name the engine to check (--engine E, or exactly one --plugin P)");
        conf.engine = loaded.front();
      }
    }
    // run, compare and paper in a worker process when they use a plugin (or --isolate all).
    for (auto [cmd, iso] : {std::pair{run_cmd, &run_iso}, std::pair{compare_cmd, &compare_iso},
                            std::pair{paper_cmd, &paper_iso}}) {
      if (!*cmd) continue;
      const hopslope::IsolateMode mode =
          iso->mode.empty() ? hopslope::IsolateMode::plugins : hopslope::parse_isolate_mode(iso->mode, "--isolate");
      double timeout = iso->timeout.empty() ? -1.0 : hopslope::parse_case_timeout(iso->timeout, "--case-timeout");
      if (mode == hopslope::IsolateMode::none || (mode == hopslope::IsolateMode::plugins && !any_plugin)) break;
      if (timeout < 0 && cmd == run_cmd) {
        hopslope::Scenario sc = hopslope::load_scenario(run.common.scenario);
        if (!run.control.empty()) hopslope::set_param(sc, "control", run.control);
        if (!run.controller.empty()) hopslope::set_param(sc, "controller", run.controller);
        hopslope::apply_overrides(sc, run.common.sets);
        timeout = hopslope::default_case_timeout_s(hopslope::sample_count(sc));
      }
      const std::string name = cmd->get_name();
      // compare records a run whose worker crashed and makes the others (RunSupervisor).
      std::unique_ptr<hopslope::RunSupervisor> sup;
      if (cmd == compare_cmd) {
        sup = std::make_unique<hopslope::RunSupervisor>();
        compare.common.run_hooks = sup.get();
      }
      return run_isolated(name.c_str(), [&]() -> int { return dispatch(); }, timeout < 0 ? 0.0 : timeout, stop,
                          hooks, sup.get());
    }
    return dispatch();
  });
  return rc;
}

}  // namespace
