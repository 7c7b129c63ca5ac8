#include "hopslope/report.hpp"
#include "hopslope/text.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <sstream>
#include <type_traits>

namespace hopslope {

using nlohmann::json;

namespace {

std::string pct(double reduced, double base) {
  if (!(std::abs(base) > 0.0) || !std::isfinite(reduced)) return "n/a";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%+.2f %%", 100.0 * (std::abs(reduced) - std::abs(base)) / std::abs(base));
  return buf;
}

std::string fixed(double v, int prec) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", prec, v);
  return buf;
}

std::string sci(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

std::string fell_text(const RunMetrics& m) { return m.fell ? "yes @" + fixed(m.fall_time_s, 3) + "s" : "no"; }

// A run that did not end healthy: "diverged @1.234s" (the drift columns show this instead
// of a number).
std::string status_cell(const RunResult& r) { return std::string(to_string(r.status)) + " @" + fixed(r.status_time_s, 3) + "s"; }
// The drift a table shows: along x for a planar run (signed), the horizontal x-y distance
// for a run in space (whose components are listed apart).
double table_drift(const RunResult& r) { return runs_in_3d(r.scenario) ? r.metrics.drift_xy_m : r.metrics.drift_m; }
std::string drift_cell(const RunResult& r) {
  return r.status == RunStatus::ok ? format_length(table_drift(r)) : status_cell(r);
}
std::string pct_cell(const RunResult& r, const RunResult& base) {
  if (r.status != RunStatus::ok || base.status != RunStatus::ok) return "n/a";
  return pct(table_drift(r), table_drift(base));
}

json finite_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }
}  // namespace

// params_json(): tools/src/params_json.cpp (a sweep spec's case ids need it, nothing else of the report).

namespace {

template <typename T>
json metric_json(const RunResult& r, const T& v, MetricJson rule) {
  switch (rule) {
    case MetricJson::value: break;
    case MetricJson::null_unless_ok:
      if (r.status != RunStatus::ok) return nullptr;
      break;
    case MetricJson::null_if_negative:
      if constexpr (std::is_arithmetic_v<T> && !std::is_same_v<T, bool>) {
        if (!(v >= 0)) return nullptr;
      }
      break;
    case MetricJson::null_unless_fell:
      if (!r.metrics.fell) return nullptr;
      break;
  }
  return json(v);
}

json get_key(const json& run, const char* key) { return run.is_object() && run.contains(key) ? run[key] : json(nullptr); }

std::vector<const ResultField*> columns_by(int ResultField::*col) {
  std::vector<const ResultField*> v;
  for (const ResultField& f : result_fields())
    if (f.*col > 0) v.push_back(&f);
  std::sort(v.begin(), v.end(), [col](const ResultField* a, const ResultField* b) { return a->*col < b->*col; });
  return v;
}

}  // namespace

const std::vector<ResultField>& result_fields() {
  using R = const RunResult&;
  static const std::vector<ResultField> table = [] {
    std::vector<ResultField> t{
        // The run's own fields.
        {"engine", "-", "engine that ran it", [](R r) { return json(r.engine); }, 2, 0},
        {"scenario", "-", "scenario name", [](R r) { return json(r.scenario.name); }, 3, 0},
        {"control", "-", "compensator mode", [](R r) { return json(to_string(r.scenario.control.mode)); }, 4, 0},
        {"controller", "-", "the controller that ran it (paper: the compensator)", [](R r) { return json(r.controller); }, 0, 0},
        {"tilt_deg", "deg", "initial leg tilt alpha0", [](R r) { return json(r.scenario.initial.tilt_deg); }, 5, 0},
        {"three_d", "-", "whether the run was in space", [](R r) { return json(runs_in_3d(r.scenario)); }, 0, 0},
        {"wall_s", "s", "wall-clock time of the run", [](R r) { return json(r.wall_s); }, 19, 0},
        {"steps_per_s", "1/s", "samples per wall-clock second", [](R r) { return json(r.steps_per_s); }, 20, 0},
        // Run status (run/include/hopslope/health.hpp): a run that did not end healthy
        // says where and why, and reports no drift as a number.
        {"status", "-", "ok | diverged | engine_error | interrupted | controller_error", [](R r) { return json(to_string(r.status)); }, 21, 1},
        {"status_sample", "1", "sample at which the run stopped being healthy (null: ok)",
         [](R r) { return r.status == RunStatus::ok ? json(nullptr) : json(r.status_sample); }, 0, 0},
        {"status_time_s", "s", "time at which the run stopped being healthy (null: ok)",
         [](R r) { return r.status == RunStatus::ok ? json(nullptr) : json(r.status_time_s); }, 0, 9},
        {"status_reason", "-", "why the run stopped being healthy (null: ok)",
         [](R r) { return r.status == RunStatus::ok ? json(nullptr) : json(r.status_reason); }, 0, 10},
        // Columns of a sweep's results.csv derived from run.json.
        {"abs_drift_m", "m", "|drift|: the horizontal (x-y) distance; for a planar case |drift_m|, bit for bit", nullptr,
         0, 11,
         [](const json& run) {
           const json d = get_key(run, "drift_m"), dxy = get_key(run, "drift_xy_m");
           return dxy.is_number() ? dxy : (d.is_number() ? json(std::abs(d.get<double>())) : json(nullptr));
         }},
        {"compensator_could_act", "-", "whether the compensator could act (run.json's compensator.could_act)", nullptr,
         0, 12, [](const json& run) { return get_key(get_key(run, "compensator"), "could_act"); }},
    };
    // The metrics (metrics.hpp's table).
#define HOPSLOPE_METRIC_ROW(type, key, init, unit, rule, summary_col, sweep_col, doc) \
  t.push_back({#key, unit, doc, [](R r) { return metric_json(r, r.metrics.key, MetricJson::rule); }, summary_col, sweep_col});
    HOPSLOPE_RUN_METRICS(HOPSLOPE_METRIC_ROW)
#undef HOPSLOPE_METRIC_ROW
    return t;
  }();
  return table;
}

std::vector<const ResultField*> summary_columns() { return columns_by(&ResultField::summary_col); }
std::vector<const ResultField*> sweep_columns() { return columns_by(&ResultField::sweep_col); }

json field_of(const ResultField& f, const json& run) { return f.from_json != nullptr ? f.from_json(run) : get_key(run, f.key); }

json run_json(const RunResult& r) {
  json j;
  for (const ResultField& f : result_fields())
    if (f.value != nullptr) j[f.key] = f.value(r);
  if (r.controller != "paper") {
    // Another controller: its settings (as an engine's) and its telemetry under its name;
    // the compensator did not run, so there is no "compensator" object.
    json settings = json::object();
    for (const EngineSetting& s : r.controller_settings) settings[s.key] = {{"value", s.value}, {"note", s.note}};
    j["controller_settings"] = settings;
    json tele = json::object();
    for (const ControllerValue& v : r.controller_telemetry) {
      if (v.integer && std::isfinite(v.value)) tele[v.key] = static_cast<long long>(v.value);
      else tele[v.key] = finite_or_null(v.value);
    }
    j["controller_telemetry"] = {{r.controller, tele}};
  } else {
  const CompensatorTelemetry& c = r.control;
  const std::string blocked = compensator_blocked_reason(c, r.scenario.control, r.scenario.ground.slope_deg);
  j["compensator"] = {{"flights", c.flights},
                      {"bounces_ignored", c.bounces},
                      {"stance_ticks", c.stance_ticks},
                      {"cone_scaled_ticks", c.cone_scaled_ticks},
                      {"cone_zeroed_ticks", c.cone_zeroed_ticks},
                      {"force_limited_ticks", c.force_limited_ticks},
                      {"could_act", blocked.empty()},
                      {"blocked_reason", blocked},
                      {"last_alpha_target_deg", finite_or_null(rad_to_deg(c.alpha_target_rad))},
                      {"last_alpha0_deg", finite_or_null(rad_to_deg(c.alpha0_rad))},
                      {"last_flight_time_s", finite_or_null(c.flight_time_s)},
                      {"last_A_rad_s", finite_or_null(c.ab.a_rad_s)},
                      {"last_B_per_s", finite_or_null(c.ab.b_per_s)},
                      {"last_alpha_target_across_deg", finite_or_null(rad_to_deg(c.alpha_target_across_rad))},
                      {"last_alpha0_across_deg", finite_or_null(rad_to_deg(c.alpha0_across_rad))}};
  if (r.scenario.control.slope_estimator != 0.0) {  // only then: the default output is unchanged
    j["compensator"]["slope_estimate_deg"] = finite_or_null(rad_to_deg(c.slope_rad));
    j["compensator"]["slope_estimate_sigma_deg"] = finite_or_null(rad_to_deg(c.slope_sigma_rad));
    j["compensator"]["footholds"] = c.footholds;
  }
  }
  j["params"] = params_json(r.scenario);
  json settings = json::object();
  for (const EngineSetting& s : r.settings) settings[s.key] = {{"value", s.value}, {"note", s.note}};
  j["engine_settings"] = settings;
  j["health"] = {{"energy_allowance_J", r.energy_allowance_J},
                 {"max_energy_excess_J", r.max_energy_excess_J},
                 {"max_penetration_m", r.max_penetration_m},
                 {"penetration_limit_m", r.penetration_limit_m}};
  return j;
}

std::string trajectory_csv(const RunResult& r) {
  // drift_m is along the fall line's heading (x for a planar slope); the y columns and
  // drift_across_m come last, so that planar readers of the older columns are unchanged.
  const Slope sl = Slope::from_degrees(r.scenario.ground.slope_deg, r.scenario.ground.slope_heading_deg);
  std::ostringstream o;
  o << "t_s,body_x_m,body_z_m,foot_x_m,foot_z_m,body_vx_m_s,body_vz_m_s,leg_angle_deg,stance,force_x_N,force_z_N,"
       "normal_force_N,drift_m,body_y_m,foot_y_m,body_vy_m_s,force_y_N,drift_across_m\n";
  const Vec3 b0 = r.trajectory.empty() ? Vec3(Vec3::Zero()) : r.trajectory.front().body_pos_m;
  for (const TrajectorySample& s : r.trajectory) {
    const Vec3 drift = s.body_pos_m - b0;
    o << format_double(s.t_s) << ',' << format_double(x_of(s.body_pos_m)) << ',' << format_double(z_of(s.body_pos_m)) << ',' << format_double(x_of(s.foot_pos_m)) << ','
      << format_double(z_of(s.foot_pos_m)) << ',' << format_double(x_of(s.body_vel_m_s)) << ',' << format_double(z_of(s.body_vel_m_s)) << ','
      << format_double(rad_to_deg(s.leg_angle_rad)) << ',' << csv_bool(s.stance != 0) << ',' << format_double(x_of(s.force_on_body_N)) << ','
      << format_double(z_of(s.force_on_body_N)) << ',' << format_double(s.normal_force_N) << ',' << format_double(sl.along_h(drift)) << ','
      << format_double(y_of(s.body_pos_m)) << ',' << format_double(y_of(s.foot_pos_m)) << ',' << format_double(y_of(s.body_vel_m_s)) << ','
      << format_double(y_of(s.force_on_body_N)) << ',' << format_double(sl.across_h(drift)) << '\n';
  }
  return text_of(o);
}

std::string summary_csv(const std::vector<RunResult>& runs, const std::vector<std::string>& labels) {
  const std::vector<const ResultField*> cols = summary_columns();
  std::string o = "label";
  for (const ResultField* f : cols) o.append(",").append(f->key);
  o.push_back('\n');
  for (std::size_t i = 0; i < runs.size(); ++i) {
    o.append(csv_field(i < labels.size() ? labels[i] : ""));
    for (const ResultField* f : cols) {
      const json v = f->value(runs[i]);
      o.push_back(',');
      // As run.json has it: empty for null, csv_bool for a boolean, the shortest round-trip text of a number.
      if (v.is_null()) continue;
      if (v.is_boolean()) o.append(csv_bool(v.get<bool>()));
      else if (v.is_number_integer()) o.append(std::to_string(v.get<long long>()));
      else if (v.is_number()) o.append(format_double(v.get<double>()));
      else if (v.is_string()) o.append(csv_field(v.get<std::string>()));
      else o.append(csv_field(v.dump()));
    }
    o.push_back('\n');
  }
  return o;
}

const char* csv_bool(bool value) { return value ? "1" : "0"; }

std::string csv_provenance(const nlohmann::json& provenance) {
  std::string o;
  // "schema" first (a reader tells the kind from the first line), then the rest in key order.
  std::vector<std::pair<std::string, nlohmann::json>> lines;
  if (provenance.contains("schema")) lines.emplace_back("schema", provenance["schema"]);
  for (const auto& [key, value] : provenance.items())
    if (key != "schema") lines.emplace_back(key, value);
  for (const auto& [key, value] : lines) {
    std::string text = value.is_string() ? value.get<std::string>() : value.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
    for (char& c : text)
      if (c == '\n' || c == '\r') c = ' ';
    o.append("# ").append(key).append(": ").append(text).push_back('\n');
  }
  return o;
}

std::string csv_field(std::string_view text) {
  // RFC 4180: a field with a comma, a quote or a line break is quoted, quotes doubled.
  if (text.find_first_of(",\"\r\n") == std::string_view::npos) return std::string(text);
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

std::string format_length(double meters) {
  char buf[64];
  const double a = std::abs(meters);
  if (!std::isfinite(meters)) return "n/a";
  if (a >= 1.0) std::snprintf(buf, sizeof buf, "%.3g m", meters);
  else if (a >= 1e-2) std::snprintf(buf, sizeof buf, "%.3g cm", meters * 1e2);
  else if (a >= 1e-3) std::snprintf(buf, sizeof buf, "%.3g mm", meters * 1e3);
  else if (a >= 1e-6 || a == 0.0) std::snprintf(buf, sizeof buf, "%.3g um", meters * 1e6);
  else if (a >= 1e-9) std::snprintf(buf, sizeof buf, "%.3g nm", meters * 1e9);
  else std::snprintf(buf, sizeof buf, "%.2g m", meters);
  return buf;
}

// ---- hopslope run ----

std::string run_text(const RunResult& r, const std::string& written) {
  const Scenario& sc = r.scenario;
  const RunMetrics& m = r.metrics;
  const bool ok = r.status == RunStatus::ok;
  std::ostringstream o;
  o << "hopslope run: engine " << r.engine << ", scenario " << sc.name
    << (r.controller != "paper" ? ", controller " + r.controller : ", control " + std::string(to_string(sc.control.mode)))
    << ", alpha0 " << format_double(sc.initial.tilt_deg) << " deg, " << sc.ground.slope_deg << " deg slope\n";
  if (!ok) {
    o << "  status                      " << to_string(r.status) << " at t = " << fixed(r.status_time_s, 6)
      << " s, sample " << r.status_sample << ": " << r.status_reason << "\n"
      << "  (no drift is reported for this run; the numbers below stop at the last healthy sample)\n";
  }
  o << (runs_in_3d(sc) ? "  drift along the fall line   " : "  drift (x_b(end) - x_b(0))   ") << (ok ? format_length(m.drift_m) : drift_cell(r)) << "  ("
    << (ok ? format_double(m.drift_m) : std::string("-")) << " m)\n"
    << "  centre-of-mass drift        " << (ok ? format_length(m.com_drift_m) : std::string("-")) << "\n";
  if (runs_in_3d(sc))
    o << "  drift across the fall line  " << (ok ? format_length(m.drift_across_m) : std::string("-"))
      << "  (horizontal x-y: " << (ok ? format_length(m.drift_xy_m) : std::string("-")) << ")\n";
  o
    << "  foot travel along slope     " << format_length(m.foot_travel_m) << "  (first to last contact)\n"
    << "  max |drift| during the run  " << format_length(m.max_abs_drift_m) << "\n"
    << "  hops / stances / bounces    " << m.hops << " / " << m.stances << " / " << m.bounces << "  (longest bounce "
    << sci(m.longest_bounce_s) << " s; bounce limit " << sci(m.bounce_limit_s) << " s)\n"
    << "  fell                        " << (m.fell ? "yes, at " + fixed(m.fall_time_s, 4) + " s: " + m.fall_reason : "no")
    << "\n"
    << "  foot slip path, net         " << format_length(m.foot_slip_path_m) << ", " << format_length(m.foot_slip_net_m)
    << "\n"
    << "  peak foot penetration       " << format_length(m.peak_penetration_m) << "\n"
    << "  peak actuator force, couple " << sci(m.peak_force_N) << " N, " << sci(m.peak_couple_N_m) << " N m\n"
    << "  actuator work, impulse      " << sci(m.actuator_work_J) << " J, " << sci(m.actuator_impulse_N_s) << " N s\n"
    << "  energy initial -> final     " << fixed(m.energy_initial_J, 6) << " J -> " << fixed(m.energy_final_J, 6)
    << " J\n"
    << "  max leg tilt from normal    " << fixed(m.max_tilt_from_normal_deg, 3) << " deg\n"
    << "  steps, simulated time       " << m.steps << ", " << fixed(m.sim_time_s, 6) << " s\n"
    << "  wall time, steps/s          " << fixed(r.wall_s, 3) << " s, " << sci(r.steps_per_s) << "\n";
  if (r.controller != "paper") {
    o << "  controller                  " << r.controller << "\n";
    for (const EngineSetting& s : r.controller_settings) o << "    " << s.key << " = " << s.value << "\n";
    for (const ControllerValue& v : r.controller_telemetry)
      o << "    " << v.key << "  " << (v.integer ? std::to_string(static_cast<long long>(v.value)) : sci(v.value))
        << (v.unit.empty() || v.unit == "1" ? "" : " " + v.unit) << "\n";
  } else if (sc.control.mode != ControlMode::none) {
    const CompensatorTelemetry& c = r.control;
    o << "  compensator                 " << c.flights << " flights planned, " << c.bounces
      << " bounces ignored; stance commands " << c.stance_ticks << " ticks, cone-scaled " << c.cone_scaled_ticks
      << ", zeroed " << c.cone_zeroed_ticks << "; force-limited " << c.force_limited_ticks << " ticks\n";
    const std::string blocked = compensator_blocked_reason(c, sc.control, sc.ground.slope_deg);
    if (!blocked.empty()) o << "  compensator could not act:  " << blocked << "\n";
    if (sc.control.slope_estimator != 0.0)
      o << "  slope estimate              " << fixed(rad_to_deg(c.slope_rad), 3) << " deg (sd "
        << fixed(rad_to_deg(c.slope_sigma_rad), 3) << " deg) from " << c.footholds << " footholds; world "
        << fixed(sc.ground.slope_deg, 3) << " deg\n";
  }
  if (!written.empty()) o << "  wrote                       " << written << "\n";
  return text_of(o);
}

// ---- hopslope compare ----

std::vector<std::pair<std::string, RunKey>> CompareRuns::labelled_runs() const {
  std::vector<std::pair<std::string, RunKey>> v;
  for (const std::string& e : engines)
    for (ControlMode mode : kModes) v.emplace_back(to_string(mode), mode_run(e, mode));
  for (const std::string& e : engines)
    for (double t : tilts_deg) v.emplace_back("none a0=" + format_double(t), tilt_run(e, t));
  for (const std::string& e : mu_k_engines)
    for (ControlMode mode : kMuKModes) v.emplace_back(std::string(to_string(mode)) + " mu_k", mu_k_run(e, mode));
  return v;
}

std::string compare_text(const CompareRuns& c, const RunPlan& plan) {
  const Scenario& sc = c.scenario;
  std::ostringstream t;
  t << "hopslope compare: scenario " << sc.name << ", alpha0 = " << format_double(sc.initial.tilt_deg) << " deg, "
    << format_double(sc.sim.duration_s) << " s at " << sci(1.0 / sc.sim.dt_s) << " Hz\n"
    << "  the paper (one MATLAB run, idealised contact):";
  for (const auto& [mode, drift] : c.paper_drift_m) t << " " << to_string(mode) << " ~" << format_length(drift) << ",";
  t << " 'hopslope paper' runs its own section V cases\n\n";
  char line[512];
  const bool space = runs_in_3d(sc);
  std::snprintf(line, sizeof line, "  %-8s %-6s %-10s %-9s %4s %-11s %-10s %-10s %-11s %-12s %-9s %s\n", "engine", "mode",
                "drift", "vs none", "hops", "fell", "foot slip", "peak pen", "peak F", "peak couple", "steps/s",
                "max|drift|");
  if (space) {
    t << "  in space: drift = the body's horizontal (x-y) distance from its start; along and across the fall line "
         "(heading " << format_double(sc.ground.slope_heading_deg) << " deg) below the table\n";
  }
  t << line;
  for (const std::string& e : c.engines) {
    const RunResult& base = plan.result(c.mode_run(e, ControlMode::none));
    for (ControlMode mode : CompareRuns::kModes) {
      const RunResult& r = plan.result(c.mode_run(e, mode));
      const RunMetrics& m = r.metrics;
      std::snprintf(line, sizeof line, "  %-8s %-6s %-10s %-9s %4d %-11s %-10s %-10s %-11s %-12s %-9s %s\n",
                    r.engine.c_str(), to_string(mode), drift_cell(r).c_str(),
                    (mode == ControlMode::none ? std::string("-") : pct_cell(r, base)).c_str(), m.hops,
                    fell_text(m).c_str(), format_length(m.foot_slip_path_m).c_str(),
                    format_length(m.peak_penetration_m).c_str(), (sci(m.peak_force_N) + " N").c_str(),
                    (sci(m.peak_couple_N_m) + " Nm").c_str(), sci(r.steps_per_s).c_str(),
                    r.status == RunStatus::ok ? format_length(m.max_abs_drift_m).c_str() : "-");
      t << line;
    }
  }
  if (space) {
    t << "\n  horizontal drift in space: along the fall line, across it, x-y distance\n";
    for (const std::string& e : c.engines)
      for (ControlMode mode : CompareRuns::kModes) {
        const RunResult& r = plan.result(c.mode_run(e, mode));
        const bool ok = r.status == RunStatus::ok;
        std::snprintf(line, sizeof line, "  %-8s %-6s along %-10s across %-10s x-y %-10s %s\n", r.engine.c_str(),
                      to_string(mode), ok ? format_length(r.metrics.drift_m).c_str() : "-",
                      ok ? format_length(r.metrics.drift_across_m).c_str() : "-",
                      ok ? format_length(r.metrics.drift_xy_m).c_str() : "-", fell_text(r.metrics).c_str());
        t << line;
      }
  }
  for (const std::string& e : c.engines)
    for (ControlMode mode : CompareRuns::kModes) {
      const RunResult& r = plan.result(c.mode_run(e, mode));
      const std::string blocked = compensator_blocked_reason(r.control, r.scenario.control, r.scenario.ground.slope_deg);
      if (!blocked.empty()) t << "  note: " << r.engine << " " << to_string(mode) << ": " << blocked << "\n";
    }
  t << "\n  no-control drift against alpha0 (deg); F = fell (time)\n  engine  ";
  for (double tl : c.tilts_deg) {
    std::snprintf(line, sizeof line, " %16s", format_double(tl).c_str());
    t << line;
  }
  t << "\n";
  for (const std::string& e : c.engines) {
    std::snprintf(line, sizeof line, "  %-8s", e.c_str());
    t << line;
    for (double tl : c.tilts_deg) {
      const RunResult& rk = plan.result(c.tilt_run(e, tl));
      const RunMetrics& m = rk.metrics;
      std::string cell = drift_cell(rk);
      if (m.fell && rk.status == RunStatus::ok) cell += " F" + fixed(m.fall_time_s, 2);
      std::snprintf(line, sizeof line, " %16s", cell.c_str());
      t << line;
    }
    t << "\n";
  }
  if (!c.mu_k_engines.empty()) {
    t << "\n  rigid engines with their one Coulomb mu = mu_kinetic (" << format_double(sc.ground.mu_kinetic)
      << " < tan phi) instead of mu_static (<engine>.use_kinetic_mu=1)\n";
    for (const std::string& e : c.mu_k_engines)
      for (ControlMode mode : CompareRuns::kMuKModes) {
        const RunResult& r = plan.result(c.mu_k_run(e, mode));
        const RunMetrics& m = r.metrics;
        std::snprintf(line, sizeof line, "  %-8s %-8s drift %-10s hops %d, fell %s, foot slip %s\n", r.engine.c_str(),
                      (std::string(to_string(mode)) + " mu_k").c_str(), drift_cell(r).c_str(), m.hops,
                      fell_text(m).c_str(), format_length(m.foot_slip_path_m).c_str());
        t << line;
      }
  }
  const auto runs = c.labelled_runs();
  bool all_ok = true;
  for (const auto& [label, key] : runs) all_ok = all_ok && plan.result(key).status == RunStatus::ok;
  if (!all_ok) {
    t << "\n  runs that did not end healthy (no drift is reported for them; see docs/results.md, \"Numerical health\")\n";
    for (const auto& [label, key] : runs) {
      const RunResult& r = plan.result(key);
      if (r.status == RunStatus::ok) continue;
      t << "  " << r.engine << " " << label << ": " << to_string(r.status) << " at t = " << format_double(r.status_time_s)
        << " s (sample " << r.status_sample << "): " << r.status_reason << "\n";
    }
  }
  return text_of(t);
}

std::string compare_markdown(const CompareRuns& c, const RunPlan& plan, const std::string& command_line,
                             const std::string& text, const std::string& plot_ext, const std::string& trajectory_ext) {
  std::ostringstream md;
  md << "# hopslope compare\n\nCommand: `" << command_line << "`\n\n```\n" << text << "```\n\n";
  // Only the plots that were drawn (none with --no-plots), in the format they were drawn in.
  if (!plot_ext.empty()) {
    md << "![x-z paths](paths" << plot_ext << ")\n\n![drift against time](drift" << plot_ext << ")\n\n";
    if (runs_in_3d(c.scenario)) md << "![top view: x-y paths](top" << plot_ext << ")\n\n";
  }
  md << "## Engine settings\n\n";
  for (const std::string& e : c.engines) {
    md << "### " << e << "\n\n| setting | value | note |\n|---|---|---|\n";
    for (const EngineSetting& s : plan.result(c.mode_run(e, ControlMode::none)).settings)
      md << "| `" << s.key << "` | " << s.value << " | " << s.note << " |\n";
    md << "\n";
  }
  md << "## Parameters\n\n| key | value |\n|---|---|\n";
  const json params = params_json(c.scenario);
  for (const auto& [k, v] : params.items()) md << "| `" << k << "` | " << v.dump() << " |\n";
  md << "\nEvery number above comes from the runs in `runs.json` (one object per run, the keys of "
        "`hopslope run --json`). Trajectories are in `traj_<engine>_<mode>" << trajectory_ext << "`.\n";
  return text_of(md);
}

// ---- hopslope paper ----

const PaperRow* PaperRuns::row(const std::string& label) const {
  for (const PaperRow& r : rows)
    if (r.label == label) return &r;
  return nullptr;
}

std::vector<PaperReduction> paper_reductions(const PaperRuns& p, const RunPlan& plan) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const auto ratio = [nan](double d, double base) {
    return std::isfinite(d) && std::isfinite(base) && std::abs(base) > 0.0 ? 100.0 * (std::abs(d) - std::abs(base)) / std::abs(base) : nan;
  };
  const auto drift = [&](const char* label) {
    const PaperRow* row = p.row(label);
    if (row == nullptr) return nan;
    const RunResult& r = plan.result(row->key);
    return r.status == RunStatus::ok ? table_drift(r) : nan;
  };
  const auto paper_drift = [&](const char* label) {
    const PaperRow* row = p.row(label);
    return row != nullptr ? row->paper_drift_m : nan;
  };
  struct Def {
    const char *comparison, *says, *r, *base, *pr, *pbase;
    bool extra;
  };
  static constexpr Def defs[] = {
      {"step1 vs none", "a 97% decrease", "step1", "none", "(b)", "(a)", false},
      {"both vs step1", "99.9% less than if only step 1 is applied", "both", "step1", "(c)", "(b)", false},
      {"both vs none", "", "both", "none", "(c)", "(a)", true},
  };
  std::vector<PaperReduction> out;
  for (const Def& d : defs) {
    PaperReduction r;
    r.comparison = d.comparison;
    r.paper_says = d.says;
    r.extra = d.extra;
    r.paper_pct = ratio(paper_drift(d.r), paper_drift(d.base));
    r.rows = std::string(d.r) + " vs " + d.base;
    r.paper_rows = std::string(d.pr) + " vs " + d.pbase;
    r.hopslope_pct = ratio(drift(d.r), drift(d.base));
    r.hopslope_paper_rows_pct = ratio(drift(d.pr), drift(d.pbase));
    out.push_back(r);
  }
  return out;
}

json paper_json(const PaperRuns& p, const RunPlan& plan) {
  json j;
  j["engine"] = p.engine;
  j["tilts_deg"] = p.tilts_deg;
  j["runs"] = json::array();
  for (const PaperRow& row : p.rows) {
    json rj = run_json(plan.result(row.key));
    rj["label"] = row.label;
    rj["title"] = row.title;
    rj["paper_drift_m"] = row.paper_drift_m;
    json sens = json::array();
    for (double t : p.tilts_deg) {
      const RunResult& s = plan.result(PaperRuns::tilt_run(row, t));
      const bool ok = s.status == RunStatus::ok;
      sens.push_back({{"tilt_deg", t}, {"drift_m", ok ? json(s.metrics.drift_m) : json(nullptr)},
                      {"fell", s.metrics.fell}, {"hops", s.metrics.hops}, {"status", to_string(s.status)}});
    }
    rj["sensitivity"] = sens;
    j["runs"].push_back(rj);
  }
  j["reductions"] = json::array();
  for (const PaperReduction& r : paper_reductions(p, plan))
    j["reductions"].push_back({{"comparison", r.comparison}, {"paper_says", r.extra ? json(nullptr) : json(r.paper_says)},
                               {"extra", r.extra}, {"paper_pct", finite_or_null(r.paper_pct)}, {"rows", r.rows},
                               {"hopslope_pct", finite_or_null(r.hopslope_pct)}, {"paper_rows", r.paper_rows},
                               {"hopslope_paper_rows_pct", finite_or_null(r.hopslope_paper_rows_pct)}});
  return j;
}

std::string paper_text(const PaperRuns& p, const RunPlan& plan) {
  std::ostringstream t;
  t << "hopslope paper: the paper's section V on engine '" << p.engine << "' (3 s, 200 kHz unless overridden)\n\n";
  t << "  run     paper drift   hopslope drift   max|drift|   hops  fell         peak F     peak couple  what\n";
  for (const PaperRow& row : p.rows) {
    const RunResult& r = plan.result(row.key);
    const RunMetrics& m = r.metrics;
    char line[512];
    std::snprintf(line, sizeof line, "  %-6s  %-12s  %-15s  %-11s  %4d  %-11s  %-9s  %-11s  %s\n", row.label.c_str(),
                  format_length(row.paper_drift_m).c_str(), drift_cell(r).c_str(),
                  r.status == RunStatus::ok ? format_length(m.max_abs_drift_m).c_str() : "-", m.hops,
                  fell_text(m).c_str(), (sci(m.peak_force_N) + " N").c_str(), (sci(m.peak_couple_N_m) + " N m").c_str(),
                  row.title.c_str());
    t << line;
  }
  // The reductions as the paper states them, each against its own baseline.
  const auto pct_text = [](double v, int prec) {
    if (!std::isfinite(v)) return std::string("n/a");
    char b[32];
    std::snprintf(b, sizeof b, "%+.*f %%", prec, v);
    return std::string(b);
  };
  t << "\n  reductions, each against the baseline the paper uses (paper: from its own drifts; hopslope: its\n"
       "  compensator rows at the same alpha0, and its rows of the paper's own runs (a)-(c)):\n";
  char line[512];
  std::snprintf(line, sizeof line, "    %-14s %-10s %-9s %-15s %-9s %-11s %s\n", "comparison", "paper", "hopslope", "(rows)",
                "paper's", "(runs)", "the paper's words");
  t << line;
  for (const PaperReduction& r : paper_reductions(p, plan)) {
    std::snprintf(line, sizeof line, "    %-14s %-10s %-9s %-15s %-9s %-11s %s\n", r.comparison.c_str(),
                  pct_text(r.paper_pct, 3).c_str(), pct_text(r.hopslope_pct, 2).c_str(), r.rows.c_str(),
                  pct_text(r.hopslope_paper_rows_pct, 2).c_str(), r.paper_rows.c_str(),
                  r.extra ? "extra row: the paper does not state it" : ("\"" + r.paper_says + "\"").c_str());
    t << line;
  }
  t << "\n  sensitivity: drift after 3 s against the initial tilt alpha0 (deg); F = fell\n  run   ";
  for (double tl : p.tilts_deg) {
    char c[32];
    std::snprintf(c, sizeof c, " %11s", format_double(tl).c_str());
    t << c;
  }
  t << "\n";
  for (const PaperRow& row : p.rows) {
    char c[32];
    std::snprintf(c, sizeof c, "  %-6s", row.label.c_str());
    t << c;
    for (double tl : p.tilts_deg) {
      const RunResult& rk = plan.result(PaperRuns::tilt_run(row, tl));
      const std::string cell = rk.status == RunStatus::ok ? format_length(rk.metrics.drift_m) + (rk.metrics.fell ? "F" : "")
                                                          : std::string(to_string(rk.status));
      std::snprintf(c, sizeof c, " %11s", cell.c_str());
      t << c;
    }
    t << "\n";
  }
  return text_of(t);
}

}  // namespace hopslope
