#pragma once
// Output as a transaction. A result folder (--out DIR) is built whole in a fresh
// temporary folder beside DIR and published in one atomic step that replaces any previous
// result whole; an interrupted or failed run leaves the old result or nothing, and at most
// one temporary folder, which the next run into DIR removes. One run at a time writes to
// DIR: a lock beside it is taken before any run starts, and a second hopslope aiming at the
// same DIR fails at once with a message.
//
// Names beside DIR = PARENT/NAME (all in PARENT):
//   .NAME.hopslope-lock   the lock (flock), removed when the run ends
//   .NAME.hopslope-new    the temporary folder: the new result, and after the exchange the
//                         old one until it is removed
#include <atomic>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace hopslope {

// A failure to publish a result (exit status 1; nothing was published).
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Raised when SIGINT or SIGTERM stopped the command (exit status 128 + signal).
class Interrupted : public std::runtime_error {
 public:
  explicit Interrupted(int signal);
  int signal() const { return signal_; }

 private:
  int signal_;
};

// Throws Interrupted if `stop` holds a signal number.
void throw_if_stopped(const std::atomic<int>* stop);

// The one way a file is published (a result folder's files, a sweep folder's manifest):
// `contents` goes to a temporary .NAME.PID.tmp in the folder `dir_fd` (created
// exclusively, never through a symbolic link), every byte is written and fsynced, the
// temporary is renamed to NAME and the folder fsynced (best effort, as a folder on some
// file systems cannot be). A reader, also after a crash, sees the old NAME or the new one
// whole, never part of one. With `replace` false an existing NAME is refused (EEXIST)
// instead of replaced. On failure the temporary is removed and OutputError says
// "<prefix>cannot create|write '<shown_dir>/...': <why>".
void write_file_atomic(int dir_fd, const std::string& shown_dir, const std::string& name, std::string_view contents,
                       bool replace, const std::string& prefix = "");

class ResultFolder {
 public:
  // Takes the lock and creates the temporary folder. Throws ParamError("--out", ...) for
  // a DIR that cannot be a result folder (a file, a symbolic link, a folder of other
  // files, a parent that cannot be written) and OutputError when another hopslope holds
  // the lock.
  ResultFolder(const std::string& dir, const std::atomic<int>* stop);
  // Unless published: removes the temporary folder, the lock and any parent folders this
  // object created.
  ~ResultFolder();
  ResultFolder(const ResultFolder&) = delete;
  ResultFolder& operator=(const ResultFolder&) = delete;

  // Writes one file into the temporary folder (write_file_atomic, refusing a name written
  // before). Throws OutputError.
  void write(const std::string& name, std::string_view contents);
  // The temporary folder's path, for a helper that writes files into it (the plots).
  const std::string& staging_path() const { return staging_path_; }
  // The folder the result will be published as.
  const std::string& path() const { return dir_; }

  // Publishes the result: fsyncs the temporary folder, exchanges it with DIR in one
  // atomic step (renameat2 RENAME_EXCHANGE; a fresh DIR is renamed into place with
  // RENAME_NOREPLACE), removes the old result and fsyncs the parent. Throws OutputError
  // or Interrupted (before the exchange only).
  void publish();

  // The plot step: runs python_interpreter() with helper_script(script) and `args`
  // (run_helper), a helper that draws into the temporary folder. A
  // picture never costs the data: a helper that cannot start, exits non-zero or is killed
  // by a signal (or a script that is missing) is reported on stderr and noted in PLOTS-FAILED.txt (which helper, its
  // exit, the last lines it printed), the folder is still published with its data, and
  // plots_failed() is true (the command then exits with status 1, saying the data were published). Interrupted (SIGINT,
  // SIGTERM) still stops the command and publishes nothing.
  void draw(const std::string& script, const std::vector<std::string>& args, const std::string& what);
  bool plots_failed() const { return !plot_failures_.empty(); }

 private:
  void test_hook(const char* point) const;
  void release();  // what the destructor does; also when the constructor fails

  std::string dir_;            // as given
  std::string parent_path_;
  std::string name_;           // last component of dir_
  std::string lock_name_;
  std::string staging_name_;
  std::string staging_path_;
  const std::atomic<int>* stop_;
  int parent_fd_ = -1;
  int lock_fd_ = -1;
  int staging_fd_ = -1;
  bool published_ = false;
  std::vector<std::string> created_parents_;  // deepest last
  std::vector<std::string> plot_failures_;    // one note per failed draw()
};

// The exit status of a command whose result was published whole but a plot (or
// report.html) failed: PLOTS-FAILED.txt in the folder says which and why.
inline constexpr int kExitPlotsFailed = 1;  // "it ran, something failed": here the plots, with the data published

// Runs a helper (python3 with a plot script) from an argument vector: no shell, stdin from
// /dev/null, its stdout and stderr to our stderr (never our stdout), SIGINT/SIGTERM back to
// their defaults. Polls `stop`; on a signal it terminates the helper and throws
// Interrupted. Throws OutputError if the helper cannot start, exits non-zero or is killed.
// With `output`, the helper's stdout and stderr are also kept (the last 4 KiB) in *output.
void run_helper(const std::vector<std::string>& argv, const std::atomic<int>* stop, const std::string& what,
                std::string* output = nullptr);

// The plot scripts, found relative to this binary: <bindir>/../share/hopslope/<script>
// (the build tree copies them there; `cmake --install` installs them there). Throws
// OutputError if the script is missing.
std::string helper_script(const std::string& script);

// The Python interpreter: $HOPSLOPE_PYTHON if set (a path, run directly), else
// /usr/bin/python3.
std::string python_interpreter();

}  // namespace hopslope
