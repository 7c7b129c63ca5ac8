#include "hopslope/slope_estimator.hpp"

#include <cmath>

namespace hopslope {

SlopeEstimator::SlopeEstimator(const SlopeEstimatorDef& def)
    : def_(def), phi_rad_(def.prior_phi_rad), sigma_rad_(def.prior_sigma_rad) {
  prior_g_ = std::tan(def.prior_phi_rad);
  const double c = std::cos(def.prior_phi_rad);
  const double sigma_g = def.prior_sigma_rad / (c * c);  // d tan / d phi = 1 / cos^2
  prior_w_ = 1.0 / (sigma_g * sigma_g);
}

bool SlopeEstimator::update(const Observation& obs, HopEvent event, bool in_contact) {
  const Vec3& p = obs.state.foot_pos_m;
  const double x = def_.heading_rad == 0.0 ? x_of(p) : x_of(p) * std::cos(def_.heading_rad) + y_of(p) * std::sin(def_.heading_rad);
  const double z = z_of(p);
  if (event == HopEvent::bounce) {  // a contact that did not carry the body: no foothold
    in_contact_ = false;
    return false;
  }
  if (event == HopEvent::liftoff) {
    const bool have = in_contact_ && samples_ > 0;
    in_contact_ = false;
    if (!have) return false;
    const double fx = sum_x_ / static_cast<double>(samples_), fz = sum_z_ / static_cast<double>(samples_);
    if (!std::isfinite(fx) || !std::isfinite(fz)) return false;
    if (n_ == 0) {
      x0_ = fx;
      z0_ = fz;
    }
    // Welford's update of the centred sums, on coordinates relative to the first foothold.
    const double dx = fx - x0_, dz = fz - z0_;
    ++n_;
    const double ex = dx - mean_x_;
    mean_x_ += ex / n_;
    mean_z_ += (dz - mean_z_) / n_;
    sxx_ += ex * (dx - mean_x_);
    sxz_ += ex * (dz - mean_z_);
    if (!(sxx_ > 0.0)) return false;  // every foothold on one vertical: nothing to see yet
    const double wf = 1.0 / (def_.foothold_sigma_m * def_.foothold_sigma_m);
    const double w = prior_w_ + sxx_ * wf;
    const double g = (prior_g_ * prior_w_ + sxz_ * wf) / w;
    const double phi = std::atan(g);
    const double c = std::cos(phi);
    phi_rad_ = phi;
    sigma_rad_ = c * c / std::sqrt(w);
    return true;
  }
  if (in_contact && !in_contact_) {  // a contact began (or the run starts in one)
    in_contact_ = true;
    samples_ = 0;
    sum_x_ = sum_z_ = 0.0;
  }
  if (in_contact_ && in_contact) {
    ++samples_;
    sum_x_ += x;
    sum_z_ += z;
  }
  return false;
}

}  // namespace hopslope
