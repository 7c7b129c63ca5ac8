// hopslope bench: step throughput of every built engine on slope30 at the scenario's
// dt (5 us), through the Engine interface and the runner's loop, with the compensator
// off and on, first flight only and the whole run; the core's fast paths; and, with
// --accuracy, speed against accuracy over dt from 5 us to 1 ms (error against the
// engine's own finest-dt run and against core). Timings are wall-clock on this machine,
// one run at a time (never in parallel, so runs do not slow each other). A front end:
// the cases, their setup and the accuracy study are the benchmark suite's own
// (bench/cases, hopslope/bench_cases.hpp); this file times them and writes the tables.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <optional>
#include <sstream>
#include <thread>

#include "hopslope/bench_cases.hpp"
#include "hopslope/commands.hpp"
#include "hopslope/core_batch.hpp"
#include "hopslope/engine.hpp"
#include "hopslope/output.hpp"
#include "hopslope/report.hpp"
#include "hopslope/runner.hpp"
#include "hopslope/scenario_io.hpp"
#include "hopslope/text.hpp"

namespace hopslope::cli {

using nlohmann::json;

namespace {

using bench::seconds_since;

struct Row {
  std::string engine, kase;
  bench::Timing timing;
  double dt_s = 0.0;
  std::vector<double> all_sps;  // steps/s of every repeat, in order (the spread)
  double steps_per_s() const { return timing.steps_per_s(); }
  // min, median, max of all_sps
  std::array<double, 3> spread() const {
    std::vector<double> v = all_sps;
    if (v.empty()) return {0, 0, 0};
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    const double med = n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
    return {v.front(), med, v.back()};
  }
  double rtf() const { return steps_per_s() * dt_s; }
};

// Keeps the faster of two timings (the best of `repeat`).
void keep_best(bench::Timing& best, long long steps, double wall_s, bool first) {
  if (first || static_cast<double>(steps) / wall_s > best.steps_per_s()) best = {steps, wall_s};
}

// One engine case of the benchmark suite; the engine is created before the clock starts.
Row time_engine(const EngineSet& es, const Scenario& sc, const bench::EngineCase& c, int repeat,
                const std::atomic<int>* stop) {
  Row r{c.engine, c.name(), {}, sc.sim.dt_s, {}};
  for (int k = 0; k < repeat; ++k) {
    bench::EngineCaseRun run(sc, c, &es);
    const auto t0 = std::chrono::steady_clock::now();
    const long long taken = run.run(stop);
    const double wall = seconds_since(t0);
    throw_if_stopped(stop);
    if (k == 0 && run.status() != RunStatus::ok) r.kase += std::string(" (") + to_string(run.status()) + ")";
    keep_best(r.timing, taken, wall, k == 0);
    r.all_sps.push_back(bench::Timing{taken, wall}.steps_per_s());
  }
  return r;
}

// The core's fast paths (bitwise the same results as core_step; tests/core_batch_test.cpp).
std::vector<Row> time_core_fast(const Scenario& base, int repeat, long long batch_steps) {
  std::vector<Row> rows;
  Scenario sc = base;
  sc.control.mode = ControlMode::none;
  const ModelPtr model = make_model(sc);
  const CoreModel m = make_core_model(*model);
  const CoreState start_state = make_core_state(*model);
  const long long steps = sample_count(sc);
  Row single{"core", "core_run/whole/none (one hopper, no compensator, no metrics)", {}, sc.sim.dt_s, {}};
  for (int k = 0; k < repeat; ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    const CoreState st = bench::core_run_case(m, start_state, steps);
    const double wall = seconds_since(t0);
    keep_best(single.timing, steps, wall, k == 0);
    single.all_sps.push_back(bench::Timing{steps, wall}.steps_per_s());
    if (k == 0 && !std::isfinite(x_of(st.s.body_pos_m))) single.kase += " (non-finite!)";
  }
  rows.push_back(single);
  constexpr std::size_t kLanes = 1024;
  const long long kBatchSteps = batch_steps;
  const std::vector<CoreState> start = bench::alpha0_sweep_states(sc, kLanes);
  const int hw = static_cast<int>(std::max(1U, std::thread::hardware_concurrency()));
  for (int threads : {1, hw}) {
    CoreBatch batch(m, kLanes);
    Row r{"core",
          std::string("batch/") + to_string(best_simd_isa()) + "/" + std::to_string(threads) + " threads/" +
              std::to_string(kLanes) + " hoppers (hopper-steps)",
          {}, sc.sim.dt_s, {}};
    for (int k = 0; k < repeat; ++k) {
      bench::load_states(batch, start);
      const auto t0 = std::chrono::steady_clock::now();
      batch.run(kBatchSteps, threads);
      const double wall = seconds_since(t0);
      keep_best(r.timing, kBatchSteps * static_cast<long long>(kLanes), wall, k == 0);
      r.all_sps.push_back(bench::Timing{kBatchSteps * static_cast<long long>(kLanes), wall}.steps_per_s());
    }
    rows.push_back(r);
    if (hw == 1) break;
  }
  return rows;
}

std::string machine_text() {
  std::string m;
  for (const auto& [key, value] : bench::machine_info()) m += key + "," + csv_field(value) + "\n";
  return m;
}

std::string num(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

}  // namespace

int cmd_bench(const BenchArgs& a) {
  const EngineSet& es = engines_of(a.common);
  Scenario sc = load_scenario(a.common.scenario);
  if (a.quick) set_param(sc, "duration_s", "0.5");  // before --set, which still wins
  apply_overrides(sc, a.common.sets);
  if (sc.controller != "paper")  // its cases are the compensator off and on
    throw ParamError("controller", "'hopslope bench' times the engines with the paper's compensator; got '" + sc.controller + "'");
  std::vector<std::string> engines = a.engines;
  if (engines.empty())
    for (const EngineInfo& e : es.engines()) engines.emplace_back(e.name);
  for (const std::string& e : engines) es.create(e, make_model(sc));  // unknown engine or bad option: exit 2 now
  es.check_settings_in_run(sc, engines);
  // Bench runs one case at a time (timings); the result folder is opened before the first.
  std::optional<ResultFolder> out;
  if (!a.common.out.empty()) out.emplace(a.common.out, a.common.stop);
  const int repeat = std::max(1, a.repeat);
  const bool progress = !a.common.json;

  std::vector<Row> rows;
  for (const bench::EngineCase& c : bench::engine_cases(engines)) {
    if (progress) std::fprintf(stderr, "hopslope bench: %s %s\n", c.engine.c_str(), c.name().c_str());
    rows.push_back(time_engine(es, sc, c, repeat, a.common.stop));
  }
  if (std::find(engines.begin(), engines.end(), "core") != engines.end()) {
    const std::vector<Row> fast = time_core_fast(sc, repeat, a.quick ? 2000 : 20000);
    rows.insert(rows.end(), fast.begin(), fast.end());
  }

  std::vector<bench::AccuracyRow> acc;
  if (a.accuracy) {
    Scenario s = load_scenario(a.common.scenario);
    set_param(s, "control", "both");  // a stable run: errors measure the integrator, not the instability
    set_param(s, "duration_s", "1.0");
    apply_overrides(s, a.common.sets);
    const auto on_run = [&](const std::string& e, double dt) {
      if (progress) std::fprintf(stderr, "hopslope bench: accuracy %s dt=%s\n", e.c_str(), format_double(dt).c_str());
    };
    acc = bench::accuracy_study(engines, s, a.dts_s, on_run, a.common.stop, &es);
    throw_if_stopped(a.common.stop);
  }

  json arr = json::array();
  for (const Row& r : rows)
    arr.push_back({{"engine", r.engine}, {"case", r.kase}, {"steps", r.timing.steps}, {"dt_s", r.dt_s}, {"wall_s", r.timing.wall_s},
                   {"steps_per_s", r.steps_per_s()}, {"realtime_factor", r.rtf()},
                   {"steps_per_s_min", r.spread()[0]}, {"steps_per_s_median", r.spread()[1]},
                   {"steps_per_s_max", r.spread()[2]}, {"repeats", r.all_sps.size()}});
  for (const bench::AccuracyRow& r : acc)
    arr.push_back({{"engine", r.engine}, {"case", "accuracy/dt=" + format_double(r.dt_s)}, {"dt_s", r.dt_s},
                   {"steps_per_s", r.steps_per_s}, {"realtime_factor", r.rtf},
                   {"err_self_rms_m", r.err_self_rms_m}, {"err_self_max_m", r.err_self_max_m},
                   {"err_core_rms_m", r.err_core_rms_m}, {"err_core_max_m", r.err_core_max_m},
                   {"drift_m", r.drift_m}, {"fell", r.fell}, {"samples_compared", r.compared},
                   {"status", to_string(r.status)}});

  std::ostringstream t, csv, acsv;
  char line[512];
  t << "hopslope bench: scenario " << sc.name << ", dt " << format_double(sc.sim.dt_s) << " s, "
    << format_double(sc.sim.duration_s) << " s runs" << (a.quick ? " (--quick: a first look)" : "") << "; best of "
    << repeat << " (wall clock, one run at a time)" << (repeat > 1 ? "; spread: min / median / max steps/s" : "")
    << "\n\n";
  std::snprintf(line, sizeof line, "  %-8s %-62s %10s %10s %12s %10s%s\n", "engine", "case", "steps", "wall s",
                "steps/s", "RTF", repeat > 1 ? "   min / median / max steps/s" : "");
  t << line;
  csv << "engine,case,steps,dt_s,wall_s,steps_per_s,realtime_factor,steps_per_s_min,steps_per_s_median,steps_per_s_max,"
         "repeats\n";
  for (const Row& r : rows) {
    const std::array<double, 3> sp = r.spread();
    std::string spread;
    if (repeat > 1) spread = "   " + num(sp[0]) + " / " + num(sp[1]) + " / " + num(sp[2]);
    std::snprintf(line, sizeof line, "  %-8s %-62s %10lld %10.4f %12.4g %10.4g%s\n", r.engine.c_str(), r.kase.c_str(),
                  r.timing.steps, r.timing.wall_s, r.steps_per_s(), r.rtf(), spread.c_str());
    t << line;
    csv << r.engine << ",\"" << r.kase << "\"," << r.timing.steps << "," << format_double(r.dt_s) << ","
        << format_double(r.timing.wall_s) << "," << format_double(r.steps_per_s()) << "," << format_double(r.rtf()) << ","
        << format_double(sp[0]) << "," << format_double(sp[1]) << "," << format_double(sp[2]) << "," << r.all_sps.size()
        << "\n";
  }
  if (!acc.empty()) {
    t << "\n  speed against accuracy: control both, 1 s; body position error every 1 ms, RMS (max), against the\n"
         "  engine's own finest-dt run (self) and against core at the finest dt\n";
    std::snprintf(line, sizeof line, "  %-8s %9s %10s %9s %22s %22s %10s %5s\n", "engine", "dt s", "steps/s", "RTF",
                  "self RMS (max) m", "vs core RMS (max) m", "drift m", "fell");
    t << line;
    acsv << "engine,dt_s,steps_per_s,realtime_factor,err_self_rms_m,err_self_max_m,err_core_rms_m,err_core_max_m,"
            "drift_m,fell,samples_compared\n";
    for (const bench::AccuracyRow& r : acc) {
      std::snprintf(line, sizeof line, "  %-8s %9.2g %10.4g %9.4g %22s %22s %10.4g %5s\n", r.engine.c_str(), r.dt_s,
                    r.steps_per_s, r.rtf, (num(r.err_self_rms_m) + " (" + num(r.err_self_max_m) + ")").c_str(),
                    (num(r.err_core_rms_m) + " (" + num(r.err_core_max_m) + ")").c_str(), r.drift_m,
                    r.fell ? "yes" : "no");
      t << line;
      acsv << r.engine << "," << format_double(r.dt_s) << "," << format_double(r.steps_per_s) << ","
           << format_double(r.rtf) << "," << format_double(r.err_self_rms_m) << "," << format_double(r.err_self_max_m)
           << "," << format_double(r.err_core_rms_m) << "," << format_double(r.err_core_max_m) << ","
           << format_double(r.drift_m) << "," << csv_bool(r.fell) << "," << r.compared << "\n";
    }
  }

  if (out) {
    out->write("throughput.csv", csv_provenance(provenance_json(a.common, "hopslope-bench-throughput-1")) + text_of(csv));
    out->write("machine.csv", csv_provenance(provenance_json(a.common, "hopslope-bench-machine-1")) + "key,value\n" + machine_text());
    out->write("bench.txt", text_of(t));
    if (!acc.empty()) {
      out->write("accuracy.csv", csv_provenance(provenance_json(a.common, "hopslope-bench-accuracy-1")) + text_of(acsv));
      run_plot_script(a.common, "plot_accuracy.py",
                      {out->staging_path() + "/accuracy.csv", out->staging_path() + "/accuracy.png"});
    }
    out->publish();
  }
  if (a.common.json) std::cout << arr.dump(2, ' ', false, json::error_handler_t::replace) << "\n";
  else std::cout << text_of(t);
  return 0;
}

}  // namespace hopslope::cli
