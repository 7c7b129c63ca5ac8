// The Raibert-style baseline controller (raibert.hpp; the law and its derivation are in
// docs/controllers.md, "The Raibert-style baseline").
#include "hopslope/controllers/raibert.hpp"

#include <algorithm>
#include <array>
#include <limits>
#include <cmath>
#include <memory>
#include <numbers>
#include <utility>

#include "hopslope/atan2.hpp"
#include "hopslope/engine_options.hpp"
#include "hopslope/hop_cycle.hpp"

namespace hopslope {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The option table: one row per setting (docs/controllers.md gives the reason for each
// default).
constexpr std::array<OptionSpec, 9> kOptions{{
    {"rate_hz", 0.0, 0.0, 1e6, OptionType::number, "Hz", "control rate; 0: every sample (zero-order hold otherwise)"},
    {"servo_bandwidth_rad_s", 40.0, 0.0, 1e4, OptionType::number, "rad/s",
     "natural frequency of the flight leg-angle servo", true},
    {"servo_damping", 1.0, 0.0, 10.0, OptionType::number, "", "damping ratio of the flight leg-angle servo", true},
    {"velocity_gain", 1.0, 0.0, 2.0, OptionType::number, "",
     "foot-placement gain as a fraction of the deadbeat gain of the stance map; 0: neutral point only"},
    {"target_velocity_m_s", 0.0, -10.0, 10.0, OptionType::number, "m/s",
     "desired horizontal velocity along the fall line (+ uphill)"},
    {"max_lean_deg", 20.0, 0.0, 80.0, OptionType::number, "deg",
     "largest touchdown lean from the vertical the placement may ask", true},
    {"assumed_mu", 0.6, 0.0, 10.0, OptionType::number, "",
     "friction coefficient the placement's friction band assumes"},
    {"friction_use", 0.99, 0.0, 1.0, OptionType::number, "",
     "fraction of the assumed friction cone the touchdown leg may use", true},
    {"apex_height_m", 0.0, 0.0, 10.0, OptionType::number, "m",
     "hop height servo (thrust along the leg in stance): desired apex of the body above the slope; 0: off"},
}};

// One vertical section of the hopper: (horizontal coordinate, z) of the leg d = r_b − r_f
// and of its rate.
struct Section {
  Vec2 d = Vec2::Zero();
  Vec2 dd = Vec2::Zero();
  double angle() const { return atan2_dd(x_of(d), z_of(d)); }
  double rate() const { return cross(d, dd) / d.dot(d); }
};

// The leg-angle servo in one section: a PD on the angle with the leg's inertia about the
// centre of mass, I = mu·|d|², realised as the force pair across the leg (the hip couple
// tau = |d|·P_perp).
Vec2 servo_force(const Section& s, double target_rad, double mu_kg, double wn, double zeta) {
  const double len2 = s.d.dot(s.d);
  const double couple = mu_kg * len2 * (wn * wn * (target_rad - s.angle()) - 2.0 * zeta * wn * s.rate());
  return (couple / std::sqrt(len2)) * leg_normal(s.d);
}

HopCycleDef believed_cycle_def(const Model& m) {
  HopCycleDef d = hop_cycle_def(m.scenario());
  const HopperDef& h = m.believed_hopper();
  d.bounce_max_s = 0.25 * std::numbers::pi * std::sqrt(h.body_mass_kg / h.spring_k_N_per_m);
  d.slope = m.believed_slope();
  return d;
}

class RaibertController final : public Controller {
 public:
  explicit RaibertController(ModelPtr model)
      : model_(std::move(model)),
        options_("raibert", kOptions, *model_),
        hopper_(model_->believed_hopper()),
        slope_(model_->believed_slope()),
        gravity_m_s2_(model_->gravity_m_s2()),
        three_d_(model_->three_d()),
        cycle_(believed_cycle_def(*model_)) {
    rate_hz_ = options_.number("rate_hz");
    wn_ = options_.number("servo_bandwidth_rad_s");
    zeta_ = options_.number("servo_damping");
    gain_fraction_ = options_.number("velocity_gain");
    v_desired_ = options_.number("target_velocity_m_s");
    const double max_lean = deg_to_rad(options_.number("max_lean_deg"));
    const double c = options_.number("friction_use") * options_.number("assumed_mu");
    band_along_ = raibert_friction_band(slope_.phi_rad, c, max_lean);
    band_across_ = raibert_friction_band(0.0, c, max_lean);  // the slope is level across its fall line
    apex_target_m_ = options_.number("apex_height_m");
    mu_kg_ = reduced_mass_kg(hopper_);
    mass_kg_ = hopper_.body_mass_kg + hopper_.foot_mass_kg;
    tan_phi_ = std::tan(slope_.phi_rad);
  }

  double rate_hz() const override { return rate_hz_; }

  Actuation command(const Observation& obs) override {
    const bool first = !started_;
    started_ = true;
    const HopEvent event = cycle_.update(obs);
    const HopperState& s = obs.state;
    if (event == HopEvent::touchdown) {
      max_compression_m_ = 0.0;
    } else if (event == HopEvent::liftoff) {
      begin_flight(obs);
    }
    if (first && !cycle_.in_contact()) begin_flight(obs);
    Vec3 force = Vec3::Zero();
    if (!cycle_.in_contact()) {
      // The body's height above the slope, for the hop height servo.
      const double h = z_of(s.body_pos_m) - tan_phi_ * slope_.along_h(s.body_pos_m);
      apex_now_m_ = std::max(apex_now_m_, h);
      last_apex_m_ = apex_now_m_;
      force = flight_force(obs);
    } else if (apex_target_m_ > 0.0 && cycle_.in_stance()) {
      force = thrust_force(s);
    }
    return limit(force);
  }

  std::vector<ControllerValue> telemetry() const override {
    return {
        {"flights", static_cast<double>(flights_), true, "1"},
        {"touchdown_target_deg", rad_to_deg(target_rad_), false, "deg"},
        {"neutral_angle_deg", rad_to_deg(neutral_rad_), false, "deg"},
        {"placement_velocity_m_s", placement_v_m_s_, false, "m/s"},
        {"predicted_touchdown_speed_m_s", touchdown_speed_m_s_, false, "m/s"},
        {"predicted_stance_s", coeff_.stance_s, false, "s"},
        {"neutral_coefficient_s", coeff_.neutral_s, false, "s"},
        {"deadbeat_gain_s", coeff_.deadbeat_s, false, "s"},
        {"band_clipped_ticks", static_cast<double>(clipped_ticks_), true, "1"},
        {"force_limited_ticks", static_cast<double>(force_limited_ticks_), true, "1"},
        {"thrust_ticks", static_cast<double>(thrust_ticks_), true, "1"},
        {"last_apex_m", last_apex_m_, false, "m"},
    };
  }

  std::vector<EngineSetting> settings() const override { return options_.settings(); }

 private:
  Actuation limit(Vec3 force) {
    const double n = force.norm();
    if (n > hopper_.max_force_N) {
      force *= hopper_.max_force_N / n;
      ++force_limited_ticks_;
    }
    return {force};
  }

  // A flight begins (the start in flight, or a liftoff): predict the touchdown speed from
  // the ballistic arc of the centre of mass to the slope (the slope decides how far the
  // hopper falls), and from it the next stance's map and the placement's coefficients.
  void begin_flight(const Observation& obs) {
    ++flights_;
    apex_now_m_ = -kInf;
    const HopperState& s = obs.state;
    const Vec3 v = com_vel(hopper_, s);
    const double c0 = slope_.height(s.foot_pos_m) - hopper_.foot_radius_m;
    const double vn = slope_.normal.dot(v);
    const double gn = gravity_m_s2_ * z_of(slope_.normal);
    const double disc = vn * vn + 2.0 * gn * c0;
    const double t_flight = disc > 0.0 ? std::max(0.0, (vn + std::sqrt(disc)) / gn) : 0.0;
    touchdown_speed_m_s_ = std::max(gravity_m_s2_ * t_flight - z_of(v), kMinTouchdownSpeed_m_s);
    const StanceMap map = raibert_stance_map(touchdown_speed_m_s_, hopper_.body_mass_kg, hopper_.spring_k_N_per_m,
                                             hopper_.rest_length_m, gravity_m_s2_);
    map_ = map;
    coeff_ = raibert_placement(map, hopper_.body_mass_kg, hopper_.foot_mass_kg);
  }

  // Flight: the touchdown angle from the centre of mass's horizontal velocity (constant in
  // flight: the actuator pair is internal), and the leg servoed to it.
  Vec3 flight_force(const Observation& obs) {
    const HopperState& s = obs.state;
    const Vec3 v = com_vel(hopper_, s);
    const double gain = gain_fraction_ * coeff_.deadbeat_s;
    const Vec3 d = s.body_pos_m - s.foot_pos_m;
    const Vec3 dd = s.body_vel_m_s - s.foot_vel_m_s;
    placement_v_m_s_ = slope_.along_h(v);
    neutral_rad_ = raibert_neutral_angle_rad(placement_v_m_s_, coeff_.neutral_s, hopper_.rest_length_m);
    // The placement law, then the friction band over the whole predicted stance.
    bool clipped = false;
    target_rad_ = raibert_stance_feasible_rad(
        raibert_touchdown_angle_rad(placement_v_m_s_, v_desired_, coeff_.neutral_s, gain, hopper_.rest_length_m,
                                    AngleBand{-kInf, kInf}),
        placement_v_m_s_, map_, hopper_.rest_length_m, band_along_, &clipped);
    const Section along{Vec2{slope_.along_h(d), z_of(d)}, Vec2{slope_.along_h(dd), z_of(dd)}};
    const Vec2 f_along = servo_force(along, target_rad_, mu_kg_, wn_, zeta_);
    if (!three_d_) {
      if (clipped) ++clipped_ticks_;
      return Vec3{x_of(f_along), 0.0, z_of(f_along)};
    }
    bool clipped_across = false;
    const double v_across = slope_.across_h(v);
    const double target_across = raibert_stance_feasible_rad(
        raibert_touchdown_angle_rad(v_across, 0.0, coeff_.neutral_s, gain, hopper_.rest_length_m, AngleBand{-kInf, kInf}),
        v_across, map_, hopper_.rest_length_m, band_across_, &clipped_across);
    if (clipped || clipped_across) ++clipped_ticks_;
    const Section across{Vec2{slope_.across_h(d), z_of(d)}, Vec2{slope_.across_h(dd), z_of(dd)}};
    const Vec2 f_across = servo_force(across, target_across, mu_kg_, wn_, zeta_);
    return slope_.from_h(x_of(f_along), x_of(f_across), z_of(f_along) + z_of(f_across));
  }

  // Stance, with the hop height servo on: while the leg extends, a thrust along it that
  // puts back the energy the last apex fell short of, M·g·(h* − h_apex), spread over the
  // extension stroke (the largest compression of this stance). Along the leg, the thrust's
  // reaction on the foot points where the spring's does: it leaves the foot's force inside
  // the friction cone where the spring's is.
  Vec3 thrust_force(const HopperState& s) {
    const Vec3 d = s.body_pos_m - s.foot_pos_m;
    const double len = d.norm();
    const double compression = hopper_.rest_length_m - len;
    max_compression_m_ = std::max(max_compression_m_, compression);
    const Vec3 dd = s.body_vel_m_s - s.foot_vel_m_s;
    if (compression <= 0.0 || d.dot(dd) <= 0.0 || !(last_apex_m_ > -kInf) || max_compression_m_ <= 0.0) {
      return Vec3::Zero();
    }
    const double energy_J = mass_kg_ * gravity_m_s2_ * (apex_target_m_ - last_apex_m_);
    if (energy_J <= 0.0) return Vec3::Zero();
    ++thrust_ticks_;
    return (energy_J / max_compression_m_ / len) * d;
  }

  static constexpr double kMinTouchdownSpeed_m_s = 0.1;  // a floor for a grazing flight's prediction

  ModelPtr model_;
  EngineOptions options_;
  const HopperDef& hopper_;
  const Slope& slope_;
  double gravity_m_s2_;
  bool three_d_;
  double rate_hz_ = 0.0, wn_ = 0.0, zeta_ = 0.0, gain_fraction_ = 0.0, v_desired_ = 0.0, apex_target_m_ = 0.0;
  AngleBand band_along_, band_across_;
  double mu_kg_ = 0.0, mass_kg_ = 0.0, tan_phi_ = 0.0;

  HopCycle cycle_;
  bool started_ = false;
  double touchdown_speed_m_s_ = 0.0;
  StanceMap map_;
  PlacementCoefficients coeff_;
  double max_compression_m_ = 0.0;
  double apex_now_m_ = -kInf;
  double last_apex_m_ = -kInf;
  // Telemetry.
  int flights_ = 0;
  double target_rad_ = 0.0, neutral_rad_ = 0.0, placement_v_m_s_ = 0.0;
  long long clipped_ticks_ = 0, force_limited_ticks_ = 0, thrust_ticks_ = 0;
};

std::unique_ptr<Controller> create_raibert(ModelPtr model) { return std::make_unique<RaibertController>(std::move(model)); }

}  // namespace

std::span<const OptionSpec> raibert_options() { return kOptions; }

double raibert_stance_time_s(double touchdown_speed_m_s, double body_mass_kg, double spring_k_N_per_m,
                             double gravity_m_s2) {
  // Compression x(t) = (g/w²)(1 − cos wt) + (V/w) sin wt; x = 0 again at
  // tan(wt/2) = −V·w/g, i.e. wt = 2(pi − atan(V·w/g)).
  const double w = std::sqrt(spring_k_N_per_m / body_mass_kg);
  return 2.0 / w * (std::numbers::pi - std::atan2(touchdown_speed_m_s * w, gravity_m_s2));
}

StanceMap raibert_stance_map(double touchdown_speed_m_s, double body_mass_kg, double spring_k_N_per_m,
                             double rest_length_m, double gravity_m_s2, int steps) {
  // y = (r, r', x1, x1', x2, x2'): the vertical bounce and the two columns of the map.
  using Y = std::array<double, 6>;
  const double k_m = spring_k_N_per_m / body_mass_kg;
  const double r_min = 0.05 * rest_length_m;  // keeps a stance that would crush the leg finite
  const auto f = [&](const Y& y) {
    const double r = std::max(y[0], r_min);
    const double a = k_m * (rest_length_m - r) / r;
    return Y{y[1], k_m * (rest_length_m - y[0]) - gravity_m_s2, y[3], a * y[2], y[5], a * y[4]};
  };
  const double t_est = raibert_stance_time_s(touchdown_speed_m_s, body_mass_kg, spring_k_N_per_m, gravity_m_s2);
  const double h = t_est / steps;
  Y y{rest_length_m, -touchdown_speed_m_s, 1.0, 0.0, 0.0, 1.0};
  double t = 0.0;
  for (int n = 0; n < 4 * steps; ++n) {
    Y k1 = f(y), k2, k3, k4, mid;
    for (int i = 0; i < 6; ++i) mid[i] = y[i] + 0.5 * h * k1[i];
    k2 = f(mid);
    for (int i = 0; i < 6; ++i) mid[i] = y[i] + 0.5 * h * k2[i];
    k3 = f(mid);
    for (int i = 0; i < 6; ++i) mid[i] = y[i] + h * k3[i];
    k4 = f(mid);
    Y next;
    for (int i = 0; i < 6; ++i) next[i] = y[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    if (t > 0.5 * t_est && next[0] >= rest_length_m) {
      // Liftoff inside this step: interpolate every component linearly to r = d0.
      const double s = (rest_length_m - y[0]) / (next[0] - y[0]);
      for (int i = 0; i < 6; ++i) y[i] += s * (next[i] - y[i]);
      t += s * h;
      return {t, y[2], y[4], y[3], y[5]};
    }
    y = next;
    t += h;
  }
  return {t, y[2], y[4], y[3], y[5]};
}

PlacementCoefficients raibert_placement(const StanceMap& map, double body_mass_kg, double foot_mass_kg) {
  const double ratio = (body_mass_kg + foot_mass_kg) / body_mass_kg;  // M/m_b
  return {map.stance_s, (map.uu - ratio) / map.ux, ratio / map.ux};
}

double raibert_neutral_angle_rad(double v_m_s, double neutral_s, double rest_length_m) {
  return -std::asin(std::clamp(v_m_s * neutral_s / rest_length_m, -1.0, 1.0));
}

AngleBand raibert_friction_band(double phi_rad, double friction_c, double max_lean_rad) {
  const double beta = std::atan(friction_c);
  AngleBand b{std::max(-phi_rad - beta, -max_lean_rad), std::min(-phi_rad + beta, max_lean_rad)};
  if (b.lo_rad > b.hi_rad) b.lo_rad = b.hi_rad = std::clamp(-phi_rad + beta, -max_lean_rad, max_lean_rad);
  return b;
}

double raibert_touchdown_angle_rad(double v_m_s, double v_desired_m_s, double neutral_s, double gain_s,
                                   double rest_length_m, AngleBand band, bool* clipped) {
  const double x_f = v_m_s * neutral_s + gain_s * (v_m_s - v_desired_m_s);
  const double a = -std::asin(std::clamp(x_f / rest_length_m, -1.0, 1.0));
  const double t = std::clamp(a, band.lo_rad, band.hi_rad);
  if (clipped != nullptr) *clipped = t != a;
  return t;
}

double raibert_stance_feasible_rad(double alpha_td, double v_m_s, const StanceMap& map, double rest_length_m,
                                   AngleBand band, bool* clipped) {
  const double lo_x = rest_length_m * std::sin(band.lo_rad), hi_x = rest_length_m * std::sin(band.hi_rad);
  double x0 = rest_length_m * std::sin(std::clamp(alpha_td, band.lo_rad, band.hi_rad));
  const double x_lo = map.xx * x0 + map.xu * v_m_s;
  if (x_lo > hi_x) x0 = (hi_x - map.xu * v_m_s) / map.xx;
  if (x_lo < lo_x) x0 = (lo_x - map.xu * v_m_s) / map.xx;
  const double a = std::asin(std::clamp(x0, lo_x, hi_x) / rest_length_m);
  if (clipped != nullptr) *clipped = a != alpha_td;
  return a;
}

const ControllerInfo& raibert_controller_info() {
  static const ControllerInfo info{
      "raibert",
      "Raibert-style baseline: foot placement from the horizontal velocity about a slope-aware neutral point "
      "(flight leg-angle servo through the hip couple), passive stance, optional hop height thrust",
      &create_raibert, kOptions};
  return info;
}

}  // namespace hopslope
