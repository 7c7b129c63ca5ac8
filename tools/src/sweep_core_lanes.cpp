// Core-model runs as lanes of one CoreBatch, each with its own compensator (see
// sweep_core_lanes.hpp). The per-lane bookkeeping is run_scenario()'s, in the same order.
#include "hopslope/sweep_core_lanes.hpp"

#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>

#include "hopslope/core_contact.hpp"
#include "hopslope/report.hpp"

// The quiet pass below runs on the kernel's vector lanes (GCC vectors compiled inside
// target-specific wrappers with `flatten`, as core_batch.cpp does).
#pragma GCC diagnostic ignored "-Wpsabi"
#include "core_kernel.hpp"  // ScalarOps
#include "simd_lanes.hpp"

namespace hopslope {

std::string core_model_key(const Scenario& sc) {
  // The parameters a CoreModel is not built from (make_core_model reads the hopper, the
  // ground, dt, gravity and the integrator); each must be a key of the parameter table, so
  // that a renamed key fails here instead of silently splitting batches.
  static const char* const kNotInModel[] = {
      "drop_height_m",   "tilt_deg",         "foot_x_m",           "leg_stretch_m",   "duration_s",
      "fall_tilt_deg",   "decimation",       "control",            "gamma_kg_per_s",  "stance_window_s",
      "touchdown_angle_deg", "control_rate_hz", "servo_time_s",    "min_horizon_s",   "eq11_flight_weight",
      "arrive_early_s",  "assumed_mu",       "friction_use",       "impact_model",
      "assumed_slope_error_deg", "assumed_body_mass_kg", "assumed_foot_mass_kg", "assumed_spring_k_N_per_m",
      // The sensing layer (each lane has its own, as run_scenario() does).
      "sense_pos_noise_m", "sense_vel_noise_m_s", "sense_leg_angle_noise_deg", "sense_leg_rate_noise_deg_per_s",
      "contact_miss_prob", "contact_false_prob", "sense_delay_s", "sense_pos_quantum_m", "sense_vel_quantum_m_s",
      "actuator_delay_s", "actuator_bandwidth_Hz", "actuator_quantum_N", "seed"};
  nlohmann::json p = params_json(sc);
  for (const char* k : kNotInModel) {
    if (!p.contains(k)) throw std::logic_error(std::string("core_model_key: '") + k + "' is not a parameter key");
    p.erase(k);
  }
  return p.dump();
}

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
  // The quiet pass (below): whether this lane takes part, whether the arrays hold samples
  // its objects have not seen, and what write_objects() gives them then.
  bool quiet_capable = false;
  bool dirty = false;
  CoreState cur;     // the state after the sample
  Observation prev;  // the observation before it
  long long prev_sample = 0;
  long long metric_steps = 0;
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
// After each sample, health.check() and metrics.add() of most lanes only advance a few
// accumulators: no check fails, the hop cycle has no event, no skip is in progress, the
// tilt is no new maximum (MetricsAccumulator::QuietLane, HealthMonitor::QuietLane). The
// quiet pass computes those samples for every lane at once, with the same IEEE
// operations in the same order as check(), add(), HopCycle::update(), LegTilt and
// core_contact_report() (the planar state's y components are +0 and enter every dot
// product, norm and cross product as they do there), and says which lanes were quiet;
// every other lane's sample goes to the objects themselves, which are brought up to date
// from these arrays first and read back after. So each lane's result is the single run's
// bit for bit (tests/sweep_core_lanes_test.cpp).

// The arrays, one entry per lane, padded to a multiple of 8. Masks are 0 or ~0.
struct QuietArrays {
#define HOPSLOPE_QUIET_DOUBLES(X)                                                                         \
  X(bpx) X(bpz) X(bvx) X(bvz) X(fpx) X(fpz) X(fvx) X(fvz) X(t)               /* the state after the sample */ \
  X(pbpx) X(pbpz) X(pbvx) X(pbvz) X(pfpx) X(pfpz) X(pfvx) X(pfvz)           /* and before it */             \
  X(ax) X(ay) X(az)                                                          /* the actuation applied */     \
  X(e0) X(allow) X(tan_fall) X(bx0) X(by0)                                   /* per-lane constants */        \
  X(cstart) X(liftoff) X(gap_start)                                         /* read */                      \
  X(tan_max) X(max_tilt) X(apex) X(path) X(net) X(ppen) X(pforce) X(pcouple) X(mwork) X(imp) X(maxd) X(lcfx) X(lcfy) X(lcfz)       \
  X(hwork) X(maxex) X(hpen)                                                  /* written */
#define HOPSLOPE_QUIET_MASKS(X) X(contact) X(live) X(quiet) X(in_contact) X(in_stance) X(hop_pending) X(in_flight) X(have_cf)
#define HOPSLOPE_DECLARE_DOUBLE(n) std::vector<double> n;
#define HOPSLOPE_DECLARE_MASK(n) std::vector<long long> n;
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
  double nx, ny, nz, rho, rb;        // core_contact_report(): the model's slope and spheres
  double cnx, cny, cnz, ctx, cty, ctz, cax, cay, caz, crb, bounce_max, cphi;  // the metrics' hop cycle
  double mtx, mty, mtz, max_, may, maz, tan_phi, dt;                    // the metrics' slope, dt
  double mb, mf, k, d0, g, hdt;      // the health check: energy, dt
};

static long long mask_of(bool b) { return b ? ~0LL : 0LL; }

template <class O>
[[gnu::always_inline]] inline void ld(typename O::V& v, const std::vector<double>& a, std::size_t i) {
  if constexpr (O::width == 1) v = a[i];
  else std::memcpy(&v, a.data() + i, sizeof v);
}
template <class O>
[[gnu::always_inline]] inline void ldm(typename O::M& m, const std::vector<long long>& a, std::size_t i) {
  if constexpr (O::width == 1) m = a[i] != 0;
  else std::memcpy(&m, a.data() + i, sizeof m);
}
// a[i] = m ? v : a[i]
template <class O>
[[gnu::always_inline]] inline void st(std::vector<double>& a, std::size_t i, const typename O::M& m, const typename O::V& v) {
  typename O::V old;
  ld<O>(old, a, i);
  const typename O::V x = O::sel(m, v, old);
  if constexpr (O::width == 1) a[i] = x;
  else std::memcpy(a.data() + i, &x, sizeof x);
}
template <class O>
[[gnu::always_inline]] inline void stm(std::vector<long long>& a, std::size_t i, const typename O::M& m) {
  if constexpr (O::width == 1) a[i] = m ? ~0LL : 0LL;
  else std::memcpy(a.data() + i, &m, sizeof m);
}

template <class O>
inline void quiet_group(const QuietConsts& k, QuietArrays& q, std::size_t i) {
  using V = typename O::V;
  using M = typename O::M;
  const V zero{};  // +0: the y of every planar position and velocity
#define HOPSLOPE_LD(n) V n; ld<O>(n, q.n, i);
#define HOPSLOPE_LDM(n) M n; ldm<O>(n, q.n, i);
  HOPSLOPE_QUIET_DOUBLES(HOPSLOPE_LD)
  HOPSLOPE_QUIET_MASKS(HOPSLOPE_LDM)
#undef HOPSLOPE_LD
#undef HOPSLOPE_LDM
  (void)quiet;
  // std::max(a, b): (a < b) ? b : a. Eigen's dot product of two Vec3: (x·x' + y·y') + z·z'.
  // (Macros, not lambdas: a lambda returning a vector is a function of its own, outside
  // the wrapper's target, whose vector return GCC's -Wpsabi rightly flags.)
#define HOPSLOPE_MAX(a, b) O::sel((a) < (b), (b), (a))
#define HOPSLOPE_DOT3(ax_, ay_, az_, bx_, by_, bz_) (((ax_) * (bx_) + (ay_) * (by_)) + (az_) * (bz_))

  // core_contact_report(): penetration and the body's touch.
  const V clear_f = HOPSLOPE_DOT3(zero + k.nx, zero + k.ny, zero + k.nz, fpx, zero, fpz) - k.rho;
  const V pen = O::sel(clear_f < 0.0, -clear_f, zero);
  const M body_touch = HOPSLOPE_DOT3(zero + k.nx, zero + k.ny, zero + k.nz, bpx, zero, bpz) - k.rb <= 0.0;

  // HealthMonitor::check() that passes.
  const V fin = ((((bpx - bpx) + (bpz - bpz)) + ((bvx - bvx) + (bvz - bvz))) +
                 (((fpx - fpx) + (fpz - fpz)) + ((fvx - fvx) + (fvz - fvz)))) +
                (((ax - ax) + (ay - ay)) + ((az - az) + (t - t)));
  const V rvx = 0.5 * ((bvx - fvx) + (pbvx - pfvx));
  const V rvy = 0.5 * ((zero - zero) + (zero - zero));
  const V rvz = 0.5 * ((bvz - fvz) + (pbvz - pfvz));
  const V hwork1 = hwork + HOPSLOPE_DOT3(ax, ay, az, rvx, rvy, rvz) * k.hdt;
  const V dx = bpx - fpx, dy = zero - zero, dz = bpz - fpz;
  const V stretch = O::sqrt((dx * dx + dy * dy) + dz * dz) - k.d0;
  const V energy = 0.5 * k.mb * HOPSLOPE_DOT3(bvx, zero, bvz, bvx, zero, bvz) + 0.5 * k.mf * HOPSLOPE_DOT3(fvx, zero, fvz, fvx, zero, fvz) +
                   k.g * (k.mb * bpz + k.mf * fpz) + 0.5 * k.k * stretch * stretch;
  const V excess = energy - e0 - hwork1;
  const M ok_health = O::mand(O::mand(fin == 0.0, excess - excess == 0.0),
                              O::mand(O::mnot(excess > allow), pen <= k.rho));

  // HopCycle::update() of the metrics without an event: the same contact, no loading, no
  // fall, no hop completed.
  const V u = HOPSLOPE_DOT3(zero + k.cnx, zero + k.cny, zero + k.cnz, dx, dy, dz);
  const V v = HOPSLOPE_DOT3(zero + k.ctx, zero + k.cty, zero + k.ctz, dx, dy, dz);
  const V w = HOPSLOPE_DOT3(zero + k.cax, zero + k.cay, zero + k.caz, dx, dy, dz);
  const V r = (O::abs(dx) + O::abs(dy)) + O::abs(dz);
  const V tangential = O::sel(w == 0.0, O::abs(v), O::sqrt(v * v + w * w));
  // LegTilt::certainly_below(q)
#define HOPSLOPE_BELOW(qq) O::mand(O::mand((qq) < 10.0, u > 0.0), tangential + 1e-9 * r <= u * (qq) * (1.0 - 1e-9))
  const M loads = O::mand(O::mand(contact, O::mnot(in_stance)), t - cstart >= k.bounce_max);
  const M hops = O::mand(hop_pending, t - liftoff >= k.bounce_max);
  const V clear_b = HOPSLOPE_DOT3(zero + k.cnx, zero + k.cny, zero + k.cnz, bpx, zero, bpz) - k.crb;
  M ok = O::mand(live, O::mand(ok_health, contact == in_contact));
  ok = O::mand(ok, O::mnot(O::mor(O::mor(loads, hops), O::mor(body_touch, clear_b <= 0.0))));
  ok = O::mand(ok, HOPSLOPE_BELOW(tan_fall));

  // MetricsAccumulator::add() without an event.
  const V height = bpz - bpx * k.tan_phi;
  const V apex1 = O::sel(in_flight, HOPSLOPE_MAX(apex, height), apex);
  const V dfx = fpx - pfpx, dfy = zero - zero, dfz = fpz - pfpz;
  const V ds = HOPSLOPE_DOT3(zero + k.mtx, zero + k.mty, zero + k.mtz, dfx, dfy, dfz);
  const V dc = HOPSLOPE_DOT3(zero + k.max_, zero + k.may, zero + k.maz, dfx, dfy, dfz);
  const M slips = O::mand(in_contact, contact);
  const V path1 = O::sel(slips, path + O::sel(dc == 0.0, O::abs(ds), O::sqrt(ds * ds + dc * dc)), path);
  const V net1 = O::sel(slips, net + ds, net);
  ok = O::mand(ok, O::mor(slips, O::mnot(gap_start >= 0.0)));  // a skip in progress: add()
  ok = O::mand(ok, O::mor(O::mnot(contact), have_cf));         // the first contact foot: add()
  const V ppen1 = HOPSLOPE_MAX(ppen, pen);
  const V pmag = O::sqrt((ax * ax + ay * ay) + az * az);
  const V pforce1 = HOPSLOPE_MAX(pforce, pmag);
  const V ddx = pbpx - pfpx, ddy = zero - zero, ddz = pbpz - pfpz;
  const V cx = ddy * az - ddz * ay, cy = ddz * ax - ddx * az, cz = ddx * ay - ddy * ax;
  const V couple = O::sel(O::mand(cx == 0.0, cz == 0.0), O::abs(cy), O::sqrt((cx * cx + cy * cy) + cz * cz));
  const V pcouple1 = HOPSLOPE_MAX(pcouple, couple);
  const V mwork1 = mwork + HOPSLOPE_DOT3(ax, ay, az, rvx, rvy, rvz) * k.dt;
  const V imp1 = imp + pmag * k.dt;
  // The largest tilt: a tilt not certainly below the largest so far is computed exactly,
  // LegTilt::exact() in the plane (an atan2 per lane, as add() calls it).
  const M new_max = O::mand(ok, O::mnot(HOPSLOPE_BELOW(tan_max)));
  ok = O::mand(ok, O::mor(O::mnot(new_max), O::mand(w == 0.0, dy == 0.0)));  // out of the plane: add()
  V max_tilt1 = max_tilt, tan_max1 = tan_max;
  if (O::any(O::mand(ok, new_max))) {
    const V tan_tilt = O::sel(u > 0.0, tangential / u, zero + std::numeric_limits<double>::infinity());
    if constexpr (O::width == 1) {
      if (ok && new_max) {
        max_tilt1 = HOPSLOPE_MAX(max_tilt, rad_to_deg(std::abs(std::atan2(dx, dz) + k.cphi)));
        tan_max1 = HOPSLOPE_MAX(tan_max, tan_tilt);
      }
    } else {
      for (int l = 0; l < O::width; ++l) {
        if (ok[l] == 0 || new_max[l] == 0) continue;
        const double deg = rad_to_deg(std::abs(std::atan2(dx[l], dz[l]) + k.cphi));
        max_tilt1[l] = max_tilt[l] < deg ? deg : max_tilt[l];
        tan_max1[l] = tan_max[l] < tan_tilt[l] ? tan_tilt[l] : tan_max[l];
      }
    }
  }
  const V hx = bpx - bx0, hy = zero - by0;
  const V maxd1 = HOPSLOPE_MAX(maxd, O::sel(hy == 0.0, O::abs(hx), O::sqrt(hx * hx + hy * hy)));

  stm<O>(q.quiet, i, ok);
  st<O>(q.hwork, i, ok, hwork1);
  st<O>(q.maxex, i, ok, HOPSLOPE_MAX(maxex, excess));
  st<O>(q.hpen, i, ok, HOPSLOPE_MAX(hpen, pen));
  st<O>(q.apex, i, ok, apex1);
  st<O>(q.path, i, ok, path1);
  st<O>(q.net, i, ok, net1);
  st<O>(q.lcfx, i, O::mand(ok, contact), fpx);
  st<O>(q.lcfy, i, O::mand(ok, contact), zero);
  st<O>(q.lcfz, i, O::mand(ok, contact), fpz);
  st<O>(q.ppen, i, ok, ppen1);
  st<O>(q.pforce, i, ok, pforce1);
  st<O>(q.pcouple, i, ok, pcouple1);
  st<O>(q.mwork, i, ok, mwork1);
  st<O>(q.imp, i, ok, imp1);
  st<O>(q.maxd, i, ok, maxd1);
  st<O>(q.max_tilt, i, ok, max_tilt1);
  st<O>(q.tan_max, i, ok, tan_max1);
#undef HOPSLOPE_MAX
#undef HOPSLOPE_DOT3
#undef HOPSLOPE_BELOW
}

template <class O>
inline void quiet_all(const QuietConsts& k, QuietArrays& q, std::size_t n) {
  for (std::size_t i = 0; i < n; i += O::width) quiet_group<O>(k, q, i);
}
[[gnu::flatten]] void quiet_scalar(const QuietConsts& k, QuietArrays& q, std::size_t n) {
  quiet_all<core_kernel::ScalarOps>(k, q, n);
}
[[gnu::flatten]] void quiet_sse2(const QuietConsts& k, QuietArrays& q, std::size_t n) {
  quiet_all<simd_lanes::Sse2Ops>(k, q, n);
}
[[gnu::target("avx2"), gnu::flatten]] void quiet_avx2(const QuietConsts& k, QuietArrays& q, std::size_t n) {
  quiet_all<simd_lanes::Avx2Ops>(k, q, n);
}
[[gnu::target("avx512f"), gnu::flatten]] void quiet_avx512(const QuietConsts& k, QuietArrays& q, std::size_t n) {
  quiet_all<simd_lanes::Avx512Ops>(k, q, n);
}

// The objects' fields into lane i of the arrays, and back.
void read_objects(const LaneRun& L, QuietArrays& q, std::size_t i) {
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
void write_objects(const QuietArrays& q, std::size_t i, const Observation& prev, long long steps, long long prev_sample,
                   LaneRun& L) {
  MetricsAccumulator::QuietLane m;
  m.steps = steps;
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
  m.prev = prev;
  L.metrics->set_quiet_lane(m);
  HealthMonitor::QuietLane h;
  h.work_J = q.hwork[i];
  h.max_excess_J = q.maxex[i];
  h.max_penetration_m = q.hpen[i];
  h.last_ok = prev;
  h.last_ok_sample = prev_sample;
  L.health->set_quiet_lane(h);
}

}  // namespace

std::vector<RunResult> run_core_lanes(const std::vector<const Scenario*>& lanes, const std::atomic<int>* stop,
                                      SimdIsa isa, CoreLaneStats* stats) {
  std::vector<RunResult> results(lanes.size());
  if (lanes.empty()) return results;
  for (const Scenario* sc : lanes)
    if (!core_lane_capable(*sc)) throw ParamError("mu_sigma", "run_core_lanes: friction that varies per touchdown cannot run as a lane");
  const std::string key = core_model_key(*lanes.front());
  for (const Scenario* sc : lanes) {
    validate(*sc);
    if (core_model_key(*sc) != key) throw ParamError("lanes", "the scenarios of one core batch must share one model");
  }
  const CoreModel model = make_core_model(*lanes.front());
  CoreBatch batch(model, lanes.size());
  std::vector<LaneRun> run(lanes.size());
  std::size_t live = 0;
  long long longest = 0;
  for (std::size_t i = 0; i < lanes.size(); ++i) {
    LaneRun& L = run[i];
    L.sc = lanes[i];
    L.engine = create_engine("core", *L.sc);
    L.comp.emplace(*L.sc);
    L.start = make_core_state(model, *L.sc);
    L.obs = {L.start.time_s, L.start.s, L.start.phase};
    if (L.sc->sensing.active()) {
      L.sensing.emplace(L.sc->sensing, L.sc->sim.dt_s);
      L.seen = L.sensing->sense(0, L.obs);
    }
    L.metrics.emplace(*L.sc, L.obs);
    L.health.emplace(*L.sc, L.obs);
    L.steps = sample_count(*L.sc);
    batch.set_state(i, L.start);
    L.live = true;
    if (L.health->status() != RunStatus::ok || L.steps <= 0) {
      finish_lane(L, results[i]);
      continue;
    }
    ++live;
    longest = std::max(longest, L.steps);
  }
  // The quiet pass: for planar slopes (the lanes' y components are then +0, which the
  // pass relies on) and a core engine without a fault, which never has one.
  const SimdIsa quiet_isa = isa == SimdIsa::best ? best_simd_isa() : isa;
  if (!simd_isa_supported(quiet_isa)) throw ParamError("isa", std::string(to_string(quiet_isa)) + " is not supported here");
  void (*const quiet_pass)(const QuietConsts&, QuietArrays&, std::size_t) =
      quiet_isa == SimdIsa::avx512 ? &quiet_avx512
      : quiet_isa == SimdIsa::avx2 ? &quiet_avx2
      : quiet_isa == SimdIsa::sse2 ? &quiet_sse2
                                   : &quiet_scalar;
  const std::size_t padded = (lanes.size() + 7) / 8 * 8;
  QuietArrays q(padded);
  QuietConsts k{};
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
  }
  for (std::size_t i = 0; i < run.size(); ++i) {
    LaneRun& L = run[i];
    if (!L.live) continue;
    const MetricsAccumulator& m = *L.metrics;
    L.quiet_capable = model.slope.planar() && m.slope().planar() && m.cycle().def().slope.planar() && L.engine->fault().empty();
    L.prev = L.obs;
    q.live[i] = mask_of(L.quiet_capable);
    q.tan_fall[i] = m.cycle().tan_fall_tilt();
    q.bx0[i] = x_of(m.body_start());
    q.by0[i] = y_of(m.body_start());
    q.pbpx[i] = x_of(L.obs.state.body_pos_m), q.pbpz[i] = z_of(L.obs.state.body_pos_m);
    q.pbvx[i] = x_of(L.obs.state.body_vel_m_s), q.pbvz[i] = z_of(L.obs.state.body_vel_m_s);
    q.pfpx[i] = x_of(L.obs.state.foot_pos_m), q.pfpz[i] = z_of(L.obs.state.foot_pos_m);
    q.pfvx[i] = x_of(L.obs.state.foot_vel_m_s), q.pfvz[i] = z_of(L.obs.state.foot_vel_m_s);
    read_objects(L, q, i);
  }
  // Brings lane i's objects up to the arrays.
  auto sync = [&](std::size_t i) {
    LaneRun& L = run[i];
    if (!L.dirty) return;
    write_objects(q, i, L.prev, L.metric_steps, L.prev_sample, L);
    L.dirty = false;
  };
  long long lane_samples = 0, quiet_samples = 0;
  constexpr long long kStopMask = kStopCheckSamples - 1;
  const Actuation zero{};
  // A finished lane goes back to its start with no force and keeps stepping unseen: a
  // harmless, finite state (no NaN or subnormal slow paths) until the batch ends.
  auto retire = [&](std::size_t i) {
    batch.set_state(i, run[i].start);
    batch.set_actuation(i, zero);
    q.live[i] = 0;
    --live;
  };
  for (long long n = 0; live > 0 && n < longest;) {
    for (std::size_t i = 0; i < run.size(); ++i) {
      LaneRun& L = run[i];
      if (!L.live) continue;
      L.act = L.sensing ? L.sensing->actuate(L.comp->update(L.seen)) : L.comp->update(L.obs);
      if (!L.health->check_command(n + 1, L.obs.time_s, L.act)) {
        sync(i);
        finish_lane(L, results[i]);
        retire(i);
        continue;
      }
      batch.set_actuation(i, L.act);
      q.ax[i] = x_of(L.act.force_on_body_N);
      q.ay[i] = y_of(L.act.force_on_body_N);
      q.az[i] = z_of(L.act.force_on_body_N);
    }
    if (live == 0) break;
    batch.run(1, 1, isa);
    ++n;
    const bool check_stop = (n & kStopMask) == 0 && stop != nullptr && stop->load(std::memory_order_relaxed) != 0;
    for (std::size_t i = 0; i < run.size(); ++i) {
      LaneRun& L = run[i];
      if (!L.live) continue;
      L.cur = batch.state(i);
      const HopperState& s = L.cur.s;
      L.obs = {L.cur.time_s, s, L.cur.phase};
      if (L.sensing) L.seen = L.sensing->sense(n, L.obs);
      q.bpx[i] = x_of(s.body_pos_m), q.bpz[i] = z_of(s.body_pos_m);
      q.bvx[i] = x_of(s.body_vel_m_s), q.bvz[i] = z_of(s.body_vel_m_s);
      q.fpx[i] = x_of(s.foot_pos_m), q.fpz[i] = z_of(s.foot_pos_m);
      q.fvx[i] = x_of(s.foot_vel_m_s), q.fvz[i] = z_of(s.foot_vel_m_s);
      q.t[i] = L.cur.time_s;
      q.contact[i] = mask_of(L.cur.phase == ContactPhase::stance);
    }
    quiet_pass(k, q, padded);
    for (std::size_t i = 0; i < run.size(); ++i) {
      LaneRun& L = run[i];
      if (!L.live) continue;
      bool end = false;
      ++lane_samples;
      if (q.quiet[i] != 0) {
        ++quiet_samples;
        ++L.metric_steps;
        L.dirty = true;
      } else {
        sync(i);
        const ContactReport contact = core_contact_report(model, L.cur);
        end = !L.health->check(n, L.obs, contact, L.act, *L.engine);
        if (!end) end = !L.metrics->add(L.obs, contact, L.act);
        if (L.quiet_capable) {
          read_objects(L, q, i);
          L.metric_steps = L.metrics->quiet_lane().steps;
        }
      }
      L.prev = L.obs;
      L.prev_sample = n;
      q.pbpx[i] = q.bpx[i], q.pbpz[i] = q.bpz[i], q.pbvx[i] = q.bvx[i], q.pbvz[i] = q.bvz[i];
      q.pfpx[i] = q.fpx[i], q.pfpz[i] = q.fpz[i], q.pfvx[i] = q.fvx[i], q.pfvz[i] = q.fvz[i];
      if (!end && check_stop) {  // run_loop checks the stop flag before its loop condition
        sync(i);
        L.health->interrupt(n, L.obs.time_s);
        end = true;
      }
      if (!end && n >= L.steps) end = true;
      if (end) {
        sync(i);
        finish_lane(L, results[i]);
        retire(i);
      }
    }
  }
  if (stats != nullptr) {
    stats->lane_samples += lane_samples;
    stats->quiet_samples += quiet_samples;
  }
  return results;
}

}  // namespace hopslope
