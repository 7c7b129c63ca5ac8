#pragma once
// hopslope's atan2: the leg angle and the leg's tilt on every engine and every lane.
//
// A fixed sequence of IEEE operations (core/include/hopslope/detail/leg_atan2.hpp has the method and its error
// bound): within 0.5 + 2^-15 ulp of the true value, the same bits on every machine and
// libm, and the same on the sweep's SIMD lanes as here. Zeros, infinities, NaN and
// magnitudes outside [2^-100, 2^100] go to std::atan2.
namespace hopslope {

double atan2_dd(double y, double x);

}  // namespace hopslope
