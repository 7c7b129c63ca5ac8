// The 3-D core (core3d.hpp). The sample is the planar kernel's (core_kernel.hpp) with
// vectors in space, and every expression keeps the planar kernel's operation order, with
// the y terms in the middle of each sum: with y = 0 they add ±0, so a planar scenario gives
// the planar core's bits (tests/core3d_test.cpp checks a whole run sample by sample).
// The friction cone is circular: the stick test compares |F_t| with mu_s·N and kinetic
// friction acts against the slip velocity as a vector.
#include "hopslope/core3d.hpp"

#include <cmath>

namespace hopslope {

namespace {

double sign_of(double v) { return v > 0.0 ? 1.0 : (v < 0.0 ? -1.0 : 0.0); }

// One sample: stages 1–2 (forces, contact) and stage 3 (integration), as the planar kernel.
void step(const CoreModel& m, CoreState& st, const Vec3& act) {
  const HopperDef& hp = m.hopper;
  const Slope& sl = m.slope;
  const double dt = m.dt_s;
  HopperState& s = st.s;

  // Stage 1 — spring (eqs. 2–3) and actuator pair; gravity (0, 0, −g).
  const Vec3 d = s.body_pos_m - s.foot_pos_m;
  const double len = d.norm();  // sqrt((dx² + dy²) + dz²)
  const double scale = (-hp.spring_k_N_per_m * (len - hp.rest_length_m)) / len;
  const Vec3 sb = len > 0.0 ? Vec3(scale * d) : Vec3(Vec3::Zero());
  const Vec3 gb{0.0, 0.0, -m.gravity_m_s2};
  const Vec3 gf{hp.foot_mass_kg * 0.0, hp.foot_mass_kg * 0.0, hp.foot_mass_kg * -m.gravity_m_s2};
  const Vec3 ab = gb + (sb + act) / hp.body_mass_kg;
  const Vec3 ff = gf + (-sb - act);  // the non-contact force F on the foot

  // Stage 2 — contact of the foot.
  const Vec3& vf = s.foot_vel_m_s;
  const double normal = -sl.normal.dot(ff);  // N = −n·F
  const double nv = sl.normal.dot(vf);
  Vec3 af = Vec3::Zero();
  bool stops = false, stance = false, td = false, slide = false;
  double normal_out = 0.0;
  if (st.phase == ContactPhase::flight) {
    // Touchdown, eq. (4): the foot inside the slope and moving into it; the impact removes
    // all of the foot's momentum (a_f = −v_f/Δt, written out in stage 3).
    if (sl.height(s.foot_pos_m) - hp.foot_radius_m <= 0.0 && nv < 0.0) {
      td = stops = stance = true;
      normal_out = normal - (hp.foot_mass_kg * nv) / dt;
    } else {
      af = ff / hp.foot_mass_kg;
    }
  } else if (normal <= 0.0) {
    af = ff / hp.foot_mass_kg;  // liftoff: the ground cannot pull
  } else {
    stance = true;
    normal_out = normal;
    // The tangential force and velocity in the plane's basis (uphill, across).
    const double ft1 = sl.tangent.dot(ff), ft2 = sl.across.dot(ff);
    const double vt1 = sl.tangent.dot(vf), vt2 = sl.across.dot(vf);
    const bool vt_zero = vt1 == 0.0 && vt2 == 0.0;
    // |F_t|, |v_t|: with no across component exactly |along| (the planar core's abs()).
    const double ft_mag = ft2 == 0.0 ? std::abs(ft1) : std::sqrt(ft1 * ft1 + ft2 * ft2);
    if (vt_zero && ft_mag <= m.mu_static * normal) {
      stops = true;  // sticks: inside the circular cone, in whichever direction F_t points
    } else {
      slide = true;
      // Kinetic friction against the slip (or the pull, from rest): the unit direction.
      double dir1, dir2;
      if (!vt_zero) {
        if (vt2 == 0.0) {
          dir1 = sign_of(vt1);
          dir2 = 0.0;
        } else {
          const double vt_mag = std::sqrt(vt1 * vt1 + vt2 * vt2);
          dir1 = vt1 / vt_mag;
          dir2 = vt2 / vt_mag;
        }
      } else if (ft2 == 0.0) {
        dir1 = sign_of(ft1);
        dir2 = 0.0;
      } else {
        dir1 = ft1 / ft_mag;
        dir2 = ft2 / ft_mag;
      }
      const double at1 = (ft1 - m.mu_kinetic * normal * dir1) / hp.foot_mass_kg;
      const double at2 = (ft2 - m.mu_kinetic * normal * dir2) / hp.foot_mass_kg;
      // At rest instead if the slip would reverse within the sample: the new tangential
      // velocity has no component left along the old slip direction.
      const double ahead = (vt1 + at1 * dt) * dir1 + (vt2 + at2 * dt) * dir2;
      const bool reverse = !vt_zero && (dir2 == 0.0 ? sign_of(vt1 + at1 * dt) != sign_of(vt1) : ahead <= 0.0);
      if (reverse) stops = true;
      else af = at1 * sl.tangent + at2 * sl.across;
    }
  }
  st.phase = stance ? ContactPhase::stance : ContactPhase::flight;
  st.normal_force_N = normal_out;
  st.touchdown = td;
  st.sliding = slide;

  // Stage 3 — integration: paper eq. (1), or semi-implicit Euler.
  if (m.integrator == Integrator::paper_eq1) {
    const double half_dt2 = 0.5 * dt * dt;
    s.body_pos_m = s.body_pos_m + (dt * s.body_vel_m_s + half_dt2 * ab);
    s.body_vel_m_s = s.body_vel_m_s + dt * ab;
    if (stops) {
      s.foot_pos_m = s.foot_pos_m + (0.5 * dt) * s.foot_vel_m_s;
      s.foot_vel_m_s = Vec3::Zero();
    } else {
      s.foot_pos_m = s.foot_pos_m + (dt * s.foot_vel_m_s + half_dt2 * af);
      s.foot_vel_m_s = s.foot_vel_m_s + dt * af;
    }
  } else {
    s.body_vel_m_s = s.body_vel_m_s + dt * ab;
    s.body_pos_m = s.body_pos_m + dt * s.body_vel_m_s;
    if (stops) {
      s.foot_vel_m_s = Vec3::Zero();
    } else {
      s.foot_vel_m_s = s.foot_vel_m_s + dt * af;
      s.foot_pos_m = s.foot_pos_m + dt * s.foot_vel_m_s;
    }
  }
}

}  // namespace

void core3_step(const CoreModel& m, CoreState& st, const Vec3& force_on_body_N) {
  step(m, st, force_on_body_N);
  ++st.sample;
  st.time_s = static_cast<double>(st.sample) * m.dt_s;
}

void core3_run(const CoreModel& m, CoreState& st, const Vec3& force_on_body_N, long long samples) {
  for (long long i = 0; i < samples; ++i) step(m, st, force_on_body_N);
  st.sample += samples;
  st.time_s = static_cast<double>(st.sample) * m.dt_s;
}

}  // namespace hopslope
