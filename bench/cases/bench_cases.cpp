#include "hopslope/bench_cases.hpp"

#include <sys/utsname.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <thread>

namespace hopslope::bench {

std::string EngineCase::name() const { return std::string(flight_only ? "flight/" : "whole/") + to_string(control); }

std::vector<EngineCase> engine_cases(const std::vector<std::string>& engines) {
  std::vector<EngineCase> v;
  for (const std::string& e : engines)
    for (ControlMode mode : {ControlMode::none, ControlMode::both})
      for (bool flight : {true, false}) v.push_back({e, mode, flight});
  return v;
}

namespace {
ModelPtr with_control(Scenario sc, ControlMode mode) {
  sc.control.mode = mode;
  return make_model(sc);
}
}  // namespace

EngineCaseRun::EngineCaseRun(const Scenario& base, const EngineCase& c, const EngineSet* engines)
    : model_(with_control(base, c.control)),
      steps_(c.flight_only ? std::min(kFlightSteps, sample_count(model_->scenario())) : sample_count(model_->scenario())),
      engine_((engines != nullptr ? *engines : EngineSet::builtin()).create(c.engine, model_)),
      comp_(model_),
      metrics_(model_, engine_->observe()),
      health_(model_, engine_->observe()) {}

long long EngineCaseRun::run(const std::atomic<int>* stop) {
  RunOptions opts;
  opts.stop = stop;
  return run_loop(*engine_, comp_, metrics_, steps_, opts, nullptr, 1, &health_);
}

CoreState core_run_case(const CoreModel& m, const CoreState& start, long long steps) {
  CoreState st = start;
  core_run(m, st, Actuation{}, steps);
  return st;
}

std::vector<CoreState> alpha0_sweep_states(Scenario sc, std::size_t lanes) {
  std::vector<CoreState> v;
  v.reserve(lanes);
  for (std::size_t i = 0; i < lanes; ++i) {
    sc.initial.tilt_deg = 0.001 * static_cast<double>(i);
    v.push_back(make_core_state(*make_model(sc)));
  }
  return v;
}

void load_states(CoreBatch& batch, const std::vector<CoreState>& states) {
  for (std::size_t i = 0; i < states.size(); ++i) batch.set_state(i, states[i]);
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

namespace {

// Body position every 1 ms, keyed by the millisecond.
std::map<long long, Vec3> body_path(const RunResult& r) {
  std::map<long long, Vec3> p;
  for (const TrajectorySample& s : r.trajectory) {
    const double ms = s.t_s * 1e3;
    const long long k = std::llround(ms);
    if (std::abs(ms - static_cast<double>(k)) < 1e-6) p[k] = s.body_pos_m;
  }
  return p;
}

void path_error(const std::map<long long, Vec3>& a, const std::map<long long, Vec3>& ref, double& rms, double& mx,
                int& n) {
  double sum = 0.0;
  mx = 0.0;
  n = 0;
  for (const auto& [k, p] : a) {
    const auto it = ref.find(k);
    if (it == ref.end()) continue;
    const double e = (p - it->second).norm();
    sum += e * e;
    mx = std::max(mx, e);
    ++n;
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  rms = n > 0 ? std::sqrt(sum / n) : nan;
  if (n == 0) mx = nan;
}

}  // namespace

std::vector<AccuracyRow> accuracy_study(const std::vector<std::string>& engines, const Scenario& base,
                                        const std::vector<double>& dts_s,
                                        const std::function<void(const std::string&, double)>& on_run,
                                        const std::atomic<int>* stop, const EngineSet* engine_set) {
  const EngineSet& es = engine_set != nullptr ? *engine_set : EngineSet::builtin();
  std::vector<AccuracyRow> rows;
  if (dts_s.empty()) return rows;
  std::vector<double> sorted = dts_s;
  std::sort(sorted.begin(), sorted.end());
  const auto stopped = [&] { return stop != nullptr && stop->load() != 0; };
  const auto run_at = [&](const std::string& e, double dt) {
    Scenario sc = base;
    sc.sim.dt_s = dt;
    sc.sim.trajectory_decimation = static_cast<int>(std::max(1LL, std::llround(1e-3 / dt)));
    validate(sc);
    RunOptions o;
    o.record_trajectory = true;
    o.stop = stop;
    o.engines = &es;
    if (on_run) on_run(e, dt);
    return run_scenario(sc, e, o);
  };
  std::map<long long, Vec3> core_ref;
  if (es.find("core") != nullptr) core_ref = body_path(run_at("core", sorted.front()));
  for (const std::string& e : engines) {
    std::map<long long, Vec3> finest;
    for (double dt : sorted) {
      if (stopped()) return rows;
      const RunResult r = run_at(e, dt);
      const auto path = body_path(r);
      if (dt == sorted.front()) finest = path;
      AccuracyRow a;
      a.engine = e;
      a.dt_s = dt;
      a.steps_per_s = r.steps_per_s;
      a.rtf = r.steps_per_s * dt;
      a.status = r.status;
      a.drift_m = r.status == RunStatus::ok ? r.metrics.drift_m : std::numeric_limits<double>::quiet_NaN();
      a.fell = r.metrics.fell;
      path_error(path, finest, a.err_self_rms_m, a.err_self_max_m, a.compared);
      int n = 0;
      a.err_core_rms_m = a.err_core_max_m = std::numeric_limits<double>::quiet_NaN();
      if (!core_ref.empty()) path_error(path, core_ref, a.err_core_rms_m, a.err_core_max_m, n);
      rows.push_back(a);
    }
  }
  return rows;
}

std::vector<std::pair<std::string, std::string>> machine_info() {
  std::ifstream cpu("/proc/cpuinfo");
  std::string line, model = "unknown";
  while (std::getline(cpu, line))
    if (line.rfind("model name", 0) == 0) {
      model = line.substr(line.find(':') + 2);
      break;
    }
  utsname u{};
  uname(&u);
  return {{"cpu", model},
          {"logical_cpus", std::to_string(std::thread::hardware_concurrency())},
          {"kernel", std::string(u.sysname) + " " + u.release},
          {"machine", u.machine},
          {"compiler", std::string("GCC ") + __VERSION__},
          {"simd_batch_isa", to_string(best_simd_isa())}};
}

}  // namespace hopslope::bench
