#include "hopslope/report.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

namespace hopslope {

using nlohmann::json;

namespace {

json finite_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }
}  // namespace

json params_json(const Scenario& sc) {
  json p = json::object();
  for (const ParamInfo& info : param_table()) {
    const std::string text = get_param(sc, info.key);
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (end != nullptr && *end == '\0' && !text.empty()) p[info.key] = v;
    else p[info.key] = text;
  }
  for (const auto& [key, value] : sc.engine_options) p[key] = value;
  return p;
}

json run_json(const RunResult& r) {
  const RunMetrics& m = r.metrics;
  json j;
  j["engine"] = r.engine;
  j["scenario"] = r.scenario.name;
  j["control"] = to_string(r.scenario.control.mode);
  j["drift_m"] = m.drift_m;
  j["hops"] = m.hops;
  j["fell"] = m.fell;
  j["steps"] = m.steps;
  j["sim_time_s"] = m.sim_time_s;
  j["wall_s"] = r.wall_s;
  j["steps_per_s"] = r.steps_per_s;
  j["com_drift_m"] = m.com_drift_m;
  j["foot_travel_m"] = m.foot_travel_m;
  j["max_abs_drift_m"] = m.max_abs_drift_m;
  j["stances"] = m.stances;
  j["bounces"] = m.bounces;
  j["contacts"] = m.contacts;
  j["longest_bounce_s"] = m.longest_bounce_s;
  j["bounce_limit_s"] = m.bounce_limit_s;
  j["shortest_flight_s"] = m.shortest_flight_s >= 0.0 ? json(m.shortest_flight_s) : json(nullptr);
  j["fall_time_s"] = m.fell ? json(m.fall_time_s) : json(nullptr);
  j["fall_reason"] = m.fall_reason;
  j["first_touchdown_s"] = m.first_touchdown_s >= 0.0 ? json(m.first_touchdown_s) : json(nullptr);
  j["apex_heights_m"] = m.apex_heights_m;
  j["stance_durations_s"] = m.stance_durations_s;
  j["foot_slip_path_m"] = m.foot_slip_path_m;
  j["foot_slip_net_m"] = m.foot_slip_net_m;
  j["foot_skip_path_m"] = m.foot_skip_path_m;
  j["peak_penetration_m"] = m.peak_penetration_m;
  j["peak_force_N"] = m.peak_force_N;
  j["peak_couple_N_m"] = m.peak_couple_N_m;
  j["actuator_work_J"] = m.actuator_work_J;
  j["actuator_impulse_N_s"] = m.actuator_impulse_N_s;
  j["energy_initial_J"] = m.energy_initial_J;
  j["energy_final_J"] = m.energy_final_J;
  j["max_tilt_from_normal_deg"] = m.max_tilt_from_normal_deg;
  j["tilt_deg"] = r.scenario.initial.tilt_deg;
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
                      {"last_B_per_s", finite_or_null(c.ab.b_per_s)}};
  j["params"] = params_json(r.scenario);
  json settings = json::object();
  for (const EngineSetting& s : r.settings) settings[s.key] = {{"value", s.value}, {"note", s.note}};
  j["engine_settings"] = settings;
  // Run status (engines/include/hopslope/health.hpp): a run that did not end healthy
  // says where and why, and reports no drift as a number.
  j["status"] = to_string(r.status);
  j["status_sample"] = r.status == RunStatus::ok ? json(nullptr) : json(r.status_sample);
  j["status_time_s"] = r.status == RunStatus::ok ? json(nullptr) : json(r.status_time_s);
  j["status_reason"] = r.status == RunStatus::ok ? json(nullptr) : json(r.status_reason);
  j["health"] = {{"energy_allowance_J", r.energy_allowance_J},
                 {"max_energy_excess_J", r.max_energy_excess_J},
                 {"max_penetration_m", r.max_penetration_m},
                 {"penetration_limit_m", r.penetration_limit_m}};
  if (r.status != RunStatus::ok)
    for (const char* k : {"drift_m", "com_drift_m", "max_abs_drift_m", "foot_travel_m"})
      if (j.contains(k)) j[k] = nullptr;
  return j;
}

std::string trajectory_csv(const RunResult& r) {
  std::ostringstream o;
  o << "t_s,body_x_m,body_z_m,foot_x_m,foot_z_m,body_vx_m_s,body_vz_m_s,leg_angle_deg,stance,force_x_N,force_z_N,"
       "normal_force_N,drift_m\n";
  const double x0 = r.trajectory.empty() ? 0.0 : r.trajectory.front().body_pos_m.x;
  for (const TrajectorySample& s : r.trajectory) {
    o << format_double(s.t_s) << ',' << format_double(s.body_pos_m.x) << ',' << format_double(s.body_pos_m.z) << ',' << format_double(s.foot_pos_m.x) << ','
      << format_double(s.foot_pos_m.z) << ',' << format_double(s.body_vel_m_s.x) << ',' << format_double(s.body_vel_m_s.z) << ','
      << format_double(rad_to_deg(s.leg_angle_rad)) << ',' << s.stance << ',' << format_double(s.force_on_body_N.x) << ','
      << format_double(s.force_on_body_N.z) << ',' << format_double(s.normal_force_N) << ',' << format_double(s.body_pos_m.x - x0) << '\n';
  }
  return o.str();
}

std::string summary_csv(const std::vector<RunResult>& runs, const std::vector<std::string>& labels) {
  std::ostringstream o;
  o << "label,engine,scenario,control,tilt_deg,drift_m,com_drift_m,max_abs_drift_m,hops,fell,fall_time_s,foot_slip_path_m,"
       "peak_penetration_m,peak_force_N,peak_couple_N_m,actuator_work_J,steps,sim_time_s,wall_s,steps_per_s,status\n";
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const RunResult& r = runs[i];
    const RunMetrics& m = r.metrics;
    const bool ok = r.status == RunStatus::ok;  // no drift for a run that did not end healthy
    o << csv_field(i < labels.size() ? labels[i] : "") << ',' << csv_field(r.engine) << ',' << csv_field(r.scenario.name) << ','
      << to_string(r.scenario.control.mode) << ',' << format_double(r.scenario.initial.tilt_deg) << ',' << (ok ? format_double(m.drift_m) : "") << ',' << (ok ? format_double(m.com_drift_m) : "") << ','
      << (ok ? format_double(m.max_abs_drift_m) : "") << ',' << m.hops << ',' << (m.fell ? 1 : 0) << ','
      << (m.fell ? format_double(m.fall_time_s) : std::string()) << ',' << format_double(m.foot_slip_path_m) << ',' << format_double(m.peak_penetration_m)
      << ',' << format_double(m.peak_force_N) << ',' << format_double(m.peak_couple_N_m) << ',' << format_double(m.actuator_work_J) << ','
      << m.steps << ',' << format_double(m.sim_time_s) << ',' << format_double(r.wall_s) << ',' << format_double(r.steps_per_s) << ',' << to_string(r.status) << '\n';
  }
  return o.str();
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

}  // namespace hopslope
