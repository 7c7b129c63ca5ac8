#pragma once
// The compensator's slope estimator (docs/realism.md, "The slope estimator"): it infers the
// slope angle phi from what the robot observes, so that it can hop on a slope it was not
// told. It sees only Observations (the compensator's, after the sensing layer) and the hop
// cycle's events of them; it never knows which engine runs it.
//
// What it uses: footholds. A planar slope is a line in the (x, z) plane, and a foot that
// stands on it marks a point of that line (its centre one foot radius off the surface along
// the normal: a constant offset, which drops out of the line's gradient). Each stance (a
// contact the hop cycle calls a stance, ended by its liftoff; bounces are discarded) gives
// one foothold, the mean foot centre over the stance's observations. The gradient
// g = tan phi is the slope of the line through the footholds, found by Bayesian linear
// regression: z_i = c + g x_i + e_i, e_i ~ N(0, foothold_sigma^2), a flat prior on the
// offset c and the prior g ~ N(tan phi0, sigma_g^2), sigma_g = prior_sigma / cos^2 phi0
// (phi0 the slope it was told or believes, prior_sigma its uncertainty, linearised). Then
//   g_hat = (tan phi0 / sigma_g^2 + Sxz / sf^2) / (1 / sigma_g^2 + Sxx / sf^2),
//   Var g  = 1 / (1 / sigma_g^2 + Sxx / sf^2),
// Sxx, Sxz the footholds' centred sums. With fewer than two footholds, or footholds on one
// vertical (Sxx = 0), it returns its prior exactly: it cannot see the slope then.
//
// What the robot must know for this: its foot centre's position in a frame whose z axis is
// the vertical (gravity's direction, e.g. from an IMU) and whose origin does not move
// between stances (odometry without drift); the hop cycle's stance; on a slope in space,
// the fall line's heading (x below is then the horizontal coordinate along it). It needs not know the
// foot radius, the release height or the contact forces: with a sticking foot those carry
// no slope information (a vertical leg's forces on a slope are the same as on the flat).
// What it cannot do: a hopper that hops exactly in place leaves all footholds on one point
// and learns nothing; the estimate is only as good as the footholds' spread along x.
// Allocation-free.
#include "hopslope/hop_cycle.hpp"
#include "hopslope/hopper.hpp"

namespace hopslope {

struct SlopeEstimatorDef {
  double prior_phi_rad = 0.0;     // phi0: what it starts from (the compensator's believed slope)
  double prior_sigma_rad = 0.0;   // its standard deviation, > 0
  double foothold_sigma_m = 0.0;  // sd of one foothold's height about the line, > 0
  // The fall line's heading it is told (0: planar): the footholds' horizontal coordinate
  // is taken along it (x itself at 0); across it the plane is level. It estimates phi only.
  double heading_rad = 0.0;
};

class SlopeEstimator {
 public:
  SlopeEstimator() = default;
  explicit SlopeEstimator(const SlopeEstimatorDef& def);

  // Feed every observation the compensator sees, in order, with the hop cycle's event of
  // it and whether the cycle is in contact after it. Returns true when the estimate has
  // changed (at the liftoff that ends a stance).
  bool update(const Observation& obs, HopEvent event, bool in_contact);

  double phi_rad() const { return phi_rad_; }      // the estimate (the prior until it can see)
  double sigma_rad() const { return sigma_rad_; }  // its posterior sd (linearised)
  int footholds() const { return n_; }

 private:
  SlopeEstimatorDef def_;
  double prior_g_ = 0.0;
  double prior_w_ = 0.0;  // 1 / sigma_g^2
  double phi_rad_ = 0.0;
  double sigma_rad_ = 0.0;
  // The current contact's sums.
  bool in_contact_ = false;
  long long samples_ = 0;
  double sum_x_ = 0.0, sum_z_ = 0.0;
  // Footholds, relative to the first one (x0, z0): count, means and centred sums (Welford).
  int n_ = 0;
  double x0_ = 0.0, z0_ = 0.0;
  double mean_x_ = 0.0, mean_z_ = 0.0;
  double sxx_ = 0.0, sxz_ = 0.0;
};

}  // namespace hopslope
