#pragma once
// The core model's sample, written once. Private to hopslope_core.
//
// Every path that advances the core model goes through step_lane() below:
//  - core_step() (core_model.cpp): one sample of one hopper, on a `double` lane;
//  - core_run() (core_batch.cpp): many samples of one hopper, the same `double` lane kept
//    in registers;
//  - CoreBatch (core_batch.cpp): many hoppers, on GCC vectors of 2, 4 or 8 doubles;
//  - core_accelerations() (core_model.cpp): stages 1–2 only, on a `double` lane;
//  - core3_step() and core3_run() (core3d.cpp): the same sample in space.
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
// It is also a template over the dimension, kDim: 2 for the sagittal (x–z) plane, 3 for
// space (core3d.hpp). The planar lane state has no y components at all (Lane<O, 2>); the
// spatial one adds them (Lane<O, 3>), and every y term is written inside an
// `if constexpr (kDim == 3)` or a helper that keeps the planar expression as it was. In
// space each sum keeps the planar order with its y term in the middle
// ((x·x' + y·y') + z·z', as Eigen's dot product of a Vec3 adds), and the friction cone is
// circular: the stick test compares |F_t| with μs·N, kinetic friction acts against the
// slip velocity as a vector. With y = 0 those add ±0 and take the planar rule's branch,
// so a planar scenario in space gives the planar bits (tests/core3d_test.cpp).
//
// Floating point: the build has -ffp-contract=off (no FMA). Keep every expression's
// operation order as it is; regrouping, reciprocals or FMA change the last bits of every
// trajectory, which tests/core_batch_test.cpp, tests/core3d_test.cpp and the golden hash
// in tests/determinism_test.cpp catch.
#include <emmintrin.h>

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
  // In space only: the y components, and the across direction t2 (hopper.hpp's Slope).
  double gby() const { return 0.0; }  // gravity = {0, 0, -g}
  double gfy() const { return m.hopper.foot_mass_kg * 0.0; }
  double ny() const { return y_of(m.slope.normal); }
  double ty() const { return y_of(m.slope.tangent); }
  double ax() const { return x_of(m.slope.across); }
  double ay() const { return y_of(m.slope.across); }
  double az() const { return z_of(m.slope.across); }
  double mus() const { return m.mu_static; }
  double muk() const { return m.mu_kinetic; }
  double dt() const { return m.dt_s; }
  double half_dt() const { return 0.5 * m.dt_s; }
  double half_dt2() const { return 0.5 * m.dt_s * m.dt_s; }  // (½·Δt)·Δt
};

struct Consts {
  double neg_k_, d0_, mb_, mf_, gbx_, gbz_, gfx_, gfz_, rho_, nx_, nz_, tx_, tz_, mus_, muk_, dt_, half_dt_, half_dt2_;
  bool eq1_;
  double gby_, gfy_, ny_, ty_, ax_, ay_, az_;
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
  double gby() const { return gby_; }
  double gfy() const { return gfy_; }
  double ny() const { return ny_; }
  double ty() const { return ty_; }
  double ax() const { return ax_; }
  double ay() const { return ay_; }
  double az() const { return az_; }
  double mus() const { return mus_; }
  double muk() const { return muk_; }
  double dt() const { return dt_; }
  double half_dt() const { return half_dt_; }
  double half_dt2() const { return half_dt2_; }
};

inline Consts consts_of(const CoreModel& m) {
  const ModelConsts k{m};
  return {k.neg_k(), k.d0(), k.mb(), k.mf(),  k.gbx(), k.gbz(), k.gfx(),     k.gfz(),      k.rho(), k.nx(),
          k.nz(),    k.tx(), k.tz(), k.mus(), k.muk(), k.dt(),  k.half_dt(), k.half_dt2(), k.eq1(),
          k.gby(),   k.gfy(), k.ny(), k.ty(), k.ax(), k.ay(), k.az()};
}

// The state of one lane (one hopper, or one hopper per vector element): in the x–z plane
// (kDim = 2), or in space (kDim = 3: the y components as well).
template <class O, int kDim = 2>
struct Lane;

template <class O>
struct Lane<O, 2> {
  typename O::V bpx, bpz, bvx, bvz, fpx, fpz, fvx, fvz, actx, actz;
  typename O::M stance;
  // Diagnostics of the last sample (written only by a step with kDiag).
  typename O::V normal;
  typename O::M touchdown, sliding;
};

template <class O>
struct Lane<O, 3> : Lane<O, 2> {
  typename O::V bpy, bvy, fpy, fvy, acty;
};

template <class O>
typename O::V sign_of(typename O::V v) {
  const typename O::V one = O::splat(1.0), minus_one = O::splat(-1.0), zero = O::splat(0.0);
  return O::sel(v > 0.0, one, O::sel(v < 0.0, minus_one, zero));
}

// x + y + z terms in the dimension's order: (x + y) + z in space; x + z in the plane,
// which has no y term (the y argument, there a product with 0, is dropped unused).
template <int kDim, class V>
inline V sum_xyz(const V& x, const V& y, const V& z) {
  if constexpr (kDim == 3) return (x + y) + z;
  else return x + z;
}

// What stages 1–2 decided for one sample.
template <class O, int kDim = 2>
struct Contact;

template <class O>
struct Contact<O, 2> {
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

template <class O>
struct Contact<O, 3> : Contact<O, 2> {
  typename O::V aby, afy, fvy;
};

// Stages 1–2: forces (gravity, spring eqs. (2)–(3), actuator pair), then the contact of
// the foot with the slope: touchdown (eq. (4), a_f = −v_f/Δt), and in stance liftoff when
// N = −n·F ≤ 0, stick when v_t = 0 and |F_t| ≤ μs·N, else slide with μk against the slip
// (or the pull, from rest), coming to rest if the slip would reverse within the sample.
// kDiag: also compute the normal force, which nothing inside a run needs.
template <class O, bool kDiag, class C, int kDim>
inline Contact<O, kDim> forces_and_contact(const C& c, const Lane<O, kDim>& s) {
  using V = typename O::V;
  using M = typename O::M;
  constexpr bool k3 = kDim == 3;
  const V zero = O::splat(0.0);
  Contact<O, kDim> r;

  // Stage 1 — spring (as internal_forces() in hopper.hpp computes it) and actuator pair.
  const V dx = s.bpx - s.fpx;
  const V dz = s.bpz - s.fpz;
  V dy = zero;
  if constexpr (k3) dy = s.bpy - s.fpy;
  const V len = O::sqrt(sum_xyz<kDim>(dx * dx, dy * dy, dz * dz));
  const V scale = (c.neg_k() * (len - c.d0())) / len;
  const M has_len = len > 0.0;
  const V sbx = O::sel(has_len, scale * dx, zero);
  const V sbz = O::sel(has_len, scale * dz, zero);
  r.abx = c.gbx() + (sbx + s.actx) / c.mb();
  r.abz = c.gbz() + (sbz + s.actz) / c.mb();
  const V ffx = c.gfx() + (-sbx - s.actx);  // non-contact force F on the foot
  const V ffz = c.gfz() + (-sbz - s.actz);
  V ffy = zero, fvy = zero;
  if constexpr (k3) {
    const V sby = O::sel(has_len, scale * dy, zero);
    r.aby = c.gby() + (sby + s.acty) / c.mb();
    ffy = c.gfy() + (-sby - s.acty);
    fvy = s.fvy;
  }

  // Stage 2 — contact of the foot. The flight rules are evaluated only if a lane is in
  // flight, the stance rules only if a lane is in stance (for the `double` lane: an
  // ordinary if/else); a mask left at its default is all-false.
  const M flight = O::mnot(s.stance);
  const V normal = -sum_xyz<kDim>(c.nx() * ffx, c.ny() * ffy, c.nz() * ffz);  // N = −n·F
  const V nv = sum_xyz<kDim>(c.nx() * s.fvx, c.ny() * fvy, c.nz() * s.fvz);   // n·v_f
  const M none = O::mand(flight, s.stance);  // all-false
  M td = none, free_foot = none, in_stance = none, stick = none, slide = none, stops = none;
  V afx = zero, afy = zero, afz = zero;
  if (O::any(flight)) {
    // Touchdown, eq. (4): in flight, the foot inside the slope (c = n·r_f − ρ ≤ 0) and
    // moving into it.
    V fpy = zero;
    if constexpr (k3) fpy = s.fpy;
    const V clear = sum_xyz<kDim>(c.nx() * s.fpx, c.ny() * fpy, c.nz() * s.fpz) - c.rho();
    td = O::mand(flight, O::mand(clear <= 0.0, nv < 0.0));
    free_foot = O::mand(flight, O::mnot(td));
    stops = td;
  }
  if (O::any(s.stance)) {
    // Liftoff when the ground would have to pull (N ≤ 0); else stick or slide.
    const M lift = O::mand(s.stance, normal <= 0.0);
    in_stance = O::mand(s.stance, O::mnot(lift));
    free_foot = O::mor(free_foot, lift);
    // The tangential force and velocity: along the fall line (F_t = t·F, v_t = t·v_f),
    // and in space across it too (t2·F, t2·v_f).
    const V ft = sum_xyz<kDim>(c.tx() * ffx, c.ty() * ffy, c.tz() * ffz);
    const V vt = sum_xyz<kDim>(c.tx() * s.fvx, c.ty() * fvy, c.tz() * s.fvz);
    V ft2 = zero, vt2 = zero, ft_mag = O::abs(ft);
    M vt_zero = vt == 0.0;
    if constexpr (k3) {
      ft2 = (c.ax() * ffx + c.ay() * ffy) + c.az() * ffz;
      vt2 = (c.ax() * s.fvx + c.ay() * fvy) + c.az() * s.fvz;
      vt_zero = O::mand(vt_zero, vt2 == 0.0);
      // |F_t|: with no across component exactly |along| (the planar rule's abs()).
      const M round_f = O::mand(in_stance, ft2 != 0.0);
      if (O::any(round_f)) ft_mag = O::sel(round_f, O::sqrt(ft * ft + ft2 * ft2), ft_mag);
    }
    stick = O::mand(in_stance, O::mand(vt_zero, ft_mag <= c.mus() * normal));
    slide = O::mand(in_stance, O::mnot(stick));
    stops = O::mor(stops, stick);
    if (O::any(slide)) {
      // Kinetic friction against the slip (or the pull, from rest); at rest instead if
      // the slip would reverse within the sample. The direction: the sign of the slip (or
      // the pull) along the fall line; in space, where the slip (or the pull) has an
      // across component, its unit vector.
      V dir = O::sel(vt_zero, sign_of<O>(ft), sign_of<O>(vt));
      V dir2 = zero;
      if constexpr (k3) {
        const M not_vt_zero = O::mnot(vt_zero);
        const M round_v = O::mand(slide, O::mand(not_vt_zero, vt2 != 0.0));
        const M round_pull = O::mand(slide, O::mand(vt_zero, ft2 != 0.0));
        if (O::any(O::mor(round_v, round_pull))) {
          const V vt_mag = O::sqrt(vt * vt + vt2 * vt2);
          dir = O::sel(round_v, vt / vt_mag, O::sel(round_pull, ft / ft_mag, dir));
          dir2 = O::sel(round_v, vt2 / vt_mag, O::sel(round_pull, ft2 / ft_mag, dir2));
        }
      }
      const V at = (ft - c.muk() * normal * dir) / c.mf();
      const V vt_next = vt + at * c.dt();
      M reverses = sign_of<O>(vt_next) != sign_of<O>(vt);
      V at2 = zero;
      if constexpr (k3) {
        at2 = (ft2 - c.muk() * normal * dir2) / c.mf();
        // Off the fall line: the new tangential velocity has no component left along the
        // old slip direction.
        const V ahead = vt_next * dir + (vt2 + at2 * c.dt()) * dir2;
        const M on_fall_line = dir2 == 0.0;
        reverses = O::mor(O::mand(on_fall_line, reverses), O::mand(O::mnot(on_fall_line), ahead <= 0.0));
      }
      const M reverse = O::mand(slide, O::mand(O::mnot(vt_zero), reverses));
      stops = O::mor(stops, reverse);
      const M moves = O::mand(slide, O::mnot(reverse));
      if constexpr (k3) {
        afx = O::sel(moves, at * c.tx() + at2 * c.ax(), afx);
        afy = O::sel(moves, at * c.ty() + at2 * c.ay(), afy);
        afz = O::sel(moves, at * c.tz() + at2 * c.az(), afz);
      } else {
        afx = O::sel(moves, at * c.tx(), afx);
        afz = O::sel(moves, at * c.tz(), afz);
      }
    }
  }
  if (O::any(free_foot)) {
    afx = O::sel(free_foot, ffx / c.mf(), afx);
    if constexpr (k3) afy = O::sel(free_foot, ffy / c.mf(), afy);
    afz = O::sel(free_foot, ffz / c.mf(), afz);
  }
  r.afx = afx;
  r.afz = afz;
  r.fvx = s.fvx;
  r.fvz = s.fvz;
  if constexpr (k3) {
    r.afy = afy;
    r.fvy = fvy;
  }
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

// Stage 3 — integration of one sample, per component. Paper eq. (1) (kEq1):
// v[n] = v[n−1] + a·Δt, r[n] = r[n−1] + v[n−1]·Δt + ½·a·Δt²; else semi-implicit Euler (v
// first, then r with the new v). A foot that stops: a_f = −v_f/Δt in eq. (1) gives
// r += ½·v·Δt and v = 0, written out so that the foot is at rest exactly (the stick test
// needs v_t == 0, not 1e-19).
template <class O, bool kEq1, class C>
inline void integrate_axis(const C& c, const typename O::M& stops, const typename O::V& ab, const typename O::V& af,
                           typename O::V& bp, typename O::V& bv, typename O::V& fp, typename O::V& fv) {
  const typename O::V zero = O::splat(0.0);
  if constexpr (kEq1) {
    bp = bp + (c.dt() * bv + c.half_dt2() * ab);
    bv = bv + c.dt() * ab;
    fp = O::sel(stops, fp + c.half_dt() * fv, fp + (c.dt() * fv + c.half_dt2() * af));
    fv = O::sel(stops, zero, fv + c.dt() * af);
  } else {
    bv = bv + c.dt() * ab;
    bp = bp + c.dt() * bv;
    fv = O::sel(stops, zero, fv + c.dt() * af);
    fp = O::sel(stops, fp, fp + c.dt() * fv);
  }
}

template <class O, bool kEq1, class C, int kDim>
inline void integrate(const C& c, const Contact<O, kDim>& a, Lane<O, kDim>& s) {
  integrate_axis<O, kEq1>(c, a.stops, a.abx, a.afx, s.bpx, s.bvx, s.fpx, s.fvx);
  if constexpr (kDim == 3) integrate_axis<O, kEq1>(c, a.stops, a.aby, a.afy, s.bpy, s.bvy, s.fpy, s.fvy);
  integrate_axis<O, kEq1>(c, a.stops, a.abz, a.afz, s.bpz, s.bvz, s.fpz, s.fvz);
}

// One sample on every lane of `s`. kDiag: also write the diagnostics (normal force,
// touchdown and sliding flags), which nothing inside a run reads.
template <class O, bool kEq1, bool kDiag, class C, int kDim>
inline void step_lane(const C& c, Lane<O, kDim>& s) {
  const Contact<O, kDim> a = forces_and_contact<O, kDiag>(c, s);
  if constexpr (kDiag) {
    s.normal = a.normal;
    s.touchdown = a.td;
    s.sliding = a.slide;
  }
  s.stance = a.stance;
  integrate<O, kEq1>(c, a, s);
}

// ---- A CoreState on the `double` lane and back: in the plane (the x and z of the state;
// its y components are 0) or in space. ----
template <int kDim = 2>
inline Lane<ScalarOps, kDim> lane_of(const CoreState& st, const Actuation& act) {
  Lane<ScalarOps, kDim> s;
  s.bpx = x_of(st.s.body_pos_m);
  s.bpz = z_of(st.s.body_pos_m);
  s.bvx = x_of(st.s.body_vel_m_s);
  s.bvz = z_of(st.s.body_vel_m_s);
  s.fpx = x_of(st.s.foot_pos_m);
  s.fpz = z_of(st.s.foot_pos_m);
  s.fvx = x_of(st.s.foot_vel_m_s);
  s.fvz = z_of(st.s.foot_vel_m_s);
  s.actx = x_of(act.force_on_body_N);
  s.actz = z_of(act.force_on_body_N);
  s.stance = st.phase == ContactPhase::stance;
  s.normal = st.normal_force_N;
  s.touchdown = st.touchdown;
  s.sliding = st.sliding;
  if constexpr (kDim == 3) {
    s.bpy = y_of(st.s.body_pos_m);
    s.bvy = y_of(st.s.body_vel_m_s);
    s.fpy = y_of(st.s.foot_pos_m);
    s.fvy = y_of(st.s.foot_vel_m_s);
    s.acty = y_of(act.force_on_body_N);
  }
  return s;
}

// One Vec3 of the state: x and y in one 16-byte store, z in one 8-byte store, the widths
// in which the Observation's copies read a Vec3 (Eigen's packet, then the last element), so
// that the next sample's reads of the state take the stored values without waiting for
// them to reach the cache (a load spanning two stores cannot be forwarded from them).
inline void store_vec3(Vec3& v, double x, double y, double z) {
  _mm_storeu_pd(v.data(), _mm_set_pd(y, x));
  v[2] = z;
}

// Everything but the sample count and the time, which the caller advances.
template <int kDim>
inline void store_lane(const Lane<ScalarOps, kDim>& s, CoreState& st) {
  double bpy = 0.0, bvy = 0.0, fpy = 0.0, fvy = 0.0;
  if constexpr (kDim == 3) bpy = s.bpy, bvy = s.bvy, fpy = s.fpy, fvy = s.fvy;
  store_vec3(st.s.body_pos_m, s.bpx, bpy, s.bpz);
  store_vec3(st.s.body_vel_m_s, s.bvx, bvy, s.bvz);
  store_vec3(st.s.foot_pos_m, s.fpx, fpy, s.fpz);
  store_vec3(st.s.foot_vel_m_s, s.fvx, fvy, s.fvz);
  st.phase = s.stance ? ContactPhase::stance : ContactPhase::flight;
  st.normal_force_N = s.normal;
  st.touchdown = s.touchdown;
  st.sliding = s.sliding;
}

}  // namespace hopslope::core_kernel
