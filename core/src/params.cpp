#include <algorithm>
#include <charconv>
#include <cmath>
#include <string>
#include <string_view>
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

// The ranges of the rows below: [lo, hi], (lo, hi], [lo, hi), (lo, hi), a whole number in
// [lo, hi], and 0 (meaning `zero`) or [lo, hi]. Every number has one: physically motivated
// for a hopper of grams to tonnes and centimetres to metres, and narrow enough that no value
// reaches a limit inside an engine (ODE's and Bullet's mass and inertia checks, MuJoCo's
// compiler, overflow of an energy).
constexpr ParamBounds in(double lo, double hi) { return {true, lo, hi, false, false, false, nullptr}; }
constexpr ParamBounds above(double lo, double hi) { return {true, lo, hi, true, false, false, nullptr}; }
constexpr ParamBounds below(double lo, double hi) { return {true, lo, hi, false, true, false, nullptr}; }
constexpr ParamBounds open(double lo, double hi) { return {true, lo, hi, true, true, false, nullptr}; }
constexpr ParamBounds integer(double lo, double hi) { return {true, lo, hi, false, false, true, nullptr}; }
constexpr ParamBounds off_or(double lo, double hi, const char* zero) { return {true, lo, hi, false, false, false, zero}; }

const std::vector<Row>& rows() {
  static const std::string control_doc = "compensator mode: " + control_mode_names();
  static const std::vector<Row> table{
      {{"body_mass_kg", "kg", "body point mass m_b", in(1e-4, 1e3)}, HOPSLOPE_FIELD(hopper.body_mass_kg)},
      {{"foot_mass_kg", "kg", "foot mass m_f", in(1e-4, 1e3)}, HOPSLOPE_FIELD(hopper.foot_mass_kg)},
      {{"body_radius_m", "m", "body collision sphere radius (rigid engines; fall test)", in(1e-4, 1.0)}, HOPSLOPE_FIELD(hopper.body_radius_m)},
      {{"foot_radius_m", "m", "foot sphere radius rho", in(1e-4, 1.0)}, HOPSLOPE_FIELD(hopper.foot_radius_m)},
      {{"spring_k_N_per_m", "N/m", "leg spring stiffness k", in(0.0, 1e7)}, HOPSLOPE_FIELD(hopper.spring_k_N_per_m)},
      {{"rest_length_m", "m", "leg spring rest length d0", in(1e-3, 10.0)}, HOPSLOPE_FIELD(hopper.rest_length_m)},
      {{"max_force_N", "N", "actuator limit |P| <= max_force_N", in(0.0, 1e5)}, HOPSLOPE_FIELD(hopper.max_force_N)},
      {{"slope_deg", "deg", "slope angle phi, uphill is +x, in [0, 90)", below(0.0, 90.0)}, HOPSLOPE_FIELD(ground.slope_deg)},
      {{"slope_heading_deg", "deg", "heading of the fall line (uphill), from +x toward +y; 0 = planar, else 3-D", in(-360.0, 360.0)}, HOPSLOPE_FIELD(ground.slope_heading_deg)},
      {{"mu_static", "1", "static friction coefficient (rigid engines' default Coulomb mu)", in(0.0, 10.0)}, HOPSLOPE_FIELD(ground.mu_static)},
      {{"mu_kinetic", "1", "kinetic friction coefficient, <= mu_static", in(0.0, 10.0)}, HOPSLOPE_FIELD(ground.mu_kinetic)},
      {{"restitution", "1", "coefficient of restitution e in [0, 1] (core: 0 only)", in(0.0, 1.0)}, HOPSLOPE_FIELD(ground.restitution)},
      {{"mu_sigma", "1", "friction spread: sigma of each touchdown's mu_static draw (mu_kinetic scaled alike), from seed and the touchdown count (0 = uniform)", in(0.0, 10.0)}, HOPSLOPE_FIELD(ground.mu_sigma)},
      {{"mu_patch_m", "m", "friction patches: > 0 draws mu_sigma per patch of this length along the slope (patch floor(s / mu_patch_m), s the foot's along-slope coordinate) instead of per touchdown (0 = per touchdown)", off_or(1e-6, 1e6, "per touchdown")}, HOPSLOPE_FIELD(ground.mu_patch_m)},
      {{"drop_height_m", "m", "initial foot centre height above the surface point beneath it", in(0.0, 100.0)}, HOPSLOPE_FIELD(initial.drop_height_m)},
      {{"tilt_deg", "deg", "initial leg tilt alpha0 from vertical, + = body uphill", open(-90.0, 90.0)}, HOPSLOPE_FIELD(initial.tilt_deg)},
      {{"tilt_azimuth_deg", "deg", "heading of the initial lean (body from foot), from +x toward +y; 0 = sagittal", in(-360.0, 360.0)}, HOPSLOPE_FIELD(initial.tilt_azimuth_deg)},
      {{"foot_x_m", "m", "initial foot x", in(-1e3, 1e3)}, HOPSLOPE_FIELD(initial.foot_x_m)},
      {{"leg_stretch_m", "m", "initial spring stretch: body starts at rest_length + this (0 = docs/definition.md §4)", in(-10.0, 10.0)}, HOPSLOPE_FIELD(initial.leg_stretch_m)},
      {{"dt_s", "s", "sample time (5e-6 = 200 kHz)", in(1e-8, 1e-2)}, HOPSLOPE_FIELD(sim.dt_s)},
      {{"duration_s", "s", "simulated time", above(0.0, 1e5)}, HOPSLOPE_FIELD(sim.duration_s)},
      {{"gravity_m_s2", "m/s^2", "gravitational acceleration g", in(1e-12, 1e3)}, HOPSLOPE_FIELD(sim.gravity_m_s2)},
      {{"fall_tilt_deg", "deg", "|alpha + phi| (leg from slope normal) beyond this is a fall", above(0.0, 90.0)}, HOPSLOPE_FIELD(sim.fall_tilt_deg)},
      {{"integrator", "-", "core integrator: paper_eq1 | semi_implicit_euler"}, nullptr},
      {{"decimation", "samples", "trajectory CSV keeps every Nth sample (integer >= 1)", integer(1.0, 1e9)}, nullptr},
      {{"scene_3d", "0|1", "1: run in space (3-D core, rigid scenes without plane locks, cross-section control) even for a planar scenario", integer(0.0, 1.0)}, HOPSLOPE_FIELD(sim.scene_3d)},
      {{"controller", "-", "the controller that runs the hopper: paper (the paper's compensator: control and the rows below) or another ('hopslope controllers')"}, nullptr},
      {{"control", "-", control_doc.c_str()}, nullptr},
      {{"gamma_kg_per_s", "kg/s", "eq. (14) reactivity gamma", in(0.0, 1e4)}, HOPSLOPE_FIELD(control.gamma_kg_per_s)},
      {{"stance_window_s", "s", "eq. (13) pre-takeoff window t_s", in(1e-6, 10.0)}, HOPSLOPE_FIELD(control.stance_window_s)},
      {{"touchdown_angle_deg", "deg", "eq. (6) desired touchdown leg angle alpha_d (world; 0 = vertical)", open(-90.0, 90.0)}, HOPSLOPE_FIELD(control.touchdown_angle_deg)},
      {{"control_rate_hz", "Hz", "compensator rate, zero-order hold (0 = every sample)", off_or(1e-3, 1e9, "every sample")}, HOPSLOPE_FIELD(control.rate_hz)},
      {{"servo_time_s", "s", "time constant of the flight spin-rate servo realising eq. (8)", in(1e-6, 10.0)}, HOPSLOPE_FIELD(control.servo_time_s)},
      {{"min_horizon_s", "s", "eq. (8) flight-time horizon is never taken below this", in(1e-6, 10.0)}, HOPSLOPE_FIELD(control.min_horizon_s)},
      {{"eq11_flight_weight", "1", "weight of eq. (11)'s 1/T term (1 = paper; 0 = land at the impact-cancelling angle)", in(0.0, 1e3)}, HOPSLOPE_FIELD(control.eq11_flight_weight)},
      {{"arrive_early_s", "s", "step 1 reaches alpha_d* this long before the predicted touchdown, then holds it", in(0.0, 10.0)}, HOPSLOPE_FIELD(control.arrive_early_s)},
      {{"assumed_mu", "1", "friction coefficient the compensator assumes when limiting its stance force", in(0.0, 10.0)}, HOPSLOPE_FIELD(control.assumed_mu)},
      {{"friction_use", "1", "fraction of the assumed friction cone the stance command may use, (0, 1]", in(1e-6, 1.0)}, HOPSLOPE_FIELD(control.friction_use)},
      {{"assumed_slope_error_deg", "deg", "compensator's belief: slope phi it assumes = slope_deg + this (0 = told the slope)", in(-89.0, 89.0)}, HOPSLOPE_FIELD(control.assumed_slope_error_deg)},
      {{"assumed_body_mass_kg", "kg", "compensator's belief: body mass it assumes (0 = body_mass_kg)", off_or(1e-4, 1e3, "the world's")}, HOPSLOPE_FIELD(control.assumed_body_mass_kg)},
      {{"assumed_foot_mass_kg", "kg", "compensator's belief: foot mass it assumes (0 = foot_mass_kg)", off_or(1e-4, 1e3, "the world's")}, HOPSLOPE_FIELD(control.assumed_foot_mass_kg)},
      {{"assumed_spring_k_N_per_m", "N/m", "compensator's belief: leg stiffness it assumes (0 = spring_k_N_per_m)", off_or(1e-6, 1e7, "the world's")}, HOPSLOPE_FIELD(control.assumed_spring_k_N_per_m)},
      {{"slope_estimator", "-", "1: the compensator estimates the slope from its footholds (a line through the stances' foot centres), starting from its believed slope; 0 = off", integer(0.0, 1.0)}, HOPSLOPE_FIELD(control.slope_estimator)},
      {{"slope_prior_sigma_deg", "deg", "slope estimator: sd of its starting belief (the believed slope), in (0, 90]", above(0.0, 90.0)}, HOPSLOPE_FIELD(control.slope_prior_sigma_deg)},
      {{"foothold_sigma_m", "m", "slope estimator: sd it assumes of one foothold's height about the slope line, in [1e-9, 1]", in(1e-9, 1.0)}, HOPSLOPE_FIELD(control.foothold_sigma_m)},
      {{"impact_model", "-", "A(phi), B(phi) from: sticking (eq. 4, default) | normal (eq. 10)"}, nullptr},
      {{"sense_pos_noise_m", "m", "sensing: noise sigma on each axis of the observed body and foot positions", in(0.0, 1.0)}, HOPSLOPE_FIELD(sensing.pos_noise_m)},
      {{"sense_vel_noise_m_s", "m/s", "sensing: noise sigma on each axis of the observed body and foot velocities", in(0.0, 100.0)}, HOPSLOPE_FIELD(sensing.vel_noise_m_s)},
      {{"sense_leg_angle_noise_deg", "deg", "sensing: noise sigma of the observed leg angle (body turned about the foot)", in(0.0, 90.0)}, HOPSLOPE_FIELD(sensing.leg_angle_noise_deg)},
      {{"sense_leg_rate_noise_deg_per_s", "deg/s", "sensing: noise sigma of the observed leg angular rate", in(0.0, 1e5)}, HOPSLOPE_FIELD(sensing.leg_rate_noise_deg_per_s)},
      {{"contact_miss_prob", "1", "sensing: per-sample probability that a true stance reads as flight", in(0.0, 1.0)}, HOPSLOPE_FIELD(sensing.contact_miss_prob)},
      {{"contact_false_prob", "1", "sensing: per-sample probability that a true flight reads as stance", in(0.0, 1.0)}, HOPSLOPE_FIELD(sensing.contact_false_prob)},
      {{"sense_delay_s", "s", "sensing: measurement delay, rounded to whole samples", in(0.0, 10.0)}, HOPSLOPE_FIELD(sensing.delay_s)},
      {{"sense_pos_quantum_m", "m", "sensing: observed positions rounded to multiples of this (0 = off)", in(0.0, 1.0)}, HOPSLOPE_FIELD(sensing.pos_quantum_m)},
      {{"sense_vel_quantum_m_s", "m/s", "sensing: observed velocities rounded to multiples of this (0 = off)", in(0.0, 100.0)}, HOPSLOPE_FIELD(sensing.vel_quantum_m_s)},
      {{"actuator_delay_s", "s", "actuation: command latency, rounded to whole samples", in(0.0, 10.0)}, HOPSLOPE_FIELD(sensing.actuator_delay_s)},
      {{"actuator_bandwidth_Hz", "Hz", "actuation: first-order lag cut-off frequency (0 = no lag)", in(0.0, 1e9)}, HOPSLOPE_FIELD(sensing.actuator_bandwidth_Hz)},
      {{"actuator_quantum_N", "N", "actuation: command components rounded to multiples of this (0 = off)", in(0.0, 1e5)}, HOPSLOPE_FIELD(sensing.actuator_quantum_N)},
      {{"seed", "1", "noise stream of the sensing layer: an integer in [0, 2^53)", integer(0.0, 9007199254740991.0)}, HOPSLOPE_FIELD(sensing.seed)},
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

// The unit as a range says it: none for a pure number or a flag.
std::string bounds_unit(const ParamInfo& p) {
  const std::string u = p.unit;
  return (u == "1" || u == "-" || u == "0|1") ? std::string() : " " + u;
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

const ParamInfo* find_param(const std::string& key) {
  for (const ParamInfo& p : param_table())
    if (key == p.key) return &p;
  return nullptr;
}

std::string param_bounds_text(const ParamInfo& p) {
  const ParamBounds& b = p.bounds;
  if (!b.bounded) {
    const std::string k = p.key;
    if (k == "control") return control_mode_names();
    if (k == "controller") return "a controller's name (see 'hopslope controllers')";
    if (k == "integrator") return std::string(to_string(Integrator::paper_eq1)) + " | " + to_string(Integrator::semi_implicit_euler);
    if (k == "impact_model") return std::string(to_string(ImpactModel::sticking)) + " | " + to_string(ImpactModel::normal);
    return "-";
  }
  if (b.integer && b.lo == 0.0 && b.hi == 1.0) return "0 or 1";
  std::string t = b.zero_means != nullptr ? "0 (" + std::string(b.zero_means) + ") or " : std::string();
  if (b.integer) t += "an integer ";
  return t + "in " + (b.lo_open ? "(" : "[") + format_double(b.lo) + ", " + format_double(b.hi) + (b.hi_open ? ")" : "]") +
         bounds_unit(p);
}

void check_param_bounds(const ParamInfo& p, double v) {
  const ParamBounds& b = p.bounds;
  if (!b.bounded) return;
  require_finite(p.key, v);
  if (b.zero_means != nullptr && v == 0.0) return;
  const bool inside = (b.lo_open ? v > b.lo : v >= b.lo) && (b.hi_open ? v < b.hi : v <= b.hi) &&
                      (!b.integer || v == std::floor(v));
  if (!inside) throw ParamError(p.key, "must be " + param_bounds_text(p) + " (got " + format_double(v) + ")");
}

std::string control_mode_names() {
  std::string t;
  for (const ControlModeName& m : kControlModes) t += (t.empty() ? "" : " | ") + std::string(m.name);
  return t;
}

const char* to_string(ControlMode m) {
  for (const ControlModeName& n : kControlModes)
    if (n.mode == m) return n.name;
  return "?";
}
const char* to_string(ImpactModel m) { return m == ImpactModel::sticking ? "sticking" : "normal"; }
const char* to_string(Integrator i) { return i == Integrator::paper_eq1 ? "paper_eq1" : "semi_implicit_euler"; }

ControlMode parse_control_mode(const std::string& text) {
  for (const ControlModeName& n : kControlModes)
    if (text == n.name) return n.mode;
  throw ParamError("control", "unknown mode '" + text + "' (" + control_mode_names() + ")");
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
  if (key == "controller") {
    // Whether it names a controller is the run library's question (its registry); here only
    // its spelling: 1 to 32 of a-z, 0-9, _, starting with a letter (as an engine's name).
    bool ok = !value.empty() && value.size() <= 32 && value[0] >= 'a' && value[0] <= 'z';
    for (const char c : value) ok = ok && ((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_');
    if (!ok) throw ParamError(key, "'" + value + "' is not a controller name (1 to 32 of a-z, 0-9, _, starting with a letter; see 'hopslope controllers')");
    s.controller = value;
    return;
  }
  if (key == "impact_model") {
    if (value == "sticking") s.control.impact_model = ImpactModel::sticking;
    else if (value == "normal") s.control.impact_model = ImpactModel::normal;
    else throw ParamError(key, "unknown impact model '" + value + "' (sticking | normal)");
    return;
  }
  if (key == "decimation") {
    const double v = parse_number(key, value);
    check_param_bounds(*find_param(key), v);  // before the conversion to int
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
  if (key == "controller") return s.controller;
  if (key == "impact_model") return to_string(s.control.impact_model);
  if (key == "decimation") return std::to_string(s.sim.trajectory_decimation);
  for (const Row& r : rows())
    if (key == r.info.key && r.field != nullptr) return format_double(*r.field(const_cast<Scenario&>(s)));
  const auto it = s.engine_options.find(key);
  if (it != s.engine_options.end()) return format_double(it->second);
  throw ParamError(key, "unknown parameter");
}

namespace {

// A row's number in `s` (false for an enumerated row, which has none).
bool row_value(const Row& r, const Scenario& s, double& v) {
  if (r.field != nullptr) {
    v = *r.field(const_cast<Scenario&>(s));
    return true;
  }
  if (std::string_view(r.info.key) == "decimation") {
    v = static_cast<double>(s.sim.trajectory_decimation);
    return true;
  }
  return false;
}

}  // namespace

void validate(const Scenario& s) {
  // Each parameter against its own range (the table's bounds), in the table's order.
  for (const Row& r : rows()) {
    double v = 0.0;
    if (row_value(r, s, v)) check_param_bounds(r.info, v);
  }
  // The rules between parameters, each written once.
  const HopperDef& h = s.hopper;
  const GroundDef& g = s.ground;
  const ControlDef& c = s.control;
  const SensingDef& q = s.sensing;
  if (h.rest_length_m <= h.body_radius_m + h.foot_radius_m)
    throw ParamError("rest_length_m", "must exceed body_radius_m + foot_radius_m so the spheres do not overlap");
  if (g.mu_kinetic > g.mu_static)
    throw ParamError("mu_kinetic", "must not exceed mu_static (" + format_double(g.mu_kinetic) + " > " + format_double(g.mu_static) + ")");
  if (s.initial.drop_height_m < h.foot_radius_m)
    throw ParamError("drop_height_m", "must be >= foot_radius_m so the foot starts on or above the slope");
  if (std::abs(s.initial.leg_stretch_m) > h.rest_length_m)
    throw ParamError("leg_stretch_m", "must be in [-rest_length_m, rest_length_m] = [" + format_double(-h.rest_length_m) + ", " +
                                          format_double(h.rest_length_m) + "] m (got " + format_double(s.initial.leg_stretch_m) + ")");
  if (h.rest_length_m + s.initial.leg_stretch_m <= h.body_radius_m + h.foot_radius_m)
    throw ParamError("leg_stretch_m", "the initial leg would make the body and foot spheres overlap");
  if (std::llround(s.sim.duration_s / s.sim.dt_s) < 1)
    throw ParamError("duration_s", "is shorter than one sample (dt_s = " + format_double(s.sim.dt_s) + " s): nothing would run");
  if (s.sim.duration_s / s.sim.dt_s > kMaxSamples)
    throw ParamError("duration_s", "more than " + format_double(kMaxSamples) + " samples (duration_s / dt_s)");
  if (std::abs(g.slope_deg + c.assumed_slope_error_deg) >= 90.0)
    throw ParamError("assumed_slope_error_deg", "the believed slope slope_deg + this must be in (-90, 90) degrees");
  // A delay is a ring buffer of whole samples, allocated once: at most kMaxDelaySamples.
  for (const auto& [key, v] : {std::pair<const char*, double>{"sense_delay_s", q.delay_s},
                               std::pair<const char*, double>{"actuator_delay_s", q.actuator_delay_s}}) {
    if (v / s.sim.dt_s > kMaxDelaySamples)
      throw ParamError(key, "is more than " + format_double(kMaxDelaySamples) + " samples of dt_s");
  }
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
