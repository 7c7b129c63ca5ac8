// Core-model runs as lanes of one CoreBatch, each with its own compensator (see
// sweep_core_lanes.hpp). The per-lane bookkeeping is run_scenario()'s, in the same order;
// its quiet samples go through the SIMD passes below.
//
// Keeping the passes right: they repeat, operation for operation, Compensator::update()'s
// quiet tick, HealthMonitor::check(), MetricsAccumulator::add(), HopCycle::update(),
// LegTilt and core_contact_report(). A change to any of those needs the same change here;
// tests/sweep_core_lanes_test.cpp then compares whole run JSONs and the compensator's
// telemetry against single runs over a range of models and modes, and fails on any bit.
#include "hopslope/sweep_core_lanes.hpp"

#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>

#include "hopslope/core_contact.hpp"

// The quiet pass below runs on the kernel's vector lanes (GCC vectors compiled inside
// target-specific wrappers with `flatten`, as core_batch.cpp does).
#pragma GCC diagnostic ignored "-Wpsabi"
#include "core_kernel.hpp"  // ScalarOps
#include "simd_lanes.hpp"
#include "leg_atan2.hpp"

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
  // not seen is QuietArrays' m_dirty and c_dirty).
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
// opens no stance window (Compensator::QuietLane), and after the step the health check
// passes and the metrics' hop cycle has no event, no skip is in progress and no first
// contact foot is recorded (MetricsAccumulator::QuietLane, HealthMonitor::QuietLane). Two
// passes compute such samples for every lane at once: the command before the step, and
// the checks and accumulators after it. They do the same IEEE operations in the same
// order as Compensator::update(), HealthMonitor::check(), MetricsAccumulator::add(),
// HopCycle::update(), LegTilt and core_contact_report() (the planar state's y components
// are +0 and enter every dot product, norm and cross product as they do there, and each
// atan2 is hopslope::atan2_dd on the lanes, as in the objects), and say which lanes were quiet. Every other lane's sample
// goes to the objects themselves, which are brought up to date from the arrays first and
// read back after. So each lane's result is the single run's bit for bit
// (tests/sweep_core_lanes_test.cpp compares whole run JSONs over a range of models).

// The arrays, one entry per lane, padded as the batch's. Masks are 0 or ~0. The state
// after the sample and the actuation's x and z are the batch's own (CoreBatch::View).
struct QuietArrays {
#define HOPSLOPE_QUIET_DOUBLES(X)                                                                       \
  X(pbpx) X(pbpz) X(pbvx) X(pbvz) X(pfpx) X(pfpz) X(pfvx) X(pfvz) /* the state before the sample */  \
  X(ay)                                                          /* the actuation's y */             \
  X(e0) X(allow) X(tan_fall) X(bx0) X(by0)                       /* per-lane constants */            \
  X(cstart) X(liftoff) X(gap_start)                              /* read */                          \
  X(tan_max) X(max_tilt) X(apex) X(path) X(net) X(ppen) X(pforce) X(pcouple) X(mwork) X(imp) X(maxd) \
  X(lcfx) X(lcfy) X(lcfz) X(hwork) X(maxex) X(hpen)              /* written */                       \
  X(msteps)                                      /* the metrics' sample count (exact below 2^53) */  \
  X(k_trem) X(k_angle)                           /* the command pass's first half, for its second */  \
  /* the compensator: its constants (the believed hopper and slope, the control's settings) */      \
  X(c_mu) X(c_rf) X(c_m) X(c_mb) X(c_mf) X(c_k) X(c_d0) X(c_gn) X(c_arrive) X(c_minh) X(c_servo)       \
  X(c_fmax) X(c_gamma) X(c_wdur) X(c_cfr) X(c_bmax) X(c_tanfall) X(c_rb)                             \
  X(snx) X(sny) X(snz) X(stx) X(sty) X(stz) X(sax) X(say) X(saz)                                     \
  /* what it reads, and writes */                                                                    \
  X(c_cstart) X(c_liftoff) X(c_td) X(c_pred) X(c_target) X(c_pre)                                    \
  X(c_stance_ticks) X(c_scaled) X(c_zeroed) X(c_limited) X(c_fscale)
#define HOPSLOPE_QUIET_MASKS(X)                                                                           \
  X(pstance) X(live) X(quiet) X(in_contact) X(in_stance) X(hop_pending) X(in_flight) X(have_cf)                     \
  X(c_live) X(c_quiet) X(c_none) X(c_flight) X(c_stance) X(c_both) X(c_in_contact) X(c_in_stance)       \
  X(c_hop_pending) X(c_window)                                                                          \
  X(run_live) X(plain) /* the lane is running; it has no sensing layer */                              \
  X(m_dirty) X(c_dirty) /* the arrays hold metrics, checks, compensator state its objects lack */    \
  X(k_ok) X(k_fly)
#define HOPSLOPE_DECLARE_DOUBLE(n) LaneArray<double> n;
#define HOPSLOPE_DECLARE_MASK(n) LaneArray<long long> n;
  HOPSLOPE_QUIET_DOUBLES(HOPSLOPE_DECLARE_DOUBLE)
  HOPSLOPE_QUIET_MASKS(HOPSLOPE_DECLARE_MASK)
#undef HOPSLOPE_DECLARE_DOUBLE
#undef HOPSLOPE_DECLARE_MASK
  explicit QuietArrays(std::size_t padded) {
#define HOPSLOPE_SIZE(n) n.assign(padded, 0);
    HOPSLOPE_QUIET_DOUBLES(HOPSLOPE_SIZE)
    HOPSLOPE_QUIET_MASKS(HOPSLOPE_SIZE)
#undef HOPSLOPE_SIZE
  }
};

// What every lane of the batch shares: the model's constants as each check reads them.
struct QuietConsts {
  double nx, ny, nz, rho, rb;  // core_contact_report(): the model's slope and spheres
  double cnx, cny, cnz, ctx, cty, ctz, cax, cay, caz, crb, bounce_max, cphi;  // the metrics' hop cycle
  double mtx, mty, mtz, max_, may, maz, tan_phi, dt;                          // the metrics' slope, dt
  double mb, mf, k, d0, g, hdt;  // the health check: energy, dt
};

long long mask_of(bool b) { return b ? ~0LL : 0LL; }

template <class O>
[[gnu::always_inline]] inline void ld(typename O::V& v, const double* a, std::size_t i) {
  if constexpr (O::width == 1) v = a[i];
  else std::memcpy(&v, a + i, sizeof v);
}
template <class O>
[[gnu::always_inline]] inline void ldm(typename O::M& m, const long long* a, std::size_t i) {
  if constexpr (O::width == 1) m = a[i] != 0;
  else std::memcpy(&m, a + i, sizeof m);
}
// a[i] = m ? v : a[i]
template <class O>
[[gnu::always_inline]] inline void st(double* a, std::size_t i, const typename O::M& m, const typename O::V& v) {
  if constexpr (requires { O::store_where(a, m, v); }) {
    O::store_where(a + i, m, v);
    return;
  }
  typename O::V old;
  ld<O>(old, a, i);
  const typename O::V x = O::sel(m, v, old);
  if constexpr (O::width == 1) a[i] = x;
  else std::memcpy(a + i, &x, sizeof x);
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

// Loads of the batch's state after the sample (or before the next one) and of the arrays.
#define HOPSLOPE_LOAD_STATE(v)                                                                          \
  V bpx, bpz, bvx, bvz, fpx, fpz, fvx, fvz;                                                              \
  M contact;                                                                                             \
  ld<O>(bpx, v.bpx, i), ld<O>(bpz, v.bpz, i), ld<O>(bvx, v.bvx, i), ld<O>(bvz, v.bvz, i);                \
  ld<O>(fpx, v.fpx, i), ld<O>(fpz, v.fpz, i), ld<O>(fvx, v.fvx, i), ld<O>(fvz, v.fvz, i);                \
  ldm<O>(contact, v.stance, i);
#define HOPSLOPE_LD(n) V n; ld<O>(n, q.n.data(), i);
#define HOPSLOPE_LDM(n) M n; ldm<O>(n, q.n.data(), i);
// std::max(a, b): (a < b) ? b : a; std::min(a, b): (b < a) ? b : a. Eigen's dot product of
// two Vec3: (x·x' + y·y') + z·z'. (Macros, not lambdas: a lambda returning a vector is a
// function of its own, outside the wrapper's target, whose vector return GCC's -Wpsabi
// rightly flags.)
#define HOPSLOPE_MAX(a, b) O::sel((a) < (b), (b), (a))
#define HOPSLOPE_MIN(a, b) O::sel((b) < (a), (b), (a))
#define HOPSLOPE_DOT3(ax_, ay_, az_, bx_, by_, bz_) (((ax_) * (bx_) + (ay_) * (by_)) + (az_) * (bz_))
// `cond ? a : sqrt(sq)` per lane, the square root taken only when a lane needs it (in the
// plane the objects' norms of vectors with one nonzero component take `a`).
#define HOPSLOPE_SEL_SQRT(cond, a, sq) (O::any(O::mnot(cond)) ? O::sel((cond), (a), O::sqrt(sq)) : (a))
// LegTilt::certainly_below(q) of the tilt whose u, tangential and r are in scope.
#define HOPSLOPE_BELOW(qq) O::mand(O::mand((qq) < 10.0, u > 0.0), tangential + 1e-9 * r <= u * (qq) * (1.0 - 1e-9))
// HopCycle::update() of the state in scope (dx, dy, dz, bpx, bpz, contact, t) for a cycle
// whose slope has normal n, tangent tt and cross direction a (each x, y, z): LegTilt's u, v,
// w, r and tangential, and `name`, the mask of lanes at which update() finds no event and
// no fall (the same contact, no loading, no hop completed, the body clear of the slope, a
// tilt certainly below tan_fall_).
#define HOPSLOPE_HOP_CYCLE(name, nx_, ny_, nz_, tx_, ty_, tz_, ax_, ay_, az_, in_contact_, in_stance_, cstart_,      \
                           hop_pending_, liftoff_, bounce_max_, body_radius_, tan_fall_)                            \
  const V u = HOPSLOPE_DOT3(nx_, ny_, nz_, dx, dy, dz);                                                            \
  const V v = HOPSLOPE_DOT3(tx_, ty_, tz_, dx, dy, dz);                                                            \
  const V w = HOPSLOPE_DOT3(ax_, ay_, az_, dx, dy, dz);                                                            \
  const V r = (O::abs(dx) + O::abs(dy)) + O::abs(dz);                                                              \
  const V tangential = HOPSLOPE_SEL_SQRT(w == 0.0, O::abs(v), v * v + w * w);                                       \
  const M name = O::mand(                                                                                          \
      O::mand(contact == (in_contact_),                                                                            \
              O::mnot(O::mor(O::mand(O::mand(contact, O::mnot(in_stance_)), t - (cstart_) >= (bounce_max_)),      \
                             O::mand(hop_pending_, t - (liftoff_) >= (bounce_max_))))),                             \
      O::mand(O::mnot(HOPSLOPE_DOT3(nx_, ny_, nz_, bpx, zero, bpz) - (body_radius_) <= 0.0), HOPSLOPE_BELOW(tan_fall_)));

// ---- The command: Compensator::update() of a quiet tick. ----
// In two halves, each a loop over the vectors (command_all() below): the first ends with the
// flight time and the leg angle, the second starts from them. Each half's chain of divides
// and square roots is then short enough for the CPU to overlap several vectors' chains.
template <class O, int kHalf>
inline void command_group(const CoreBatch::View& view, QuietArrays& q, double t, double g, std::size_t i,
                          bool& attention) {
  using V = typename O::V;
  using M = typename O::M;
  const V zero{};
  HOPSLOPE_LOAD_STATE(view)
  HOPSLOPE_QUIET_DOUBLES(HOPSLOPE_LD)
  HOPSLOPE_QUIET_MASKS(HOPSLOPE_LDM)
  (void)quiet, (void)live, (void)in_contact, (void)in_stance, (void)hop_pending, (void)in_flight, (void)have_cf;
  (void)c_quiet, (void)msteps, (void)plain, (void)m_dirty;
  const V dx = bpx - fpx, dy = zero - zero, dz = bpz - fpz;
  M ok, fly;
  V t_rem, angle;
  if constexpr (kHalf == 1) {
    (void)k_ok, (void)k_fly, (void)k_trem, (void)k_angle;
    // The compensator's hop cycle (no body contact given): the same contact, no loading, no
    // fall, no hop completed.
    HOPSLOPE_HOP_CYCLE(no_event, snx, sny, snz, stx, sty, stz, sax, say, saz, c_in_contact, c_in_stance, c_cstart,
                       c_hop_pending, c_liftoff, c_bmax, c_rb, c_tanfall)
    ok = O::mand(c_live, no_event);
    // Flight (step 1, modes step1 and both): flight_time_s(), then section_servo() in the
    // fall-line section (d = (dx, dz) in the plane).
    fly = O::mand(ok, O::mand(O::mnot(contact), c_flight));
    t_rem = zero, angle = zero;
    if (O::any(fly)) {
      const V c0 = HOPSLOPE_DOT3(snx, sny, snz, fpx, zero, fpz) - c_rf;
      const V vcx = (c_mb * bvx + c_mf * fvx) / c_m;
      // (c_mb·0 + c_mf·0)/c_m, the planar velocity's y: +0, the masses being positive and
      // finite (validate() holds them to 1e-4 … 1e3 kg).
      const V vcy = zero;
      const V vcz = (c_mb * bvz + c_mf * fvz) / c_m;
      const V vn = HOPSLOPE_DOT3(snx, sny, snz, vcx, vcy, vcz);
      const V disc = vn * vn + 2.0 * c_gn * c0;
      const V tq = (vn + O::sqrt(O::sel(disc <= 0.0, zero, disc))) / c_gn;
      const V tf = O::sel(disc <= 0.0, zero, HOPSLOPE_MAX(zero, tq));
      t_rem = HOPSLOPE_MAX(tf - c_arrive, c_minh);
      // leg_angle_rad(): atan2_dd() on the lanes (std::atan2 where it leaves them to it).
      M in_range;
      leg_atan2::atan2_lanes<O>(angle, in_range, dx, dz);
      if constexpr (O::width == 1) {
        if (!in_range) angle = std::atan2(dx, dz);
      } else if (O::any(O::mand(fly, O::mnot(in_range)))) {
        for (int l = 0; l < O::width; ++l)
          if (fly[l] != 0 && in_range[l] == 0) angle[l] = std::atan2(dx[l], dz[l]);
      }
    }
    stm<O>(q.k_ok.data(), i, ok), stm<O>(q.k_fly.data(), i, fly);
    stv<O>(q.k_trem.data(), i, t_rem), stv<O>(q.k_angle.data(), i, angle);
    return;
  } else {
    ok = k_ok, fly = k_fly, t_rem = k_trem, angle = k_angle;
  }
  V fx = zero, fy = zero, fz = zero;
  const V ddx = bvx - fvx, ddz = bvz - fvz;
  const V d2 = dx * dx + dz * dz;
  const V len = O::sqrt(d2);
  if (O::any(fly)) {
    const V omega = (c_target - angle) / t_rem;
    const V inertia = c_mu * d2;
    const V rate = (dz * ddx - dx * ddz) / d2;
    const V couple = inertia * (omega - rate) / c_servo;
    fx = O::sel(fly, (couple / len) * (dz / len), fx);
    fz = O::sel(fly, (couple / len) * (-dx / len), fz);
  }
  // Stance (modes damping and both): eq. (14), the pre-couple window (mode both), the
  // friction cone (its planar branch).
  const M stand = O::mand(ok, O::mand(contact, c_stance));
  V kf = zero + 1.0;
  M zeroed = O::mand(stand, O::mnot(stand)), scaled = zeroed;
  if (O::any(stand)) {
    const V since_td = t - c_td;
    // The window opens: update() (an event).
    ok = O::mand(ok, O::mnot(O::mand(O::mand(stand, c_both), O::mand(O::mnot(c_window), since_td >= c_pred - c_wdur))));
    const M pre = O::mand(stand, O::mand(c_both, c_window));
    const V gx = -c_gamma * bvx;
    const V px = (c_pre / len) * (dz / len), pz = (c_pre / len) * (-dx / len);
    const V sx = O::sel(pre, gx + px, gx), sy = O::sel(pre, zero + zero, zero), sz = O::sel(pre, zero + pz, zero);
    // within_friction_cone(): f0 = m_f·g + the spring's force on the foot (no actuation).
    // |d| as within_friction_cone() forms it, (dx² + dy²) + dz²: with dy = +0 that is d2,
    // bit for bit (dx² + +0 = dx²), so its square root is len.
    const V len3 = len;
    const V scale = (-c_k * (len3 - c_d0)) / len3;
    const M has_len = len3 > 0.0;
    const V sbx = O::sel(has_len, scale * dx, zero), sby = O::sel(has_len, scale * dy, zero),
            sbz = O::sel(has_len, scale * dz, zero);
    const V f0x = c_mf * 0.0 + (-sbx - zero), f0y = c_mf * 0.0 + (-sby - zero), f0z = c_mf * -g + (-sbz - zero);
    const V n0 = -HOPSLOPE_DOT3(snx, sny, snz, f0x, f0y, f0z);
    const V t0 = HOPSLOPE_DOT3(stx, sty, stz, f0x, f0y, f0z);
    const V a = HOPSLOPE_DOT3(snx, sny, snz, sx, sy, sz);
    const V b = HOPSLOPE_DOT3(stx, sty, stz, sx, sy, sz);
    const V ps0 = t0 - c_cfr * n0, ps1 = -t0 - c_cfr * n0;
    const V qs0 = -b - c_cfr * a, qs1 = b - c_cfr * a;
    // k = 1; for i in 0, 1: if ps[i] > 0 { k = 0; break; } if qs[i] > 0: k = min(k, -ps[i]/qs[i])
    const M out0 = ps0 > 0.0;
    V kk = O::sel(qs0 > 0.0, HOPSLOPE_MIN(kf, -ps0 / qs0), kf);
    const M out1 = ps1 > 0.0;
    kk = O::sel(qs1 > 0.0, HOPSLOPE_MIN(kk, -ps1 / qs1), kk);
    kk = O::sel(O::mor(out0, out1), zero, kk);
    kf = O::sel(stand, kk, kf);
    zeroed = O::mand(stand, kk == 0.0);
    scaled = O::mand(stand, O::mand(O::mnot(kk == 0.0), kk < 1.0));
    fx = O::sel(stand, kk * sx, fx);
    fy = O::sel(stand, kk * sy, fy);
    fz = O::sel(stand, kk * sz, fz);
  }
  // limit(): flight and stance commands.
  const M limited = O::mor(fly, stand);
  const V mag = O::sqrt((fx * fx + fy * fy) + fz * fz);
  const M clip = O::mand(limited, O::mand(mag > c_fmax, mag > 0.0));
  if (O::any(clip)) {
    const V s = c_fmax / mag;
    fx = O::sel(clip, fx * s, fx);
    fy = O::sel(clip, fy * s, fy);
    fz = O::sel(clip, fz * s, fz);
  }
  // Mode none: no command, no tick at all. A command that is not finite: update() (and
  // check_command()).
  ok = O::mand(ok, ((fx - fx) + (fy - fy)) + (fz - fz) == 0.0);
  ok = O::mor(ok, c_none);
  const V one = zero + 1.0;
  stm<O>(q.c_quiet.data(), i, ok);
  stm<O>(q.c_dirty.data(), i, O::mor(c_dirty, ok));
  // A running lane whose command update() computes.
  if (O::any(O::mand(run_live, O::mnot(ok)))) attention = true;
  st<O>(view.actx, i, ok, fx);
  st<O>(q.ay.data(), i, ok, fy);
  st<O>(view.actz, i, ok, fz);
  st<O>(q.c_stance_ticks.data(), i, O::mand(ok, stand), c_stance_ticks + one);
  st<O>(q.c_zeroed.data(), i, O::mand(ok, zeroed), c_zeroed + one);
  st<O>(q.c_scaled.data(), i, O::mand(ok, scaled), c_scaled + one);
  st<O>(q.c_fscale.data(), i, O::mand(ok, stand), kf);
  st<O>(q.c_limited.data(), i, O::mand(ok, clip), c_limited + one);
}

// ---- After the step: HealthMonitor::check() that passes, MetricsAccumulator::add() without an event. ----
template <class O>
inline void after_group(const CoreBatch::View& view, const QuietConsts& k, QuietArrays& q, double t, std::size_t i,
                        bool& attention) {
  using V = typename O::V;
  using M = typename O::M;
  const V zero{};  // +0: the y of every planar position and velocity
  HOPSLOPE_LOAD_STATE(view)
  V ax, az;
  ld<O>(ax, view.actx, i), ld<O>(az, view.actz, i);
  HOPSLOPE_QUIET_DOUBLES(HOPSLOPE_LD)
  HOPSLOPE_QUIET_MASKS(HOPSLOPE_LDM)
  (void)quiet, (void)c_quiet, (void)c_live, (void)c_none, (void)c_flight, (void)c_stance, (void)c_both;
  (void)c_in_contact, (void)c_in_stance, (void)c_hop_pending, (void)c_window, (void)c_dirty;

  // core_contact_report(): penetration and the body's touch.
  const V clear_f = HOPSLOPE_DOT3(zero + k.nx, zero + k.ny, zero + k.nz, fpx, zero, fpz) - k.rho;
  const V pen = O::sel(clear_f < 0.0, -clear_f, zero);
  const M body_touch = HOPSLOPE_DOT3(zero + k.nx, zero + k.ny, zero + k.nz, bpx, zero, bpz) - k.rb <= 0.0;

  // HealthMonitor::check().
  const V fin = ((((bpx - bpx) + (bpz - bpz)) + ((bvx - bvx) + (bvz - bvz))) +
                 (((fpx - fpx) + (fpz - fpz)) + ((fvx - fvx) + (fvz - fvz)))) +
                ((ax - ax) + (ay - ay)) + ((az - az) + (t - t));
  const V rvx = 0.5 * ((bvx - fvx) + (pbvx - pfvx));
  const V rvy = 0.5 * ((zero - zero) + (zero - zero));
  const V rvz = 0.5 * ((bvz - fvz) + (pbvz - pfvz));
  const V hwork1 = hwork + HOPSLOPE_DOT3(ax, ay, az, rvx, rvy, rvz) * k.hdt;
  const V dx = bpx - fpx, dy = zero - zero, dz = bpz - fpz;
  const V stretch = O::sqrt((dx * dx + dy * dy) + dz * dz) - k.d0;
  const V energy = 0.5 * k.mb * HOPSLOPE_DOT3(bvx, zero, bvz, bvx, zero, bvz) +
                   0.5 * k.mf * HOPSLOPE_DOT3(fvx, zero, fvz, fvx, zero, fvz) + k.g * (k.mb * bpz + k.mf * fpz) +
                   0.5 * k.k * stretch * stretch;
  const V excess = energy - e0 - hwork1;
  const M ok_health =
      O::mand(O::mand(fin == 0.0, excess - excess == 0.0), O::mand(O::mnot(excess > allow), pen <= k.rho));

  // HopCycle::update() of the metrics: the same contact, no loading, no fall, no hop
  // completed.
  HOPSLOPE_HOP_CYCLE(no_event, zero + k.cnx, zero + k.cny, zero + k.cnz, zero + k.ctx, zero + k.cty, zero + k.ctz,
                     zero + k.cax, zero + k.cay, zero + k.caz, in_contact, in_stance, cstart, hop_pending, liftoff,
                     k.bounce_max, k.crb, tan_fall)
  M ok = O::mand(live, O::mand(ok_health, O::mand(no_event, O::mnot(body_touch))));

  // MetricsAccumulator::add().
  const V height = bpz - bpx * k.tan_phi;
  const V apex1 = O::sel(in_flight, HOPSLOPE_MAX(apex, height), apex);
  const V dfx = fpx - pfpx, dfy = zero - zero, dfz = fpz - pfpz;
  const V ds = HOPSLOPE_DOT3(zero + k.mtx, zero + k.mty, zero + k.mtz, dfx, dfy, dfz);
  const V dc = HOPSLOPE_DOT3(zero + k.max_, zero + k.may, zero + k.maz, dfx, dfy, dfz);
  const M slips = O::mand(in_contact, contact);
  const V path1 = O::sel(slips, path + HOPSLOPE_SEL_SQRT(dc == 0.0, O::abs(ds), ds * ds + dc * dc), path);
  const V net1 = O::sel(slips, net + ds, net);
  ok = O::mand(ok, O::mor(slips, O::mnot(gap_start >= 0.0)));  // a skip in progress: add()
  ok = O::mand(ok, O::mor(O::mnot(contact), have_cf));         // the first contact foot: add()
  const V ppen1 = HOPSLOPE_MAX(ppen, pen);
  const V pmag = O::sqrt((ax * ax + ay * ay) + az * az);
  const V pforce1 = HOPSLOPE_MAX(pforce, pmag);
  const V ddx = pbpx - pfpx, ddy = zero - zero, ddz = pbpz - pfpz;
  const V cx = ddy * az - ddz * ay, cy = ddz * ax - ddx * az, cz = ddx * ay - ddy * ax;
  const V couple = HOPSLOPE_SEL_SQRT(O::mand(cx == 0.0, cz == 0.0), O::abs(cy), (cx * cx + cy * cy) + cz * cz);
  const V pcouple1 = HOPSLOPE_MAX(pcouple, couple);
  const V mwork1 = mwork + HOPSLOPE_DOT3(ax, ay, az, rvx, rvy, rvz) * k.dt;
  const V imp1 = imp + pmag * k.dt;
  // The largest tilt: a tilt not certainly below the largest so far is computed exactly,
  // LegTilt::exact() in the plane (atan2_dd on the lanes, as add() calls it).
  const M new_max = O::mand(ok, O::mnot(HOPSLOPE_BELOW(tan_max)));
  ok = O::mand(ok, O::mor(O::mnot(new_max), O::mand(w == 0.0, dy == 0.0)));  // out of the plane: add()
  V max_tilt1 = max_tilt, tan_max1 = tan_max;
  if (O::any(O::mand(ok, new_max))) {
    const V tan_tilt = O::sel(u > 0.0, tangential / u, zero + std::numeric_limits<double>::infinity());
    V angle;
    M in_range;
    leg_atan2::atan2_lanes<O>(angle, in_range, dx, dz);
    if constexpr (O::width == 1) {
      if (ok && new_max) {
        if (!in_range) angle = std::atan2(dx, dz);
        max_tilt1 = HOPSLOPE_MAX(max_tilt, rad_to_deg(std::abs(angle + k.cphi)));
        tan_max1 = HOPSLOPE_MAX(tan_max, tan_tilt);
      }
    } else {
      for (int l = 0; l < O::width; ++l) {
        if (ok[l] == 0 || new_max[l] == 0) continue;
        const double deg = rad_to_deg(std::abs((in_range[l] != 0 ? angle[l] : std::atan2(dx[l], dz[l])) + k.cphi));
        max_tilt1[l] = max_tilt[l] < deg ? deg : max_tilt[l];
        tan_max1[l] = tan_max[l] < tan_tilt[l] ? tan_tilt[l] : tan_max[l];
      }
    }
  }
  const V hx = bpx - bx0, hy = zero - by0;
  const V maxd1 = HOPSLOPE_MAX(maxd, HOPSLOPE_SEL_SQRT(hy == 0.0, O::abs(hx), hx * hx + hy * hy));

  stm<O>(q.quiet.data(), i, ok);
  stm<O>(q.m_dirty.data(), i, O::mor(m_dirty, ok));
  st<O>(q.msteps.data(), i, ok, msteps + 1.0);
  // A running lane whose sample check() and add() take, or whose sensing layer senses.
  if (O::any(O::mand(run_live, O::mnot(O::mand(ok, plain))))) attention = true;
  st<O>(q.hwork.data(), i, ok, hwork1);
  st<O>(q.maxex.data(), i, ok, HOPSLOPE_MAX(maxex, excess));
  st<O>(q.hpen.data(), i, ok, HOPSLOPE_MAX(hpen, pen));
  st<O>(q.apex.data(), i, ok, apex1);
  st<O>(q.path.data(), i, ok, path1);
  st<O>(q.net.data(), i, ok, net1);
  st<O>(q.lcfx.data(), i, O::mand(ok, contact), fpx);
  st<O>(q.lcfy.data(), i, O::mand(ok, contact), zero);
  st<O>(q.lcfz.data(), i, O::mand(ok, contact), fpz);
  st<O>(q.ppen.data(), i, ok, ppen1);
  st<O>(q.pforce.data(), i, ok, pforce1);
  st<O>(q.pcouple.data(), i, ok, pcouple1);
  st<O>(q.mwork.data(), i, ok, mwork1);
  st<O>(q.imp.data(), i, ok, imp1);
  st<O>(q.maxd.data(), i, ok, maxd1);
  st<O>(q.max_tilt.data(), i, ok, max_tilt1);
  st<O>(q.tan_max.data(), i, ok, tan_max1);
}
#undef HOPSLOPE_LOAD_STATE
#undef HOPSLOPE_LD
#undef HOPSLOPE_LDM
#undef HOPSLOPE_MAX
#undef HOPSLOPE_MIN
#undef HOPSLOPE_DOT3
#undef HOPSLOPE_SEL_SQRT
#undef HOPSLOPE_BELOW
#undef HOPSLOPE_HOP_CYCLE

// Both passes over the vectors that hold the batch's `lanes` lanes (not its padding), on
// one instruction set.
// Each returns whether a running lane needs the objects (the loops of run_core_lanes()
// below then look at every lane; otherwise at none).
template <class O>
inline bool command_all(const CoreBatch::View& v, std::size_t lanes, QuietArrays& q, double t, double g) {
  bool attention = false;
  for (std::size_t i = 0; i < lanes; i += O::width) command_group<O, 1>(v, q, t, g, i, attention);
  for (std::size_t i = 0; i < lanes; i += O::width) command_group<O, 2>(v, q, t, g, i, attention);
  return attention;
}
template <class O>
inline bool after_all(const CoreBatch::View& v, std::size_t lanes, const QuietConsts& k, QuietArrays& q, double t) {
  bool attention = false;
  for (std::size_t i = 0; i < lanes; i += O::width) after_group<O>(v, k, q, t, i, attention);
  return attention;
}
struct QuietPasses {
  bool (*command)(const CoreBatch::View&, std::size_t, QuietArrays&, double, double);
  bool (*after)(const CoreBatch::View&, std::size_t, const QuietConsts&, QuietArrays&, double);
};
#define HOPSLOPE_PASSES(name, ops, ...)                                                                        \
  __VA_ARGS__ bool command_##name(const CoreBatch::View& v, std::size_t n, QuietArrays& q, double t, double g) {     \
    return command_all<ops>(v, n, q, t, g);                                                                    \
  }                                                                                                            \
  __VA_ARGS__ bool after_##name(const CoreBatch::View& v, std::size_t n, const QuietConsts& k, QuietArrays& q,      \
                                double t) {                                                                    \
    return after_all<ops>(v, n, k, q, t);                                                                      \
  }
HOPSLOPE_PASSES(scalar, core_kernel::ScalarOps, [[gnu::flatten]])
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

// The objects' fields into lane i of the arrays, and back.
void read_metrics(const LaneRun& L, QuietArrays& q, std::size_t i) {
  const MetricsAccumulator::QuietLane m = L.metrics->quiet_lane();
  const HealthMonitor::QuietLane h = L.health->quiet_lane();
  q.in_contact[i] = mask_of(m.in_contact);
  q.in_stance[i] = mask_of(m.in_stance);
  q.hop_pending[i] = mask_of(m.hop_pending);
  q.in_flight[i] = mask_of(m.in_real_flight);
  q.have_cf[i] = mask_of(m.have_contact_foot);
  q.cstart[i] = m.contact_start_s;
  q.liftoff[i] = m.liftoff_s;
  q.gap_start[i] = m.gap_start_s;
  q.tan_max[i] = m.tan_max_tilt;
  q.max_tilt[i] = m.max_tilt_deg;
  q.apex[i] = m.apex_candidate_m;
  q.path[i] = m.slip_path_m;
  q.net[i] = m.slip_net_m;
  q.ppen[i] = m.peak_penetration_m;
  q.pforce[i] = m.peak_force_N;
  q.pcouple[i] = m.peak_couple_N_m;
  q.mwork[i] = m.work_J;
  q.imp[i] = m.impulse_N_s;
  q.maxd[i] = m.max_abs_drift_m;
  q.lcfx[i] = x_of(m.last_contact_foot);
  q.lcfy[i] = y_of(m.last_contact_foot);
  q.lcfz[i] = z_of(m.last_contact_foot);
  q.e0[i] = h.energy0_J;
  q.allow[i] = h.energy_allowance_J;
  q.hwork[i] = h.work_J;
  q.maxex[i] = h.max_excess_J;
  q.hpen[i] = h.max_penetration_m;
}
void write_metrics(const QuietArrays& q, std::size_t i, LaneRun& L) {
  MetricsAccumulator::QuietLane m;
  m.steps = static_cast<long long>(q.msteps[i]);
  m.tan_max_tilt = q.tan_max[i];
  m.max_tilt_deg = q.max_tilt[i];
  m.apex_candidate_m = q.apex[i];
  m.slip_path_m = q.path[i];
  m.slip_net_m = q.net[i];
  m.peak_penetration_m = q.ppen[i];
  m.peak_force_N = q.pforce[i];
  m.peak_couple_N_m = q.pcouple[i];
  m.work_J = q.mwork[i];
  m.impulse_N_s = q.imp[i];
  m.max_abs_drift_m = q.maxd[i];
  m.last_contact_foot = Vec3{q.lcfx[i], q.lcfy[i], q.lcfz[i]};
  m.prev = L.prev;
  L.metrics->set_quiet_lane(m);
  HealthMonitor::QuietLane h;
  h.work_J = q.hwork[i];
  h.max_excess_J = q.maxex[i];
  h.max_penetration_m = q.hpen[i];
  h.last_ok = L.prev;
  h.last_ok_sample = L.prev_sample;
  L.health->set_quiet_lane(h);
}
void read_comp(const Compensator& c, bool capable, QuietArrays& q, std::size_t i) {
  const Compensator::QuietLane x = c.quiet_lane();
  q.c_in_contact[i] = mask_of(x.in_contact);
  q.c_in_stance[i] = mask_of(x.in_stance);
  q.c_hop_pending[i] = mask_of(x.hop_pending);
  q.c_window[i] = mask_of(x.window_started);
  q.c_cstart[i] = x.contact_start_s;
  q.c_liftoff[i] = x.liftoff_s;
  q.c_td[i] = x.touchdown_time_s;
  q.c_pred[i] = x.predicted_stance_s;
  q.c_target[i] = x.alpha_target_rad;
  q.c_pre[i] = x.pre_couple_N_m;
  q.c_stance_ticks[i] = static_cast<double>(x.stance_ticks);
  q.c_scaled[i] = static_cast<double>(x.cone_scaled_ticks);
  q.c_zeroed[i] = static_cast<double>(x.cone_zeroed_ticks);
  q.c_limited[i] = static_cast<double>(x.force_limited_ticks);
  q.c_fscale[i] = x.friction_scale;
  // A tick before the first is update()'s (it plans the first flight).
  q.c_live[i] = mask_of(capable && x.started);
}
void write_comp(const QuietArrays& q, std::size_t i, Compensator& c) {
  Compensator::QuietLane x;
  x.stance_ticks = static_cast<long long>(q.c_stance_ticks[i]);
  x.cone_scaled_ticks = static_cast<long long>(q.c_scaled[i]);
  x.cone_zeroed_ticks = static_cast<long long>(q.c_zeroed[i]);
  x.force_limited_ticks = static_cast<long long>(q.c_limited[i]);
  x.friction_scale = q.c_fscale[i];
  c.set_quiet_lane(x);
}
// The compensator's constants into lane i (once).
void comp_constants(const Compensator& c, QuietArrays& q, std::size_t i) {
  const ControlDef& d = c.def();
  const HopperDef& h = c.believed_hopper();
  const Slope& sl = c.believed_slope();
  const HopCycle& cy = c.cycle();
  q.c_none[i] = mask_of(d.mode == ControlMode::none);
  q.c_flight[i] = mask_of(d.mode == ControlMode::step1 || d.mode == ControlMode::both);
  q.c_stance[i] = mask_of(d.mode == ControlMode::damping || d.mode == ControlMode::both);
  q.c_both[i] = mask_of(d.mode == ControlMode::both);
  q.c_mu[i] = reduced_mass_kg(h);
  q.c_rf[i] = h.foot_radius_m;
  q.c_m[i] = h.body_mass_kg + h.foot_mass_kg;
  q.c_mb[i] = h.body_mass_kg;
  q.c_mf[i] = h.foot_mass_kg;
  q.c_k[i] = h.spring_k_N_per_m;
  q.c_d0[i] = h.rest_length_m;
  q.c_gn[i] = c.gravity_m_s2() * z_of(sl.normal);
  q.c_arrive[i] = d.arrive_early_s;
  q.c_minh[i] = d.min_horizon_s;
  q.c_servo[i] = d.servo_time_s;
  q.c_fmax[i] = h.max_force_N;
  q.c_gamma[i] = d.gamma_kg_per_s;
  q.c_wdur[i] = d.stance_window_s;
  q.c_cfr[i] = d.friction_use * d.assumed_mu;
  q.c_bmax[i] = cy.def().bounce_max_s;
  q.c_tanfall[i] = cy.tan_fall_tilt();
  q.c_rb[i] = cy.def().body_radius_m;
  q.snx[i] = x_of(sl.normal), q.sny[i] = y_of(sl.normal), q.snz[i] = z_of(sl.normal);
  q.stx[i] = x_of(sl.tangent), q.sty[i] = y_of(sl.tangent), q.stz[i] = z_of(sl.tangent);
  q.sax[i] = x_of(sl.across), q.say[i] = y_of(sl.across), q.saz[i] = z_of(sl.across);
}

}  // namespace
std::vector<RunResult> run_core_lanes(const std::vector<ModelPtr>& lanes, const std::atomic<int>* stop, SimdIsa isa,
                                      CoreLaneStats* stats) {
  std::vector<RunResult> results(lanes.size());
  if (lanes.empty()) return results;
  for (const ModelPtr& m : lanes)
    if (!core_lane_capable(m->scenario())) throw ParamError("mu_sigma", "run_core_lanes: friction that varies per touchdown cannot run as a lane");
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
  QuietArrays q(view.padded);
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
    q.run_live[i] = ~0LL;
    q.plain[i] = mask_of(!L.sensing);
    longest = std::max(longest, L.steps);
    // The passes take planar slopes (the lanes' y components are then +0, which they rely
    // on), lanes that start at sample 0 (their time is the batch's sample count times dt)
    // and a core engine without a fault (it never has one).
    const MetricsAccumulator& m = *L.metrics;
    L.quiet_capable = model.slope.planar() && m.slope().planar() && m.cycle().def().slope.planar() &&
                      L.start.sample == 0 && L.engine->fault().empty();
    L.comp_capable = L.quiet_capable && !L.sensing && L.comp->quiet_lane().capable;
    q.live[i] = mask_of(L.quiet_capable);
    q.tan_fall[i] = m.cycle().tan_fall_tilt();
    q.bx0[i] = x_of(m.body_start());
    q.by0[i] = y_of(m.body_start());
    read_metrics(L, q, i);
    comp_constants(*L.comp, q, i);
    q.c_none[i] = mask_of(q.c_none[i] != 0 && L.comp_capable);
    read_comp(*L.comp, L.comp_capable, q, i);
  }
  QuietConsts k{};
  double gravity = 0.0;
  {
    const MetricsAccumulator& m0 = *run.front().metrics;
    const HopCycleDef& cd = m0.cycle().def();
    const Slope& ms = m0.slope();
    k = {x_of(model.slope.normal), y_of(model.slope.normal), z_of(model.slope.normal), model.hopper.foot_radius_m,
         model.hopper.body_radius_m,
         x_of(cd.slope.normal), y_of(cd.slope.normal), z_of(cd.slope.normal),
         x_of(cd.slope.tangent), y_of(cd.slope.tangent), z_of(cd.slope.tangent),
         x_of(cd.slope.across), y_of(cd.slope.across), z_of(cd.slope.across), cd.body_radius_m, cd.bounce_max_s,
         cd.slope.phi_rad,
         x_of(ms.tangent), y_of(ms.tangent), z_of(ms.tangent), x_of(ms.across), y_of(ms.across), z_of(ms.across),
         m0.tan_phi(), m0.dt_s(),
         model.hopper.body_mass_kg, model.hopper.foot_mass_kg, model.hopper.spring_k_N_per_m,
         model.hopper.rest_length_m, model.gravity_m_s2, model.dt_s};
    gravity = run.front().comp->gravity_m_s2();
  }
  const auto observe = [&](std::size_t i) {
    const CoreState st = batch.state(i);
    return Observation{st.time_s, st.s, st.phase};
  };
  // The observation at sample n - 1, from the arrays of the state before the sample.
  const auto observe_prev = [&](std::size_t i, long long n) {
    const HopperState s{Vec3{q.pbpx[i], 0.0, q.pbpz[i]}, Vec3{q.pbvx[i], 0.0, q.pbvz[i]}, Vec3{q.pfpx[i], 0.0, q.pfpz[i]},
                        Vec3{q.pfvx[i], 0.0, q.pfvz[i]}};
    return Observation{static_cast<double>(n - 1) * model.dt_s, s,
                       q.pstance[i] != 0 ? ContactPhase::stance : ContactPhase::flight};
  };
  // Brings lane i's objects up to the arrays; `last` is the last observation they saw.
  const auto sync = [&](std::size_t i, const Observation& last, long long last_sample) {
    LaneRun& L = run[i];
    if (q.m_dirty[i] != 0) {
      L.prev = last;
      L.prev_sample = last_sample;
      write_metrics(q, i, L);
      q.m_dirty[i] = 0;
    }
    if (q.c_dirty[i] != 0) {
      write_comp(q, i, *L.comp);
      q.c_dirty[i] = 0;
    }
  };
  const auto actuation = [&](std::size_t i) { return Actuation{Vec3{view.actx[i], q.ay[i], view.actz[i]}}; };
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
    q.ay[i] = 0.0;
    q.live[i] = 0;
    q.c_live[i] = 0;
    q.c_none[i] = 0;
    q.run_live[i] = 0;
    --live;
  };
  for (long long n = 0; live > 0 && n < longest;) {
    // The command of every lane: the quiet pass, then update() for the others (when the
    // pass found any).
    const long long live_before_command = static_cast<long long>(live);
    long long loud_commands = 0;
    bool retired = false;
    if (passes.command(view, run.size(), q, static_cast<double>(n) * model.dt_s, gravity)) {
      for (std::size_t i = 0; i < run.size(); ++i) {
        LaneRun& L = run[i];
        if (!L.live || q.c_quiet[i] != 0) continue;
        ++loud_commands;
        if (q.c_dirty[i] != 0) {
          write_comp(q, i, *L.comp);
          q.c_dirty[i] = 0;
        }
        const Observation obs = n == 0 ? L.obs : observe(i);
        L.act = L.sensing ? L.sensing->actuate(L.comp->update(L.seen)) : L.comp->update(obs);
        if (L.comp_capable) read_comp(*L.comp, true, q, i);
        if (!L.health->check_command(n + 1, obs.time_s, L.act)) {
          L.obs = obs;
          sync(i, obs, n);
          finish_lane(L, results[i]);
          retire(i);
          retired = true;
          continue;
        }
        view.actx[i] = x_of(L.act.force_on_body_N);
        q.ay[i] = y_of(L.act.force_on_body_N);
        view.actz[i] = z_of(L.act.force_on_body_N);
      }
    }
    quiet_commands += live_before_command - loud_commands;
    if (retired) next_end = first_end();
    if (live == 0) break;
    std::memcpy(q.pbpx.data(), view.bpx, view.padded * sizeof(double));
    std::memcpy(q.pbpz.data(), view.bpz, view.padded * sizeof(double));
    std::memcpy(q.pbvx.data(), view.bvx, view.padded * sizeof(double));
    std::memcpy(q.pbvz.data(), view.bvz, view.padded * sizeof(double));
    std::memcpy(q.pfpx.data(), view.fpx, view.padded * sizeof(double));
    std::memcpy(q.pfpz.data(), view.fpz, view.padded * sizeof(double));
    std::memcpy(q.pfvx.data(), view.fvx, view.padded * sizeof(double));
    std::memcpy(q.pfvz.data(), view.fvz, view.padded * sizeof(double));
    std::memcpy(q.pstance.data(), view.stance, view.padded * sizeof(long long));
    batch.run(1, 1, isa);
    ++n;
    const bool check_stop = (n & kStopMask) == 0 && stop != nullptr && stop->load(std::memory_order_relaxed) != 0;
    // The checks and the metrics of every lane: the quiet pass, then check() and add()
    // for the others, the sensing layers, the lanes' ends and an interruption. The pass
    // counts a quiet sample in the lane's metrics (msteps) and marks its arrays dirty.
    const bool attention = passes.after(view, run.size(), k, q, static_cast<double>(n) * model.dt_s);
    const long long live_before_after = static_cast<long long>(live);
    lane_samples += live_before_after;
    long long loud_samples = 0;
    if (attention || check_stop || n >= next_end) {
      retired = false;
      for (std::size_t i = 0; i < run.size(); ++i) {
        LaneRun& L = run[i];
        if (!L.live) continue;
        bool end = false;
        if (q.quiet[i] == 0 || L.sensing) {
          const CoreState st = batch.state(i);
          L.obs = {st.time_s, st.s, st.phase};
          if (L.sensing) L.seen = L.sensing->sense(n, L.obs);
          if (q.quiet[i] == 0) {
            ++loud_samples;
            if (q.m_dirty[i] != 0) sync(i, observe_prev(i, n), n - 1);
            const ContactReport contact = core_contact_report(model, st);
            const Actuation act = actuation(i);
            end = !L.health->check(n, L.obs, contact, act, *L.engine);
            if (!end) end = !L.metrics->add(L.obs, contact, act);
            if (L.quiet_capable) {
              read_metrics(L, q, i);
              q.msteps[i] = static_cast<double>(L.metrics->quiet_lane().steps);
            }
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
