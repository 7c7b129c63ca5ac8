// Core-model runs as lanes of one CoreBatch, each with its own compensator (see
// sweep_core_lanes.hpp). The per-lane bookkeeping is run_scenario()'s, in the same order;
// its quiet samples go through the SIMD passes below, which call the objects' own
// per-sample functions (hopslope/detail/*_lane.hpp) on vector lanes.
// The passes run inside target-specific wrappers with `flatten` (as core_batch.cpp's), and
// the per-sample templates return vectors by value inside them.
#pragma GCC diagnostic ignored "-Wpsabi"
#include "hopslope/sweep_core_lanes.hpp"

#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>

#include <type_traits>

#include "hopslope/core_contact.hpp"
#include "hopslope/detail/leg_atan2.hpp"
#include "hopslope/detail/simd_lanes.hpp"

namespace hopslope {

namespace {
// Appends the bytes of each value: equal keys are equal values bit for bit (+0 and -0
// differ, as they may in the kernel).
template <class... T>
void put_bytes(std::string& key, const T&... v) {
  (key.append(reinterpret_cast<const char*>(&v), sizeof v), ...);
}
void put_vec(std::string& key, const Vec3& v) { put_bytes(key, x_of(v), y_of(v), z_of(v)); }
}  // namespace

std::string core_model_key(const CoreModel& m) {
  // Every field of CoreModel, in order; the asserts fail when a field is added, so that
  // a new field cannot be left out of the key (two lanes that differ in it would share a
  // batch, and one of them would run on the other's model).
  static_assert(sizeof(HopperDef) == 7 * sizeof(double), "a HopperDef field was added: add it below");
  static_assert(sizeof(Slope) == 2 * sizeof(double) + 3 * sizeof(Vec3), "a Slope field was added: add it below");
  static_assert(sizeof(CoreModel) == sizeof(HopperDef) + sizeof(Slope) + 5 * sizeof(double),
                "a CoreModel field was added: add it below");
  std::string key;
  key.reserve(sizeof(CoreModel));
  const HopperDef& h = m.hopper;
  put_bytes(key, h.body_mass_kg, h.foot_mass_kg, h.body_radius_m, h.foot_radius_m, h.spring_k_N_per_m,
            h.rest_length_m, h.max_force_N);
  put_bytes(key, m.slope.phi_rad, m.slope.heading_rad);
  put_vec(key, m.slope.normal);
  put_vec(key, m.slope.tangent);
  put_vec(key, m.slope.across);
  put_bytes(key, m.dt_s, m.gravity_m_s2, m.mu_static, m.mu_kinetic, static_cast<int>(m.integrator));
  return key;
}

std::string core_model_key(const Model& m) { return core_model_key(make_core_model(m)); }

namespace {

struct LaneRun {
  const Scenario* sc = nullptr;
  std::unique_ptr<Engine> engine;  // the core engine of this scenario: its settings, its fault()
  std::optional<Compensator> comp;
  std::optional<MetricsAccumulator> metrics;
  std::optional<HealthMonitor> health;
  CoreState start;
  Observation obs;
  std::optional<SensingLayer> sensing;  // only when a knob acts, as in run_model()
  Observation seen;                     // what the compensator sees through it
  Actuation act{};
  long long steps = 0;
  bool live = false;
  // The quiet passes (below): whether this lane takes part, and what write_metrics() gives
  // its objects with the arrays' fields (whether the arrays hold samples the objects have
  // not seen is the flags' m_dirty and dirty).
  bool quiet_capable = false;
  bool comp_capable = false;
  Observation prev;  // the observation before the sample
  long long prev_sample = 0;
};

// run_scenario()'s ending: status, metrics to the last healthy sample, telemetry, health.
void finish_lane(LaneRun& L, RunResult& r) {
  r.engine = "core";
  r.scenario = *L.sc;
  r.settings = L.engine->settings();
  const HealthMonitor& h = *L.health;
  if (h.status() != RunStatus::ok) {
    r.status = h.status();
    r.status_sample = h.failed_sample();
    r.status_time_s = h.failed_time_s();
    r.status_reason = h.reason();
  }
  r.metrics = L.metrics->finish(r.status == RunStatus::ok ? L.obs : h.last_healthy());
  r.control = L.comp->telemetry();
  r.energy_allowance_J = h.energy_allowance_J();
  r.max_energy_excess_J = h.max_energy_excess_J();
  r.max_penetration_m = h.max_penetration_m();
  r.penetration_limit_m = h.penetration_limit_m();
  L.live = false;
}

// ---- Quiet samples as SIMD lanes. ----
// Most samples of most lanes are quiet: the compensator's tick has no hop-cycle event and
// opens no stance window, and after the step the health check passes and the metrics' hop
// cycle has no event, no skip is in progress and no first contact foot is recorded. Two
// passes compute such samples for every lane at once: the command before the step, and
// the checks and accumulators after it. The second calls the objects' own per-sample
// functions (lanes::contact_lanes, health_sample, hop_cycle_quiet, metrics_sample) on
// vectors, with the planar state's y components +0 (as the objects see them), and says
// which lanes were quiet. Every other lane's sample goes to the objects themselves, which
// are brought up to date from the arrays first (lanes::scatter_lane) and read back after
// (lanes::gather_lane). tests/sweep_core_lanes_test.cpp compares whole run JSONs of lanes
// and single runs over a range of models and modes.

using lanes::ArrayRefs;

// Arrays, one entry per lane, padded as the batch's, of each field of a lane-state struct
// S (masks 0 or ~0).
template <template <class> class S>
class LaneStore {
 public:
  explicit LaneStore(std::size_t padded) {
    std::size_t doubles = 0, masks = 0;
    S<ArrayRefs>::fields(
        [&](auto& p) {
          if constexpr (std::is_same_v<std::remove_reference_t<decltype(p)>, double*>) ++doubles;
          else ++masks;
        },
        refs_);
    d_.assign(doubles, LaneArray<double>(padded, 0.0));
    m_.assign(masks, LaneArray<long long>(padded, 0));
    doubles = masks = 0;
    S<ArrayRefs>::fields(
        [&](auto& p) {
          if constexpr (std::is_same_v<std::remove_reference_t<decltype(p)>, double*>) p = d_[doubles++].data();
          else p = m_[masks++].data();
        },
        refs_);
  }
  const S<ArrayRefs>& at() const { return refs_; }

 private:
  std::vector<LaneArray<double>> d_;
  std::vector<LaneArray<long long>> m_;
  S<ArrayRefs> refs_{};
};

// The state before the sample (the state after it is the batch's own: CoreBatch::View).
template <class O>
struct PrevLane {
  typename O::V bpx, bpz, bvx, bvz, fpx, fpz, fvx, fvz;
  typename O::M stance;
  template <class F, class... S>
  static void fields(F&& f, S&&... s) {
    (f(s.bpx...), f(s.bpz...), f(s.bvx...), f(s.bvz...), f(s.fpx...), f(s.fpz...), f(s.fvx...), f(s.fvz...),
     f(s.stance...));
  }
};
// The driver's own per-lane flags, and the one per-lane constant of the metrics' hop cycle.
template <class O>
struct LaneFlags {
  typename O::M run_live;  // the lane is running
  typename O::M live;      // ... and the after pass takes part (quiet_capable)
  typename O::M plain;     // ... with no sensing layer
  typename O::M quiet;     // written: the after pass computed the lane's sample
  typename O::M m_dirty;   // the arrays hold metrics and checks its objects lack
  typename O::V tan_fall;  // the metrics' hop cycle's tan(fall_tilt)
  typename O::V ay;        // the actuation's y (its x and z are the batch's)
  template <class F, class... S>
  static void fields(F&& f, S&&... s) {
    (f(s.run_live...), f(s.live...), f(s.plain...), f(s.quiet...), f(s.m_dirty...), f(s.tan_fall...), f(s.ay...));
  }
};

// What the after pass reads and writes.
struct AfterArrays {
  explicit AfterArrays(std::size_t padded)
      : prev(padded), flags(padded), health(padded), cycle(padded), metrics(padded) {}
  LaneStore<PrevLane> prev;
  LaneStore<LaneFlags> flags;
  LaneStore<lanes::HealthLane> health;
  LaneStore<lanes::HopCycleLane> cycle;  // the metrics' hop cycle
  LaneStore<lanes::MetricsLane> metrics;
};
// What every lane of the batch shares.
struct AfterFrame {
  lanes::SlopeFrame<double> slope;  // the model's (core_contact_report())
  double foot_radius_m, body_radius_m;
  lanes::HealthFrame health;
  lanes::HopCycleFrame<double> cycle;  // the metrics' hop cycle
  double cycle_phi_rad;                // its slope's angle (LegTilt::exact())
  lanes::MetricsFrame metrics;
};

long long mask_of(bool b) { return b ? ~0LL : 0LL; }

template <class O>
[[gnu::always_inline]] inline void ld(typename O::V& v, const double* a, std::size_t i) {
  lanes::load_at<O>(v, a, i);
}
template <class O>
[[gnu::always_inline]] inline void ldm(typename O::M& m, const long long* a, std::size_t i) {
  lanes::load_at<O>(m, a, i);
}
template <class O>
[[gnu::always_inline]] inline void st(double* a, std::size_t i, const typename O::M& m, const typename O::V& v) {
  lanes::store_where<O>(a, i, m, v);
}
template <class O>
[[gnu::always_inline]] inline void stv(double* a, std::size_t i, const typename O::V& v) {
  if constexpr (O::width == 1) a[i] = v;
  else std::memcpy(a + i, &v, sizeof v);
}
template <class O>
[[gnu::always_inline]] inline void stm(long long* a, std::size_t i, const typename O::M& m) {
  if constexpr (O::width == 1) a[i] = m ? ~0LL : 0LL;
  else std::memcpy(a + i, &m, sizeof m);
}
// The batch's state after the sample as the objects see it (y components +0).
template <class O>
[[gnu::always_inline]] inline lanes::HopperLane<O> state_after(const CoreBatch::View& v, std::size_t i) {
  typename O::V bpx, bpz, bvx, bvz, fpx, fpz, fvx, fvz;
  ld<O>(bpx, v.bpx, i), ld<O>(bpz, v.bpz, i), ld<O>(bvx, v.bvx, i), ld<O>(bvz, v.bvz, i);
  ld<O>(fpx, v.fpx, i), ld<O>(fpz, v.fpz, i), ld<O>(fvx, v.fvx, i), ld<O>(fvz, v.fvz, i);
  const typename O::V zero{};
  return {bpx, zero, bpz, bvx, zero, bvz, fpx, zero, fpz, fvx, zero, fvz};
}
template <class O>
[[gnu::always_inline]] inline lanes::HopperLane<O> state_of(const PrevLane<O>& p) {
  const typename O::V zero{};
  return {p.bpx, zero, p.bpz, p.bvx, zero, p.bvz, p.fpx, zero, p.fpz, p.fvx, zero, p.fvz};
}

// The driver's per-lane flags of the command pass, and what its first half hands its second.
template <class O>
struct CommandFlags {
  typename O::M live;   // the pass takes the lane's tick (a capable compensator, started)
  typename O::M none;   // mode none: no tick at all
  typename O::M quiet;  // written: the pass computed the lane's tick
  typename O::M dirty;  // the arrays hold compensator state its object lacks
  typename O::M ok, fly;
  typename O::V t_rem, angle;
  template <class F, class... S>
  static void fields(F&& f, S&&... s) {
    (f(s.live...), f(s.none...), f(s.quiet...), f(s.dirty...), f(s.ok...), f(s.fly...), f(s.t_rem...),
     f(s.angle...));
  }
};
struct CommandArrays {
  explicit CommandArrays(std::size_t padded) : flags(padded), frame(padded), comp(padded), cycle(padded) {}
  LaneStore<CommandFlags> flags;
  LaneStore<lanes::CompensatorFrame> frame;
  LaneStore<lanes::CompensatorLane> comp;
  LaneStore<lanes::HopCycleLane> cycle;  // the compensator's hop cycle
};

// ---- The command: Compensator::update() of a quiet tick. ----
// In two halves, each a loop over the vectors (command_all() below): the first ends with the
// flight time and the leg angle, the second starts from them. Each half's chain of divides
// and square roots is then short enough for the CPU to overlap several vectors' chains.
template <class O, int kHalf>
inline void command_group(const CoreBatch::View& view, const CommandArrays& a, const LaneFlags<ArrayRefs>& flags,
                          double time_s, std::size_t i, bool& attention) {
  using V = typename O::V;
  using M = typename O::M;
  const V zero = O::splat(0.0);
  const V t = O::splat(time_s);
  const lanes::HopperLane<O> s = state_after<O>(view, i);
  M contact;
  ldm<O>(contact, view.stance, i);
  const lanes::CompensatorFrame<O> cf = lanes::load_lanes<lanes::CompensatorFrame, O>(a.frame.at(), i);
  CommandFlags<O> fl = lanes::load_lanes<CommandFlags, O>(a.flags.at(), i);
  if constexpr (kHalf == 1) {
    // The compensator's hop cycle (no body contact given): no event, no fall.
    const lanes::HopCycleLane<O> cy = lanes::load_lanes<lanes::HopCycleLane, O>(a.cycle.at(), i);
    fl.ok = O::mand(fl.live, lanes::hop_cycle_quiet<O>(cy, cf.cycle(), cf.tan_fall_tilt, s,
                                                       lanes::leg_tilt<O>(s, cf.slope()), contact, t));
    // Flight (step 1, modes step1 and both): its horizon and the leg angle (atan2_dd on
    // the lanes, as the fall-line section's angle()).
    fl.fly = O::mand(fl.ok, O::mand(O::mnot(contact), cf.flight));
    fl.t_rem = zero, fl.angle = zero;
    if (O::any(fl.fly)) {
      fl.t_rem = lanes::flight_horizon_lanes<O, true>(cf, s);
      fl.angle = leg_atan2::atan2_full<O>(s.bpx - s.fpx, s.bpz - s.fpz, fl.fly);
    }
    lanes::store_lanes<CommandFlags, O>(a.flags.at(), i, fl.live == fl.live, fl);
    return;
  }
  lanes::CompensatorLane<O> cl = lanes::load_lanes<lanes::CompensatorLane, O>(a.comp.at(), i);
  M ok = fl.ok;
  lanes::ForceLane<O> f{zero, zero, zero};
  if (O::any(fl.fly)) {
    const lanes::ForceLane<O> servo = lanes::flight_servo_lanes<O>(cf, s, cl.alpha_target_rad, fl.t_rem, fl.angle);
    f = {O::sel(fl.fly, servo.x, f.x), O::sel(fl.fly, servo.y, f.y), O::sel(fl.fly, servo.z, f.z)};
  }
  // Stance (modes damping and both): eq. (14), the pre-couple window (mode both), the
  // friction cone (its planar branch).
  const M stand = O::mand(ok, O::mand(contact, cf.stance));
  V kf = O::splat(1.0);
  M zeroed = lanes::no_lanes<O>(), scaled = zeroed;
  if (O::any(stand)) {
    // The window opens: update() (an event).
    const M opens = O::mand(O::mand(stand, cf.both), O::mand(O::mnot(cl.window_started),
                                                             t - cl.touchdown_time_s >= cl.predicted_stance_s - cf.stance_window_s));
    ok = O::mand(ok, O::mnot(opens));
    const M pre = O::mand(stand, O::mand(cf.both, cl.window_started));
    const lanes::ForceLane<O> push = lanes::stance_push_lanes<O>(cf, s, cl.pre_couple_N_m, pre);
    const V kk = lanes::cone_scale_lanes<O>(lanes::cone_terms_lanes<O, true>(cf, s, push), cf.friction_c);
    const lanes::ConeCounts<O> counts = lanes::cone_counts<O>(kk);
    kf = O::sel(stand, kk, kf);
    zeroed = O::mand(stand, counts.zeroed);
    scaled = O::mand(stand, counts.scaled);
    f = {O::sel(stand, kk * push.x, f.x), O::sel(stand, kk * push.y, f.y), O::sel(stand, kk * push.z, f.z)};
  }
  const M clip = lanes::limit_lanes<O>(cf, f, O::mor(fl.fly, stand));
  // Mode none: no command, no tick at all. A command that is not finite: update() (and
  // check_command()).
  ok = O::mand(ok, ((f.x - f.x) + (f.y - f.y)) + (f.z - f.z) == 0.0);
  ok = O::mor(ok, fl.none);
  stm<O>(a.flags.at().quiet, i, ok);
  stm<O>(a.flags.at().dirty, i, O::mor(fl.dirty, ok));
  // A running lane whose command update() computes.
  M run_live;
  ldm<O>(run_live, flags.run_live, i);
  if (O::any(O::mand(run_live, O::mnot(ok)))) attention = true;
  st<O>(view.actx, i, ok, f.x);
  st<O>(flags.ay, i, ok, f.y);
  st<O>(view.actz, i, ok, f.z);
  const V one = O::splat(1.0);
  cl.stance_ticks = O::sel(stand, cl.stance_ticks + one, cl.stance_ticks);
  cl.cone_zeroed_ticks = O::sel(zeroed, cl.cone_zeroed_ticks + one, cl.cone_zeroed_ticks);
  cl.cone_scaled_ticks = O::sel(scaled, cl.cone_scaled_ticks + one, cl.cone_scaled_ticks);
  cl.friction_scale = O::sel(stand, kf, cl.friction_scale);
  cl.force_limited_ticks = O::sel(clip, cl.force_limited_ticks + one, cl.force_limited_ticks);
  lanes::store_lanes<lanes::CompensatorLane, O>(a.comp.at(), i, ok, cl);
}

// ---- After the step: HealthMonitor::check() that passes, MetricsAccumulator::add() without an event. ----
template <class O>
inline void after_group(const CoreBatch::View& view, const AfterFrame& k, const AfterArrays& a, double time_s,
                        std::size_t i, bool& attention) {
  using V = typename O::V;
  using M = typename O::M;
  const V t = O::splat(time_s);
  const lanes::HopperLane<O> s = state_after<O>(view, i);
  M contact;
  ldm<O>(contact, view.stance, i);
  V ax, az;
  ld<O>(ax, view.actx, i), ld<O>(az, view.actz, i);
  const LaneFlags<O> fl = lanes::load_lanes<LaneFlags, O>(a.flags.at(), i);
  const lanes::HopperLane<O> prev = state_of<O>(lanes::load_lanes<PrevLane, O>(a.prev.at(), i));

  // core_contact_report(), HealthMonitor::check(), the metrics' HopCycle::update().
  const lanes::ContactLane<O> c = lanes::contact_lanes<O>(k.slope, k.foot_radius_m, k.body_radius_m, s);
  lanes::HealthLane<O> h = lanes::load_lanes<lanes::HealthLane, O>(a.health.at(), i);
  const lanes::HealthSample<O> hs = lanes::health_sample<O>(k.health, h, s, prev, ax, fl.ay, az, t, c.penetration_m);
  const lanes::HopCycleLane<O> cy = lanes::load_lanes<lanes::HopCycleLane, O>(a.cycle.at(), i);
  const lanes::TiltLane<O> tilt = lanes::leg_tilt<O>(s, k.cycle.slope);
  M ok = O::mand(O::mand(fl.live, lanes::health_passes<O>(k.health, h, hs)),
                 O::mand(lanes::hop_cycle_quiet<O>(cy, k.cycle, fl.tan_fall, s, tilt, contact, t),
                         O::mnot(c.body_touched)));
  lanes::health_record<O>(h, hs);

  // MetricsAccumulator::add(): the largest tilt's exact angle in the plane (atan2_dd on
  // the lanes, as LegTilt::exact() computes it); a leg out of the plane goes to add().
  lanes::MetricsLane<O> m = lanes::load_lanes<lanes::MetricsLane, O>(a.metrics.at(), i);
  const double phi = k.cycle_phi_rad;
  const lanes::MetricsSample<O> ms = lanes::metrics_sample<O>(
      m, k.metrics, s, prev, ax, fl.ay, az, c.penetration_m, cy.in_contact, contact, tilt, [&](const M& need) {
        const V angle = leg_atan2::atan2_full<O>(tilt.dx, tilt.dz, need);
        return std::pair<V, M>{O::abs(angle + phi), O::mand(tilt.w == 0.0, tilt.dy == 0.0)};
      });
  ok = O::mand(ok, ms.quiet);

  stm<O>(a.flags.at().quiet, i, ok);
  stm<O>(a.flags.at().m_dirty, i, O::mor(fl.m_dirty, ok));
  // A running lane whose sample check() and add() take, or whose sensing layer senses.
  if (O::any(O::mand(fl.run_live, O::mnot(O::mand(ok, fl.plain))))) attention = true;
  lanes::store_lanes<lanes::HealthLane, O>(a.health.at(), i, ok, h);
  lanes::store_lanes<lanes::MetricsLane, O>(a.metrics.at(), i, ok, m);
}
// Both passes over the vectors that hold the batch's `lanes` lanes (not its padding), on
// one instruction set.
// Each returns whether a running lane needs the objects (the loops of run_core_lanes()
// below then look at every lane; otherwise at none).
template <class O>
inline bool command_all(const CoreBatch::View& v, std::size_t lanes, const CommandArrays& a,
                        const LaneFlags<ArrayRefs>& f, double t) {
  bool attention = false;
  for (std::size_t i = 0; i < lanes; i += O::width) command_group<O, 1>(v, a, f, t, i, attention);
  for (std::size_t i = 0; i < lanes; i += O::width) command_group<O, 2>(v, a, f, t, i, attention);
  return attention;
}
template <class O>
inline bool after_all(const CoreBatch::View& v, std::size_t lanes, const AfterFrame& k, const AfterArrays& a,
                      double t) {
  bool attention = false;
  for (std::size_t i = 0; i < lanes; i += O::width) after_group<O>(v, k, a, t, i, attention);
  return attention;
}
struct QuietPasses {
  bool (*command)(const CoreBatch::View&, std::size_t, const CommandArrays&, const LaneFlags<ArrayRefs>&, double);
  bool (*after)(const CoreBatch::View&, std::size_t, const AfterFrame&, const AfterArrays&, double);
};
#define HOPSLOPE_PASSES(name, ops, ...)                                                                        \
  __VA_ARGS__ bool command_##name(const CoreBatch::View& v, std::size_t n, const CommandArrays& c,            \
                                  const LaneFlags<ArrayRefs>& f, double t) {                                   \
    return command_all<ops>(v, n, c, f, t);                                                                    \
  }                                                                                                            \
  __VA_ARGS__ bool after_##name(const CoreBatch::View& v, std::size_t n, const AfterFrame& k,                  \
                                const AfterArrays& a, double t) {                                              \
    return after_all<ops>(v, n, k, a, t);                                                                      \
  }
HOPSLOPE_PASSES(scalar, lanes::ScalarOps, [[gnu::flatten]])
HOPSLOPE_PASSES(sse2, simd_lanes::Sse2Ops, [[gnu::flatten]])
HOPSLOPE_PASSES(avx2, simd_lanes::Avx2Ops, [[gnu::target("avx2,fma"), gnu::flatten]])
HOPSLOPE_PASSES(avx512, simd_lanes::Avx512Ops, [[gnu::target(HOPSLOPE_AVX512_TARGET), gnu::flatten]])
#undef HOPSLOPE_PASSES

QuietPasses quiet_passes(SimdIsa isa) {
  switch (isa) {
    case SimdIsa::avx512: return {&command_avx512, &after_avx512};
    case SimdIsa::avx2: return {&command_avx2, &after_avx2};
    case SimdIsa::sse2: return {&command_sse2, &after_sse2};
    default: return {&command_scalar, &after_scalar};
  }
}

// The metrics' and health's objects into lane i of the arrays, and back (the metrics'
// hop cycle is only read: a quiet sample does not change it).
void read_metrics(const LaneRun& L, const AfterArrays& a, std::size_t i) {
  lanes::gather_lane(a.metrics.at(), i, L.metrics->lane());
  lanes::gather_lane(a.cycle.at(), i, L.metrics->cycle().lane());
  lanes::gather_lane(a.health.at(), i, L.health->lane());
}
void write_metrics(const AfterArrays& a, std::size_t i, LaneRun& L) {
  lanes::scatter_lane(a.metrics.at(), i, L.metrics->lane());
  L.metrics->set_last_observation(L.prev);
  lanes::scatter_lane(a.health.at(), i, L.health->lane());
  L.health->set_last_healthy(L.prev, L.prev_sample);
}
// The compensator and its hop cycle into lane i of the arrays, and back (the cycle is
// only read: a quiet tick does not change it). A tick before the first is update()'s (it
// plans the first flight).
void read_comp(const Compensator& c, bool capable, const CommandArrays& a, std::size_t i) {
  lanes::gather_lane(a.comp.at(), i, c.lane());
  lanes::gather_lane(a.cycle.at(), i, c.cycle().lane());
  a.flags.at().live[i] = mask_of(capable && c.started());
}
void write_comp(const CommandArrays& a, std::size_t i, Compensator& c) { lanes::scatter_lane(a.comp.at(), i, c.lane()); }

}  // namespace
std::vector<RunResult> run_core_lanes(const std::vector<ModelPtr>& lanes, const std::atomic<int>* stop, SimdIsa isa,
                                      CoreLaneStats* stats) {
  std::vector<RunResult> results(lanes.size());
  if (lanes.empty()) return results;
  for (const ModelPtr& m : lanes) {
    if (m->scenario().controller != "paper")
      throw ParamError("controller", "run_core_lanes: only the paper controller runs as a lane (got '" + m->scenario().controller + "')");
    if (!core_lane_capable(m->scenario())) throw ParamError("mu_sigma", "run_core_lanes: friction that varies per touchdown cannot run as a lane");
  }
  // One batch runs one CoreModel: every lane's must equal the first's, bit for bit.
  const CoreModel model = make_core_model(*lanes.front());
  const std::string key = core_model_key(model);
  for (const ModelPtr& m : lanes)
    if (core_model_key(*m) != key) throw ParamError("lanes", "the scenarios of one core batch must share one model");
  const SimdIsa pass_isa = isa == SimdIsa::best ? best_simd_isa() : isa;
  if (!simd_isa_supported(pass_isa)) throw ParamError("isa", std::string(to_string(pass_isa)) + " is not supported here");
  const QuietPasses passes = quiet_passes(pass_isa);
  CoreBatch batch(model, lanes.size());
  const CoreBatch::View view = batch.view();
  CommandArrays ca(view.padded);
  const CommandFlags<ArrayRefs>& cflags = ca.flags.at();
  AfterArrays a(view.padded);
  const LaneFlags<ArrayRefs>& flags = a.flags.at();
  const PrevLane<ArrayRefs>& prev = a.prev.at();
  std::vector<LaneRun> run(lanes.size());
  std::size_t live = 0;
  long long longest = 0;
  for (std::size_t i = 0; i < lanes.size(); ++i) {
    LaneRun& L = run[i];
    // Everything of a lane is built from its one compiled model (validated once, by
    // whoever compiled it).
    const ModelPtr& lm = lanes[i];
    L.sc = &lm->scenario();
    L.engine = create_engine("core", lm);
    L.comp.emplace(lm);
    L.start = make_core_state(*lm);
    L.obs = {L.start.time_s, L.start.s, L.start.phase};
    if (L.sc->sensing.active()) {
      L.sensing.emplace(L.sc->sensing, L.sc->sim.dt_s);
      L.seen = L.sensing->sense(0, L.obs);
    }
    L.metrics.emplace(lm, L.obs);
    L.health.emplace(lm, L.obs);
    L.steps = lm->samples();
    batch.set_state(i, L.start);
    L.live = true;
    if (L.health->status() != RunStatus::ok || L.steps <= 0) {
      finish_lane(L, results[i]);
      continue;
    }
    ++live;
    flags.run_live[i] = ~0LL;
    flags.plain[i] = mask_of(!L.sensing);
    longest = std::max(longest, L.steps);
    // The passes take planar slopes (the lanes' y components are then +0, which they rely
    // on), lanes that start at sample 0 (their time is the batch's sample count times dt)
    // and a core engine without a fault (it never has one).
    const MetricsAccumulator& m = *L.metrics;
    L.quiet_capable = model.slope.planar() && m.slope().planar() && m.cycle().def().slope.planar() &&
                      L.start.sample == 0 && L.engine->fault().empty();
    L.comp_capable = L.quiet_capable && !L.sensing && L.comp->lane_capable();
    flags.live[i] = mask_of(L.quiet_capable);
    flags.tan_fall[i] = m.cycle().tan_fall_tilt();
    read_metrics(L, a, i);
    lanes::gather_lane(ca.frame.at(), i, L.comp->frame());
    cflags.none[i] = mask_of(L.comp->def().mode == ControlMode::none && L.comp_capable);
    read_comp(*L.comp, L.comp_capable, ca, i);
  }
  AfterFrame k{};
  {
    const MetricsAccumulator& m0 = *run.front().metrics;
    k = {lanes::slope_frame(model.slope), model.hopper.foot_radius_m, model.hopper.body_radius_m,
         run.front().health->frame(), m0.cycle().frame(), m0.cycle().def().slope.phi_rad, m0.frame()};
  }
  const auto observe = [&](std::size_t i) {
    const CoreState st = batch.state(i);
    return Observation{st.time_s, st.s, st.phase};
  };
  // The observation at sample n - 1, from the arrays of the state before the sample.
  const auto observe_prev = [&](std::size_t i, long long n) {
    const HopperState s{Vec3{prev.bpx[i], 0.0, prev.bpz[i]}, Vec3{prev.bvx[i], 0.0, prev.bvz[i]},
                        Vec3{prev.fpx[i], 0.0, prev.fpz[i]}, Vec3{prev.fvx[i], 0.0, prev.fvz[i]}};
    return Observation{static_cast<double>(n - 1) * model.dt_s, s,
                       prev.stance[i] != 0 ? ContactPhase::stance : ContactPhase::flight};
  };
  // Brings lane i's objects up to the arrays; `last` is the last observation they saw.
  const auto sync = [&](std::size_t i, const Observation& last, long long last_sample) {
    LaneRun& L = run[i];
    if (flags.m_dirty[i] != 0) {
      L.prev = last;
      L.prev_sample = last_sample;
      write_metrics(a, i, L);
      flags.m_dirty[i] = 0;
    }
    if (cflags.dirty[i] != 0) {
      write_comp(ca, i, *L.comp);
      cflags.dirty[i] = 0;
    }
  };
  const auto actuation = [&](std::size_t i) { return Actuation{Vec3{view.actx[i], flags.ay[i], view.actz[i]}}; };
  long long lane_samples = 0, quiet_commands = 0, quiet_samples = 0;
  constexpr long long kStopMask = kStopCheckSamples - 1;
  const Actuation zero{};
  // A finished lane goes back to its start with no force and keeps stepping unseen: a
  // harmless, finite state (no NaN or subnormal slow paths) until the batch ends.
  // The earliest sample at which a running lane ends.
  const auto first_end = [&] {
    long long e = std::numeric_limits<long long>::max();
    for (const LaneRun& L : run)
      if (L.live) e = std::min(e, L.steps);
    return e;
  };
  long long next_end = first_end();
  const auto retire = [&](std::size_t i) {
    batch.set_state(i, run[i].start);
    batch.set_actuation(i, zero);
    flags.ay[i] = 0.0;
    flags.live[i] = 0;
    cflags.live[i] = 0;
    cflags.none[i] = 0;
    flags.run_live[i] = 0;
    --live;
  };
  for (long long n = 0; live > 0 && n < longest;) {
    // The command of every lane: the quiet pass, then update() for the others (when the
    // pass found any).
    const long long live_before_command = static_cast<long long>(live);
    long long loud_commands = 0;
    bool retired = false;
    if (passes.command(view, run.size(), ca, flags, static_cast<double>(n) * model.dt_s)) {
      for (std::size_t i = 0; i < run.size(); ++i) {
        LaneRun& L = run[i];
        if (!L.live || cflags.quiet[i] != 0) continue;
        ++loud_commands;
        if (cflags.dirty[i] != 0) {
          write_comp(ca, i, *L.comp);
          cflags.dirty[i] = 0;
        }
        const Observation obs = n == 0 ? L.obs : observe(i);
        L.act = L.sensing ? L.sensing->actuate(L.comp->update(L.seen)) : L.comp->update(obs);
        if (L.comp_capable) read_comp(*L.comp, true, ca, i);
        if (!L.health->check_command(n + 1, obs.time_s, L.act)) {
          L.obs = obs;
          sync(i, obs, n);
          finish_lane(L, results[i]);
          retire(i);
          retired = true;
          continue;
        }
        view.actx[i] = x_of(L.act.force_on_body_N);
        flags.ay[i] = y_of(L.act.force_on_body_N);
        view.actz[i] = z_of(L.act.force_on_body_N);
      }
    }
    quiet_commands += live_before_command - loud_commands;
    if (retired) next_end = first_end();
    if (live == 0) break;
    const std::size_t bytes = view.padded * sizeof(double);
    std::memcpy(prev.bpx, view.bpx, bytes), std::memcpy(prev.bpz, view.bpz, bytes);
    std::memcpy(prev.bvx, view.bvx, bytes), std::memcpy(prev.bvz, view.bvz, bytes);
    std::memcpy(prev.fpx, view.fpx, bytes), std::memcpy(prev.fpz, view.fpz, bytes);
    std::memcpy(prev.fvx, view.fvx, bytes), std::memcpy(prev.fvz, view.fvz, bytes);
    std::memcpy(prev.stance, view.stance, view.padded * sizeof(long long));
    batch.run(1, 1, isa);
    ++n;
    const bool check_stop = (n & kStopMask) == 0 && stop != nullptr && stop->load(std::memory_order_relaxed) != 0;
    // The checks and the metrics of every lane: the quiet pass, then check() and add()
    // for the others, the sensing layers, the lanes' ends and an interruption. The pass
    // counts a quiet sample in the lane's metrics (msteps) and marks its arrays dirty.
    const bool attention = passes.after(view, run.size(), k, a, static_cast<double>(n) * model.dt_s);
    const long long live_before_after = static_cast<long long>(live);
    lane_samples += live_before_after;
    long long loud_samples = 0;
    if (attention || check_stop || n >= next_end) {
      retired = false;
      for (std::size_t i = 0; i < run.size(); ++i) {
        LaneRun& L = run[i];
        if (!L.live) continue;
        bool end = false;
        if (flags.quiet[i] == 0 || L.sensing) {
          const CoreState st = batch.state(i);
          L.obs = {st.time_s, st.s, st.phase};
          if (L.sensing) L.seen = L.sensing->sense(n, L.obs);
          if (flags.quiet[i] == 0) {
            ++loud_samples;
            if (flags.m_dirty[i] != 0) sync(i, observe_prev(i, n), n - 1);
            const ContactReport contact = core_contact_report(model, st);
            const Actuation act = actuation(i);
            end = !L.health->check(n, L.obs, contact, act, *L.engine);
            if (!end) end = !L.metrics->add(L.obs, contact, act);
            if (L.quiet_capable) read_metrics(L, a, i);
          }
        }
        if (!end && check_stop) {  // run_loop checks the stop flag before its loop condition
          L.obs = observe(i);
          sync(i, L.obs, n);
          L.health->interrupt(n, L.obs.time_s);
          end = true;
        }
        if (!end && n >= L.steps) end = true;
        if (end) {
          L.obs = observe(i);
          sync(i, L.obs, n);
          finish_lane(L, results[i]);
          retire(i);
          retired = true;
        }
      }
      if (retired) next_end = first_end();
    }
    quiet_samples += live_before_after - loud_samples;
  }
  if (stats != nullptr) {
    stats->lane_samples += lane_samples;
    stats->quiet_commands += quiet_commands;
    stats->quiet_samples += quiet_samples;
  }
  return results;
}

}  // namespace hopslope
