#pragma once
// The slope compensator of paper section IV.B (docs/definition.md §5). It sees only an
// Observation and returns the actuator pair; it never knows which engine runs it.
// docs/model.md maps every paper equation (6)–(14) to the functions here.
//
// In space (docs/model.md, "The compensator in 3-D") it runs the paper's planar law on two
// vertical sections of the hopper: the fall-line section (horizontal coordinate along the
// fall line's heading, the slope rising at phi in it) and the cross section (horizontal
// coordinate across the fall line, where the slope is level). Step 1 plans and servoes the
// leg's angle in each section, step 2 damps the horizontal velocity as a vector and pre-loads
// each section's spin, and the stance force is kept inside the circular friction cone. For
// a planar scenario the cross section is not computed (its command is exactly zero there),
// and the fall-line section is the x–z plane: the planar law's operations on the same numbers.
#include <string>

#include "hopslope/detail/compensator_lane.hpp"
#include "hopslope/hop_cycle.hpp"
#include "hopslope/hopper.hpp"
#include "hopslope/model.hpp"
#include "hopslope/params.hpp"
#include "hopslope/slope_estimator.hpp"

namespace hopslope {

// The linearised impact model behind eq. (11): the spin change an impact gives,
// Δω(α) = ΔL_impact(α)/I ≈ A + B·(α − α_d), I = mu·d0² the leg's inertia about the
// centre of mass. A in rad/s, B in 1/s.
struct ImpactCoefficients {
  double a_rad_s = 0.0;
  double b_per_s = 0.0;
};

// ΔL_impact/I and its derivative at leg angle alpha for an impact of the foot moving
// at `foot_vel` (foot and body moving together, leg at rest length), eqs. (9)–(10), in one
// vertical section (horizontal coordinate, z) whose slope normal is `normal`.
//  - sticking (paper eq. 4, the core's rule): the ground removes all foot momentum,
//    J = −m_f·v_f;
//  - normal (paper eq. 10): J = m_f(1+e)·v_n along the slope normal only.
ImpactCoefficients impact_coefficients(ImpactModel model, double alpha_rad, Vec2 foot_vel, Vec2 normal,
                                       double restitution, double rest_length_m);

// The slope's normal in its fall-line section, (−sin phi, cos phi); the cross section's is (0, 1).
inline Vec2 fall_line_normal(const Slope& s) { return Vec2{-std::sin(s.phi_rad), std::cos(s.phi_rad)}; }

// Eq. (11): the touchdown angle minimising (A + B(α−α_d))²/(2B) + (α−α0)²/(2T).
double touchdown_angle_eq11(double alpha_d, double alpha0, double flight_time_s, ImpactCoefficients ab);

// Time until the foot reaches the slope on a ballistic arc at the centre of mass's
// velocity (leg held); 0 if that arc does not leave the surface.
double predict_flight_time_s(const Observation& obs, const HopperDef& hopper, double gravity_m_s2, const Slope& slope);

// What the compensator decided at its last tick, and how often its limits acted, for
// telemetry and tests. Counts are in control ticks (every sample at the default rate).
struct CompensatorTelemetry {
  double alpha_target_rad = 0.0;   // alpha_d* of eq. (11) for the current flight (fall-line section)
  double alpha0_rad = 0.0;         // takeoff angle of the current flight (fall-line section)
  double flight_time_s = 0.0;      // T of eqs. (7)–(8), predicted at takeoff
  ImpactCoefficients ab;           // A(phi), B(phi) used for the current flight (fall-line section)
  double pre_couple_N_m = 0.0;     // eq. (13) torque held in the current stance window (fall-line section)
  // The same in the cross section (3-D scenarios only; 0 for a planar one).
  double alpha_target_across_rad = 0.0;
  double alpha0_across_rad = 0.0;
  ImpactCoefficients ab_across;
  double pre_couple_across_N_m = 0.0;
  double friction_scale = 1.0;     // last stance command's scale from the friction-cone limit
  int flights = 0;                 // flights planned: the start, then one per liftoff of a stance
  int bounces = 0;                 // contacts the hop cycle called bounces (no re-plan)
  long long stance_ticks = 0;      // ticks with a stance command (modes damping, both)
  long long cone_scaled_ticks = 0; // ... of which the friction-cone limit scaled down (0 < k < 1)
  long long cone_zeroed_ticks = 0; // ... of which it zeroed (k = 0)
  long long force_limited_ticks = 0;  // ticks whose command was clipped to max_force_N
  // The slope the compensator works with (the believed one; with slope_estimator, its
  // latest estimate), its estimate's sd and the footholds it has seen (0 without it).
  double slope_rad = 0.0;
  double slope_sigma_rad = 0.0;
  int footholds = 0;
};

// Whether the compensator could act as its mode asks, and why not. Derived from the
// telemetry: "" when it could. In modes damping and both, step 2 cannot act when the
// friction-cone limit zeroed every stance command: the foot's passive force alone is
// already outside friction_use × the cone of assumed_mu (on a slope steeper than
// atan(friction_use · assumed_mu)), so any stance force could start a slide.
std::string compensator_blocked_reason(const CompensatorTelemetry& t, const ControlDef& def, double slope_deg);

class Compensator {
 public:
  // Holds the model (shared, read-only) for its whole life.
  explicit Compensator(ModelPtr model);

  // Call once per sample, before the engine steps. Runs the control law at
  // control.rate_hz (every sample when 0) and holds the command in between.
  Actuation update(const Observation& obs);

  const CompensatorTelemetry& telemetry() const;

  // A quiet tick is one at which control_tick() finds no hop-cycle event, no fall, no
  // first tick and no stance window opening: it computes a command and advances only the
  // counters of lane(). Its arithmetic is lanes::flight_horizon_lanes(), flight_servo_lanes(),
  // stance_push_lanes(), cone_terms_lanes(), cone_scale_lanes() and limit_lanes()
  // (hopslope/detail/compensator_lane.hpp), which the sweep's SIMD lanes call too, for a
  // compensator that is `lane_capable()` (a planar model, no slope estimator, a tick every
  // sample), handing every other tick to update().
  bool lane_capable() const { return !three_d_ && !estimate_slope_ && control_period_s_ == 0.0; }
  bool started() const { return started_; }
  const lanes::CompensatorLane<lanes::ScalarOps>& lane() const { return lane_; }
  lanes::CompensatorLane<lanes::ScalarOps>& lane() { return lane_; }
  const lanes::CompensatorFrame<lanes::ScalarOps>& frame() const { return frame_; }
  // What a quiet tick computes from (the believed hopper and slope, the control's settings).
  const ControlDef& def() const { return def_; }
  const HopperDef& believed_hopper() const { return hopper_; }
  const Slope& believed_slope() const { return slope_; }
  const HopCycle& cycle() const { return cycle_; }
  double gravity_m_s2() const { return gravity_m_s2_; }

 private:
  Actuation control_tick(const Observation& obs);
  void begin_flight(const Observation& obs);
  Actuation flight_command(const Observation& obs);
  Actuation stance_command(const Observation& obs);
  Actuation limit(Vec3 force);
  Vec3 within_friction_cone(const HopperState& s, Vec3 force);

  // Configuration: the model, and the parts of it read here.
  ModelPtr model_;
  const ControlDef& def_;
  const HopperDef& hopper_;
  // The believed slope, by value: with slope_estimator it is replaced by the estimate at
  // each liftoff (before the flight is planned), and only here.
  Slope slope_;
  SlopeEstimator estimator_;
  bool estimate_slope_;
  double gravity_m_s2_;
  double restitution_;
  double control_period_s_;
  bool three_d_;  // the cross section is computed (Model::three_d())

  // State.
  HopCycle cycle_;
  lanes::CompensatorFrame<lanes::ScalarOps> frame_;  // the constants above (the slope's: its latest estimate)
  bool started_ = false;
  double next_tick_s_ = 0.0;
  Actuation held_{};
  // window_started, touchdown_time_s, predicted_stance_s, alpha_target_rad, pre_couple_N_m,
  // the counters, friction_scale (telemetry() copies them into tele_).
  lanes::CompensatorLane<lanes::ScalarOps> lane_{false, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0};
  mutable CompensatorTelemetry tele_;
};

}  // namespace hopslope
