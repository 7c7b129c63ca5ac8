#include "hopslope/output.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>

#include "hopslope/params.hpp"

extern char** environ;

namespace hopslope {

namespace fs = std::filesystem;

namespace {

constexpr const char* kMarker = ".hopslope-result";

std::string errno_text(int err) { return std::strerror(err); }

// A destination that cannot be created or written: bad input (exit 2) when the path itself
// is wrong (a file in the way, a name too long, a link loop), a failure to write (exit 1)
// when the file system refuses it (read-only, permissions, full, I/O).
[[noreturn]] void throw_destination_error(const std::string& what, int err) {
  if (err == ENOTDIR || err == ENAMETOOLONG || err == ELOOP) throw ParamError("--out", what + ": " + errno_text(err));
  throw OutputError("--out: " + what + ": " + errno_text(err) + "; nothing written");
}

// What hopslope wrote into result folders before they carried the marker: such a folder
// may be replaced too.
bool is_hopslope_file(const std::string& n) {
  static const char* const names[] = {"run.json",   "trajectory.csv", "paths.png",  "drift.png",      "runs.json",
                                      "summary.csv", "report.md",     "paper.json", "paper.txt",      "throughput.csv",
                                      "machine.csv", "bench.txt",     "accuracy.csv", "accuracy.png", "top.png", "report.html",
                                      "landing.png", "PLOTS-FAILED.txt", "trajectory.h5", kMarker};
  for (const char* k : names)
    if (n == k) return true;
  const auto ends_with = [&](const char* s) {
    const std::size_t len = std::strlen(s);
    return n.size() >= len && n.compare(n.size() - len, len, s) == 0;
  };
  if (n.rfind("traj_", 0) == 0 && (ends_with(".csv") || ends_with(".h5"))) return true;
  return n.size() > 1 && n[0] == '.' && ends_with(".tmp");  // the old file-by-file temporaries
}

std::vector<std::string> entries_of(int dir_fd) {
  std::vector<std::string> names;
  const int fd = ::dup(dir_fd);
  if (fd < 0) return names;
  DIR* d = ::fdopendir(fd);
  if (d == nullptr) {
    ::close(fd);
    return names;
  }
  ::rewinddir(d);
  while (const dirent* e = ::readdir(d)) {
    const std::string n = e->d_name;
    if (n != "." && n != "..") names.push_back(n);
  }
  ::closedir(d);
  return names;
}

// Removes `name` in `dir_fd`: a file or a link itself, a folder with all it holds. Never
// follows a symbolic link. Best effort.
void remove_tree_at(int dir_fd, const std::string& name) {
  struct stat st {};
  if (::fstatat(dir_fd, name.c_str(), &st, AT_SYMLINK_NOFOLLOW) != 0) return;
  if (!S_ISDIR(st.st_mode)) {
    ::unlinkat(dir_fd, name.c_str(), 0);
    return;
  }
  const int fd = ::openat(dir_fd, name.c_str(), O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
  if (fd >= 0) {
    for (const std::string& e : entries_of(fd)) remove_tree_at(fd, e);
    ::close(fd);
  }
  ::unlinkat(dir_fd, name.c_str(), AT_REMOVEDIR);
}

// Is the existing folder `name` one that a new result may replace: empty, marked as a
// hopslope result, or holding only files hopslope writes? Throws ParamError otherwise.
void check_replaceable(int parent_fd, const std::string& name, const std::string& shown) {
  struct stat st {};
  if (::fstatat(parent_fd, name.c_str(), &st, AT_SYMLINK_NOFOLLOW) != 0) {
    if (errno == ENOENT) return;
    throw ParamError("--out", "cannot inspect '" + shown + "': " + errno_text(errno));
  }
  if (S_ISLNK(st.st_mode))
    throw ParamError("--out", "'" + shown + "' is a symbolic link; give the folder itself");
  if (!S_ISDIR(st.st_mode)) throw ParamError("--out", "'" + shown + "' exists and is not a directory");
  const int fd = ::openat(parent_fd, name.c_str(), O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
  if (fd < 0) throw ParamError("--out", "cannot open '" + shown + "': " + errno_text(errno));
  const std::vector<std::string> names = entries_of(fd);
  ::close(fd);
  bool marked = false;
  for (const std::string& n : names) marked = marked || n == kMarker;
  if (marked) return;
  for (const std::string& n : names) {
    if (!is_hopslope_file(n)) {
      throw ParamError("--out", "'" + shown + "' holds files hopslope did not write (e.g. '" + n +
                                    "'); the result replaces the folder whole, so give a new or empty folder or a "
                                    "previous hopslope result");
    }
  }
}

// 0, or the errno of the write that failed.
int write_all(int fd, std::string_view data) {
  while (!data.empty()) {
    const ssize_t n = ::write(fd, data.data(), data.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      return errno;
    }
    data.remove_prefix(static_cast<std::size_t>(n));
  }
  return 0;
}

std::string signal_name(int sig) {
  if (sig == SIGINT) return "SIGINT";
  if (sig == SIGTERM) return "SIGTERM";
  return "signal " + std::to_string(sig);
}

void sleep_ms(long ms) {
  timespec ts{0, ms * 1000000L};
  while (::nanosleep(&ts, &ts) != 0 && errno == EINTR) {
  }
}

}  // namespace

Interrupted::Interrupted(int sig) : std::runtime_error("interrupted by " + signal_name(sig)), signal_(sig) {}

void throw_if_stopped(const std::atomic<int>* stop) {
  if (stop != nullptr) {
    const int sig = stop->load();
    if (sig != 0) throw Interrupted(sig);
  }
}

ResultFolder::ResultFolder(const std::string& dir, const std::atomic<int>* stop) : dir_(dir), stop_(stop) {
  std::error_code ec;
  fs::path p = fs::absolute(dir, ec).lexically_normal();
  if (ec) throw ParamError("--out", "cannot resolve '" + dir + "': " + ec.message());
  while (!p.empty() && p.filename().empty() && p != p.root_path()) p = p.parent_path();
  name_ = p.filename().string();
  if (name_.empty() || name_ == "." || name_ == ".." || p == p.root_path())
    throw ParamError("--out", "'" + dir + "' cannot be replaced as a result folder; name a folder inside it");
  parent_path_ = p.parent_path().string();
  lock_name_ = "." + name_ + ".hopslope-lock";
  staging_name_ = "." + name_ + ".hopslope-new";
  staging_path_ = (p.parent_path() / staging_name_).string();
  try {
    // Missing parents are created (and removed again if nothing is published).
    std::vector<fs::path> missing;
    for (fs::path q = p.parent_path(); !q.empty(); q = q.parent_path()) {
      struct stat st {};
      if (::lstat(q.c_str(), &st) == 0) break;
      missing.push_back(q);
      if (q == q.root_path()) break;
    }
    for (auto it = missing.rbegin(); it != missing.rend(); ++it) {
      if (::mkdir(it->c_str(), 0755) != 0 && errno != EEXIST)
        throw_destination_error("cannot create '" + it->string() + "'", errno);
      created_parents_.push_back(it->string());
    }
    parent_fd_ = ::open(parent_path_.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (parent_fd_ < 0) throw ParamError("--out", "cannot open '" + parent_path_ + "': " + errno_text(errno));
    check_replaceable(parent_fd_, name_, dir_);

    // The lock: a file beside DIR, flock()ed. After taking it, make sure it is still the
    // file of that name (a run that just finished removes its lock file).
    for (int attempt = 0;; ++attempt) {
      lock_fd_ = ::openat(parent_fd_, lock_name_.c_str(), O_RDWR | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0644);
      if (lock_fd_ < 0) {
        if (errno == ELOOP) throw ParamError("--out", "'" + parent_path_ + "/" + lock_name_ + "' is a symbolic link");
        throw_destination_error("cannot write in '" + parent_path_ + "'", errno);
      }
      if (::flock(lock_fd_, LOCK_EX | LOCK_NB) != 0) {
        const int err = errno;
        char pid[32] = {};
        const ssize_t n = ::pread(lock_fd_, pid, sizeof pid - 1, 0);
        ::close(lock_fd_);
        lock_fd_ = -1;
        if (err == EWOULDBLOCK) {
          throw OutputError("--out: '" + dir_ + "' is being written by another hopslope run" +
                            (n > 0 ? " (pid " + std::string(pid, static_cast<std::size_t>(n)) + ")" : std::string()) +
                            "; nothing written by this one");
        }
        throw OutputError("--out: cannot lock '" + parent_path_ + "/" + lock_name_ + "': " + errno_text(err));
      }
      struct stat held {}, named {};
      if (::fstat(lock_fd_, &held) == 0 &&
          ::fstatat(parent_fd_, lock_name_.c_str(), &named, AT_SYMLINK_NOFOLLOW) == 0 && held.st_ino == named.st_ino &&
          held.st_dev == named.st_dev)
        break;
      ::close(lock_fd_);
      lock_fd_ = -1;
      if (attempt == 5) throw OutputError("--out: '" + dir_ + "' is being written by another hopslope run");
    }
    const std::string pid = std::to_string(::getpid());
    if (::ftruncate(lock_fd_, 0) == 0) {
      [[maybe_unused]] const ssize_t n = ::pwrite(lock_fd_, pid.data(), pid.size(), 0);
    }

    // A leftover temporary folder (a run killed before it finished) goes; then a fresh one,
    // created exclusively (mkdir fails on anything already there, a symbolic link included).
    remove_tree_at(parent_fd_, staging_name_);
    remove_tree_at(parent_fd_, "." + name_ + ".hopslope-old");
    if (::mkdirat(parent_fd_, staging_name_.c_str(), 0755) != 0)
      throw OutputError("--out: cannot create '" + staging_path_ + "': " + errno_text(errno));
    staging_fd_ = ::openat(parent_fd_, staging_name_.c_str(), O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
    if (staging_fd_ < 0) throw OutputError("--out: cannot open '" + staging_path_ + "': " + errno_text(errno));
  } catch (...) {
    release();
    throw;
  }
  test_hook("staged");
}

ResultFolder::~ResultFolder() { release(); }

void ResultFolder::release() {
  if (staging_fd_ >= 0) ::close(staging_fd_);
  staging_fd_ = -1;
  if (parent_fd_ >= 0) {
    if (!published_ && lock_fd_ >= 0) remove_tree_at(parent_fd_, staging_name_);
    if (lock_fd_ >= 0) ::unlinkat(parent_fd_, lock_name_.c_str(), 0);  // while still held: see the inode check
    ::close(parent_fd_);
    parent_fd_ = -1;
  }
  if (lock_fd_ >= 0) ::close(lock_fd_);
  lock_fd_ = -1;
  if (!published_) {
    for (auto it = created_parents_.rbegin(); it != created_parents_.rend(); ++it) ::rmdir(it->c_str());
  }
  created_parents_.clear();
}

void ResultFolder::test_hook(const char* point) const {
  // Test-only: tests/reliability_test.sh kills the process at each step of publishing.
  const char* at = std::getenv("HOPSLOPE_TEST_KILL_AT");
  if (at != nullptr && std::strcmp(at, point) == 0) ::raise(SIGKILL);
}

void ResultFolder::write(const std::string& name, std::string_view contents) {
  throw_if_stopped(stop_);
  if (name.empty() || name == "." || name == ".." || name.find('/') != std::string::npos)
    throw OutputError("--out: bad file name '" + name + "'");
  write_file_atomic(staging_fd_, staging_path_, name, contents, false, "--out: ");
  test_hook("file");
}

void ResultFolder::publish() {
  throw_if_stopped(stop_);
  if (!plot_failures_.empty()) {
    std::string note = "The data of this folder are whole; these pictures failed:\n\n";
    for (const std::string& f : plot_failures_) note += f + "\n";
    note += "Draw them again with `hopslope plot DIR` (or `hopslope sweep plot DIR`).\n";
    write("PLOTS-FAILED.txt", note);
  }
  write(kMarker, "This folder is one hopslope result, published whole; the next hopslope --out into it replaces it "
                 "whole.\n");
  if (::fsync(staging_fd_) != 0) throw OutputError("--out: cannot sync '" + staging_path_ + "': " + errno_text(errno));
  check_replaceable(parent_fd_, name_, dir_);
  throw_if_stopped(stop_);
  test_hook("files");

  int rc = ::renameat2(parent_fd_, staging_name_.c_str(), parent_fd_, name_.c_str(), RENAME_NOREPLACE);
  bool swapped_old = false;  // the old result is now at staging_name_
  if (rc != 0 && errno == EEXIST) {
    rc = ::renameat2(parent_fd_, staging_name_.c_str(), parent_fd_, name_.c_str(), RENAME_EXCHANGE);
    swapped_old = rc == 0;
    if (rc != 0 && (errno == EINVAL || errno == ENOSYS)) {
      // A filesystem without RENAME_EXCHANGE: move the old result aside, then the new one
      // into place (for a moment DIR is missing; the old result is at .NAME.hopslope-old).
      const std::string old_name = "." + name_ + ".hopslope-old";
      rc = ::renameat(parent_fd_, name_.c_str(), parent_fd_, old_name.c_str());
      if (rc == 0) {
        rc = ::renameat(parent_fd_, staging_name_.c_str(), parent_fd_, name_.c_str());
        if (rc != 0) {
          const int err = errno;
          ::renameat(parent_fd_, old_name.c_str(), parent_fd_, name_.c_str());
          errno = err;
        } else {
          remove_tree_at(parent_fd_, old_name);
        }
      }
    }
  }
  if (rc != 0) throw OutputError("--out: cannot publish '" + dir_ + "': " + errno_text(errno));
  published_ = true;
  ::close(staging_fd_);
  staging_fd_ = -1;
  test_hook("exchanged");
  if (swapped_old) remove_tree_at(parent_fd_, staging_name_);
  ::fsync(parent_fd_);
}

// ---- One file, whole or not at all. ----

void write_file_atomic(int dir_fd, const std::string& shown_dir, const std::string& name, std::string_view contents,
                       bool replace, const std::string& prefix) {
  const std::string tmp = "." + name + "." + std::to_string(::getpid()) + ".tmp";
  const int fd = ::openat(dir_fd, tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd < 0) throw OutputError(prefix + "cannot create '" + shown_dir + "/" + tmp + "': " + errno_text(errno));
  int err = write_all(fd, contents);
  if (err == 0 && ::fsync(fd) != 0) err = errno;
  if (::close(fd) != 0 && err == 0) err = errno;
  if (err == 0) {
    int rc = ::renameat2(dir_fd, tmp.c_str(), dir_fd, name.c_str(), replace ? 0U : RENAME_NOREPLACE);
    if (rc != 0 && !replace && (errno == EINVAL || errno == ENOSYS)) {
      // A file system without RENAME_NOREPLACE: a hard link refuses an existing name too.
      rc = ::linkat(dir_fd, tmp.c_str(), dir_fd, name.c_str(), 0);
      if (rc == 0) ::unlinkat(dir_fd, tmp.c_str(), 0);
    }
    if (rc != 0) err = errno;
  }
  if (err != 0) {
    ::unlinkat(dir_fd, tmp.c_str(), 0);
    throw OutputError(prefix + "cannot write '" + shown_dir + "/" + name + "': " + errno_text(err));
  }
  ::fsync(dir_fd);
}

// ---- Helpers (plots). ----

std::string python_interpreter() {
  const char* p = std::getenv("HOPSLOPE_PYTHON");
  return p != nullptr && *p != '\0' ? std::string(p) : std::string("/usr/bin/python3");
}

std::string helper_script(const std::string& script) {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw OutputError("plots: cannot find this binary's folder: " + ec.message() + " (use --no-plots)");
  const fs::path path = (exe.parent_path() / ".." / "share" / "hopslope" / script).lexically_normal();
  if (::access(path.c_str(), R_OK) != 0)
    throw OutputError("plots: script '" + path.string() + "' not found (build or install hopslope again, or use --no-plots)");
  return path.string();
}

void run_helper(const std::vector<std::string>& argv, const std::atomic<int>* stop, const std::string& what,
                std::string* output) {
  throw_if_stopped(stop);
  // With `output`: the helper writes into an unnamed file, copied to our stderr after it.
  int log_fd = -1;
  if (output != nullptr) log_fd = ::open("/tmp", O_TMPFILE | O_RDWR | O_CLOEXEC, 0600);
  struct LogFile {
    int fd;
    ~LogFile() {
      if (fd >= 0) ::close(fd);
    }
  } log{log_fd};
  const auto collect = [&] {
    if (log.fd < 0) return;
    std::string text;
    char buf[4096];
    off_t at = 0;
    for (;;) {
      const ssize_t n = ::pread(log.fd, buf, sizeof buf, at);
      if (n <= 0) break;
      text.append(buf, static_cast<std::size_t>(n));
      at += n;
    }
    if (!text.empty()) [[maybe_unused]] const int e = write_all(STDERR_FILENO, text);
    *output = text.size() > 4096 ? text.substr(text.size() - 4096) : text;
  };
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);

  posix_spawn_file_actions_t actions;
  posix_spawnattr_t attr;
  posix_spawn_file_actions_init(&actions);
  posix_spawnattr_init(&attr);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  if (log.fd >= 0) {
    posix_spawn_file_actions_adddup2(&actions, log.fd, STDOUT_FILENO);
    posix_spawn_file_actions_adddup2(&actions, log.fd, STDERR_FILENO);
  } else {
    posix_spawn_file_actions_adddup2(&actions, STDERR_FILENO, STDOUT_FILENO);  // nothing reaches our stdout
  }
  sigset_t none, defaults;
  sigemptyset(&none);
  sigemptyset(&defaults);
  sigaddset(&defaults, SIGINT);
  sigaddset(&defaults, SIGTERM);
  sigaddset(&defaults, SIGPIPE);
  posix_spawnattr_setsigmask(&attr, &none);
  posix_spawnattr_setsigdefault(&attr, &defaults);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
  pid_t pid = 0;
  const int rc = ::posix_spawn(&pid, args[0], &actions, &attr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attr);
  if (rc != 0) throw OutputError(what + ": cannot run '" + argv[0] + "': " + errno_text(rc) + " (use --no-plots)");

  int status = 0;
  for (;;) {
    const pid_t w = ::waitpid(pid, &status, WNOHANG);
    if (w == pid) break;
    if (w < 0 && errno != EINTR) throw OutputError(what + ": waitpid failed: " + errno_text(errno));
    const int sig = stop != nullptr ? stop->load() : 0;
    if (sig != 0) {
      ::kill(pid, SIGTERM);
      for (int i = 0; i < 200 && ::waitpid(pid, &status, WNOHANG) == 0; ++i) sleep_ms(10);
      if (::waitpid(pid, &status, WNOHANG) == 0) {
        ::kill(pid, SIGKILL);
        ::waitpid(pid, &status, 0);
      }
      collect();
      throw Interrupted(sig);
    }
    sleep_ms(10);
  }
  collect();
  if (WIFSIGNALED(status))
    throw OutputError(what + ": '" + argv[0] + "' was killed by " + signal_name(WTERMSIG(status)));
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    throw OutputError(what + ": '" + argv[0] + "' exited with status " + std::to_string(WEXITSTATUS(status)) +
                      " (is python3-matplotlib installed? ./setup.sh installs it; or use --no-plots)");
  }
}

void ResultFolder::draw(const std::string& script, const std::vector<std::string>& args, const std::string& what) {
  std::string printed;
  try {
    std::vector<std::string> argv{python_interpreter(), helper_script(script)};
    argv.insert(argv.end(), args.begin(), args.end());
    run_helper(argv, stop_, what, &printed);
  } catch (const OutputError& e) {
    std::string note = "- " + what + ": " + e.what() + "\n";
    if (!printed.empty()) {
      note += "  its last output:\n";
      std::size_t from = 0;
      while (from < printed.size()) {
        std::size_t to = printed.find('\n', from);
        if (to == std::string::npos) to = printed.size();
        note += "    " + printed.substr(from, to - from) + "\n";
        from = to + 1;
      }
    }
    std::fprintf(stderr, "hopslope: %s (the data are published; PLOTS-FAILED.txt says so)\n", e.what());
    plot_failures_.push_back(note);
  }
}

}  // namespace hopslope
