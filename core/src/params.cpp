#include <algorithm>
#include <charconv>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "hopslope/params.hpp"

namespace hopslope {
namespace {

// One row of the flat parameter table. Numeric rows point at their field; the
// enumerated ones (integrator, control, impact_model) are handled by name below.
struct Row {
  ParamInfo info;
  double* (*field)(Scenario&);  // nullptr for enumerated / integer keys
};

#define HOPSLOPE_FIELD(expr) [](Scenario& s) -> double* { return &s.expr; }

const std::vector<Row>& rows() {
  static const std::vector<Row> table{
      {{"body_mass_kg", "kg", "body point mass m_b"}, HOPSLOPE_FIELD(hopper.body_mass_kg)},
      {{"foot_mass_kg", "kg", "foot mass m_f"}, HOPSLOPE_FIELD(hopper.foot_mass_kg)},
      {{"body_radius_m", "m", "body collision sphere radius (rigid engines; fall test)"}, HOPSLOPE_FIELD(hopper.body_radius_m)},
      {{"foot_radius_m", "m", "foot sphere radius rho"}, HOPSLOPE_FIELD(hopper.foot_radius_m)},
      {{"spring_k_N_per_m", "N/m", "leg spring stiffness k"}, HOPSLOPE_FIELD(hopper.spring_k_N_per_m)},
      {{"rest_length_m", "m", "leg spring rest length d0"}, HOPSLOPE_FIELD(hopper.rest_length_m)},
      {{"max_force_N", "N", "actuator limit |P| <= max_force_N"}, HOPSLOPE_FIELD(hopper.max_force_N)},
      {{"slope_deg", "deg", "slope angle phi, uphill is +x, in [0, 90)"}, HOPSLOPE_FIELD(ground.slope_deg)},
      {{"slope_heading_deg", "deg", "heading of the fall line (uphill), from +x toward +y; 0 = planar, else 3-D"}, HOPSLOPE_FIELD(ground.slope_heading_deg)},
      {{"mu_static", "1", "static friction coefficient (rigid engines' default Coulomb mu)"}, HOPSLOPE_FIELD(ground.mu_static)},
      {{"mu_kinetic", "1", "kinetic friction coefficient, <= mu_static"}, HOPSLOPE_FIELD(ground.mu_kinetic)},
      {{"restitution", "1", "coefficient of restitution e in [0, 1] (core: 0 only)"}, HOPSLOPE_FIELD(ground.restitution)},
      {{"mu_sigma", "1", "friction spread: sigma of each touchdown's mu_static draw (mu_kinetic scaled alike), from seed and the touchdown count (0 = uniform)"}, HOPSLOPE_FIELD(ground.mu_sigma)},
      {{"mu_patch_m", "m", "friction patches: > 0 draws mu_sigma per patch of this length along the slope (patch floor(s / mu_patch_m), s the foot's along-slope coordinate) instead of per touchdown (0 = per touchdown)"}, HOPSLOPE_FIELD(ground.mu_patch_m)},
      {{"drop_height_m", "m", "initial foot centre height above the surface point beneath it"}, HOPSLOPE_FIELD(initial.drop_height_m)},
      {{"tilt_deg", "deg", "initial leg tilt alpha0 from vertical, + = body uphill"}, HOPSLOPE_FIELD(initial.tilt_deg)},
      {{"tilt_azimuth_deg", "deg", "heading of the initial lean (body from foot), from +x toward +y; 0 = sagittal"}, HOPSLOPE_FIELD(initial.tilt_azimuth_deg)},
      {{"foot_x_m", "m", "initial foot x"}, HOPSLOPE_FIELD(initial.foot_x_m)},
      {{"leg_stretch_m", "m", "initial spring stretch: body starts at rest_length + this (0 = docs/definition.md §4)"}, HOPSLOPE_FIELD(initial.leg_stretch_m)},
      {{"dt_s", "s", "sample time (5e-6 = 200 kHz)"}, HOPSLOPE_FIELD(sim.dt_s)},
      {{"duration_s", "s", "simulated time"}, HOPSLOPE_FIELD(sim.duration_s)},
      {{"gravity_m_s2", "m/s^2", "gravitational acceleration g"}, HOPSLOPE_FIELD(sim.gravity_m_s2)},
      {{"fall_tilt_deg", "deg", "|alpha + phi| (leg from slope normal) beyond this is a fall"}, HOPSLOPE_FIELD(sim.fall_tilt_deg)},
      {{"integrator", "-", "core integrator: paper_eq1 | semi_implicit_euler"}, nullptr},
      {{"decimation", "samples", "trajectory CSV keeps every Nth sample (integer >= 1)"}, nullptr},
      {{"scene_3d", "0|1", "1: run in space (3-D core, rigid scenes without plane locks, cross-section control) even for a planar scenario"}, HOPSLOPE_FIELD(sim.scene_3d)},
      {{"control", "-", "compensator mode: none | step1 | damping | both"}, nullptr},
      {{"gamma_kg_per_s", "kg/s", "eq. (14) reactivity gamma"}, HOPSLOPE_FIELD(control.gamma_kg_per_s)},
      {{"stance_window_s", "s", "eq. (13) pre-takeoff window t_s"}, HOPSLOPE_FIELD(control.stance_window_s)},
      {{"touchdown_angle_deg", "deg", "eq. (6) desired touchdown leg angle alpha_d (world; 0 = vertical)"}, HOPSLOPE_FIELD(control.touchdown_angle_deg)},
      {{"control_rate_hz", "Hz", "compensator rate, zero-order hold (0 = every sample)"}, HOPSLOPE_FIELD(control.rate_hz)},
      {{"servo_time_s", "s", "time constant of the flight spin-rate servo realising eq. (8)"}, HOPSLOPE_FIELD(control.servo_time_s)},
      {{"min_horizon_s", "s", "eq. (8) flight-time horizon is never taken below this"}, HOPSLOPE_FIELD(control.min_horizon_s)},
      {{"eq11_flight_weight", "1", "weight of eq. (11)'s 1/T term (1 = paper; 0 = land at the impact-cancelling angle)"}, HOPSLOPE_FIELD(control.eq11_flight_weight)},
      {{"arrive_early_s", "s", "step 1 reaches alpha_d* this long before the predicted touchdown, then holds it"}, HOPSLOPE_FIELD(control.arrive_early_s)},
      {{"assumed_mu", "1", "friction coefficient the compensator assumes when limiting its stance force"}, HOPSLOPE_FIELD(control.assumed_mu)},
      {{"friction_use", "1", "fraction of the assumed friction cone the stance command may use, (0, 1]"}, HOPSLOPE_FIELD(control.friction_use)},
      {{"assumed_slope_error_deg", "deg", "compensator's belief: slope phi it assumes = slope_deg + this (0 = told the slope)"}, HOPSLOPE_FIELD(control.assumed_slope_error_deg)},
      {{"assumed_body_mass_kg", "kg", "compensator's belief: body mass it assumes (0 = body_mass_kg)"}, HOPSLOPE_FIELD(control.assumed_body_mass_kg)},
      {{"assumed_foot_mass_kg", "kg", "compensator's belief: foot mass it assumes (0 = foot_mass_kg)"}, HOPSLOPE_FIELD(control.assumed_foot_mass_kg)},
      {{"assumed_spring_k_N_per_m", "N/m", "compensator's belief: leg stiffness it assumes (0 = spring_k_N_per_m)"}, HOPSLOPE_FIELD(control.assumed_spring_k_N_per_m)},
      {{"slope_estimator", "-", "1: the compensator estimates the slope from its footholds (a line through the stances' foot centres), starting from its believed slope; 0 = off"}, HOPSLOPE_FIELD(control.slope_estimator)},
      {{"slope_prior_sigma_deg", "deg", "slope estimator: sd of its starting belief (the believed slope), in (0, 90]"}, HOPSLOPE_FIELD(control.slope_prior_sigma_deg)},
      {{"foothold_sigma_m", "m", "slope estimator: sd it assumes of one foothold's height about the slope line, in [1e-9, 1]"}, HOPSLOPE_FIELD(control.foothold_sigma_m)},
      {{"impact_model", "-", "A(phi), B(phi) from: sticking (eq. 4, default) | normal (eq. 10)"}, nullptr},
      {{"sense_pos_noise_m", "m", "sensing: noise sigma on each axis of the observed body and foot positions"}, HOPSLOPE_FIELD(sensing.pos_noise_m)},
      {{"sense_vel_noise_m_s", "m/s", "sensing: noise sigma on each axis of the observed body and foot velocities"}, HOPSLOPE_FIELD(sensing.vel_noise_m_s)},
      {{"sense_leg_angle_noise_deg", "deg", "sensing: noise sigma of the observed leg angle (body turned about the foot)"}, HOPSLOPE_FIELD(sensing.leg_angle_noise_deg)},
      {{"sense_leg_rate_noise_deg_per_s", "deg/s", "sensing: noise sigma of the observed leg angular rate"}, HOPSLOPE_FIELD(sensing.leg_rate_noise_deg_per_s)},
      {{"contact_miss_prob", "1", "sensing: per-sample probability that a true stance reads as flight"}, HOPSLOPE_FIELD(sensing.contact_miss_prob)},
      {{"contact_false_prob", "1", "sensing: per-sample probability that a true flight reads as stance"}, HOPSLOPE_FIELD(sensing.contact_false_prob)},
      {{"sense_delay_s", "s", "sensing: measurement delay, rounded to whole samples"}, HOPSLOPE_FIELD(sensing.delay_s)},
      {{"sense_pos_quantum_m", "m", "sensing: observed positions rounded to multiples of this (0 = off)"}, HOPSLOPE_FIELD(sensing.pos_quantum_m)},
      {{"sense_vel_quantum_m_s", "m/s", "sensing: observed velocities rounded to multiples of this (0 = off)"}, HOPSLOPE_FIELD(sensing.vel_quantum_m_s)},
      {{"actuator_delay_s", "s", "actuation: command latency, rounded to whole samples"}, HOPSLOPE_FIELD(sensing.actuator_delay_s)},
      {{"actuator_bandwidth_Hz", "Hz", "actuation: first-order lag cut-off frequency (0 = no lag)"}, HOPSLOPE_FIELD(sensing.actuator_bandwidth_Hz)},
      {{"actuator_quantum_N", "N", "actuation: command components rounded to multiples of this (0 = off)"}, HOPSLOPE_FIELD(sensing.actuator_quantum_N)},
      {{"seed", "1", "noise stream of the sensing layer: an integer in [0, 2^53)"}, HOPSLOPE_FIELD(sensing.seed)},
  };
  return table;
}

#undef HOPSLOPE_FIELD

// Denormal (subnormal) numbers are refused for every parameter and engine setting: no
// quantity of the model is meaningful below 2.2e-308, and a denormal reaching an engine's
// arithmetic is where its internal limits lie (README, "Input is refused").
void require_normal(const std::string& key, double v) {
  if (std::fpclassify(v) == FP_SUBNORMAL)
    throw ParamError(key, "is a denormal number (" + format_double(v) + "): give 0 or a magnitude of at least 2.2250738585072014e-308");
}

double parse_number(const std::string& key, const std::string& text) {
  double v = 0.0;
  const char* first = text.data();
  const char* last = text.data() + text.size();
  if (!text.empty() && *first == '+') ++first;
  const auto res = std::from_chars(first, last, v);
  if (res.ec != std::errc() || res.ptr != last)
    throw ParamError(key, "not a number: '" + text + "'");
  require_normal(key, v);
  return v;
}

// Keys renamed when the unit suffixes became SI symbols (docs/definition.md, "Names"):
// an old scenario file or --set gets the new name instead of "unknown parameter".
constexpr std::pair<const char*, const char*> kRenamedKeys[] = {
    {"spring_k_n_per_m", "spring_k_N_per_m"}, {"max_force_n", "max_force_N"}, {"gamma_kg_s", "gamma_kg_per_s"}};

void require_finite(const char* key, double v) {
  if (!std::isfinite(v)) throw ParamError(key, "must be a finite number (got " + format_double(v) + ")");
}
void require_positive(const char* key, double v) {
  require_finite(key, v);
  if (!(v > 0.0)) throw ParamError(key, "must be > 0 (got " + format_double(v) + ")");
}
void require_non_negative(const char* key, double v) {
  require_finite(key, v);
  if (!(v >= 0.0)) throw ParamError(key, "must be >= 0 (got " + format_double(v) + ")");
}

}  // namespace

const std::vector<ParamInfo>& param_table() {
  static const std::vector<ParamInfo> infos = [] {
    std::vector<ParamInfo> v;
    for (const Row& r : rows()) v.push_back(r.info);
    return v;
  }();
  return infos;
}

const char* to_string(ControlMode m) {
  switch (m) {
    case ControlMode::none: return "none";
    case ControlMode::step1: return "step1";
    case ControlMode::damping: return "damping";
    case ControlMode::both: return "both";
  }
  return "?";
}
const char* to_string(ImpactModel m) { return m == ImpactModel::sticking ? "sticking" : "normal"; }
const char* to_string(Integrator i) { return i == Integrator::paper_eq1 ? "paper_eq1" : "semi_implicit_euler"; }

ControlMode parse_control_mode(const std::string& text) {
  if (text == "none") return ControlMode::none;
  if (text == "step1") return ControlMode::step1;
  if (text == "damping") return ControlMode::damping;
  if (text == "both") return ControlMode::both;
  throw ParamError("control", "unknown mode '" + text + "' (none | step1 | damping | both)");
}

namespace {
// The parameter key nearest to `key` (edit distance, at most a third of its length and at
// least 1 edit away), or "": the "did you mean" of an unknown key.
std::string nearest_key(const std::string& key) {
  std::string best;
  std::size_t best_d = key.size() / 3 + 1;
  std::vector<std::size_t> prev, cur;
  for (const ParamInfo& p : param_table()) {
    const std::string k = p.key;
    prev.resize(k.size() + 1);
    cur.resize(k.size() + 1);
    for (std::size_t j = 0; j <= k.size(); ++j) prev[j] = j;
    for (std::size_t i = 1; i <= key.size(); ++i) {
      cur[0] = i;
      for (std::size_t j = 1; j <= k.size(); ++j)
        cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (key[i - 1] == k[j - 1] ? 0 : 1)});
      std::swap(prev, cur);
    }
    if (prev[k.size()] < best_d) {
      best_d = prev[k.size()];
      best = k;
    }
  }
  return best;
}
}  // namespace

void set_param(Scenario& s, const std::string& key, const std::string& value) {
  if (key.find('.') != std::string::npos) {
    s.engine_options[key] = parse_number(key, value);
    return;
  }
  if (key == "integrator") {
    if (value == "paper_eq1") s.sim.integrator = Integrator::paper_eq1;
    else if (value == "semi_implicit_euler") s.sim.integrator = Integrator::semi_implicit_euler;
    else throw ParamError(key, "unknown integrator '" + value + "' (paper_eq1 | semi_implicit_euler)");
    return;
  }
  if (key == "control") { s.control.mode = parse_control_mode(value); return; }
  if (key == "impact_model") {
    if (value == "sticking") s.control.impact_model = ImpactModel::sticking;
    else if (value == "normal") s.control.impact_model = ImpactModel::normal;
    else throw ParamError(key, "unknown impact model '" + value + "' (sticking | normal)");
    return;
  }
  if (key == "decimation") {
    const double v = parse_number(key, value);
    if (!(v >= 1.0) || v != std::floor(v) || v > 1e9) throw ParamError(key, "must be an integer >= 1 (got " + value + ")");
    s.sim.trajectory_decimation = static_cast<int>(v);
    return;
  }
  for (const Row& r : rows()) {
    if (key == r.info.key && r.field != nullptr) {
      *r.field(s) = parse_number(key, value);
      return;
    }
  }
  for (const auto& [old_key, new_key] : kRenamedKeys)
    if (key == old_key) throw ParamError(key, std::string("renamed to ") + new_key);
  const std::string near = nearest_key(key);
  throw ParamError(key, "unknown parameter" + (near.empty() ? std::string() : "; did you mean '" + near + "'?") +
                            " (see 'hopslope params')");
}

std::string format_double(double v) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

bool set_number_param(Scenario& s, const std::string& key, double value) {
  require_normal(key, value);
  if (key.find('.') != std::string::npos) {
    s.engine_options[key] = value;
    return true;
  }
  for (const Row& r : rows()) {
    if (key == r.info.key && r.field != nullptr) {
      *r.field(s) = value;
      return true;
    }
  }
  return false;
}

std::string get_param(const Scenario& s, const std::string& key) {
  if (key == "integrator") return to_string(s.sim.integrator);
  if (key == "control") return to_string(s.control.mode);
  if (key == "impact_model") return to_string(s.control.impact_model);
  if (key == "decimation") return std::to_string(s.sim.trajectory_decimation);
  for (const Row& r : rows())
    if (key == r.info.key && r.field != nullptr) return format_double(*r.field(const_cast<Scenario&>(s)));
  const auto it = s.engine_options.find(key);
  if (it != s.engine_options.end()) return format_double(it->second);
  throw ParamError(key, "unknown parameter");
}

namespace {

// Every number has a range: physically motivated for a hopper of grams to tonnes and
// centimetres to metres, and narrow enough that no value reaches a limit inside an engine
// (ODE's and Bullet's mass and inertia checks, MuJoCo's compiler, overflow of an energy).
// A ParamError names the key and the range.
void require_range(const char* key, double v, double lo, double hi, const char* unit) {
  require_finite(key, v);
  if (!(v >= lo && v <= hi)) {
    throw ParamError(key, "must be in [" + format_double(lo) + ", " + format_double(hi) + "] " + unit + " (got " + format_double(v) + ")");
  }
}

}  // namespace

void validate(const Scenario& s) {
  const HopperDef& h = s.hopper;
  require_positive("body_mass_kg", h.body_mass_kg);
  require_range("body_mass_kg", h.body_mass_kg, 1e-4, 1e3, "kg");
  require_positive("foot_mass_kg", h.foot_mass_kg);
  require_range("foot_mass_kg", h.foot_mass_kg, 1e-4, 1e3, "kg");
  require_positive("body_radius_m", h.body_radius_m);
  require_range("body_radius_m", h.body_radius_m, 1e-4, 1.0, "m");
  require_positive("foot_radius_m", h.foot_radius_m);
  require_range("foot_radius_m", h.foot_radius_m, 1e-4, 1.0, "m");
  require_non_negative("spring_k_N_per_m", h.spring_k_N_per_m);
  require_range("spring_k_N_per_m", h.spring_k_N_per_m, 0.0, 1e7, "N/m");
  require_positive("rest_length_m", h.rest_length_m);
  require_range("rest_length_m", h.rest_length_m, 1e-3, 10.0, "m");
  if (h.rest_length_m <= h.body_radius_m + h.foot_radius_m)
    throw ParamError("rest_length_m", "must exceed body_radius_m + foot_radius_m so the spheres do not overlap");
  require_non_negative("max_force_N", h.max_force_N);
  require_range("max_force_N", h.max_force_N, 0.0, 1e5, "N");
  const GroundDef& g = s.ground;
  require_finite("slope_deg", g.slope_deg);
  if (!(g.slope_deg >= 0.0 && g.slope_deg < 90.0))
    throw ParamError("slope_deg", "must be in [0, 90) degrees (got " + format_double(g.slope_deg) + ")");
  require_range("slope_heading_deg", g.slope_heading_deg, -360.0, 360.0, "deg");
  require_non_negative("mu_static", g.mu_static);
  require_range("mu_static", g.mu_static, 0.0, 10.0, "");
  require_non_negative("mu_kinetic", g.mu_kinetic);
  if (g.mu_kinetic > g.mu_static)
    throw ParamError("mu_kinetic", "must not exceed mu_static (" + format_double(g.mu_kinetic) + " > " + format_double(g.mu_static) + ")");
  require_non_negative("mu_sigma", g.mu_sigma);
  require_range("mu_sigma", g.mu_sigma, 0.0, 10.0, "");
  require_non_negative("mu_patch_m", g.mu_patch_m);
  require_range("mu_patch_m", g.mu_patch_m, 0.0, 1e6, "m");
  if (g.mu_patch_m > 0.0 && g.mu_patch_m < 1e-6)
    throw ParamError("mu_patch_m", "must be 0 (off) or at least 1e-6 m (got " + format_double(g.mu_patch_m) + ")");
  require_non_negative("restitution", g.restitution);
  if (g.restitution > 1.0) throw ParamError("restitution", "must be in [0, 1] (got " + format_double(g.restitution) + ")");
  require_finite("drop_height_m", s.initial.drop_height_m);
  if (s.initial.drop_height_m < h.foot_radius_m)
    throw ParamError("drop_height_m", "must be >= foot_radius_m so the foot starts on or above the slope");
  require_range("drop_height_m", s.initial.drop_height_m, 0.0, 100.0, "m");
  require_finite("tilt_deg", s.initial.tilt_deg);
  if (std::abs(s.initial.tilt_deg) >= 90.0) throw ParamError("tilt_deg", "must be in (-90, 90) degrees");
  require_range("tilt_azimuth_deg", s.initial.tilt_azimuth_deg, -360.0, 360.0, "deg");
  if (!(s.sim.scene_3d == 0.0 || s.sim.scene_3d == 1.0))
    throw ParamError("scene_3d", "must be 0 or 1 (got " + format_double(s.sim.scene_3d) + ")");
  require_range("foot_x_m", s.initial.foot_x_m, -1e3, 1e3, "m");
  require_range("leg_stretch_m", s.initial.leg_stretch_m, -h.rest_length_m, h.rest_length_m, "m (|stretch| <= rest_length_m)");
  if (h.rest_length_m + s.initial.leg_stretch_m <= h.body_radius_m + h.foot_radius_m)
    throw ParamError("leg_stretch_m", "the initial leg would make the body and foot spheres overlap");
  require_positive("dt_s", s.sim.dt_s);
  require_range("dt_s", s.sim.dt_s, 1e-8, 1e-2, "s");
  require_positive("duration_s", s.sim.duration_s);
  require_range("duration_s", s.sim.duration_s, 0.0, 1e5, "s");
  if (std::llround(s.sim.duration_s / s.sim.dt_s) < 1)
    throw ParamError("duration_s", "is shorter than one sample (dt_s = " + format_double(s.sim.dt_s) + " s): nothing would run");
  if (s.sim.duration_s / s.sim.dt_s > kMaxSamples)
    throw ParamError("duration_s", "more than " + format_double(kMaxSamples) + " samples (duration_s / dt_s)");
  require_positive("gravity_m_s2", s.sim.gravity_m_s2);
  require_range("gravity_m_s2", s.sim.gravity_m_s2, 1e-12, 1e3, "m/s^2");
  require_positive("fall_tilt_deg", s.sim.fall_tilt_deg);
  if (s.sim.fall_tilt_deg > 90.0) throw ParamError("fall_tilt_deg", "must be in (0, 90] degrees");
  const ControlDef& c = s.control;
  require_non_negative("gamma_kg_per_s", c.gamma_kg_per_s);
  require_range("gamma_kg_per_s", c.gamma_kg_per_s, 0.0, 1e4, "kg/s");
  require_positive("stance_window_s", c.stance_window_s);
  require_range("stance_window_s", c.stance_window_s, 1e-6, 10.0, "s");
  require_finite("touchdown_angle_deg", c.touchdown_angle_deg);
  if (std::abs(c.touchdown_angle_deg) >= 90.0) throw ParamError("touchdown_angle_deg", "must be in (-90, 90) degrees");
  require_non_negative("control_rate_hz", c.rate_hz);
  if (c.rate_hz != 0.0) require_range("control_rate_hz", c.rate_hz, 1e-3, 1e9, "Hz (or 0: every sample)");
  require_positive("servo_time_s", c.servo_time_s);
  require_range("servo_time_s", c.servo_time_s, 1e-6, 10.0, "s");
  require_positive("min_horizon_s", c.min_horizon_s);
  require_range("min_horizon_s", c.min_horizon_s, 1e-6, 10.0, "s");
  require_non_negative("arrive_early_s", c.arrive_early_s);
  require_range("arrive_early_s", c.arrive_early_s, 0.0, 10.0, "s");
  require_non_negative("eq11_flight_weight", c.eq11_flight_weight);
  require_range("eq11_flight_weight", c.eq11_flight_weight, 0.0, 1e3, "");
  require_non_negative("assumed_mu", c.assumed_mu);
  require_range("assumed_mu", c.assumed_mu, 0.0, 10.0, "");
  require_positive("friction_use", c.friction_use);
  if (c.friction_use > 1.0) throw ParamError("friction_use", "must be in (0, 1] (got " + format_double(c.friction_use) + ")");
  require_range("friction_use", c.friction_use, 1e-6, 1.0, "");
  require_range("assumed_slope_error_deg", c.assumed_slope_error_deg, -89.0, 89.0, "deg");
  if (std::abs(g.slope_deg + c.assumed_slope_error_deg) >= 90.0)
    throw ParamError("assumed_slope_error_deg", "the believed slope slope_deg + this must be in (-90, 90) degrees");
  require_finite("slope_estimator", c.slope_estimator);
  if (c.slope_estimator != 0.0 && c.slope_estimator != 1.0)
    throw ParamError("slope_estimator", "must be 0 (off) or 1 (on) (got " + format_double(c.slope_estimator) + ")");
  require_positive("slope_prior_sigma_deg", c.slope_prior_sigma_deg);
  require_range("slope_prior_sigma_deg", c.slope_prior_sigma_deg, 0.0, 90.0, "deg");
  require_positive("foothold_sigma_m", c.foothold_sigma_m);
  require_range("foothold_sigma_m", c.foothold_sigma_m, 1e-9, 1.0, "m");
  for (const auto& [key, v] : {std::pair<const char*, double>{"assumed_body_mass_kg", c.assumed_body_mass_kg},
                               std::pair<const char*, double>{"assumed_foot_mass_kg", c.assumed_foot_mass_kg}}) {
    if (v != 0.0) require_range(key, v, 1e-4, 1e3, "kg (or 0: the world's)");
  }
  if (c.assumed_spring_k_N_per_m != 0.0)
    require_range("assumed_spring_k_N_per_m", c.assumed_spring_k_N_per_m, 1e-6, 1e7, "N/m (or 0: the world's)");
  const SensingDef& q = s.sensing;
  require_range("sense_pos_noise_m", q.pos_noise_m, 0.0, 1.0, "m");
  require_range("sense_vel_noise_m_s", q.vel_noise_m_s, 0.0, 100.0, "m/s");
  require_range("sense_leg_angle_noise_deg", q.leg_angle_noise_deg, 0.0, 90.0, "deg");
  require_range("sense_leg_rate_noise_deg_per_s", q.leg_rate_noise_deg_per_s, 0.0, 1e5, "deg/s");
  require_range("contact_miss_prob", q.contact_miss_prob, 0.0, 1.0, "");
  require_range("contact_false_prob", q.contact_false_prob, 0.0, 1.0, "");
  require_range("sense_pos_quantum_m", q.pos_quantum_m, 0.0, 1.0, "m");
  require_range("sense_vel_quantum_m_s", q.vel_quantum_m_s, 0.0, 100.0, "m/s");
  require_range("actuator_bandwidth_Hz", q.actuator_bandwidth_Hz, 0.0, 1e9, "Hz");
  require_range("actuator_quantum_N", q.actuator_quantum_N, 0.0, 1e5, "N");
  // A delay is a ring buffer of whole samples, allocated once: at most kMaxDelaySamples.
  for (const auto& [key, v] : {std::pair<const char*, double>{"sense_delay_s", q.delay_s},
                               std::pair<const char*, double>{"actuator_delay_s", q.actuator_delay_s}}) {
    require_range(key, v, 0.0, 10.0, "s");
    if (v / s.sim.dt_s > kMaxDelaySamples)
      throw ParamError(key, "is more than " + format_double(kMaxDelaySamples) + " samples of dt_s");
  }
  require_range("seed", q.seed, 0.0, 9007199254740991.0, "");
  if (q.seed != std::floor(q.seed)) throw ParamError("seed", "must be an integer (got " + format_double(q.seed) + ")");
  for (const auto& [key, value] : s.engine_options) {
    if (!std::isfinite(value)) throw ParamError(key, "must be a finite number");
  }
}

}  // namespace hopslope

namespace hopslope {

const char* three_d_parameter(const Scenario& s) {
  if (s.ground.slope_heading_deg != 0.0) return "slope_heading_deg";
  // Any azimuth but 0 leans the leg out of the x–z plane (the planar convention for a
  // downhill lean is a negative tilt_deg), unless the leg starts vertical.
  if (s.initial.tilt_deg != 0.0 && s.initial.tilt_azimuth_deg != 0.0) return "tilt_azimuth_deg";
  return nullptr;
}

bool runs_in_3d(const Scenario& s) { return s.sim.scene_3d != 0.0 || three_d_parameter(s) != nullptr; }

}  // namespace hopslope
