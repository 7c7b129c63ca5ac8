// hopslope sweep: the runner, the durable record logs, merge, results and maps.
//
// A sweep folder (--out DIR) holds
//   sweep.json                   the plan: every case's index, id, engine and axis values
//   records-K-of-N.jsonl         one line per finished case of shard K/N, appended with one
//                                write and fsynced before the case counts as done
//   results/                     (unsharded runs) the merged results, published whole
// A line that is not complete (a kill in the middle of a write) is not a record: resume
// cuts it off and runs that case again.
#include "hopslope/sweep_run.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include "hopslope/batch.hpp"
#include "hopslope/commands.hpp"
#include "hopslope/engine.hpp"
#include "hopslope/isolation.hpp"
#include "hopslope/output.hpp"
#include "hopslope/params.hpp"
#include "hopslope/read_file.hpp"
#include "hopslope/report.hpp"
#include "hopslope/sweep_core_lanes.hpp"
#include "hopslope/thread_pool.hpp"
#include "hopslope/text.hpp"

namespace hopslope::sweep {

using nlohmann::json;

namespace {

constexpr const char* kFormat = "hopslope-sweep-1";

std::string errno_text(int err) { return std::strerror(err); }

// ---- The plan as a manifest. ----
json manifest_json(const Plan& p) {
  json cases = json::array();
  for (const Case& c : p.cases) cases.push_back(json::array({c.index, c.id, c.coords}));
  return {{"format", kFormat},
          {"version", program_version()},
          {"name", p.name},
          {"question", p.question},
          {"plan_id", p.plan_id},
          {"spec_text", p.spec_text},
          {"axes", p.axis_keys},
          {"plot_x", p.plot_x},
          {"plot_y", p.plot_y},
          {"cases", cases}};
}

// What merge and plot need of a plan, read back from a manifest.
struct Manifest {
  std::string name, question, plan_id, spec_text, version, plot_x, plot_y;
  std::vector<std::string> axes;
  struct Row {
    long long index;
    std::string id;
    std::vector<std::string> coords;
  };
  std::vector<Row> cases;
  std::string text;  // as written
};

Manifest manifest_of(const Plan& p) {
  Manifest m;
  m.name = p.name;
  m.question = p.question;
  m.plan_id = p.plan_id;
  m.spec_text = p.spec_text;
  m.version = program_version();
  m.plot_x = p.plot_x;
  m.plot_y = p.plot_y;
  m.axes = p.axis_keys;
  for (const Case& c : p.cases) m.cases.push_back({c.index, c.id, c.coords});
  m.text = manifest_json(p).dump() + "\n";
  return m;
}

// Every file read from a sweep or result folder: opened without following a link and
// without blocking (a FIFO planted in the folder must not hang the command), and refused
// unless it is a regular file. False with errno set (EINVAL: not a regular file).
bool read_whole(const std::string& path, std::string& out) {
  const ReadFailure f = read_regular_file(path, out, {.follow_links = false});
  if (!f) return true;
  errno = f.kind == ReadFailure::not_regular ? EINVAL : f.err;
  return false;
}

std::string read_error(int err) { return err == EINVAL ? "not a regular file" : std::strerror(err); }

Manifest read_manifest(const std::string& dir) {
  const std::string path = dir + "/sweep.json";
  std::string text;
  if (!read_whole(path, text)) {
    const int err = errno;
    if (err == EINVAL || err == ELOOP) throw ParamError(path, "not a regular file; a sweep's manifest must be one");
    throw ParamError(dir, "not a sweep folder (no readable sweep.json)");
  }
  Manifest m;
  try {
    const json j = json::parse(text);
    if (j.value("format", "") != kFormat) throw ParamError(dir, "sweep.json is not a " + std::string(kFormat) + " manifest");
    m.name = j.at("name");
    m.question = j.at("question");
    m.plan_id = j.at("plan_id");
    m.spec_text = j.at("spec_text");
    m.version = j.at("version");
    m.plot_x = j.at("plot_x");
    m.plot_y = j.at("plot_y");
    m.axes = j.at("axes").get<std::vector<std::string>>();
    for (const json& c : j.at("cases")) m.cases.push_back({c.at(0), c.at(1), c.at(2).get<std::vector<std::string>>()});
  } catch (const json::exception& e) {
    throw ParamError(dir, std::string("sweep.json is damaged: ") + e.what());
  }
  // The plan id is the hash of the version, the axes and every case (make_plan): a
  // manifest whose cases, axes or version were edited no longer matches it.
  std::string h = std::string("hopslope sweep plan\n") + m.version + "\n";
  for (const std::string& k : m.axes) h += k + "\t";
  for (const Manifest::Row& c : m.cases) {
    h += c.id;
    for (const std::string& v : c.coords) h += "\t" + v;
    h += "\n";
  }
  if (content_hash(h) != m.plan_id)
    throw ParamError(path, "its cases do not hash to its plan_id " + m.plan_id + ": the manifest was edited or damaged");
  m.text = text;
  return m;
}

// ---- Records. ----
// A record line proves what it is: {"check":"<16 hex>","id":...,"result":...}, where the
// check is content_hash() of the line's text after it, opening brace restored: an edited
// or damaged record no longer matches its check. The case id names what the result is of
// (program version, engine, every parameter and setting, a plugin's file hash).
constexpr std::size_t kCheckHead = 10;  // {"check":"
std::string seal(const json& rec) {
  const std::string body = rec.dump(-1, ' ', false, json::error_handler_t::replace);
  return "{\"check\":\"" + content_hash(body) + "\"," + body.substr(1) + "\n";
}
bool seal_holds(const std::string& line) {
  if (line.size() < kCheckHead + 19 || line.compare(0, kCheckHead, "{\"check\":\"") != 0 ||
      line.compare(kCheckHead + 16, 2, "\",") != 0)
    return false;
  return content_hash("{" + line.substr(kCheckHead + 18)) == line.substr(kCheckHead, 16);
}

std::string record_line(const std::string& id, const RunResult& r) {
  json res = run_json(r);
  res.erase("wall_s");       // timings are not results: they differ run to run
  res.erase("steps_per_s");
  return seal(json{{"id", id}, {"result", res}});
}

std::string failed_line(const std::string& id, const std::string& engine, const std::string& why) {
  return seal(json{{"id", id},
                   {"result", {{"engine", engine}, {"status", "failed"}, {"status_reason", why}, {"drift_m", nullptr}}}});
}

bool is_record_file(const std::string& n) {
  return n.size() > 14 && n.compare(0, 8, "records-") == 0 && n.compare(n.size() - 6, 6, ".jsonl") == 0;
}

std::vector<std::string> record_files(const std::string& dir) {
  std::vector<std::string> out;
  DIR* d = ::opendir(dir.c_str());
  if (d == nullptr) return out;
  while (const dirent* e = ::readdir(d)) {
    const std::string n = e->d_name;
    if (is_record_file(n)) out.push_back(n);
  }
  ::closedir(d);
  std::sort(out.begin(), out.end());
  return out;
}

// The complete records of one log `file`: (id, line without its newline); `valid_bytes` is
// the length of the prefix that holds only complete records (a torn last line, without its
// newline, is left out: a kill in the middle of a write). A complete line that is not a
// record whose check holds was edited or damaged: ParamError naming the file and line.
std::vector<std::pair<std::string, std::string>> parse_records(const std::string& text, std::size_t* valid_bytes,
                                                               const std::string& file) {
  std::vector<std::pair<std::string, std::string>> out;
  std::size_t pos = 0, valid = 0, line_no = 0;
  while (pos < text.size()) {
    const std::size_t nl = text.find('\n', pos);
    if (nl == std::string::npos) break;  // a torn last line
    const std::string line = text.substr(pos, nl - pos);
    pos = nl + 1;
    ++line_no;
    const auto refuse = [&](const std::string& why) {
      throw ParamError(file + ":" + std::to_string(line_no),
                       why + "; the record log was edited or damaged (remove the line to run that case again)");
    };
    json j;
    try {
      j = json::parse(line);
    } catch (const json::exception&) {
      refuse("not a JSON record");
    }
    if (!j.is_object() || !j.contains("id") || !j["id"].is_string() || !j.contains("result")) refuse("not a record");
    if (!seal_holds(line)) refuse("the record does not match its check");
    out.emplace_back(j["id"].get<std::string>(), line);
    valid = pos;
  }
  if (valid_bytes != nullptr) *valid_bytes = valid;
  return out;
}

struct RecordSet {
  std::map<std::string, std::string> by_id;  // id -> record line
  std::map<std::string, std::string> where;  // id -> "FILE:LINE" of its first record
  long long duplicates = 0;
  std::vector<std::string> conflicts;        // "case ID: FILE:LINE and FILE:LINE", one per conflict
};

void collect_records(const std::string& dir, RecordSet& rs) {
  for (const std::string& f : record_files(dir)) {
    std::string text;
    if (!read_whole(dir + "/" + f, text)) {
      const int err = errno;
      if (err == EINVAL || err == ELOOP) throw ParamError(dir + "/" + f, "not a regular file; a record log must be one");
      throw OutputError("cannot read '" + dir + "/" + f + "': " + read_error(err));
    }
    std::size_t n = 0;
    for (auto& [id, line] : parse_records(text, nullptr, dir + "/" + f)) {
      ++n;
      const std::string at = dir + "/" + f + ":" + std::to_string(n);
      const auto [it, fresh] = rs.by_id.emplace(id, line);
      if (fresh) {
        rs.where.emplace(id, at);
        continue;
      }
      ++rs.duplicates;
      if (it->second != line) rs.conflicts.push_back("case " + id + ": " + rs.where[id] + " and " + at);
    }
  }
}

std::string rs_conflict_text(const RecordSet& rs) {
  return rs.conflicts.front() + " hold two different records" +
         (rs.conflicts.size() > 1 ? " (" + std::to_string(rs.conflicts.size()) + " such cases)" : std::string());
}

// Whether another process holds the lock of DIR's record log of shard K/N (a sweep writing it).
bool record_log_held(const std::string& dir, int k, int n) {
  const std::string path = dir + "/records-" + std::to_string(k) + "-of-" + std::to_string(n) + ".jsonl";
  const int fd = ::open(path.c_str(), O_RDONLY | O_NOFOLLOW | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
  if (fd < 0) return false;
  struct stat st {};
  const bool held = ::fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && ::flock(fd, LOCK_SH | LOCK_NB) != 0 &&
                    errno == EWOULDBLOCK;
  ::close(fd);
  return held;
}

// An append-only log, flock()ed while this process writes it.
class RecordLog {
 public:
  RecordLog(const std::string& dir, int k, int n) {
    name_ = "records-" + std::to_string(k) + "-of-" + std::to_string(n) + ".jsonl";
    path_ = dir + "/" + name_;
    fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_APPEND | O_NOFOLLOW | O_NONBLOCK | O_NOCTTY | O_CLOEXEC, 0644);
    if (fd_ < 0 && errno == ELOOP) throw ParamError(path_, "is a symbolic link; a record log must be a regular file");
    if (fd_ < 0) throw OutputError("cannot open '" + path_ + "': " + errno_text(errno));
    struct stat st {};
    if (::fstat(fd_, &st) != 0 || !S_ISREG(st.st_mode)) {
      ::close(fd_);
      fd_ = -1;
      throw ParamError(path_, "not a regular file; a record log must be one");
    }
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      ::close(fd_);
      fd_ = -1;
      throw OutputError("'" + path_ + "' is being written by another hopslope sweep (the same shard); nothing run");
    }
    // Cut off a torn last line left by a kill.
    std::string text;
    if (!read_whole(path_, text)) throw OutputError("cannot read '" + path_ + "'");
    std::size_t valid = 0;
    parse_records(text, &valid, path_);
    if (valid != text.size() && ::ftruncate(fd_, static_cast<off_t>(valid)) != 0)
      throw OutputError("cannot truncate '" + path_ + "': " + errno_text(errno));
  }
  ~RecordLog() {
    if (fd_ >= 0) ::close(fd_);
  }
  RecordLog(const RecordLog&) = delete;
  RecordLog& operator=(const RecordLog&) = delete;

  // One write, then fsync: a record is complete on disk, or it is a torn line.
  void append(const std::string& lines) {
    std::string_view data = lines;
    while (!data.empty()) {
      const ssize_t n = ::write(fd_, data.data(), data.size());
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) throw OutputError("writing '" + path_ + "' failed: " + errno_text(errno));
      data.remove_prefix(static_cast<std::size_t>(n));
    }
    if (::fdatasync(fd_) != 0) throw OutputError("fsync of '" + path_ + "' failed: " + errno_text(errno));
  }

 private:
  std::string name_, path_;
  int fd_ = -1;
};

// Writes `text` as DIR/NAME whole or not at all (write_file_atomic: a temporary
// .NAME.PID.tmp, fsynced, renamed over NAME, the folder fsynced).
void write_atomic(const std::string& dir, const std::string& name, const std::string& text) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) throw OutputError("cannot write '" + dir + "/" + name + "': " + errno_text(errno));
  try {
    write_file_atomic(fd, dir, name, text, true);
  } catch (...) {
    ::close(fd);
    throw;
  }
  ::close(fd);
}

// ---- Results: rows in plan order, CSV, JSONL, report. ----
struct Row {
  const Manifest::Row* c;
  json result;  // null: missing
};

std::vector<Row> rows_of(const Manifest& m, const RecordSet& rs) {
  std::vector<Row> rows;
  rows.reserve(m.cases.size());
  for (const Manifest::Row& c : m.cases) {
    const auto it = rs.by_id.find(c.id);
    rows.push_back({&c, it == rs.by_id.end() ? json(nullptr) : json::parse(it->second).at("result")});
  }
  return rows;
}

std::string jsonl_text(const Manifest& m, const std::vector<Row>& rows) {
  std::string out;
  for (const Row& r : rows) {
    json axes = json::object();
    for (std::size_t a = 0; a < m.axes.size(); ++a) axes[m.axes[a]] = r.c->coords[a];
    json j = {{"case", r.c->index}, {"id", r.c->id}, {"axes", axes}};
    j["result"] = r.result.is_null() ? json{{"status", "missing"}} : r.result;
    out += j.dump(-1, ' ', false, json::error_handler_t::replace) + "\n";
  }
  return out;
}

std::string field(const json& j) {
  if (j.is_null()) return "";
  if (j.is_boolean()) return csv_bool(j.get<bool>());
  if (j.is_number_integer()) return std::to_string(j.get<long long>());
  if (j.is_number()) return format_double(j.get<double>());
  if (j.is_string()) return csv_field(j.get<std::string>());
  return csv_field(j.dump());
}

json get(const json& r, const char* key) { return r.is_object() && r.contains(key) ? r[key] : json(nullptr); }

std::string csv_text(const Manifest& m, const std::vector<Row>& rows) {
  // The columns after the axes are the result fields' (report.hpp, result_fields()) in
  // their results.csv order. Appended piece by piece (GCC 12 warns falsely about `"," + std::string`).
  const std::vector<const ResultField*> cols = sweep_columns();
  // Provenance without date, host or command line: the same file comes from one run, from
  // shards merged and from a resume (each shard's invocation is its own; the plan is not).
  json prov = cli::build_provenance("hopslope-sweep-results-1");
  prov["sweep"] = m.name;
  prov["plan_id"] = m.plan_id;
  std::string out = csv_provenance(prov);
  out.append("case,id");
  const auto put = [&out](const std::string& f) {
    out.push_back(',');
    out.append(f);
  };
  for (const std::string& a : m.axes) put(csv_field(a));
  for (const ResultField* c : cols) put(c->key);
  out.push_back('\n');
  for (const Row& r : rows) {
    out.append(std::to_string(r.c->index));
    put(r.c->id);
    for (const std::string& v : r.c->coords) put(csv_field(v));
    for (const ResultField* c : cols) {
      if (r.result.is_null() && std::strcmp(c->key, "status") == 0) put("missing");
      else put(field(field_of(*c, r.result)));
    }
    out.push_back('\n');
  }
  return out;
}

std::string status_of(const json& result) {
  if (result.is_null()) return "missing";
  const std::string s = result.value("status", "failed");
  if (s != "ok") return s;
  return result.value("fell", false) ? "fell" : "held";
}

std::string len(double m) { return format_length(m); }

std::string report_md(const Manifest& m, const std::vector<Row>& rows) {
  std::string o = "# Sweep `" + m.name + "`\n\n";
  if (!m.question.empty()) o += "**Question.** " + m.question + "\n\n";
  o += "Plan " + m.plan_id + ", " + std::to_string(m.cases.size()) + " cases, hopslope " + m.version +
       ". Axes (outermost first): ";
  for (std::size_t a = 0; a < m.axes.size(); ++a) o += (a ? ", " : "") + std::string("`") + m.axes[a] + "`";
  o += ".\n\nA case *held* when the run ended healthy without a fall; *fell* when the robot fell (its drift is up "
       "to the fall); *diverged*, *engine_error* or *failed* when the run did not end healthy (no drift reported).\n\n";
  // Per engine x control: counts and drift statistics.
  const auto col = [&](const std::string& k) {
    for (std::size_t a = 0; a < m.axes.size(); ++a)
      if (m.axes[a] == k) return static_cast<int>(a);
    return -1;
  };
  const int ce = col("engine"), cc = col("control");
  struct Agg {
    long long n = 0, held = 0, fell = 0, bad = 0, missing = 0;
    std::vector<double> held_drift;
  };
  std::map<std::pair<std::string, std::string>, Agg> agg;
  std::vector<std::pair<std::string, std::string>> order;
  for (const Row& r : rows) {
    const std::string e = ce >= 0 ? r.c->coords[static_cast<std::size_t>(ce)] : get(r.result, "engine").dump();
    const std::string c = cc >= 0 ? r.c->coords[static_cast<std::size_t>(cc)] : "(scenario)";
    const auto key = std::make_pair(e, c);
    if (agg.find(key) == agg.end()) order.push_back(key);
    Agg& a = agg[key];
    ++a.n;
    const std::string s = status_of(r.result);
    if (s == "held") {
      ++a.held;
      a.held_drift.push_back(r.result.contains("drift_xy_m") && r.result["drift_xy_m"].is_number() ? r.result["drift_xy_m"].get<double>() : std::abs(r.result.value("drift_m", 0.0)));
    } else if (s == "fell") {
      ++a.fell;
    } else if (s == "missing") {
      ++a.missing;
    } else {
      ++a.bad;
    }
  }
  o += "## Hold, fall, divergence per engine and control mode\n\n"
       "| engine | control | cases | held | fell | diverged/failed | missing | median \\|drift\\| (held) | max "
       "\\|drift\\| (held) |\n|---|---|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const auto& key : order) {
    Agg& a = agg[key];
    std::sort(a.held_drift.begin(), a.held_drift.end());
    const std::string med = a.held_drift.empty() ? "-" : len(a.held_drift[a.held_drift.size() / 2]);
    const std::string mx = a.held_drift.empty() ? "-" : len(a.held_drift.back());
    o += "| " + key.first + " | " + key.second + " | " + std::to_string(a.n) + " | " + std::to_string(a.held) + " | " +
         std::to_string(a.fell) + " | " + std::to_string(a.bad) + " | " + std::to_string(a.missing) + " | " + med +
         " | " + mx + " |\n";
  }
  // Every setting: the parameters of the first case with those that vary marked, and
  // every engine setting seen.
  o += "\n## Settings\n\nParameters of case 0; the axes vary the marked ones (results.jsonl has every case's "
       "full parameters).\n\n| parameter | value |\n|---|---|\n";
  const Row* first = nullptr;
  for (const Row& r : rows)
    if (!r.result.is_null() && r.result.contains("params")) {
      first = &r;
      break;
    }
  std::set<std::string> axis_set(m.axes.begin(), m.axes.end());
  if (first != nullptr)
    for (const auto& [k, v] : first->result["params"].items())
      o += "| `" + k + "` | " + (axis_set.count(k) ? "*axis*" : (v.is_string() ? v.get<std::string>() : v.dump())) +
           " |\n";
  o += "\n### Engine settings (every value seen in the sweep)\n\n| engine | setting | value(s) |\n|---|---|---|\n";
  std::map<std::pair<std::string, std::string>, std::set<std::string>> settings;
  for (const Row& r : rows) {
    if (r.result.is_null() || !r.result.contains("engine_settings")) continue;
    const std::string e = r.result.value("engine", "?");
    for (const auto& [k, v] : r.result["engine_settings"].items()) settings[{e, k}].insert(v.value("value", ""));
  }
  for (const auto& [k, vals] : settings) {
    std::string vs;
    int shown = 0;
    for (const std::string& v : vals) {
      if (++shown > 8) {
        vs += ", ... (" + std::to_string(vals.size()) + " values)";
        break;
      }
      vs += (vs.empty() ? "" : ", ") + v;
    }
    o += "| " + k.first + " | `" + k.second + "` | " + vs + " |\n";
  }
  // The settings of controllers other than paper (whose settings are the parameters above);
  // a sweep of the paper controller only has no such section.
  std::map<std::pair<std::string, std::string>, std::set<std::string>> csettings;
  for (const Row& r : rows) {
    if (r.result.is_null() || !r.result.contains("controller_settings")) continue;
    const std::string c = r.result.value("controller", "?");
    for (const auto& [k, v] : r.result["controller_settings"].items()) csettings[{c, k}].insert(v.value("value", ""));
  }
  if (!csettings.empty()) {
    o += "\n### Controller settings (every value seen in the sweep)\n\n| controller | setting | value(s) |\n|---|---|---|\n";
    for (const auto& [k, vals] : csettings) {
      std::string vs;
      for (const std::string& v : vals) vs += (vs.empty() ? "" : ", ") + v;
      o += "| " + k.first + " | `" + k.second + "` | " + vs + " |\n";
    }
  }
  o += "\n## Runs that did not end healthy\n\n";
  int listed = 0;
  for (const Row& r : rows) {
    const std::string s = status_of(r.result);
    if (s == "held" || s == "fell") continue;
    if (listed == 0) o += "| case | axes | status | reason |\n|---:|---|---|---|\n";
    if (++listed > 100) {
      o += "\n(more in results.csv)\n";
      break;
    }
    std::string ax;
    for (std::size_t a = 0; a < m.axes.size(); ++a) ax += (a ? ", " : "") + m.axes[a] + "=" + r.c->coords[a];
    std::string reason = r.result.is_null() ? "" : r.result.value("status_reason", "");
    for (char& ch : reason)
      if (ch == '|' || ch == '\n') ch = ' ';
    o += "| " + std::to_string(r.c->index) + " | " + ax + " | " + s + " | " + reason + " |\n";
  }
  if (listed == 0) o += "None.\n";
  o += "\n## Maps\n\n`drift_maps.png` (|drift| per engine and mode, log colour; x: fell, D: diverged or failed), "
       "`hold_fall_boundary.png` (every engine's hold/fall boundary on one plot per mode), "
       "`engine_disagreement.png` (spread of drift across engines per cell). With more than two axes the "
       "others are aggregated: a cell shows the largest |drift| over them and is marked fallen if any case fell.\n\n"
       "## The spec\n\n```json\n" + m.spec_text + (m.spec_text.empty() || m.spec_text.back() == '\n' ? "" : "\n") +
       "```\n";
  return o;
}

// An axis key's human label from the parameter table: its doc up to the first ',' or '(',
// Greek names as letters, and the unit ("slope angle φ (deg)"); "" for a key not in it.
std::string axis_label(const std::string& key) {
  for (const ParamInfo& p : param_table()) {
    if (key != p.key) continue;
    std::string doc = p.doc;
    doc = doc.substr(0, std::min(doc.find(','), doc.find('(')));
    while (!doc.empty() && doc.back() == ' ') doc.pop_back();
    static const std::pair<const char*, const char*> greek[] = {
        {"alpha", "α"}, {"gamma", "γ"}, {"phi", "φ"}, {"mu", "μ"}, {"theta", "θ"}, {"omega", "ω"}, {"sigma", "σ"}};
    for (const auto& [name, letter] : greek) {
      const std::string n = name;
      for (std::size_t at = doc.find(n); at != std::string::npos; at = doc.find(n, at + 1)) {
        const bool word_start = at == 0 || doc[at - 1] == ' ';
        const std::size_t end = at + n.size();
        const bool word_end = end == doc.size() || doc[end] == ' ' || (doc[end] >= '0' && doc[end] <= '9') || doc[end] == '_';
        if (word_start && word_end) doc.replace(at, n.size(), letter);
      }
    }
    const std::string unit = p.unit;
    return unit.empty() || unit == "1" ? doc : doc + " (" + unit + ")";
  }
  return "";
}

// Publishes OUT whole: results, manifest, report and (unless plots is false) the maps and
// report.html. True when a picture failed (the data are published all the same).
bool publish_results(const std::string& out_dir, const Manifest& m, const std::vector<Row>& rows, bool plots,
                     std::string plot_x, std::string plot_y, const std::atomic<int>* stop) {
  ResultFolder out(out_dir, stop);
  out.write("sweep.json", m.text);
  out.write("results.jsonl", jsonl_text(m, rows));
  out.write("results.csv", csv_text(m, rows));
  out.write("report.md", report_md(m, rows));
  if (plots) {
    if (plot_x.empty()) plot_x = m.plot_x;
    if (plot_y.empty()) plot_y = m.plot_y;
    std::vector<std::string> args{out.staging_path()};
    if (!plot_x.empty()) args.insert(args.end(), {"--x", plot_x});
    if (!plot_y.empty()) args.insert(args.end(), {"--y", plot_y});
    for (const std::string& k : m.axes)
      if (const std::string l = axis_label(k); !l.empty()) args.insert(args.end(), {"--label", k + "=" + l});
    out.draw("sweep_plot.py", args, "sweep maps");
    out.draw("report_html.py", {out.staging_path()}, "report.html");
  }
  out.publish();
  return out.plots_failed();
}

void check_plot_axes(const Manifest& m, const std::string& x, const std::string& y) {
  for (const std::string* k : {&x, &y})
    if (!k->empty() && std::find(m.axes.begin(), m.axes.end(), *k) == m.axes.end()) {
      std::string list;
      for (const std::string& a : m.axes) list += (list.empty() ? "" : ", ") + a;
      throw ParamError(k == &x ? "--x" : "--y", "'" + *k + "' is not an axis of this sweep (axes: " + list + ")");
    }
}

// ---- Progress. ----
class Progress {
 public:
  Progress(long long total, bool enabled) : total_(total), enabled_(enabled), tty_(isatty(STDERR_FILENO) != 0) {
    t0_ = last_ = std::chrono::steady_clock::now();
  }
  void add(long long cases, double steps, bool force = false) {
    done_ += cases;
    steps_ += steps;
    const auto now = std::chrono::steady_clock::now();
    const double since = std::chrono::duration<double>(now - last_).count();
    if (!enabled_ || (!force && since < (tty_ ? 0.5 : 10.0))) return;
    last_ = now;
    print(false);
  }
  void end() {
    if (enabled_) print(true);
  }
  double elapsed() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
  }
  double steps() const { return steps_; }

 private:
  void print(bool final_line) {
    const double t = elapsed();
    const double rate = t > 0 ? static_cast<double>(done_) / t : 0.0;
    const double eta = rate > 0 ? static_cast<double>(total_ - done_) / rate : 0.0;
    char eta_s[32];
    std::snprintf(eta_s, sizeof eta_s, "%dm%02ds", static_cast<int>(eta) / 60, static_cast<int>(eta) % 60);
    std::fprintf(stderr, "%ssweep: %lld/%lld cases, %.3g cases/s, %s %s, %.3g hopper-steps/s%s", tty_ ? "\r" : "",
                 done_, total_, rate, final_line ? "wall" : "ETA",
                 final_line ? (std::to_string(static_cast<long long>(std::round(t))) + " s").c_str() : eta_s,
                 t > 0 ? steps_ / t : 0.0, (tty_ && !final_line) ? "   " : "\n");
    std::fflush(stderr);
  }
  long long total_, done_ = 0;
  double steps_ = 0;
  bool enabled_, tty_;
  std::chrono::steady_clock::time_point t0_, last_;
};

// ---- Running the missing cases of a shard. ----
struct Unit {
  std::vector<const Case*> cases;  // core: lanes of one batch; else one case
  double cost = 0;
};

constexpr std::size_t kMaxLanes = 64;
constexpr std::size_t kMinLanes = 8;
constexpr std::size_t kUnitsPerJob = 8;

std::vector<Unit> make_units(const std::vector<const Case*>& todo, int jobs) {
  std::vector<Unit> units;
  std::map<std::string, std::vector<const Case*>> core_groups;
  for (const Case* c : todo) {
    if (c->engine == "core" && core_lane_capable(c->scenario)) core_groups[core_model_key(*c->model)].push_back(c);
    else units.push_back({{c}, 4.0 * static_cast<double>(sample_count(c->scenario))});
  }
  for (auto& [key, cases] : core_groups) {
    // Lanes per batch: at most kMaxLanes, and about kUnitsPerJob units per job. Lanes
    // that fall stop early, so equal sample counts are not equal work: with one unit per
    // job, tilt_gamma's 61 core lanes took 5.2 s of CPU and its other 60 (half of them
    // fell) 2.9 s, so one job idled for 45 % of the run. Many smaller units, taken
    // in turn by whichever job is free, even that out; kMinLanes keeps a unit wide
    // enough for the SIMD kernel (8 doubles with AVX-512).
    const std::size_t want = static_cast<std::size_t>(jobs) * kUnitsPerJob;
    const std::size_t per = std::clamp<std::size_t>((cases.size() + want - 1) / want, kMinLanes, kMaxLanes);
    for (std::size_t i = 0; i < cases.size(); i += per) {
      Unit u;
      for (std::size_t j = i; j < std::min(cases.size(), i + per); ++j) {
        u.cases.push_back(cases[j]);
        u.cost += static_cast<double>(sample_count(cases[j]->scenario));
      }
      units.push_back(std::move(u));
    }
  }
  // The most expensive first, so that the last unit to finish is a short one.
  std::stable_sort(units.begin(), units.end(), [](const Unit& a, const Unit& b) { return a.cost > b.cost; });
  return units;
}

// A case whose worker process died, timed out or returned no result (isolation.hpp).
std::string worker_line(const std::string& id, const std::string& engine, const WorkerResult& w) {
  json res = {{"engine", engine},
              {"status", to_string(w.status)},
              {"status_reason", "its worker process " + w.describe()},
              {"drift_m", nullptr}};
  if (w.status == WorkerStatus::crashed) res["signal"] = w.signal;
  if (w.status == WorkerStatus::exited) res["exit_status"] = w.exit_status;
  if (w.status == WorkerStatus::timed_out) res["case_timeout_s"] = w.timeout_s;
  return seal(json{{"id", id}, {"result", res}});
}

// One unit's runs, in this process: its record lines (interrupted runs left out) and steps.
void run_unit(const Unit& unit, const std::atomic<int>* stop, const EngineSet& engines, const ControllerSet& controllers,
              std::vector<std::pair<const Case*, std::string>>& lines, double& steps) {
  std::vector<RunResult> res;
  if (unit.cases.front()->engine == "core" && core_lane_capable(unit.cases.front()->scenario)) {
    std::vector<ModelPtr> lanes;
    for (const Case* c : unit.cases) lanes.push_back(c->model);
    res = run_core_lanes(lanes, stop);
  } else {
    RunOptions opts;
    opts.stop = stop;
    opts.engines = &engines;
    opts.controllers = &controllers;
    res.push_back(run_model(unit.cases.front()->model, unit.cases.front()->engine, opts));
  }
  for (std::size_t i = 0; i < res.size(); ++i) {
    if (res[i].status == RunStatus::interrupted) continue;  // not a result: resume runs it again
    steps += static_cast<double>(res[i].metrics.steps);
    lines.emplace_back(unit.cases[i], record_line(unit.cases[i]->id, res[i]));
  }
}

bool unit_isolated(const Unit& unit, IsolateMode mode, const EngineSet& engines, const ControllerSet& controllers) {
  if (mode == IsolateMode::all) return true;
  if (mode == IsolateMode::none) return false;
  // A plugin's engine or controller.
  return !engines.origin(unit.cases.front()->engine).empty() ||
         !controllers.origin(unit.cases.front()->scenario.controller).empty();
}

// A unit's wall-time limit in a worker: the sum of its cases' (0: none).
double unit_timeout_s(const Unit& unit, double case_timeout_s) {
  if (case_timeout_s == 0) return 0;
  double limit = 0;
  for (const Case* c : unit.cases)
    limit += case_timeout_s < 0 ? default_case_timeout_s(sample_count(c->scenario)) : case_timeout_s;
  return limit;
}

// What a unit's worker process sends back: its steps, then one record line per case.
std::string unit_in_worker(const Unit& unit, const EngineSet& engines, const ControllerSet& controllers) {
  std::vector<std::pair<const Case*, std::string>> l;
  double s = 0;
  run_unit(unit, nullptr, engines, controllers, l, s);  // the parent watches the stop flag
  std::string out = format_double(s) + "\n";
  for (const auto& [c, line] : l) out += line;
  return out;
}

// A unit's lines from what its worker gave: a worker that died or hung is a record of its
// own (crashed / exited / timed_out) for each case of the unit; one whose work threw, a
// failed record with the reason.
void unit_lines_from_worker(const Unit& unit, const WorkerResult& w,
                            std::vector<std::pair<const Case*, std::string>>& lines, double& steps) {
  if (w.status == WorkerStatus::failed) {
    for (const Case* c : unit.cases) lines.emplace_back(c, failed_line(c->id, c->engine, w.bytes));
    return;
  }
  if (w.status != WorkerStatus::ok) {
    for (const Case* c : unit.cases) lines.emplace_back(c, worker_line(c->id, c->engine, w));
    return;
  }
  std::size_t p = w.bytes.find('\n');
  steps = std::strtod(w.bytes.substr(0, p).c_str(), nullptr);
  std::vector<std::pair<const Case*, std::string>> got;
  for (const Case* c : unit.cases) {
    const std::size_t q = p == std::string::npos ? p : w.bytes.find('\n', p + 1);
    if (q == std::string::npos) {
      for (const Case* d : unit.cases)
        lines.emplace_back(d, failed_line(d->id, d->engine, "its worker process returned a short result"));
      steps = 0;
      return;
    }
    got.emplace_back(c, w.bytes.substr(p + 1, q - p));
    p = q;
  }
  for (auto& g : got) lines.push_back(std::move(g));
}

// Runs `todo`; each finished case goes to `sink` (a record line, its id, its samples).
// The units that run in this process go first, on the thread pool; then the isolated ones,
// each in a worker process, all forked from this thread once the pool has joined (a fork
// while other threads run can leave the worker a lock that no thread will release:
// isolation.hpp).
template <class Sink>
void run_cases(const std::vector<const Case*>& todo, int jobs, const std::atomic<int>* stop, const EngineSet& engines,
               const ControllerSet& controllers,
               IsolateMode isolate, double case_timeout_s, Sink&& sink) {
  const std::vector<Unit> all = make_units(todo, jobs);
  std::vector<const Unit*> here, apart;
  for (const Unit& u : all) (unit_isolated(u, isolate, engines, controllers) ? apart : here).push_back(&u);
  std::mutex mu;  // the sink
  // A unit at a time to whichever job is free (thread_pool.hpp). Out of memory or a sink
  // that fails is rethrown and stops the pool; the stop flag makes the remaining units
  // return at once.
  parallel_for(here.size(), jobs, [&](std::size_t u) {
    if (stop != nullptr && stop->load() != 0) return;
    const Unit& unit = *here[u];
    std::vector<std::pair<const Case*, std::string>> lines;
    double steps = 0;
    try {
      run_unit(unit, stop, engines, controllers, lines, steps);
    } catch (const std::bad_alloc&) {
      throw;
    } catch (const std::system_error&) {
      throw;
    } catch (const std::exception& e) {
      // A case that throws is a result too: recorded as failed, with the reason.
      lines.clear();
      for (const Case* c : unit.cases) lines.emplace_back(c, failed_line(c->id, c->engine, e.what()));
    }
    const std::lock_guard<std::mutex> lock(mu);
    sink(lines, steps);
  });
  throw_if_stopped(stop);
  // No worker process (fork or pipe failed: not the case's fault) or a sink that fails is
  // rethrown, after the running workers are killed; a stopped worker records nothing.
  run_in_workers(
      apart.size(), jobs, [&](std::size_t u) { return unit_in_worker(*apart[u], engines, controllers); },
      [&](std::size_t u) { return unit_timeout_s(*apart[u], case_timeout_s); }, stop,
      [&](std::size_t u, WorkerResult&& w) {
        if (w.status == WorkerStatus::interrupted) return;
        std::vector<std::pair<const Case*, std::string>> lines;
        double steps = 0;
        unit_lines_from_worker(*apart[u], w, lines, steps);
        sink(lines, steps);
      });
  throw_if_stopped(stop);
}

bool dir_exists(const std::string& p) {
  struct stat st {};
  return ::lstat(p.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

// Creates `p` and its missing parents; those it created are added to `created`.
void make_dirs(const std::string& p, std::vector<std::string>* created = nullptr) {
  std::string cur;
  std::size_t i = 0;
  while (i <= p.size()) {
    const std::size_t s = p.find('/', i);
    cur = p.substr(0, s == std::string::npos ? p.size() : s);
    if (!cur.empty() && ::mkdir(cur.c_str(), 0755) == 0) {
      if (created != nullptr) created->push_back(cur);
    } else if (!cur.empty() && errno != EEXIST) {
      const int err = errno;
      // A wrong path is bad input; a file system that refuses (read-only, full) a failure.
      if (err == ENOTDIR || err == ENAMETOOLONG || err == ELOOP)
        throw ParamError("--out", "cannot create '" + cur + "': " + errno_text(err));
      throw OutputError("--out: cannot create '" + cur + "': " + errno_text(err) + "; nothing written");
    }
    if (s == std::string::npos) break;
    i = s + 1;
  }
}

std::string summary_table(const Manifest& m, const std::vector<Row>& rows) {
  // The report's first table, as text.
  const std::string md = report_md(m, rows);
  const std::size_t a = md.find("| engine |");
  const std::size_t b = md.find("\n\n", a);
  return a == std::string::npos ? std::string() : md.substr(a, b - a) + "\n";
}

}  // namespace

void parse_shard(const std::string& text, int& k, int& n) {
  const std::size_t slash = text.find('/');
  auto num = [&](const std::string& s) {
    if (s.empty() || s.size() > 7 || s.find_first_not_of("0123456789") != std::string::npos)
      throw ParamError("--shard", "must be K/N with 1 <= K <= N (got '" + text + "')");
    return std::stoi(s);
  };
  if (slash == std::string::npos) throw ParamError("--shard", "must be K/N with 1 <= K <= N (got '" + text + "')");
  k = num(text.substr(0, slash));
  n = num(text.substr(slash + 1));
  if (k < 1 || n < 1 || k > n) throw ParamError("--shard", "must be K/N with 1 <= K <= N (got '" + text + "')");
}

namespace {

// --dry-run: the plan (cases, engines, controllers, samples) and an estimated wall time,
// from a calibration on this machine: the first case of each engine run once, as the sweep
// would run it (isolated or not), timed. Nothing is written. The estimate assumes the cases
// of one engine cost alike and `jobs` workers busy all along; core's cases run in SIMD
// lanes in the sweep, faster than one alone, so for core it is an upper bound.
int dry_run(const SweepArgs& a, const Plan& plan, const std::vector<const Case*>& mine, int jobs, const Spec& spec) {
  struct PerEngine {
    long long cases = 0;
    double samples = 0;
    const Case* first = nullptr;
    double calib_steps = 0, calib_wall_s = 0;
  };
  std::map<std::string, PerEngine> eng;
  std::set<std::string> controllers;
  double samples = 0;
  for (const Case* c : mine) {
    PerEngine& e = eng[c->engine];
    const double n = std::ceil(c->scenario.sim.duration_s / c->scenario.sim.dt_s);
    ++e.cases;
    e.samples += n;
    samples += n;
    if (e.first == nullptr) e.first = c;
    controllers.insert(c->scenario.controller);
  }
  double est_s = 0;
  bool estimated = true;
  for (auto& [name, e] : eng) {
    const auto t0 = std::chrono::steady_clock::now();
    bool ok = true;
    run_cases({e.first}, 1, a.stop, *spec.engine_set, *spec.controller_set, a.isolate, a.case_timeout_s,
              [&](const std::vector<std::pair<const Case*, std::string>>& lines, double steps) {
                e.calib_steps += steps;
                for (const auto& l : lines) ok = ok && l.second.find("\"status\":\"ok\"") != std::string::npos;
              });
    e.calib_wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!ok || e.calib_steps <= 0 || e.calib_wall_s <= 0) estimated = false;
    else est_s += e.samples / (e.calib_steps / e.calib_wall_s);
  }
  est_s /= std::max(1, std::min<int>(jobs, static_cast<int>(mine.size())));
  std::set<std::string> ids;
  for (const Case& c : plan.cases) ids.insert(c.id);
  if (a.json) {
    json j = {{"name", plan.name}, {"plan_id", plan.plan_id}, {"cases", plan.cases.size()}, {"distinct_cases", ids.size()},
              {"shard", std::to_string(a.shard_k) + "/" + std::to_string(a.shard_n)}, {"shard_cases", mine.size()},
              {"axes", plan.axis_keys}, {"controllers", controllers}, {"samples", samples}, {"jobs", jobs},
              {"estimated_wall_s", estimated ? json(est_s) : json(nullptr)},
              {"estimate", "calibrated on this machine: the first case of each engine run once and timed"}};
    json e = json::object();
    for (const auto& [name, p] : eng)
      e[name] = {{"cases", p.cases}, {"samples", p.samples}, {"calibration_case", p.first->index},
                 {"calibration_steps_per_s", p.calib_wall_s > 0 ? json(p.calib_steps / p.calib_wall_s) : json(nullptr)}};
    j["engines"] = e;
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  std::ostringstream o;
  o << "sweep " << plan.name << " (plan " << plan.plan_id << "), dry run: nothing run, nothing written\n"
    << "  cases        " << plan.cases.size() << " (" << ids.size() << " distinct)";
  if (a.shard_n > 1) o << ", this shard " << a.shard_k << "/" << a.shard_n << ": " << mine.size();
  o << "\n  axes         ";
  for (std::size_t i = 0; i < plan.axis_keys.size(); ++i) o << (i ? ", " : "") << plan.axis_keys[i];
  o << "\n  controllers  ";
  bool first = true;
  for (const std::string& c : controllers) o << (first ? "" : ", ") << c, first = false;
  o << "\n  samples      " << format_double(samples) << " in all\n  engines\n";
  char line[256];
  for (const auto& [name, p] : eng) {
    std::snprintf(line, sizeof line, "    %-10s %8lld cases %14.0f samples  calibration %.3g steps/s (case %lld)\n",
                  name.c_str(), p.cases, p.samples, p.calib_wall_s > 0 ? p.calib_steps / p.calib_wall_s : 0.0,
                  p.first->index);
    o << line;
  }
  if (estimated) std::snprintf(line, sizeof line, "  estimated    %.3g s wall with %d jobs", est_s, jobs);
  else std::snprintf(line, sizeof line, "  estimated    none: a calibration run did not end ok");
  o << line << " (the first case of each engine run once here and timed; core's lanes make it an upper bound)\n";
  std::cout << text_of(o);
  return 0;
}

}  // namespace

int cmd_sweep(SweepArgs a) {
  if (!a.isolate_text.empty()) a.isolate = parse_isolate_mode(a.isolate_text, "--isolate");
  if (!a.shard_text.empty()) parse_shard(a.shard_text, a.shard_k, a.shard_n);
  if (a.resume && a.out.empty()) throw ParamError("--resume", "needs --out DIR (the sweep folder to resume)");
  if (a.shard_n > 1 && a.out.empty() && !a.dry_run) throw ParamError("--shard", "needs --out DIR (merge the shards' folders)");
  Spec spec = load_spec(a.spec, a.engines, a.engine_set != nullptr ? *a.engine_set : EngineSet::builtin(),
                        a.controller_set != nullptr ? *a.controller_set : ControllerSet::builtin());
  if (!a.controller.empty()) {
    // --controller NAME: every case runs it (after the spec's own "set").
    for (const Axis& ax : spec.axes)
      if (ax.key == "controller") throw ParamError("--controller", "the spec has a 'controller' axis; give one or the other");
    if (spec.controller_set->find(a.controller) == nullptr)
      throw ParamError("--controller", "unknown controller '" + a.controller + "' (known: " + spec.controller_set->names() + ")");
    spec.sets.push_back("controller=" + a.controller);
  }
  const Plan plan = make_plan(spec, a.yes);
  const Manifest man = manifest_of(plan);
  check_plot_axes(man, a.plot_x, a.plot_y);
  const int jobs = a.jobs > 0 ? a.jobs : default_jobs();

  // This shard's cases: those whose index is K-1 modulo N; a case that repeats an earlier
  // one (same id: an engine-setting axis of another engine) is run once, by the shard of
  // its first index.
  std::set<std::string> seen;
  std::vector<const Case*> mine;
  for (const Case& c : plan.cases) {
    if (!seen.insert(c.id).second) continue;
    if (c.index % a.shard_n == a.shard_k - 1) mine.push_back(&c);
  }
  if (a.dry_run) return dry_run(a, plan, mine, jobs, spec);

  RecordSet have;
  std::unique_ptr<RecordLog> log;
  std::vector<std::string> created;  // the folders of --out this command created
  // A folder this command created and could not fill (a full disk) is removed again: no
  // empty sweep folder is left behind. Only while it holds no record and no other sweep
  // holds a record log's lock: a sweep started into the same new folder at the same moment
  // may own it (the folder was this command's mkdir, the records are the other's).
  const auto remove_created = [&] {
    if (created.empty()) return;
    log.reset();
    std::vector<int> held;
    bool idle = true;
    for (const std::string& f : record_files(a.out)) {
      const int fd = ::open((a.out + "/" + f).c_str(), O_RDONLY | O_NOFOLLOW | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
      struct stat st {};
      if (fd < 0 || ::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode) || st.st_size != 0 || ::flock(fd, LOCK_EX | LOCK_NB) != 0)
        idle = false;
      if (fd >= 0) held.push_back(fd);
    }
    if (idle) {
      ::unlink((a.out + "/sweep.json").c_str());
      for (const std::string& f : record_files(a.out)) ::unlink((a.out + "/" + f).c_str());
      for (auto it = created.rbegin(); it != created.rend(); ++it) ::rmdir(it->c_str());
    }
    for (const int fd : held) ::close(fd);
  };
  if (!a.out.empty()) {
    struct stat st {};
    if (::lstat(a.out.c_str(), &st) == 0 && !S_ISDIR(st.st_mode))
      throw ParamError("--out", "'" + a.out + "' is not a folder");
    if (dir_exists(a.out)) {
      const auto check_manifest = [&] {
        const Manifest old = read_manifest(a.out);
        if (old.plan_id != plan.plan_id)
          throw ParamError("--out", "'" + a.out + "' holds another sweep (plan " + old.plan_id + ", this one " +
                                        plan.plan_id + "); give another folder");
        if (old.text != man.text) {
          const char* what = old.name != man.name             ? "name"
                             : old.question != man.question   ? "question"
                             : old.spec_text != man.spec_text ? "spec_text"
                             : old.plot_x != man.plot_x || old.plot_y != man.plot_y ? "plot"
                                                                                    : "its text";
          throw ParamError(a.out + "/sweep.json", std::string("disagrees with this spec's plan (") + what +
                                                      " differs): the manifest was edited, or the spec was; give "
                                                      "another folder");
        }
      };
      struct stat mst {};
      if (::lstat((a.out + "/sweep.json").c_str(), &mst) == 0) {  // read_manifest refuses a non-regular one
        check_manifest();
      } else {
        // Empty, or only what a sweep killed before its manifest was in place leaves: the
        // manifest's temporary file (removed here) and empty record logs.
        DIR* d = ::opendir(a.out.c_str());
        bool empty = true, manifest_appeared = false;
        std::vector<std::string> stale;
        while (const dirent* e = d != nullptr ? ::readdir(d) : nullptr) {
          const std::string n = e->d_name;
          if (n == "." || n == "..") continue;
          // A manifest that appeared since the lstat above: a sweep starting into this folder
          // right now put it there; the folder is a sweep folder after all.
          if (n == "sweep.json") manifest_appeared = true;
          if (n == "sweep.json") continue;
          if (n.rfind(".sweep.json.", 0) == 0 && n.size() > 4 && n.compare(n.size() - 4, 4, ".tmp") == 0) {
            // .sweep.json.<pid>.tmp: stale only if that process is gone. A live one is a
            // sweep starting into this folder right now; removing its file made it fail
            // with "No such file or directory" instead of meeting the record log's lock.
            const std::string pid = n.substr(12, n.size() - 16);
            const bool digits = !pid.empty() && pid.size() < 10 && pid.find_first_not_of("0123456789") == std::string::npos;
            if (!digits || (::kill(static_cast<pid_t>(std::stol(pid)), 0) != 0 && errno == ESRCH)) stale.push_back(n);
            continue;
          }
          struct stat fst {};
          if (is_record_file(n) && ::lstat((a.out + "/" + n).c_str(), &fst) == 0 && S_ISREG(fst.st_mode) &&
              fst.st_size == 0)
            continue;
          empty = false;
        }
        if (d != nullptr) ::closedir(d);
        if (manifest_appeared) {
          check_manifest();
        } else {
          if (empty)
            for (const std::string& n : stale) ::unlink((a.out + "/" + n).c_str());
          if (!empty) throw ParamError("--out", "'" + a.out + "' is neither empty nor a sweep folder");
        }
      }
      collect_records(a.out, have);
      if (!have.conflicts.empty())
        throw ParamError("--resume", rs_conflict_text(have) + ": the folder's records disagree; nothing run");
      if (!have.by_id.empty() && !a.resume) {
        // Records of a sweep still writing them (two sweeps started together): its lock says
        // so, as the record log's would, rather than asking for --resume.
        if (record_log_held(a.out, a.shard_k, a.shard_n))
          throw OutputError("'" + a.out + "/records-" + std::to_string(a.shard_k) + "-of-" + std::to_string(a.shard_n) +
                            ".jsonl' is being written by another hopslope sweep (the same shard); nothing run");
        std::size_t in_shard = 0;
        for (const Case* c : mine) in_shard += have.by_id.count(c->id);
        if (in_shard > 0)
          throw ParamError("--out", "'" + a.out + "' already holds " + std::to_string(in_shard) +
                                        " records of this shard; add --resume to run only the missing cases");
      }
    }
    make_dirs(a.out, &created);
    try {
      std::string existing;
      if (!read_whole(a.out + "/sweep.json", existing)) write_atomic(a.out, "sweep.json", man.text);
      log = std::make_unique<RecordLog>(a.out, a.shard_k, a.shard_n);
    } catch (...) {
      remove_created();
      throw;
    }
    collect_records(a.out, have);  // again, under the lock (another shard may have written)
    if (!have.conflicts.empty())
      throw ParamError("--resume", rs_conflict_text(have) + ": the folder's records disagree; nothing run");
  }

  std::vector<const Case*> todo;
  for (const Case* c : mine)
    if (have.by_id.count(c->id) == 0) todo.push_back(c);
  const bool progress = !a.json || isatty(STDERR_FILENO) != 0;
  if (progress)
    std::fprintf(stderr, "sweep %s: %zu cases in the plan, %zu in shard %d/%d, %zu to run, %d jobs\n",
                 plan.name.c_str(), plan.cases.size(), mine.size(), a.shard_k, a.shard_n, todo.size(), jobs);
  Progress prog(static_cast<long long>(todo.size()), progress);
  RecordSet fresh;  // without --out: the results in memory
  std::size_t appended = 0;  // records this command wrote into the log
  try {
    run_cases(todo, jobs, a.stop, *spec.engine_set, *spec.controller_set, a.isolate, a.case_timeout_s, [&](const std::vector<std::pair<const Case*, std::string>>& lines, double steps) {
      std::string block;
      for (const auto& [c, line] : lines) block += line;
      if (log) log->append(block);
      appended += lines.size();
      for (const auto& [c, line] : lines) fresh.by_id.emplace(c->id, line.substr(0, line.size() - 1));
      prog.add(static_cast<long long>(lines.size()), steps);
    });
  } catch (const OutputError& e) {
    // The record log could not be written (a full disk): a folder this command created that
    // holds no record goes again; otherwise the records written stay, for --resume.
    if (appended == 0 && have.by_id.empty() && !created.empty()) {
      remove_created();
      throw OutputError(std::string(e.what()) + "; nothing written");
    }
    throw OutputError(std::string(e.what()) + "; the records written before stay in '" + a.out +
                      "' (--resume runs the rest); results not published");
  }
  prog.end();

  RecordSet all;
  if (!a.out.empty()) collect_records(a.out, all);
  else all = fresh;
  const std::vector<Row> rows = rows_of(man, all);
  long long missing = 0;
  for (const Row& r : rows) missing += r.result.is_null() ? 1 : 0;
  bool plots_failed = false;
  if (!a.out.empty() && a.shard_n == 1 && missing == 0) {
    try {
      plots_failed = publish_results(a.out + "/results", man, rows, a.plots, a.plot_x, a.plot_y, a.stop);
    } catch (const OutputError& e) {
      throw OutputError(std::string(e.what()) + "; results/ not published, the records stay in '" + a.out +
                        "' (--resume publishes them)");
    }
  }
  if (a.json) {
    json j = {{"name", plan.name}, {"plan_id", plan.plan_id}, {"cases", plan.cases.size()},
              {"shard", std::to_string(a.shard_k) + "/" + std::to_string(a.shard_n)},
              {"missing", missing}};
    if (a.out.empty()) {
      json res = json::array();
      std::string lines = jsonl_text(man, rows);
      std::size_t p = 0;
      while (p < lines.size()) {
        const std::size_t nl = lines.find('\n', p);
        res.push_back(json::parse(lines.substr(p, nl - p)));
        p = nl + 1;
      }
      j["results"] = res;
    } else {
      j["out"] = a.out;
    }
    std::cout << j.dump(2, ' ', false, json::error_handler_t::replace) << "\n";
  } else {
    std::cout << summary_table(man, rows);
    if (!a.out.empty()) {
      if (a.shard_n == 1 && missing == 0) std::cout << "results: " << a.out << "/results/\n";
      else
        std::cout << "shard " << a.shard_k << "/" << a.shard_n << " done (" << missing
                  << " cases of the plan are in other shards or missing); combine with: hopslope sweep merge DIR... "
                     "--out OUT\n";
    }
  }
  return plots_failed ? kExitPlotsFailed : 0;
}

int cmd_sweep_merge(const MergeArgs& a) {
  if (a.dirs.empty()) throw ParamError("merge", "needs at least one sweep folder");
  if (a.out.empty()) throw ParamError("--out", "merge needs --out OUT (the merged results folder)");
  Manifest man;
  RecordSet rs;
  for (std::size_t i = 0; i < a.dirs.size(); ++i) {
    Manifest m = read_manifest(a.dirs[i]);
    if (i == 0) man = std::move(m);
    else if (m.plan_id != man.plan_id)
      throw ParamError(a.dirs[i], "holds plan " + m.plan_id + ", not " + man.plan_id + " of '" + a.dirs[0] +
                                      "': folders of different sweeps cannot be merged");
  }
  check_plot_axes(man, a.plot_x, a.plot_y);
  for (const std::string& d : a.dirs) collect_records(d, rs);
  if (!rs.conflicts.empty())
    throw OutputError(rs.conflicts.front() + " hold two different records (" + std::to_string(rs.conflicts.size()) +
                      " such cases): the folders were written by different builds or a run is not deterministic; "
                      "nothing written");
  const std::vector<Row> rows = rows_of(man, rs);
  std::set<std::string> missing_ids;
  for (const Row& r : rows)
    if (r.result.is_null()) missing_ids.insert(r.c->id);
  std::set<std::string> plan_ids;
  for (const Manifest::Row& c : man.cases) plan_ids.insert(c.id);
  long long unknown = 0;
  for (const auto& [id, line] : rs.by_id) unknown += plan_ids.count(id) == 0 ? 1 : 0;
  std::fprintf(stderr, "sweep merge: %zu cases in the plan (%zu distinct), %zu records, %lld duplicates, %zu missing%s\n",
               man.cases.size(), plan_ids.size(), rs.by_id.size(), rs.duplicates, missing_ids.size(),
               unknown > 0 ? (", " + std::to_string(unknown) + " records not of this plan (ignored)").c_str() : "");
  if (!missing_ids.empty()) {
    std::string list;
    int shown = 0;
    for (const Row& r : rows)
      if (r.result.is_null() && shown++ < 10) list += (list.empty() ? "" : ", ") + std::to_string(r.c->index);
    std::fprintf(stderr, "sweep merge: missing cases (first 10 by index): %s\n", list.c_str());
    if (!a.allow_missing) {
      std::fputs("sweep merge: nothing written; run the missing shards (--resume) or add --allow-missing\n", stderr);
      return 1;
    }
  }
  const bool plots_failed = publish_results(a.out, man, rows, a.plots, a.plot_x, a.plot_y, a.stop);
  std::cout << summary_table(man, rows) << "results: " << a.out << "/\n";
  return plots_failed ? kExitPlotsFailed : 0;
}

int cmd_sweep_plot(const PlotArgs& a) {
  std::string dir = a.dir;
  std::string probe;
  if (!read_whole(dir + "/results.jsonl", probe) && read_whole(dir + "/results/results.jsonl", probe))
    dir += "/results";
  const Manifest man = read_manifest(dir);
  check_plot_axes(man, a.plot_x, a.plot_y);
  std::string text;
  if (!read_whole(dir + "/results.jsonl", text)) throw ParamError(a.dir, "no results.jsonl (merge the sweep first)");
  RecordSet rs;
  std::size_t pos = 0;
  while (pos < text.size()) {
    const std::size_t nl = text.find('\n', pos);
    if (nl == std::string::npos) break;
    try {
      const json j = json::parse(text.substr(pos, nl - pos));
      if (j.at("result").value("status", "") != "missing")
        rs.by_id.emplace(j.at("id").get<std::string>(), json{{"id", j["id"]}, {"result", j["result"]}}.dump());
    } catch (const json::exception& e) {
      throw ParamError(dir + "/results.jsonl", std::string("damaged: ") + e.what());
    }
    pos = nl + 1;
  }
  const bool plots_failed = publish_results(dir, man, rows_of(man, rs), true, a.plot_x, a.plot_y, a.stop);
  std::cout << "maps: " << dir << "/\n";
  return plots_failed ? kExitPlotsFailed : 0;
}

}  // namespace hopslope::sweep
