#pragma once
// Definition structs for one hopslope run. Every field carries its unit in its
// name. The member initialisers below are the one place of every default: the paper's
// robot and section V's set-up (docs/definition.md §2, §4); a default-constructed Scenario
// is the default definition, and a scenario file lists only what differs from it
// (scenarios/slope30.json: the 0.006° start tilt). A Scenario is validated once, when it
// is compiled into a Model (model.hpp, make_model()), never in a step.
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace hopslope {

// Raised for bad input: names the parameter and why. Tools map it to exit status 2.
class ParamError : public std::runtime_error {
 public:
  ParamError(std::string key, const std::string& why)
      : std::runtime_error(key + ": " + why), key_(std::move(key)) {}
  const std::string& key() const { return key_; }

 private:
  std::string key_;
};

struct HopperDef {
  double body_mass_kg = 0.095;
  double foot_mass_kg = 0.005;
  double body_radius_m = 0.01;     // collision sphere of the body in rigid-body engines; fall test
  double foot_radius_m = 0.005;
  double spring_k_N_per_m = 500.0;
  double rest_length_m = 0.10;
  double max_force_N = 2.0;        // actuator limit |P| <= max_force_N
};

struct GroundDef {
  double slope_deg = 30.0;         // phi, surface z = x tan(phi), uphill is +x
  // Heading of the fall line (the uphill direction), from +x toward +y: the surface is
  // z = tan(phi)·(x cos h + y sin h). 0 = the planar slope; anything else is 3-D.
  double slope_heading_deg = 0.0;
  double mu_static = 0.6;
  double mu_kinetic = 0.42;
  double restitution = 0.0;
  // Friction that varies per touchdown (docs/realism.md): touchdown k's mu_static is
  // max(0, mu_static + mu_sigma z_k), its mu_kinetic mu_kinetic times the same ratio, with
  // z_k ~ N(0, 1) drawn from the sensing seed and k. 0: the same friction everywhere.
  double mu_sigma = 0.0;
  // Friction patches along the slope (docs/realism.md): with this > 0 the draw above is
  // not per touchdown but per patch: the slope is cut, along its uphill direction, into
  // patches of this length (m), patch j = floor(s / mu_patch_m) with s the foot centre's
  // along-slope coordinate, and patch j hops on max(0, mu_static + mu_sigma z_j), z_j
  // from the seed and j. 0 (default): per touchdown.
  double mu_patch_m = 0.0;
};

struct InitialDef {
  double drop_height_m = 0.60;     // foot centre, vertically above the surface point beneath it
  double tilt_deg = 0.0;           // alpha0: leg angle from vertical, + = body uphill of foot
  // Heading of the lean (body from foot), from +x toward +y: the leg starts along
  // (sin a0 cos az, sin a0 sin az, cos a0). 0 is the sagittal plane (planar).
  double tilt_azimuth_deg = 0.0;
  double foot_x_m = 0.0;
  double leg_stretch_m = 0.0;      // body starts at rest_length + this along the leg (0: docs/definition.md §4)
};

enum class Integrator { paper_eq1, semi_implicit_euler };

struct SimDef {
  double dt_s = 5e-6;              // 200 kHz
  double duration_s = 3.0;
  double gravity_m_s2 = 9.81;
  double fall_tilt_deg = 60.0;     // |alpha + phi| beyond this (leg from slope normal) is a fall
  Integrator integrator = Integrator::paper_eq1;
  int trajectory_decimation = 100; // CSV keeps every Nth sample
  // 1: run in space (the 3-D core, each rigid engine's scene without its plane locks, the
  // compensator's cross section) even when the scenario is planar; 0: in space only when
  // three_d_parameter() names a parameter. A planar scenario gives the same result either way
  // on the core (bit for bit); docs/engines.md says how close each rigid engine comes.
  double scene_3d = 0.0;
};

enum class ControlMode { none, step1, damping, both };
enum class ImpactModel { sticking, normal };

// The compensator of paper section IV.B / docs/definition.md §5. Defaults are the paper's values
// where it gives one; docs/model.md says where each other default comes from.
struct ControlDef {
  ControlMode mode = ControlMode::none;
  double gamma_kg_per_s = 7.0;             // eq. (14) reactivity
  double stance_window_s = 0.02;       // t_s of eq. (13)
  double touchdown_angle_deg = 0.0;    // alpha_d of eq. (6) as a world angle (0 = vertical leg)
  double rate_hz = 0.0;                // 0: every sample; else zero-order hold at this rate
  double servo_time_s = 0.005;         // time constant of the flight spin-rate servo (eq. 8)
  double min_horizon_s = 0.01;         // eq. (8) horizon T is never taken below this
  double eq11_flight_weight = 1.0;     // scales eq. (11)'s 1/T term (1 = the paper; 0 = cancel the impact only)
  double arrive_early_s = 0.05;        // eq. (8) aims to reach alpha_d* this long before touchdown, then holds
  ImpactModel impact_model = ImpactModel::sticking;  // how A(phi), B(phi) are computed
  // In stance the actuator's reaction goes through the foot into the ground. The
  // compensator scales its stance command down so that the foot's force stays inside
  // friction_use x the friction cone of the coefficient it assumes (assumed_mu); its
  // estimate of the foot's force comes from its own model of the hopper.
  double assumed_mu = 0.6;
  double friction_use = 0.99;
  // What the compensator believes of the robot and the slope, where it differs from the
  // world (docs/realism.md). 0 means "the world's value": the masses and the spring are
  // positive in the world, so 0 is free, and the slope belief is the world's slope plus
  // an error, so that the default (error 0) is the world's slope to the bit.
  double assumed_slope_error_deg = 0.0;  // believed phi = slope_deg + this
  double assumed_body_mass_kg = 0.0;     // 0: body_mass_kg
  double assumed_foot_mass_kg = 0.0;     // 0: foot_mass_kg
  double assumed_spring_k_N_per_m = 0.0; // 0: spring_k_N_per_m
  // The slope estimator (slope_estimator.hpp, docs/realism.md): 1 = the compensator infers
  // phi from its footholds, starting from the believed slope above with sd
  // slope_prior_sigma_deg, each foothold's height taken with sd foothold_sigma_m. 0 (default):
  // it keeps the believed slope.
  double slope_estimator = 0.0;
  double slope_prior_sigma_deg = 30.0;
  double foothold_sigma_m = 1e-4;
};

// The sensing and actuation layer between engine and compensator (docs/realism.md).
// Every knob is 0 by default, and with all of them 0 the runner bypasses the layer, so a
// run is bit for bit what it was without it. Noise is Gaussian with the given sigma, drawn
// from a counter-based generator keyed by `seed` (an integer), the quantity and the sample.
struct SensingDef {
  double pos_noise_m = 0.0;          // sigma on each axis of the body and foot positions
  double vel_noise_m_s = 0.0;        // sigma on each axis of the body and foot velocities
  double leg_angle_noise_deg = 0.0;  // sigma of a rotation of the body about the foot (leg length kept)
  double leg_rate_noise_deg_per_s = 0.0; // sigma added to the leg's angular rate (body velocity across the leg)
  double contact_miss_prob = 0.0;    // per sample: a true stance reads as flight
  double contact_false_prob = 0.0;   // per sample: a true flight reads as stance
  double delay_s = 0.0;              // measurement delay, rounded to whole samples
  double pos_quantum_m = 0.0;        // position readings rounded to multiples of this
  double vel_quantum_m_s = 0.0;      // velocity readings rounded to multiples of this
  double actuator_delay_s = 0.0;     // command latency, rounded to whole samples
  double actuator_bandwidth_Hz = 0.0;  // first-order lag cut-off (0 = none)
  double actuator_quantum_N = 0.0;   // each command component rounded to multiples of this
  double seed = 0.0;                 // integer in [0, 2^53): the noise stream

  // Whether any knob acts (the seed alone does not).
  bool active() const {
    return pos_noise_m != 0.0 || vel_noise_m_s != 0.0 || leg_angle_noise_deg != 0.0 || leg_rate_noise_deg_per_s != 0.0 ||
           contact_miss_prob != 0.0 || contact_false_prob != 0.0 || delay_s != 0.0 || pos_quantum_m != 0.0 ||
           vel_quantum_m_s != 0.0 || actuator_delay_s != 0.0 || actuator_bandwidth_Hz != 0.0 ||
           actuator_quantum_N != 0.0;
  }
};

struct Scenario {
  std::string name = "slope30";
  std::string description;
  HopperDef hopper;
  GroundDef ground;
  InitialDef initial;
  SimDef sim;
  ControlDef control;
  SensingDef sensing;
  // The controller that runs the hopper (the run library's controller registry): "paper",
  // the paper's compensator, whose settings are the control rows above, or another one.
  std::string controller = "paper";
  // Engine and controller settings, keyed "<engine>.<setting>" (for example "ode.erp") or
  // "<controller>.<setting>": the prefix says whose. Each engine validates the keys with its
  // own prefix when it is created, and the run's controller likewise; the run library
  // refuses a prefix that is neither an engine nor a controller, or a controller not in the run.
  std::map<std::string, double> engine_options;
};

// The parameter that takes a scenario out of the sagittal plane ("slope_heading_deg" or
// "tilt_azimuth_deg"), or nullptr for a planar scenario. An engine without a 3-D scene
// (EngineCapabilities::three_d) refuses a scenario for which this is not null.
const char* three_d_parameter(const Scenario& s);
// Whether a run of `s` is in space: scene_3d = 1 or three_d_parameter(s) != nullptr.
bool runs_in_3d(const Scenario& s);

// Throws ParamError naming the first invalid parameter and its range (every number has
// one; see validate() in params.cpp).
void validate(const Scenario& s);

// The most samples (duration_s / dt_s) a scenario may have at all. The tools refuse more
// than kMaxSamplesUnconfirmed per run unless the user confirms with --yes.
inline constexpr double kMaxSamples = 1e10;
inline constexpr double kMaxSamplesUnconfirmed = 1e8;
// The longest sensing or actuator delay, in samples (each a preallocated ring buffer).
inline constexpr double kMaxDelaySamples = 1e6;

// ---- The flat parameter table: one row per key, shared by the file loader,
// --set overrides, --help and the JSON echo of every run. ----
// A numeric parameter's range, the one statement of it: validate() checks every bounded
// row against it (a loop over the table), `hopslope params` prints it, and a refusal says
// it ("must be in [1e-04, 1000] kg (got 2000)"). Rules between parameters (a leg longer
// than its two spheres, mu_kinetic <= mu_static, ...) are the only checks written by hand.
struct ParamBounds {
  bool bounded = false;        // false: an enumerated key (its names are its range)
  double lo = 0.0, hi = 0.0;
  bool lo_open = false;        // the value must be > lo (else >= lo)
  bool hi_open = false;        // the value must be < hi (else <= hi)
  bool integer = false;        // a whole number
  // Non-null: 0 is allowed too, outside [lo, hi], and means this ("the world's").
  const char* zero_means = nullptr;
};

struct ParamInfo {
  const char* key;
  const char* unit;
  const char* doc;
  ParamBounds bounds = {};
};
const std::vector<ParamInfo>& param_table();
// The row of `key`, or nullptr.
const ParamInfo* find_param(const std::string& key);
// A row's range as messages and listings say it: "in [1e-04, 1000] kg", "in [0, 90) deg",
// "0 or 1", "an integer in [1, 1e+09] samples", "0 (the world's) or in [1e-04, 1000] kg";
// for an enumerated key, its names ("none | step1 | damping | both").
std::string param_bounds_text(const ParamInfo& p);
// Throws ParamError(p.key, "must be <range> (got v)") for a value outside the row's range
// (and "must be a finite number" for NaN or infinity); nothing for an enumerated row.
void check_param_bounds(const ParamInfo& p, double v);

// Sets one parameter from text. Throws ParamError for an unknown key or a value
// that does not parse. Engine keys ("bullet.x") are stored in engine_options.
void set_param(Scenario& s, const std::string& key, const std::string& value);
// Sets one numeric parameter from a number as it is (no text in between): the numeric keys
// of the table and engine keys ("bullet.x"). Returns false, setting nothing, for any other
// key (an enumerated one, "decimation", an unknown key): give those to set_param().
bool set_number_param(Scenario& s, const std::string& key, double value);
// The parameter's current value as text (numbers with full round-trip precision).
std::string get_param(const Scenario& s, const std::string& key);

// Shortest text that reads back as the same double (std::to_chars). The one number
// formatter of every file hopslope writes.
std::string format_double(double v);

// The control modes, written once: each mode's name and the parts of the compensator it
// switches on. to_string(), parse_control_mode(), every listing of the choices (--help,
// 'hopslope params', the sweep spec's messages: control_mode_names()) and the compensator's
// dispatch (control_mode()) read this table. A mode made of these parts is one row here
// (and its line in docs/model.md); a mode with a new law adds that law to the compensator.
struct ControlModeName {
  ControlMode mode;
  const char* name;
  bool flight;  // step 1, eqs. (6)-(11): the flight servo to the touchdown angle alpha_d*
  bool stance;  // eq. (14): the stance damping F = -gamma v
  bool window;  // step 2, eqs. (12)-(13): the pre-takeoff couple over the stance window (with stance)
};
inline constexpr ControlModeName kControlModes[] = {
    {ControlMode::none, "none", false, false, false},
    {ControlMode::step1, "step1", true, false, false},
    {ControlMode::damping, "damping", false, true, false},
    {ControlMode::both, "both", true, true, true},
};
// The row of `m` (every enumerator has one: params_test checks it).
constexpr const ControlModeName& control_mode(ControlMode m) {
  for (const ControlModeName& r : kControlModes)
    if (r.mode == m) return r;
  // An enumerator without its row is a programming error, found by the first run of it.
  throw std::logic_error("control mode without a row in kControlModes");
}
// "none | step1 | damping | both".
std::string control_mode_names();

const char* to_string(ControlMode m);
const char* to_string(ImpactModel m);
const char* to_string(Integrator i);
ControlMode parse_control_mode(const std::string& text);  // throws ParamError("control", ...)

}  // namespace hopslope
