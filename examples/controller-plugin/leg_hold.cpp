// An example controller plugin: "leg_hold" holds the leg at a set angle while the hopper
// flies, with a critically damped servo of the actuator pair, and commands nothing in
// stance. It is not a hopping controller (it neither injects energy nor places the foot
// for the slope); it shows the parts every controller has: an option table read and
// validated from the scenario's "leg_hold.<key>" settings, a control rate, a command that
// does not allocate, telemetry and settings for the run's output.
//
// The servo: with the leg L = body − foot (length d, angle α = atan2(L_x, L_z) from the
// vertical, + = body toward +x) a force F on the body and −F on the foot accelerates the
// leg at F/μ (μ = m_b m_f / (m_b + m_f), the reduced mass; gravity moves both masses
// alike), so F = μ d a e_α with e_α = (cos α, −sin α) gives α'' = a about the centre of
// mass (neglecting the Coriolis term 2 d' α'/d). a = −ω²(α − α*) − 2ω α', ω = 2π·bandwidth_hz;
// |F| is clipped to the hopper's max_force_N.
#include <cmath>
#include <memory>
#include <numbers>
#include <vector>

#include "hopslope/controller_plugin.hpp"
#include "hopslope/engine_options.hpp"

namespace {

using namespace hopslope;

constexpr OptionSpec kOptions[] = {
    {"target_deg", 0.0, -60.0, 60.0, OptionType::number, "deg", "leg angle held in flight (from vertical, + = body toward +x)"},
    {"bandwidth_hz", 10.0, 0.0, 1000.0, OptionType::number, "Hz", "natural frequency of the servo", true},
    {"rate_hz", 1000.0, 0.0, 1e6, OptionType::number, "Hz", "control rate (0 = every sample)"},
};

class LegHold final : public Controller {
 public:
  explicit LegHold(ModelPtr model)
      : options_("leg_hold", kOptions, *model),  // throws ParamError for a bad leg_hold.<key>
        model_(std::move(model)),
        target_rad_(options_.number("target_deg") * std::numbers::pi / 180.0),
        omega_(2.0 * std::numbers::pi * options_.number("bandwidth_hz")) {
    const HopperDef& h = model_->scenario().hopper;
    mu_kg_ = h.body_mass_kg * h.foot_mass_kg / (h.body_mass_kg + h.foot_mass_kg);
    max_force_N_ = h.max_force_N;
  }

  double rate_hz() const override { return options_.number("rate_hz"); }

  Actuation command(const Observation& obs) override {
    ++ticks_;
    if (obs.phase == ContactPhase::stance) return {};
    ++flight_ticks_;
    const HopperState& s = obs.state;
    const double lx = x_of(s.body_pos_m) - x_of(s.foot_pos_m), lz = z_of(s.body_pos_m) - z_of(s.foot_pos_m);
    const double d = std::hypot(lx, lz);
    const double alpha = std::atan2(lx, lz);
    const double ex = std::cos(alpha), ez = -std::sin(alpha);
    const double vx = x_of(s.body_vel_m_s) - x_of(s.foot_vel_m_s), vz = z_of(s.body_vel_m_s) - z_of(s.foot_vel_m_s);
    const double alpha_dot = (vx * ex + vz * ez) / d;
    const double a = -omega_ * omega_ * (alpha - target_rad_) - 2.0 * omega_ * alpha_dot;
    double f = mu_kg_ * d * a;
    if (std::abs(f) > max_force_N_) f = std::copysign(max_force_N_, f);
    peak_force_N_ = std::max(peak_force_N_, std::abs(f));
    Actuation act;
    act.force_on_body_N = Vec3(f * ex, 0.0, f * ez);
    return act;
  }

  std::vector<ControllerValue> telemetry() const override {
    return {{"ticks", static_cast<double>(ticks_), true, "1"},
            {"flight_ticks", static_cast<double>(flight_ticks_), true, "1"},
            {"peak_force_N", peak_force_N_, false, "N"}};
  }
  std::vector<EngineSetting> settings() const override { return options_.settings(); }

 private:
  EngineOptions options_;
  ModelPtr model_;
  double target_rad_, omega_;
  double mu_kg_ = 0.0, max_force_N_ = 0.0;
  long long ticks_ = 0, flight_ticks_ = 0;
  double peak_force_N_ = 0.0;
};

std::unique_ptr<Controller> make_leg_hold(ModelPtr model) { return std::make_unique<LegHold>(std::move(model)); }

}  // namespace

HOPSLOPE_CONTROLLER_PLUGIN((hopslope::ControllerInfo{
    "leg_hold", "example plugin: holds the leg at leg_hold.target_deg in flight (a damped servo), nothing in stance",
    &make_leg_hold, kOptions}))
