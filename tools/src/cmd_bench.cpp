// hopslope bench: step throughput of every built engine on slope30 at the scenario's
// dt (5 us), through the Engine interface and the runner's loop, with the compensator
// off and on, first flight only and the whole run; the core's fast paths; and, with
// --accuracy, speed against accuracy over dt from 5 us to 1 ms (error against the
// engine's own finest-dt run and against core). Timings are wall-clock on this machine,
// one run at a time (never in parallel, so runs do not slow each other).
#include <sys/utsname.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>
#include <thread>

#include "hopslope/commands.hpp"
#include "hopslope/core_batch.hpp"
#include "hopslope/engine.hpp"
#include "hopslope/output.hpp"
#include "hopslope/report.hpp"
#include "hopslope/runner.hpp"
#include "hopslope/scenario_io.hpp"

namespace hopslope::cli {

using nlohmann::json;

namespace {

constexpr long long kFlightSteps = 60000;  // 0.3 s at 5 us: the first touchdown is at ~0.348 s

struct Row {
  std::string engine, kase;
  long long steps = 0;
  double dt_s = 0.0, wall_s = 0.0;
  double steps_per_s() const { return wall_s > 0.0 ? static_cast<double>(steps) / wall_s : 0.0; }
  double rtf() const { return steps_per_s() * dt_s; }
};

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// One run of the runner's loop; the engine is created before the clock starts.
Row time_engine(const std::string& engine, const Scenario& sc, bool flight_only, int repeat,
                const std::atomic<int>* stop) {
  Row r{engine, std::string(flight_only ? "flight/" : "whole/") + to_string(sc.control.mode), 0, sc.sim.dt_s, 0.0};
  const long long steps = flight_only ? std::min(kFlightSteps, sample_count(sc)) : sample_count(sc);
  for (int k = 0; k < repeat; ++k) {
    std::unique_ptr<Engine> e = create_engine(engine, sc);
    Compensator comp(sc);
    MetricsAccumulator metrics(sc, e->observe());
    HealthMonitor health(sc, e->observe());
    RunOptions opts;
    opts.stop = stop;
    const auto t0 = std::chrono::steady_clock::now();
    const long long taken = run_loop(*e, comp, metrics, steps, opts, nullptr, 1, &health);
    const double wall = seconds_since(t0);
    throw_if_stopped(stop);
    if (health.status() != RunStatus::ok) r.kase += std::string(" (") + to_string(health.status()) + ")";
    if (k == 0 || static_cast<double>(taken) / wall > r.steps_per_s()) {
      r.steps = taken;
      r.wall_s = wall;
    }
  }
  return r;
}

// The core's fast paths (bitwise the same results as core_step; tests/core_batch_test.cpp).
std::vector<Row> time_core_fast(const Scenario& base, int repeat) {
  std::vector<Row> rows;
  Scenario sc = base;
  set_param(sc, "control", "none");
  const CoreModel m = make_core_model(sc);
  const long long steps = sample_count(sc);
  Row single{"core", "core_run/whole/none (one hopper, no compensator, no metrics)", steps, sc.sim.dt_s, 0.0};
  for (int k = 0; k < repeat; ++k) {
    CoreState st = make_core_state(m, sc);
    const auto t0 = std::chrono::steady_clock::now();
    core_run(m, st, Actuation{}, steps);
    const double w = seconds_since(t0);
    if (k == 0 || w < single.wall_s) single.wall_s = w;
    if (!std::isfinite(st.s.body_pos_m.x)) single.kase += " (non-finite!)";
  }
  rows.push_back(single);
  constexpr std::size_t kLanes = 1024;
  constexpr long long kBatchSteps = 20000;
  const int hw = static_cast<int>(std::max(1U, std::thread::hardware_concurrency()));
  for (int threads : {1, hw}) {
    CoreBatch batch(m, kLanes);
    Row r{"core",
          std::string("batch/") + to_string(best_simd_isa()) + "/" + std::to_string(threads) + " threads/" +
              std::to_string(kLanes) + " hoppers (hopper-steps)",
          kBatchSteps * static_cast<long long>(kLanes), sc.sim.dt_s, 0.0};
    for (int k = 0; k < repeat; ++k) {
      for (std::size_t i = 0; i < kLanes; ++i) {
        sc.initial.tilt_deg = 0.001 * static_cast<double>(i);
        batch.set_state(i, make_core_state(m, sc));
      }
      const auto t0 = std::chrono::steady_clock::now();
      batch.run(kBatchSteps, threads);
      const double w = seconds_since(t0);
      if (k == 0 || w < r.wall_s) r.wall_s = w;
    }
    rows.push_back(r);
    if (hw == 1) break;
  }
  return rows;
}

// ---- Speed against accuracy. ----
struct AccuracyRow {
  std::string engine;
  double dt_s = 0.0;
  double steps_per_s = 0.0, rtf = 0.0;
  double err_self_rms_m = NAN, err_self_max_m = NAN, err_core_rms_m = NAN, err_core_max_m = NAN;
  double drift_m = 0.0;
  bool fell = false;
  RunStatus status = RunStatus::ok;
  int compared = 0;  // 1 ms samples compared
};

// Body position every 1 ms, keyed by the millisecond.
std::map<long long, Vec2> body_path(const RunResult& r) {
  std::map<long long, Vec2> p;
  for (const TrajectorySample& s : r.trajectory) {
    const double ms = s.t_s * 1e3;
    const long long k = std::llround(ms);
    if (std::abs(ms - static_cast<double>(k)) < 1e-6) p[k] = s.body_pos_m;
  }
  return p;
}

void path_error(const std::map<long long, Vec2>& a, const std::map<long long, Vec2>& ref, double& rms, double& mx,
                int& n) {
  double sum = 0.0;
  mx = 0.0;
  n = 0;
  for (const auto& [k, p] : a) {
    const auto it = ref.find(k);
    if (it == ref.end()) continue;
    const double e = norm(p - it->second);
    sum += e * e;
    mx = std::max(mx, e);
    ++n;
  }
  rms = n > 0 ? std::sqrt(sum / n) : NAN;
  if (n == 0) mx = NAN;
}

std::vector<AccuracyRow> accuracy_sweep(const std::vector<std::string>& engines, const Scenario& base,
                                        const std::vector<double>& dts, bool progress, const std::atomic<int>* stop) {
  std::vector<AccuracyRow> rows;
  std::map<std::string, std::map<long long, Vec2>> finest;
  std::map<long long, Vec2> core_ref;
  auto run_at = [&](const std::string& e, double dt) {
    Scenario sc = base;
    sc.sim.dt_s = dt;
    sc.sim.trajectory_decimation = static_cast<int>(std::max(1LL, std::llround(1e-3 / dt)));
    validate(sc);
    RunOptions o;
    o.record_trajectory = true;
    o.stop = stop;
    if (progress) std::fprintf(stderr, "hopslope bench: accuracy %s dt=%s\n", e.c_str(), format_double(dt).c_str());
    RunResult r = run_scenario(sc, e, o);
    throw_if_stopped(stop);
    return r;
  };
  const double dt_min = *std::min_element(dts.begin(), dts.end());
  if (find_engine("core") != nullptr) core_ref = body_path(run_at("core", dt_min));
  for (const std::string& e : engines) {
    std::vector<double> sorted = dts;
    std::sort(sorted.begin(), sorted.end());
    for (double dt : sorted) {
      const RunResult r = run_at(e, dt);
      const auto path = body_path(r);
      if (dt == sorted.front()) finest[e] = path;
      AccuracyRow a;
      a.engine = e;
      a.dt_s = dt;
      a.steps_per_s = r.steps_per_s;
      a.rtf = r.steps_per_s * dt;
      a.status = r.status;
      a.drift_m = r.status == RunStatus::ok ? r.metrics.drift_m : NAN;  // no drift for a run that diverged
      a.fell = r.metrics.fell;
      path_error(path, finest[e], a.err_self_rms_m, a.err_self_max_m, a.compared);
      int n = 0;
      if (!core_ref.empty()) path_error(path, core_ref, a.err_core_rms_m, a.err_core_max_m, n);
      rows.push_back(a);
    }
  }
  return rows;
}

std::string machine_text() {
  std::ostringstream m;
  std::ifstream cpu("/proc/cpuinfo");
  std::string line, model = "unknown";
  while (std::getline(cpu, line))
    if (line.rfind("model name", 0) == 0) {
      model = line.substr(line.find(':') + 2);
      break;
    }
  utsname u{};
  uname(&u);
  m << "cpu," << csv_field(model) << "\nlogical_cpus," << std::thread::hardware_concurrency() << "\nkernel," << u.sysname << " "
    << u.release << "\nmachine," << u.machine << "\ncompiler,GCC " << __VERSION__ << "\nsimd_batch_isa,"
    << to_string(best_simd_isa()) << "\n";
  return m.str();
}

std::string num(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

}  // namespace

int cmd_bench(const BenchArgs& a) {
  Scenario sc = load_scenario(a.common.scenario);
  apply_overrides(sc, a.common.sets);
  std::vector<std::string> engines = a.engines;
  if (engines.empty())
    for (const EngineInfo& e : engine_registry()) engines.emplace_back(e.name);
  for (const std::string& e : engines) create_engine(e, sc);  // unknown engine or bad option: exit 2 now
  check_engine_settings_in_run(sc, engines);
  // Bench runs one case at a time (timings); the result folder is opened before the first.
  std::optional<ResultFolder> out;
  if (!a.common.out.empty()) out.emplace(a.common.out, a.common.stop);
  const int repeat = std::max(1, a.repeat);
  const bool progress = !a.common.json;

  std::vector<Row> rows;
  for (const std::string& e : engines)
    for (const char* mode : {"none", "both"})
      for (bool flight : {true, false}) {
        Scenario s = sc;
        set_param(s, "control", mode);
        if (progress) std::fprintf(stderr, "hopslope bench: %s %s %s\n", e.c_str(), flight ? "flight" : "whole", mode);
        rows.push_back(time_engine(e, s, flight, repeat, a.common.stop));
      }
  if (std::find(engines.begin(), engines.end(), "core") != engines.end()) {
    const std::vector<Row> fast = time_core_fast(sc, repeat);
    rows.insert(rows.end(), fast.begin(), fast.end());
  }

  std::vector<AccuracyRow> acc;
  if (a.accuracy) {
    Scenario s = load_scenario(a.common.scenario);
    set_param(s, "control", "both");  // a stable run: errors measure the integrator, not the instability
    set_param(s, "duration_s", "1.0");
    apply_overrides(s, a.common.sets);
    acc = accuracy_sweep(engines, s, a.dts_s, progress, a.common.stop);
  }

  json arr = json::array();
  for (const Row& r : rows)
    arr.push_back({{"engine", r.engine}, {"case", r.kase}, {"steps", r.steps}, {"dt_s", r.dt_s}, {"wall_s", r.wall_s},
                   {"steps_per_s", r.steps_per_s()}, {"realtime_factor", r.rtf()}});
  for (const AccuracyRow& r : acc)
    arr.push_back({{"engine", r.engine}, {"case", "accuracy/dt=" + format_double(r.dt_s)}, {"dt_s", r.dt_s},
                   {"steps_per_s", r.steps_per_s}, {"realtime_factor", r.rtf},
                   {"err_self_rms_m", r.err_self_rms_m}, {"err_self_max_m", r.err_self_max_m},
                   {"err_core_rms_m", r.err_core_rms_m}, {"err_core_max_m", r.err_core_max_m},
                   {"drift_m", r.drift_m}, {"fell", r.fell}, {"samples_compared", r.compared},
                   {"status", to_string(r.status)}});

  std::ostringstream t, csv, acsv;
  char line[512];
  t << "hopslope bench: scenario " << sc.name << ", dt " << format_double(sc.sim.dt_s) << " s; best of " << repeat
    << " (wall clock, one run at a time)\n\n";
  std::snprintf(line, sizeof line, "  %-8s %-62s %10s %10s %12s %10s\n", "engine", "case", "steps", "wall s",
                "steps/s", "RTF");
  t << line;
  csv << "engine,case,steps,dt_s,wall_s,steps_per_s,realtime_factor\n";
  for (const Row& r : rows) {
    std::snprintf(line, sizeof line, "  %-8s %-62s %10lld %10.4f %12.4g %10.4g\n", r.engine.c_str(), r.kase.c_str(),
                  r.steps, r.wall_s, r.steps_per_s(), r.rtf());
    t << line;
    csv << r.engine << ",\"" << r.kase << "\"," << r.steps << "," << format_double(r.dt_s) << ","
        << format_double(r.wall_s) << "," << format_double(r.steps_per_s()) << "," << format_double(r.rtf()) << "\n";
  }
  if (!acc.empty()) {
    t << "\n  speed against accuracy: control both, 1 s; body position error every 1 ms, RMS (max), against the\n"
         "  engine's own finest-dt run (self) and against core at the finest dt\n";
    std::snprintf(line, sizeof line, "  %-8s %9s %10s %9s %22s %22s %10s %5s\n", "engine", "dt s", "steps/s", "RTF",
                  "self RMS (max) m", "vs core RMS (max) m", "drift m", "fell");
    t << line;
    acsv << "engine,dt_s,steps_per_s,realtime_factor,err_self_rms_m,err_self_max_m,err_core_rms_m,err_core_max_m,"
            "drift_m,fell,samples_compared\n";
    for (const AccuracyRow& r : acc) {
      std::snprintf(line, sizeof line, "  %-8s %9.2g %10.4g %9.4g %22s %22s %10.4g %5s\n", r.engine.c_str(), r.dt_s,
                    r.steps_per_s, r.rtf, (num(r.err_self_rms_m) + " (" + num(r.err_self_max_m) + ")").c_str(),
                    (num(r.err_core_rms_m) + " (" + num(r.err_core_max_m) + ")").c_str(), r.drift_m,
                    r.fell ? "yes" : "no");
      t << line;
      acsv << r.engine << "," << format_double(r.dt_s) << "," << format_double(r.steps_per_s) << ","
           << format_double(r.rtf) << "," << format_double(r.err_self_rms_m) << "," << format_double(r.err_self_max_m)
           << "," << format_double(r.err_core_rms_m) << "," << format_double(r.err_core_max_m) << ","
           << format_double(r.drift_m) << "," << (r.fell ? 1 : 0) << "," << r.compared << "\n";
    }
  }

  if (out) {
    out->write("throughput.csv", csv.str());
    out->write("machine.csv", "key,value\n" + machine_text());
    out->write("bench.txt", t.str());
    if (!acc.empty()) {
      out->write("accuracy.csv", acsv.str());
      if (a.common.plots) {
        run_helper({python_interpreter(), helper_script("plot_accuracy.py"), out->staging_path() + "/accuracy.csv",
                    out->staging_path() + "/accuracy.png"},
                   a.common.stop, "plots");
      }
    }
    out->publish();
  }
  if (a.common.json) std::cout << arr.dump(2, ' ', false, json::error_handler_t::replace) << "\n";
  else std::cout << t.str();
  return 0;
}

}  // namespace hopslope::cli
