#pragma once
// The core model's sample, written once. Private to hopslope_core.
//
// Every path that advances the core model goes through step_lane() below:
//  - core_step() (core_model.cpp): one sample of one hopper, on a `double` lane;
//  - core_run() (core_batch.cpp): many samples of one hopper, the same `double` lane kept
//    in registers;
//  - CoreBatch (core_batch.cpp): many hoppers, on GCC vectors of 2, 4 or 8 doubles;
//  - core_accelerations() (core_model.cpp): stages 1–2 only, on a `double` lane.
// A change to the physics is made here and nowhere else.
//
// The kernel is a template over a "lane" type O: O::V holds the numbers (a double, or a
// vector of doubles), O::M the conditions (a bool, or a vector of all-0/all-1 masks). The
// contact rules are written as masks and selects, so one lane of a vector and the
// `double` lane do the same IEEE operations in the same order and give the same bits.
// Work that only some lanes need (the flight rules, the stance rules, the free foot's
// divides, the sliding branch, the touchdown force) is done only when a lane of the
// vector needs it; for the `double` lane those are ordinary branches.
//
// Floating point: the build has -ffp-contract=off (no FMA). Keep every expression's
// operation order as it is; regrouping, reciprocals or FMA change the last bits of every
// trajectory, which tests/core_batch_test.cpp and the golden hash in
// tests/determinism_test.cpp catch.
#include <cmath>

#include "hopslope/core_model.hpp"
#include "hopslope/detail/lane_ops.hpp"

namespace hopslope::core_kernel {

// ---- The `double` lane (hopslope/detail/lane_ops.hpp; the vector lanes are in
// hopslope/detail/simd_lanes.hpp). ----
using lanes::ScalarOps;

// ---- The model's constants. ----
// Each is defined once, in ModelConsts, which reads it off the CoreModel on use:
// core_step() and core_accelerations() (one sample per call) take that. The runs of many
// samples (core_run, CoreBatch) take Consts, the same values computed once per call.
struct ModelConsts {
  const CoreModel& m;
  bool eq1() const { return m.integrator == Integrator::paper_eq1; }
  double neg_k() const { return -m.hopper.spring_k_N_per_m; }
  double d0() const { return m.hopper.rest_length_m; }
  double mb() const { return m.hopper.body_mass_kg; }
  double mf() const { return m.hopper.foot_mass_kg; }
  double gbx() const { return 0.0; }  // gravity = {0, -g}; 0 + F_x/m_b keeps -0 as +0
  double gbz() const { return -m.gravity_m_s2; }
  double gfx() const { return m.hopper.foot_mass_kg * 0.0; }  // m_f·gravity
  double gfz() const { return m.hopper.foot_mass_kg * -m.gravity_m_s2; }
  double rho() const { return m.hopper.foot_radius_m; }
  double nx() const { return x_of(m.slope.normal); }
  double nz() const { return z_of(m.slope.normal); }
  double tx() const { return x_of(m.slope.tangent); }
  double tz() const { return z_of(m.slope.tangent); }
  double mus() const { return m.mu_static; }
  double muk() const { return m.mu_kinetic; }
  double dt() const { return m.dt_s; }
  double half_dt() const { return 0.5 * m.dt_s; }
  double half_dt2() const { return 0.5 * m.dt_s * m.dt_s; }  // (½·Δt)·Δt
};

struct Consts {
  double neg_k_, d0_, mb_, mf_, gbx_, gbz_, gfx_, gfz_, rho_, nx_, nz_, tx_, tz_, mus_, muk_, dt_, half_dt_, half_dt2_;
  bool eq1_;
  bool eq1() const { return eq1_; }
  double neg_k() const { return neg_k_; }
  double d0() const { return d0_; }
  double mb() const { return mb_; }
  double mf() const { return mf_; }
  double gbx() const { return gbx_; }
  double gbz() const { return gbz_; }
  double gfx() const { return gfx_; }
  double gfz() const { return gfz_; }
  double rho() const { return rho_; }
  double nx() const { return nx_; }
  double nz() const { return nz_; }
  double tx() const { return tx_; }
  double tz() const { return tz_; }
  double mus() const { return mus_; }
  double muk() const { return muk_; }
  double dt() const { return dt_; }
  double half_dt() const { return half_dt_; }
  double half_dt2() const { return half_dt2_; }
};

inline Consts consts_of(const CoreModel& m) {
  const ModelConsts k{m};
  return {k.neg_k(), k.d0(), k.mb(), k.mf(),  k.gbx(), k.gbz(), k.gfx(),     k.gfz(),      k.rho(), k.nx(),
          k.nz(),    k.tx(), k.tz(), k.mus(), k.muk(), k.dt(),  k.half_dt(), k.half_dt2(), k.eq1()};
}

// The state of one lane (one hopper, or one hopper per vector element).
template <class O>
struct Lane {
  typename O::V bpx, bpz, bvx, bvz, fpx, fpz, fvx, fvz, actx, actz;
  typename O::M stance;
  // Diagnostics of the last sample (written only by a step with kDiag).
  typename O::V normal;
  typename O::M touchdown, sliding;
};

template <class O>
typename O::V sign_of(typename O::V v) {
  const typename O::V one = O::splat(1.0), minus_one = O::splat(-1.0), zero = O::splat(0.0);
  return O::sel(v > 0.0, one, O::sel(v < 0.0, minus_one, zero));
}

// What stages 1–2 decided for one sample.
template <class O>
struct Contact {
  typename O::V abx, abz;  // body acceleration
  typename O::V afx, afz;  // foot acceleration where the foot moves freely or slides (0 where it stops)
  typename O::V fvx, fvz;  // the foot velocity the sample started with
  typename O::M stops;     // the foot ends the sample at rest: eq. (4) impact, stick, or slip reversal
  typename O::M stick;     // of those, the ones held by static friction (acceleration 0, not −v/Δt)
  typename O::M td;        // eq. (4) touchdown in this sample
  typename O::M stance;    // the phase after the sample
  typename O::M slide;     // the foot slid (kinetic friction) in this sample
  typename O::V normal;    // N = −n·F in stance, the impact's normal force at touchdown, else 0 (kDiag only)
};

// Stages 1–2: forces (gravity, spring eqs. (2)–(3), actuator pair), then the contact of
// the foot with the slope: touchdown (eq. (4), a_f = −v_f/Δt), and in stance liftoff when
// N = −n·F ≤ 0, stick when v_t = 0 and |F_t| ≤ μs·N, else slide with μk against the slip
// (or the pull, from rest), coming to rest if the slip would reverse within the sample.
// kDiag: also compute the normal force, which nothing inside a run needs.
template <class O, bool kDiag, class C>
inline Contact<O> forces_and_contact(const C& c, const Lane<O>& s) {
  using V = typename O::V;
  using M = typename O::M;
  const V zero = O::splat(0.0);
  Contact<O> r;

  // Stage 1 — spring (as internal_forces() in hopper.hpp computes it) and actuator pair.
  const V dx = s.bpx - s.fpx;
  const V dz = s.bpz - s.fpz;
  const V len = O::sqrt(dx * dx + dz * dz);
  const V scale = (c.neg_k() * (len - c.d0())) / len;
  const M has_len = len > 0.0;
  const V sbx = O::sel(has_len, scale * dx, zero);
  const V sbz = O::sel(has_len, scale * dz, zero);
  r.abx = c.gbx() + (sbx + s.actx) / c.mb();
  r.abz = c.gbz() + (sbz + s.actz) / c.mb();
  const V ffx = c.gfx() + (-sbx - s.actx);  // non-contact force F on the foot
  const V ffz = c.gfz() + (-sbz - s.actz);

  // Stage 2 — contact of the foot. The flight rules are evaluated only if a lane is in
  // flight, the stance rules only if a lane is in stance (for the `double` lane: an
  // ordinary if/else); a mask left at its default is all-false.
  const M flight = O::mnot(s.stance);
  const V normal = -(c.nx() * ffx + c.nz() * ffz);  // N = −n·F
  const V nv = c.nx() * s.fvx + c.nz() * s.fvz;     // n·v_f
  const M none = O::mand(flight, s.stance);     // all-false
  M td = none, free_foot = none, in_stance = none, stick = none, slide = none, stops = none;
  V afx = zero, afz = zero;
  if (O::any(flight)) {
    // Touchdown, eq. (4): in flight, the foot inside the slope (c = n·r_f − ρ ≤ 0) and
    // moving into it.
    const V clear = (c.nx() * s.fpx + c.nz() * s.fpz) - c.rho();
    td = O::mand(flight, O::mand(clear <= 0.0, nv < 0.0));
    free_foot = O::mand(flight, O::mnot(td));
    stops = td;
  }
  if (O::any(s.stance)) {
    // Liftoff when the ground would have to pull (N ≤ 0); else stick or slide.
    const M lift = O::mand(s.stance, normal <= 0.0);
    in_stance = O::mand(s.stance, O::mnot(lift));
    free_foot = O::mor(free_foot, lift);
    const V ft = c.tx() * ffx + c.tz() * ffz;  // F_t = t·F
    const V vt = c.tx() * s.fvx + c.tz() * s.fvz;
    const M vt_zero = vt == 0.0;
    stick = O::mand(in_stance, O::mand(vt_zero, O::abs(ft) <= c.mus() * normal));
    slide = O::mand(in_stance, O::mnot(stick));
    stops = O::mor(stops, stick);
    if (O::any(slide)) {
      // Kinetic friction against the slip (or the pull, from rest); at rest instead if
      // the slip would reverse within the sample.
      const V dir = O::sel(vt_zero, sign_of<O>(ft), sign_of<O>(vt));
      const V at = (ft - c.muk() * normal * dir) / c.mf();
      const M reverse = O::mand(slide, O::mand(O::mnot(vt_zero), sign_of<O>(vt + at * c.dt()) != sign_of<O>(vt)));
      stops = O::mor(stops, reverse);
      const M moves = O::mand(slide, O::mnot(reverse));
      afx = O::sel(moves, at * c.tx(), afx);
      afz = O::sel(moves, at * c.tz(), afz);
    }
  }
  if (O::any(free_foot)) {
    afx = O::sel(free_foot, ffx / c.mf(), afx);
    afz = O::sel(free_foot, ffz / c.mf(), afz);
  }
  r.afx = afx;
  r.afz = afz;
  r.fvx = s.fvx;
  r.fvz = s.fvz;
  r.stops = stops;
  r.stick = stick;
  r.td = td;
  r.stance = O::mor(td, in_stance);
  r.slide = slide;
  if constexpr (kDiag) {
    V td_normal = zero;
    if (O::any(td)) td_normal = normal - (c.mf() * nv) / c.dt();  // −n·F − m_f·(n·v_f)/Δt
    r.normal = O::sel(td, td_normal, O::sel(in_stance, normal, zero));
  } else {
    r.normal = zero;
  }
  return r;
}

// Stage 3 — integration of one sample. Paper eq. (1) (kEq1): v[n] = v[n−1] + a·Δt,
// r[n] = r[n−1] + v[n−1]·Δt + ½·a·Δt²; else semi-implicit Euler (v first, then r with the
// new v). A foot that stops: a_f = −v_f/Δt in eq. (1) gives r += ½·v·Δt and v = 0, written
// out so that the foot is at rest exactly (the stick test needs v_t == 0, not 1e-19).
template <class O, bool kEq1, class C>
inline void integrate(const C& c, const Contact<O>& a, Lane<O>& s) {
  const typename O::V zero = O::splat(0.0);
  if constexpr (kEq1) {
    s.bpx = s.bpx + (c.dt() * s.bvx + c.half_dt2() * a.abx);
    s.bpz = s.bpz + (c.dt() * s.bvz + c.half_dt2() * a.abz);
    s.bvx = s.bvx + c.dt() * a.abx;
    s.bvz = s.bvz + c.dt() * a.abz;
    s.fpx = O::sel(a.stops, s.fpx + c.half_dt() * s.fvx, s.fpx + (c.dt() * s.fvx + c.half_dt2() * a.afx));
    s.fpz = O::sel(a.stops, s.fpz + c.half_dt() * s.fvz, s.fpz + (c.dt() * s.fvz + c.half_dt2() * a.afz));
    s.fvx = O::sel(a.stops, zero, s.fvx + c.dt() * a.afx);
    s.fvz = O::sel(a.stops, zero, s.fvz + c.dt() * a.afz);
  } else {
    s.bvx = s.bvx + c.dt() * a.abx;
    s.bvz = s.bvz + c.dt() * a.abz;
    s.bpx = s.bpx + c.dt() * s.bvx;
    s.bpz = s.bpz + c.dt() * s.bvz;
    s.fvx = O::sel(a.stops, zero, s.fvx + c.dt() * a.afx);
    s.fvz = O::sel(a.stops, zero, s.fvz + c.dt() * a.afz);
    s.fpx = O::sel(a.stops, s.fpx, s.fpx + c.dt() * s.fvx);
    s.fpz = O::sel(a.stops, s.fpz, s.fpz + c.dt() * s.fvz);
  }
}

// One sample on every lane of `s`. kDiag: also write the diagnostics (normal force,
// touchdown and sliding flags), which nothing inside a run reads.
template <class O, bool kEq1, bool kDiag, class C>
inline void step_lane(const C& c, Lane<O>& s) {
  const Contact<O> a = forces_and_contact<O, kDiag>(c, s);
  if constexpr (kDiag) {
    s.normal = a.normal;
    s.touchdown = a.td;
    s.sliding = a.slide;
  }
  s.stance = a.stance;
  integrate<O, kEq1>(c, a, s);
}

// ---- A CoreState on the `double` lane and back. ----
inline Lane<ScalarOps> lane_of(const CoreState& st, const Actuation& act) {
  return {x_of(st.s.body_pos_m),     z_of(st.s.body_pos_m),     x_of(st.s.body_vel_m_s), z_of(st.s.body_vel_m_s),
          x_of(st.s.foot_pos_m),     z_of(st.s.foot_pos_m),     x_of(st.s.foot_vel_m_s), z_of(st.s.foot_vel_m_s),
          x_of(act.force_on_body_N), z_of(act.force_on_body_N), st.phase == ContactPhase::stance,
          st.normal_force_N,     st.touchdown,          st.sliding};
}

// Everything but the sample count and the time, which the caller advances.
inline void store_lane(const Lane<ScalarOps>& s, CoreState& st) {
  st.s = {Vec3{s.bpx, 0.0, s.bpz}, Vec3{s.bvx, 0.0, s.bvz}, Vec3{s.fpx, 0.0, s.fpz}, Vec3{s.fvx, 0.0, s.fvz}};
  st.phase = s.stance ? ContactPhase::stance : ContactPhase::flight;
  st.normal_force_N = s.normal;
  st.touchdown = s.touchdown;
  st.sliding = s.sliding;
}

}  // namespace hopslope::core_kernel
