#include "hopslope/report.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>

namespace hopslope {

using nlohmann::json;

namespace {
std::string num(double v) { return format_double(v); }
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
  j["along_slope_m"] = m.along_slope_m;
  j["max_abs_drift_m"] = m.max_abs_drift_m;
  j["touchdowns"] = m.touchdowns;
  j["foot_bounces"] = m.foot_bounces;
  j["fall_time_s"] = m.fell ? json(m.fall_time_s) : json(nullptr);
  j["fall_reason"] = m.fall_reason;
  j["first_touchdown_s"] = m.first_touchdown_s >= 0.0 ? json(m.first_touchdown_s) : json(nullptr);
  j["apex_heights_m"] = m.apex_heights_m;
  j["stance_durations_s"] = m.stance_durations_s;
  j["foot_slip_m"] = m.foot_slip_m;
  j["peak_penetration_m"] = m.peak_penetration_m;
  j["peak_force_n"] = m.peak_force_n;
  j["peak_couple_nm"] = m.peak_couple_nm;
  j["actuator_work_j"] = m.actuator_work_j;
  j["actuator_impulse_ns"] = m.actuator_impulse_ns;
  j["energy_initial_j"] = m.energy_initial_j;
  j["energy_final_j"] = m.energy_final_j;
  j["max_tilt_from_normal_deg"] = m.max_tilt_from_normal_deg;
  j["tilt_deg"] = r.scenario.initial.tilt_deg;
  const CompensatorTelemetry& c = r.control;
  j["compensator"] = {{"flights", c.flights},
                      {"last_alpha_target_deg", finite_or_null(rad_to_deg(c.alpha_target_rad))},
                      {"last_alpha0_deg", finite_or_null(rad_to_deg(c.alpha0_rad))},
                      {"last_flight_time_s", finite_or_null(c.flight_time_s)},
                      {"last_A_rad_s", finite_or_null(c.ab.a_rad_s)},
                      {"last_B_per_s", finite_or_null(c.ab.b_per_s)}};
  j["params"] = params_json(r.scenario);
  json settings = json::object();
  for (const EngineSetting& s : r.settings) settings[s.key] = {{"value", s.value}, {"note", s.note}};
  j["engine_settings"] = settings;
  return j;
}

std::string trajectory_csv(const RunResult& r) {
  std::ostringstream o;
  o << "t_s,body_x_m,body_z_m,foot_x_m,foot_z_m,body_vx_m_s,body_vz_m_s,leg_angle_deg,stance,force_x_n,force_z_n,"
       "normal_force_n,drift_m\n";
  const double x0 = r.trajectory.empty() ? 0.0 : r.trajectory.front().body_pos_m.x;
  for (const TrajectorySample& s : r.trajectory) {
    o << num(s.t_s) << ',' << num(s.body_pos_m.x) << ',' << num(s.body_pos_m.z) << ',' << num(s.foot_pos_m.x) << ','
      << num(s.foot_pos_m.z) << ',' << num(s.body_vel_m_s.x) << ',' << num(s.body_vel_m_s.z) << ','
      << num(rad_to_deg(s.leg_angle_rad)) << ',' << s.stance << ',' << num(s.force_on_body_N.x) << ','
      << num(s.force_on_body_N.z) << ',' << num(s.normal_force_N) << ',' << num(s.body_pos_m.x - x0) << '\n';
  }
  return o.str();
}

std::string summary_csv(const std::vector<RunResult>& runs, const std::vector<std::string>& labels) {
  std::ostringstream o;
  o << "label,engine,scenario,control,tilt_deg,drift_m,com_drift_m,max_abs_drift_m,hops,fell,fall_time_s,foot_slip_m,"
       "peak_penetration_m,peak_force_n,peak_couple_nm,actuator_work_j,steps,sim_time_s,wall_s,steps_per_s\n";
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const RunResult& r = runs[i];
    const RunMetrics& m = r.metrics;
    o << (i < labels.size() ? labels[i] : "") << ',' << r.engine << ',' << r.scenario.name << ','
      << to_string(r.scenario.control.mode) << ',' << num(r.scenario.initial.tilt_deg) << ',' << num(m.drift_m) << ',' << num(m.com_drift_m) << ','
      << num(m.max_abs_drift_m) << ',' << m.hops << ',' << (m.fell ? 1 : 0) << ','
      << (m.fell ? num(m.fall_time_s) : std::string()) << ',' << num(m.foot_slip_m) << ',' << num(m.peak_penetration_m)
      << ',' << num(m.peak_force_n) << ',' << num(m.peak_couple_nm) << ',' << num(m.actuator_work_j) << ','
      << m.steps << ',' << num(m.sim_time_s) << ',' << num(r.wall_s) << ',' << num(r.steps_per_s) << '\n';
  }
  return o.str();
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

OutputDir::OutputDir(std::string dir) : dir_(std::move(dir)) {}

void OutputDir::add(const std::string& name, const std::string& contents) { files_.emplace_back(name, contents); }

void OutputDir::commit() const {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec) throw std::runtime_error("--out: cannot create directory '" + dir_ + "': " + ec.message());
  std::vector<fs::path> temps;
  auto cleanup = [&] {
    for (const auto& t : temps) fs::remove(t, ec);
  };
  for (const auto& [name, contents] : files_) {
    const fs::path tmp = fs::path(dir_) / ("." + name + ".tmp");
    temps.push_back(tmp);
    std::ofstream out(tmp, std::ios::binary);
    out << contents;
    out.close();
    if (!out) {
      cleanup();
      throw std::runtime_error("--out: cannot write '" + tmp.string() + "'");
    }
  }
  for (std::size_t i = 0; i < files_.size(); ++i) {
    fs::rename(temps[i], fs::path(dir_) / files_[i].first, ec);
    if (ec) {
      cleanup();
      throw std::runtime_error("--out: cannot rename into '" + dir_ + "': " + ec.message());
    }
  }
}

bool make_plots(const std::string& kind, const std::string& out_dir, double slope_deg,
                const std::vector<std::string>& csv_files) {
  const std::string script = std::string(HOPSLOPE_SOURCE_DIR) + "/tools/plot.py";
  const char* python = std::getenv("HOPSLOPE_PYTHON");
  std::string cmd = std::string(python != nullptr ? python : "/usr/bin/python3") + " '" + script + "' " + kind +
                    " --out '" + out_dir + "' --slope-deg " + format_double(slope_deg);
  for (const std::string& a : csv_files) cmd += " '" + a + "'";
  const int rc = std::system(cmd.c_str());
  if (rc != 0) {
    std::cerr << "hopslope: plots not written (" << cmd << " exited " << rc
              << "); is python3-matplotlib installed? Run ./setup.sh\n";
    return false;
  }
  return true;
}

}  // namespace hopslope
