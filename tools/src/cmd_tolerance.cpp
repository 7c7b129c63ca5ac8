// hopslope tolerance KNOB: the largest level of a knob whose fall probability is at most a
// criterion at a stated confidence, per engine x control mode, by bisection through
// generated sweeps, confirmed on a held-out seed block (tools/include/hopslope/tolerance.hpp).
#include "hopslope/tolerance.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <sys/stat.h>

#include "hopslope/commands.hpp"
#include "hopslope/output.hpp"
#include "hopslope/params.hpp"
#include "hopslope/report.hpp"
#include "hopslope/scenario_io.hpp"
#include "hopslope/sweep_run.hpp"
#include "hopslope/text.hpp"

namespace hopslope::tolerance {

using nlohmann::json;

double normal_quantile(double p) {
  // Bisection on the normal CDF 0.5 erfc(-z / sqrt 2): 200 halvings of [-40, 40] reach
  // the nearest double.
  if (!(p > 0.0 && p < 1.0)) throw ParamError("confidence", "quantile of " + format_double(p) + " is not in (0, 1)");
  double a = -40.0, b = 40.0;
  for (int i = 0; i < 200; ++i) {
    const double m = 0.5 * (a + b);
    if (0.5 * std::erfc(-m / std::sqrt(2.0)) < p) a = m;
    else b = m;
  }
  return 0.5 * (a + b);
}

Interval wilson(long long k, long long n, double confidence) {
  if (n <= 0) return {0.0, 1.0};
  const double z = normal_quantile(1.0 - 0.5 * (1.0 - confidence));
  const double nn = static_cast<double>(n), p = static_cast<double>(k) / nn, z2 = z * z;
  const double centre = (p + z2 / (2.0 * nn)) / (1.0 + z2 / nn);
  const double half = z / (1.0 + z2 / nn) * std::sqrt(p * (1.0 - p) / nn + z2 / (4.0 * nn * nn));
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

Verdict classify(long long k, long long n, double criterion, double confidence) {
  const Interval w = wilson(k, n, confidence);
  if (w.hi <= criterion) return Verdict::pass;
  if (w.lo > criterion) return Verdict::fail;
  return Verdict::unresolved;
}

double midpoint(double a, double b, bool log_scale) {
  const double m = log_scale ? std::sqrt(a * b) : 0.5 * (a + b);
  // The fewest significant digits (from 1) that keep the level strictly inside the bracket:
  // readable levels, the same in every run (4e-4 between 2e-4 and 1e-3).
  for (int digits = 1; digits <= 17; ++digits) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*g", digits, m);
    const double r = std::strtod(buf, nullptr);
    if (r > std::min(a, b) && r < std::max(a, b)) return r;
  }
  return m;
}

bool converged(double a, double b, bool log_scale, double resolution) {
  if (log_scale) return std::max(a, b) / std::min(a, b) <= 1.0 + resolution;
  return std::abs(b - a) <= resolution;
}

namespace {

const char* to_string(Verdict v) { return v == Verdict::pass ? "pass" : v == Verdict::fail ? "fail" : "unresolved"; }

struct Args {
  std::string knob;
  std::vector<std::string> engines{"core"};
  std::vector<std::string> controls{"step1", "both"};
  std::string scenario = "slope30";
  std::vector<std::string> sets;
  std::string criterion_text = "fall<=0.05";
  double criterion = 0.05;
  double confidence = 0.95;
  double lo = std::numeric_limits<double>::quiet_NaN(), hi = std::numeric_limits<double>::quiet_NaN();
  std::string scale = "log";
  std::string harsher = "high";  // --harsher: which bound is the harsh one when both bounds hold
  double resolution = 0.0;  // 0: 0.25 (log) or (hi - lo)/16 (linear)
  int seeds = 100;
  int max_seeds = 400;
  int validation_seeds = 200;
  long long search_seed = 1;
  long long validation_seed = 1000001;
  int max_rounds = 12;
  std::string out, work;
  std::vector<std::string> plugins;
  int jobs = 0;
  bool json = false, plots = true;
  std::vector<std::string> argv;  // the command line (provenance of the files written)
  const EngineSet* engine_set = nullptr;
  const std::atomic<int>* stop = nullptr;
};

// One block of seeds at one level.
struct Eval {
  double level = 0.0;
  long long seed_from = 0, seed_to = 0;  // inclusive; equal for a deterministic knob
  long long falls = 0, runs = 0, unhealthy = 0;  // unhealthy: diverged / engine_error / failed (counted as falls)
  std::string folder;                    // the sweep folder, relative to the work folder
  bool validation = false;
};

// The search at one level: its seed blocks together.
struct Level {
  double level = 0.0;
  long long falls = 0, runs = 0, unhealthy = 0;
  long long seed_from = 0, seed_to = 0;
  Verdict verdict = Verdict::unresolved;
};

struct Search {
  std::string engine, control;
  std::string status;       // "found", "not reached" (the harsh bound passes), "none in range" (the mild bound fails)
  bool reversed = false;    // harsher at low levels (the low bound fails, the high one passes)
  double limit = std::numeric_limits<double>::quiet_NaN();  // the passing level nearest the failing side
  double next = std::numeric_limits<double>::quiet_NaN();   // the failing (or unresolved) level next to it
  std::vector<Level> levels;  // in the order evaluated
  std::vector<Eval> evals;
  Eval validation;
  bool has_validation = false;
};

bool is_random(const Scenario& sc) {
  const SensingDef& q = sc.sensing;
  return q.pos_noise_m != 0.0 || q.vel_noise_m_s != 0.0 || q.leg_angle_noise_deg != 0.0 ||
         q.leg_rate_noise_deg_per_s != 0.0 || q.contact_miss_prob != 0.0 || q.contact_false_prob != 0.0 ||
         sc.ground.mu_sigma != 0.0;
}

std::string file_safe(std::string s) {
  for (char& c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '+' || c == '_')) c = '_';
  return s;
}

void make_dir(const std::string& path) {
  if (::mkdir(path.c_str(), 0777) != 0 && errno != EEXIST) throw OutputError("cannot create '" + path + "'");
  struct stat st {};
  if (::lstat(path.c_str(), &st) != 0 || !S_ISDIR(st.st_mode)) throw ParamError("--work", "'" + path + "' is not a folder");
}

class Finder {
 public:
  Finder(const Args& a, bool random) : a_(a), random_(random), log_(a.scale == "log") {}

  Search search(const std::string& engine, const std::string& control) {
    Search s;
    s.engine = engine;
    s.control = control;
    const std::string dir = a_.work + "/" + file_safe(engine + "-" + control);
    make_dir(dir);
    const Level at_lo = level(s, dir, a_.lo), at_hi = level(s, dir, a_.hi);
    const bool lo_ok = at_lo.verdict == Verdict::pass, hi_ok = at_hi.verdict == Verdict::pass;
    if (lo_ok && hi_ok) {
      // Both bounds held: the limit is beyond the harsh bound, which only --harsher can name.
      s.status = "not reached";
      s.reversed = a_.harsher == "low";
      s.limit = s.reversed ? a_.lo : a_.hi;
    } else if (!lo_ok && !hi_ok) {
      s.status = "none in range";
    } else {
      s.reversed = !lo_ok;
      if (s.reversed != (a_.harsher == "low"))
        std::fprintf(stderr, "tolerance: %s %s: the %s bound fails and the other holds, so %s levels are the harsher "
                             "(--harsher %s said otherwise; the search follows the measurement)\n",
                     engine.c_str(), control.c_str(), s.reversed ? "lower" : "upper", s.reversed ? "lower" : "higher",
                     a_.harsher.c_str());
      double good = lo_ok ? a_.lo : a_.hi, bad = lo_ok ? a_.hi : a_.lo;
      for (int round = 0; round < a_.max_rounds && !converged(good, bad, log_, a_.resolution); ++round) {
        const double m = midpoint(good, bad, log_);
        if (level(s, dir, m).verdict == Verdict::pass) good = m;
        else bad = m;
      }
      s.status = "found";
      s.limit = good;
      s.next = bad;
    }
    if (std::isfinite(s.limit) && random_) {
      s.validation = run(engine, control, dir, s.limit, a_.validation_seed, a_.validation_seed + a_.validation_seeds - 1, true);
      s.has_validation = true;
    }
    return s;
  }

 private:
  // Evaluates one level: the first seed block, then more blocks (doubling the count) while
  // the verdict is unresolved, up to max_seeds; a deterministic knob runs once.
  Level level(Search& s, const std::string& dir, double x) {
    Level l;
    l.level = x;
    long long from = a_.search_seed, count = random_ ? a_.seeds : 1;
    l.seed_from = from;
    for (;;) {
      const Eval e = run(s.engine, s.control, dir, x, from, from + count - 1, false);
      s.evals.push_back(e);
      l.falls += e.falls;
      l.runs += e.runs;
      l.unhealthy += e.unhealthy;
      l.seed_to = e.seed_to;
      if (!random_) {
        l.verdict = l.falls == 0 ? Verdict::pass : Verdict::fail;
        break;
      }
      l.verdict = classify(l.falls, l.runs, a_.criterion, a_.confidence);
      if (l.verdict != Verdict::unresolved || l.runs >= a_.max_seeds) break;
      from += count;
      count = std::min<long long>(l.runs, a_.max_seeds - l.runs);  // double the seeds so far
    }
    s.levels.push_back(l);
    return l;
  }

  // One sweep: the knob at x, seeds [from, to] (one run, seed as the scenario has it, when
  // the knob is deterministic), on one engine and mode, into dir/<name>/.
  Eval run(const std::string& engine, const std::string& control, const std::string& dir, double x, long long from,
           long long to, bool validation) {
    Eval e;
    e.level = x;
    e.seed_from = from;
    e.seed_to = to;
    e.validation = validation;
    const std::string name = std::string(validation ? "val" : "search") + "_" + file_safe(a_.knob) + "=" +
                             file_safe(format_double(x)) + (random_ ? "_seeds" + std::to_string(from) + "-" + std::to_string(to) : "");
    e.folder = file_safe(engine + "-" + control) + "/" + name;
    json spec;
    spec["name"] = "tolerance_" + a_.knob;
    spec["question"] = "hopslope tolerance " + a_.knob + ": " + engine + " " + control + " at " + format_double(x) +
                       (random_ ? ", seeds " + std::to_string(from) + "-" + std::to_string(to) : "") +
                       (validation ? " (held-out block)" : " (search)");
    spec["scenario"] = a_.scenario;
    json set = json::object();
    for (const std::string& kv : a_.sets) {
      const std::size_t eq = kv.find('=');
      set[kv.substr(0, eq)] = kv.substr(eq + 1);
    }
    spec["set"] = set;
    spec["engines"] = {engine};
    spec["controls"] = {control};
    json axes = json::array();
    axes.push_back({{"key", a_.knob}, {"values", {format_double(x)}}});
    if (random_) {
      json seeds = json::array();
      for (long long s = from; s <= to; ++s) seeds.push_back(std::to_string(s));
      axes.push_back({{"key", "seed"}, {"values", seeds}});
    }
    spec["axes"] = axes;
    const std::string spec_path = dir + "/" + name + ".spec.json";
    {
      std::ofstream f(spec_path, std::ios::trunc);
      f << spec.dump(1) << "\n";
      if (!f.flush()) throw OutputError("cannot write '" + spec_path + "'");
    }
    sweep::SweepArgs sa;
    sa.spec = spec_path;
    sa.engine_set = a_.engine_set;
    sa.jobs = a_.jobs;
    sa.out = dir + "/" + name;
    sa.resume = true;  // a folder from an interrupted search keeps its records
    sa.json = true;
    sa.plots = false;
    sa.yes = true;
    sa.stop = a_.stop;
    // The sweep prints its own summary on stdout: keep it off ours.
    std::ostringstream sink;
    std::streambuf* old = std::cout.rdbuf(sink.rdbuf());
    int rc = 0;
    try {
      rc = sweep::cmd_sweep(sa);
    } catch (...) {
      std::cout.rdbuf(old);
      throw;
    }
    std::cout.rdbuf(old);
    if (rc != 0) throw OutputError("the sweep into '" + sa.out + "' ended with status " + std::to_string(rc));
    std::ifstream in(sa.out + "/results/results.jsonl");
    if (!in) throw OutputError("the sweep into '" + sa.out + "' published no results/results.jsonl");
    std::string line;
    while (std::getline(in, line)) {
      if (line.empty()) continue;
      const json j = json::parse(line);
      const json& r = j.at("result");
      const std::string status = r.value("status", "failed");
      const bool fell = status != "ok" || r.value("fell", false);
      e.runs += 1;
      e.falls += fell ? 1 : 0;
      e.unhealthy += status != "ok" ? 1 : 0;
    }
    if (e.runs != (random_ ? to - from + 1 : 1))
      throw OutputError("the sweep into '" + sa.out + "' has " + std::to_string(e.runs) + " results, not " +
                        std::to_string(random_ ? to - from + 1 : 1));
    std::fprintf(stderr, "tolerance: %s %s %s=%s: %lld/%lld fell\n", engine.c_str(), control.c_str(),
                                a_.knob.c_str(), format_double(x).c_str(), e.falls, e.runs);
    return e;
  }

  const Args& a_;
  bool random_;
  bool log_;
};

std::string pfix(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3f", v);
  return b;
}
std::string num(double v) { return std::isfinite(v) ? format_double(v) : std::string("-"); }

json interval_json(long long k, long long n, double conf) {
  const Interval w = wilson(k, n, conf);
  return {{"falls", k}, {"runs", n}, {"p", n > 0 ? static_cast<double>(k) / static_cast<double>(n) : 0.0}, {"lo", w.lo}, {"hi", w.hi}};
}

json result_json(const Args& a, bool random, const std::vector<Search>& all) {
  json j;
  j["knob"] = a.knob;
  j["scenario"] = a.scenario;
  j["set"] = a.sets;
  j["criterion"] = a.criterion_text;
  j["criterion_p"] = a.criterion;
  j["confidence"] = a.confidence;
  j["z"] = normal_quantile(1.0 - 0.5 * (1.0 - a.confidence));
  j["bounds"] = {a.lo, a.hi};
  j["scale"] = a.scale;
  j["harsher_declared"] = a.harsher == "low" ? "lower levels" : "higher levels";
  j["resolution"] = a.resolution;
  j["deterministic"] = !random;
  if (random) {
    j["search_seeds"] = {{"first", a.search_seed}, {"per_level_first_block", a.seeds}, {"per_level_max", a.max_seeds}};
    j["validation_seeds"] = {{"first", a.validation_seed}, {"last", a.validation_seed + a.validation_seeds - 1}};
  }
  j["results"] = json::array();
  for (const Search& s : all) {
    json r;
    r["engine"] = s.engine;
    r["control"] = s.control;
    r["status"] = s.status;
    r["harsher"] = s.reversed ? "lower levels" : "higher levels";
    r["limit"] = std::isfinite(s.limit) ? json(s.limit) : json(nullptr);
    r["next"] = std::isfinite(s.next) ? json(s.next) : json(nullptr);
    json lv = json::array();
    for (const Level& l : s.levels) {
      json x = interval_json(l.falls, l.runs, a.confidence);
      x["level"] = l.level;
      x["verdict"] = to_string(l.verdict);
      x["unhealthy"] = l.unhealthy;
      if (random) x["seeds"] = {l.seed_from, l.seed_to};
      lv.push_back(x);
    }
    r["levels"] = lv;
    for (const Level& l : s.levels)
      if (std::isfinite(s.limit) && l.level == s.limit) {
        r["search_at_limit"] = interval_json(l.falls, l.runs, a.confidence);
        if (random) r["search_at_limit"]["seeds"] = {l.seed_from, l.seed_to};
      }
    if (s.has_validation) {
      json v = interval_json(s.validation.falls, s.validation.runs, a.confidence);
      v["seeds"] = {s.validation.seed_from, s.validation.seed_to};
      v["unhealthy"] = s.validation.unhealthy;
      v["confirmed"] = static_cast<double>(s.validation.falls) <= a.criterion * static_cast<double>(s.validation.runs);
      r["validation"] = v;
    }
    json ev = json::array();
    for (const Eval& e : s.evals) ev.push_back({{"level", e.level}, {"seeds", {e.seed_from, e.seed_to}}, {"falls", e.falls}, {"runs", e.runs}, {"sweep", e.folder}});
    r["sweeps"] = ev;
    j["results"].push_back(r);
  }
  return j;
}

std::string result_text(const json& j) {
  std::ostringstream t;
  const bool det = j["deterministic"].get<bool>();
  t << "hopslope tolerance " << j["knob"].get<std::string>() << ": scenario " << j["scenario"].get<std::string>()
    << ", bounds [" << num(j["bounds"][0].get<double>()) << ", " << num(j["bounds"][1].get<double>()) << "] ("
    << j["scale"].get<std::string>() << ", resolution " << num(j["resolution"].get<double>()) << "; harsher: "
    << j["harsher_declared"].get<std::string>() << ", unless a bound fails)\n";
  if (det)
    t << "  deterministic (no noise source is on): one run per level; tolerated = held (no fall, healthy)\n";
  else
    t << "  tolerated = " << j["criterion"].get<std::string>() << " at " << num(j["confidence"].get<double>())
      << " confidence (Wilson upper bound, z = " << pfix(j["z"].get<double>()) << ") on search seeds from "
      << j["search_seeds"]["first"].get<long long>() << " (" << j["search_seeds"]["per_level_first_block"].get<long long>()
      << " per level, up to " << j["search_seeds"]["per_level_max"].get<long long>()
      << " near the boundary); held-out block seeds " << j["validation_seeds"]["first"].get<long long>() << "-"
      << j["validation_seeds"]["last"].get<long long>() << "\n";
  char line[512];
  std::snprintf(line, sizeof line, "\n  %-8s %-6s %-13s %-10s %-10s %-30s %s\n", "engine", "mode", "status", "limit", "next",
                det ? "at the limit" : "search at the limit [Wilson]", det ? "" : "held-out block [Wilson], confirmed");
  t << line;
  for (const json& r : j["results"]) {
    std::string search = "-", val = "";
    if (r.contains("search_at_limit")) {
      const json& s = r["search_at_limit"];
      search = det ? std::string(s["falls"].get<long long>() == 0 ? "held" : "fell")
                   : std::to_string(s["falls"].get<long long>()) + "/" + std::to_string(s["runs"].get<long long>()) + " " +
                         pfix(s["p"].get<double>()) + " [" + pfix(s["lo"].get<double>()) + ", " + pfix(s["hi"].get<double>()) + "]";
    }
    if (r.contains("validation")) {
      const json& v = r["validation"];
      val = std::to_string(v["falls"].get<long long>()) + "/" + std::to_string(v["runs"].get<long long>()) + " " +
            pfix(v["p"].get<double>()) + " [" + pfix(v["lo"].get<double>()) + ", " + pfix(v["hi"].get<double>()) + "], " +
            (v["confirmed"].get<bool>() ? "yes" : "NO");
    }
    std::snprintf(line, sizeof line, "  %-8s %-6s %-13s %-10s %-10s %-30s %s\n", r["engine"].get<std::string>().c_str(),
                  r["control"].get<std::string>().c_str(), r["status"].get<std::string>().c_str(),
                  r["limit"].is_null() ? "-" : num(r["limit"].get<double>()).c_str(),
                  r["next"].is_null() ? "-" : num(r["next"].get<double>()).c_str(), search.c_str(), val.c_str());
    t << line;
  }
  t << "\n  levels evaluated (falls/runs, verdict):\n";
  for (const json& r : j["results"]) {
    t << "  " << r["engine"].get<std::string>() << " " << r["control"].get<std::string>() << ":";
    for (const json& l : r["levels"])
      t << " " << num(l["level"].get<double>()) << " " << l["falls"].get<long long>() << "/" << l["runs"].get<long long>()
        << " " << l["verdict"].get<std::string>() << ";";
    t << "\n";
  }
  return text_of(t);
}

std::string result_csv(const json& j, const json& provenance) {
  std::ostringstream o;
  o << csv_provenance(provenance);
  o << "knob,engine,control,status,limit,next,search_falls,search_runs,search_p,search_lo,search_hi,search_seed_from,"
       "search_seed_to,validation_falls,validation_runs,validation_p,validation_lo,validation_hi,validation_seed_from,"
       "validation_seed_to,confirmed,criterion,confidence\n";
  for (const json& r : j["results"]) {
    const auto f = [](const json& x, const char* k) {
      if (!x.contains(k) || x[k].is_null()) return std::string();
      return x[k].is_boolean() ? std::string(csv_bool(x[k].get<bool>())) : x[k].dump();
    };
    const json s = r.contains("search_at_limit") ? r["search_at_limit"] : json::object();
    const json v = r.contains("validation") ? r["validation"] : json::object();
    o << csv_field(j["knob"].get<std::string>()) << ',' << csv_field(r["engine"].get<std::string>()) << ','
      << r["control"].get<std::string>() << ',' << csv_field(r["status"].get<std::string>()) << ',' << f(r, "limit") << ','
      << f(r, "next") << ',' << f(s, "falls") << ',' << f(s, "runs") << ',' << f(s, "p") << ',' << f(s, "lo") << ','
      << f(s, "hi") << ',' << (s.contains("seeds") ? s["seeds"][0].dump() : "") << ','
      << (s.contains("seeds") ? s["seeds"][1].dump() : "") << ',' << f(v, "falls") << ',' << f(v, "runs") << ','
      << f(v, "p") << ',' << f(v, "lo") << ',' << f(v, "hi") << ',' << (v.contains("seeds") ? v["seeds"][0].dump() : "")
      << ',' << (v.contains("seeds") ? v["seeds"][1].dump() : "") << ',' << f(v, "confirmed") << ','
      << csv_field(j["criterion"].get<std::string>()) << ',' << j["confidence"].dump() << '\n';
  }
  return text_of(o);
}

void parse_criterion(Args& a) {
  const std::string& c = a.criterion_text;
  const std::string prefix = "fall<=";
  if (c.rfind(prefix, 0) != 0) throw ParamError("--criterion", "must read fall<=P (got '" + c + "')");
  char* end = nullptr;
  const std::string p = c.substr(prefix.size());
  a.criterion = std::strtod(p.c_str(), &end);
  if (p.empty() || end == nullptr || *end != '\0' || !(a.criterion > 0.0 && a.criterion < 1.0))
    throw ParamError("--criterion", "P in fall<=P must be a number in (0, 1) (got '" + p + "')");
}

int cmd_tolerance(Args a) {
  if (a.knob.empty()) throw ParamError("tolerance", "needs a knob (a --set key; hopslope params lists them)");
  parse_criterion(a);
  if (!(a.confidence > 0.0 && a.confidence < 1.0)) throw ParamError("--confidence", "must be in (0, 1)");
  if (a.scale != "log" && a.scale != "linear") throw ParamError("--scale", "must be log or linear (got '" + a.scale + "')");
  if (a.harsher != "high" && a.harsher != "low") throw ParamError("--harsher", "must be high or low (got '" + a.harsher + "')");
  if (!std::isfinite(a.lo) || !std::isfinite(a.hi)) throw ParamError("--lo", "--lo and --hi are both needed (finite numbers)");
  if (!(a.lo < a.hi)) throw ParamError("--lo", "must be below --hi");
  if (a.scale == "log" && !(a.lo > 0.0)) throw ParamError("--lo", "must be > 0 on a log scale");
  if (a.resolution < 0.0 || !std::isfinite(a.resolution)) throw ParamError("--resolution", "must be >= 0");
  if (a.resolution == 0.0) a.resolution = a.scale == "log" ? 0.25 : (a.hi - a.lo) / 16.0;
  if (a.seeds < 1) throw ParamError("--seeds", "must be >= 1");
  if (a.max_seeds < a.seeds) throw ParamError("--max-seeds", "must be >= --seeds");
  if (a.validation_seeds < 1) throw ParamError("--validation-seeds", "must be >= 1");
  if (a.max_rounds < 0 || a.max_rounds > 60) throw ParamError("--rounds", "must be in [0, 60]");
  if (a.search_seed < 0 || a.validation_seed < 0) throw ParamError("--search-seed", "seeds must be >= 0");
  // The held-out block must not meet any seed the search may use.
  const long long search_last = a.search_seed + a.max_seeds - 1;
  const long long val_last = a.validation_seed + a.validation_seeds - 1;
  if (!(val_last < a.search_seed || a.validation_seed > search_last))
    throw ParamError("--validation-seed", "the held-out block " + std::to_string(a.validation_seed) + "-" +
                                              std::to_string(val_last) + " overlaps the search seeds " +
                                              std::to_string(a.search_seed) + "-" + std::to_string(search_last));
  if (a.work.empty()) {
    if (a.out.empty()) throw ParamError("--work", "needs --work DIR or --out DIR (the bisection's sweeps go to --work, default OUT.sweeps)");
    a.work = a.out + ".sweeps";
  }
  if (a.controls.empty()) throw ParamError("--controls", "is empty");
  for (const std::string& c : a.controls) (void)parse_control_mode(c);
  // The knob and the sets, checked on the scenario at both bounds (one line, exit 2).
  Scenario sc = load_scenario(a.scenario);
  for (const std::string& kv : a.sets) {
    const std::size_t eq = kv.find('=');
    if (eq == std::string::npos) throw ParamError("--set", "expects key=value (got '" + kv + "')");
    set_param(sc, kv.substr(0, eq), kv.substr(eq + 1));
  }
  if (a.knob == "seed" || a.knob == "engine" || a.knob == "control")
    throw ParamError("tolerance", "the knob '" + a.knob + "' is not a level to bisect");
  bool random = false;
  for (const double x : {a.lo, a.hi}) {
    Scenario t = sc;
    set_param(t, a.knob, format_double(x));
    validate(t);
    random = random || is_random(t);
  }

  std::unique_ptr<ResultFolder> out;
  if (!a.out.empty()) out = std::make_unique<ResultFolder>(a.out, a.stop);
  make_dir(a.work);
  Finder finder(a, random);
  std::vector<Search> all;
  for (const std::string& e : a.engines)
    for (const std::string& c : a.controls) all.push_back(finder.search(e, c));
  throw_if_stopped(a.stop);

  const json j = result_json(a, random, all);
  const std::string text = result_text(j);
  if (out) {
    cli::CommonArgs who;
    who.argv = a.argv;
    json stamped = j;  // the file carries its provenance; --json on stdout prints the result without it
    stamped["provenance"] = cli::provenance_json(who, "hopslope-tolerance-1");
    out->write("tolerance.json", stamped.dump(2) + "\n");
    out->write("tolerance.txt", text);
    out->write("tolerance.csv", result_csv(j, cli::provenance_json(who, "hopslope-tolerance-results-1")));
    if (a.plots)
      run_helper({python_interpreter(), helper_script("tolerance_plot.py"), out->staging_path() + "/tolerance.json",
                  out->staging_path() + "/tolerance_" + file_safe(a.knob) + ".png"},
                 a.stop, "tolerance plot");
    out->publish();
  }
  if (a.json) std::cout << j.dump(2) << "\n";
  else std::cout << text << (out ? "  wrote " + a.out + "/{tolerance.txt,tolerance.json,tolerance.csv" +
                                       (a.plots ? ",tolerance_" + file_safe(a.knob) + ".png" : std::string()) + "}\n"
                                 : std::string());
  return 0;
}

}  // namespace

struct ToleranceCli {
  CLI::App* cmd = nullptr;
  Args args;
};

std::shared_ptr<ToleranceCli> add_tolerance_command(CLI::App& app) {
  auto c = std::make_shared<ToleranceCli>();
  Args& a = c->args;
  CLI::App* s = app.add_subcommand(
      "tolerance",
      "per engine x control mode, the largest level of KNOB whose fall probability is at most the criterion at the "
      "stated confidence (Wilson upper bound), by bisection between --lo and --hi through generated sweeps, then "
      "confirmed on a held-out seed block disjoint from the search seeds");
  c->cmd = s;
  s->add_option("knob", a.knob, "the parameter (a --set key, e.g. sense_pos_noise_m, actuator_delay_s)")->required();
  s->add_option("--engines", a.engines, "comma-separated engines")->delimiter(',')->capture_default_str();
  s->add_option("--controls", a.controls, "comma-separated control modes")->delimiter(',')->capture_default_str();
  s->add_option("--scenario", a.scenario, "built-in scenario name or a .json file")->capture_default_str();
  s->add_option("--set", a.sets, "key=value applied to every run (repeatable)");
  s->add_option("--criterion", a.criterion_text, "fall<=P: the fall probability a tolerated level may have")->capture_default_str();
  s->add_option("--confidence", a.confidence, "two-sided confidence of the Wilson interval")->capture_default_str();
  s->add_option("--lo", a.lo, "the lower bound of the knob (both bounds are evaluated first)")->required();
  s->add_option("--hi", a.hi, "the upper bound of the knob")->required();
  s->add_option("--scale", a.scale, "log | linear: where the bisection puts its midpoints")->capture_default_str();
  s->add_option("--harsher", a.harsher,
                "high | low: which bound is the harsh one, the limit reported when both bounds hold ('not reached'); "
                "low for a knob such as actuator_bandwidth_Hz, or for the negative side of a two-sided knob "
                "(--lo -20 --hi 0 on assumed_slope_error_deg). When one bound fails, the measurement decides")
      ->capture_default_str();
  s->add_option("--resolution", a.resolution,
                "stop when the bracket is this narrow: max/min <= 1 + R (log) or max - min <= R (linear); default 0.25 "
                "(log), (hi - lo)/16 (linear)");
  s->add_option("--seeds", a.seeds, "seeds of a level's first block (a random knob)")->capture_default_str();
  s->add_option("--max-seeds", a.max_seeds,
                "more seed blocks (doubling) while a level is neither shown below nor above the criterion, up to this "
                "many; still unresolved then = not tolerated")
      ->capture_default_str();
  s->add_option("--search-seed", a.search_seed, "the first search seed (the search uses seeds from here on)")->capture_default_str();
  s->add_option("--validation-seeds", a.validation_seeds, "size of the held-out block run at the limit")->capture_default_str();
  s->add_option("--validation-seed", a.validation_seed, "the held-out block's first seed (disjoint from the search's)")
      ->capture_default_str();
  s->add_option("--rounds", a.max_rounds, "at most this many bisection steps per engine x mode")->capture_default_str();
  s->add_option("--work", a.work, "the folder of the generated sweeps (one per level and seed block; rerun to resume); "
                                  "default OUT.sweeps");
  s->add_option("--out", a.out, "the result folder, published whole: tolerance.txt, tolerance.json, tolerance.csv and "
                                "the plot tolerance_KNOB.png");
  s->add_option("--plugin", a.plugins, "load a plugin of engines and/or controllers (as for sweep; repeatable)");
  s->add_option("--jobs", a.jobs, "parallel workers of each sweep (default: all cores)")->check(CLI::NonNegativeNumber);
  s->add_flag("--json", a.json, "print one JSON object on stdout");
  s->add_flag("!--no-plots", a.plots, "do not draw the plot");
  s->footer(
      "A level's fall probability is assumed not to decrease toward the harsher bound (the bisection's premise); "
      "a run that ended diverged or engine_error counts as a fall. A knob with no noise source on (latency alone) is "
      "deterministic: one run per level, tolerated = held, no held-out block.\n"
      "Exit status: 0 done; 2 bad input (one line naming the parameter; nothing written); 1 a failure (a write, a "
      "sweep, the plot; nothing published); 130/143 interrupted (the finished sweeps stay in --work: rerun to resume).");
  return c;
}

bool run_tolerance_command(const ToleranceCli& cli, const std::atomic<int>* stop, EngineSet& engines, PluginSet& plugins,
                           const std::vector<std::string>& argv, int& rc) {
  if (!*cli.cmd) return false;
  Args a = cli.args;
  a.stop = stop;
  a.argv = argv;
  cli::load_plugins(a.plugins, a.engines, plugins, engines);
  a.engine_set = &engines;
  for (const std::string& e : a.engines)
    if (engines.find(e) == nullptr) throw ParamError("--engines", "'" + e + "' is not an engine of this binary");
  rc = cmd_tolerance(a);
  return true;
}

}  // namespace hopslope::tolerance
