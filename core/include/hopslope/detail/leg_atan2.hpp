#pragma once
// hopslope's atan2, written once for every lane type of the kernel (core_kernel.hpp's
// `double` lane, the GCC vector lanes of simd_lanes.hpp). A detail header, for the
// per-sample templates and the sweep's lanes; the public scalar entry is
// hopslope::atan2_dd() (hopslope/atan2.hpp).
//
// Why hopslope has its own: the leg angle and the leg's tilt are atan2 of the leg vector,
// every sample, on every engine. glibc's atan2 is a function call per value that cannot
// run on vector lanes, and its last bit differs between glibc releases (2.35 dropped its
// correctly rounded slow path; 2.42 is correctly rounded again), so a run's bits depended
// on the machine's libm. This one is a fixed sequence of IEEE operations (+ − × ÷, fused
// multiply-add, float division), the same on every lane type and every machine:
//
//   atan2(y, x) = B ± atan(u),  u = num/den ∈ [0, 1]  (num, den = |y|, |x| or |x|, |y|),
//   atan(u)     = atan(c) + atan(r),  c = k/64 near u,  r = (num − c·den)/(den + c·num),
//
// with atan(k/64) from a table of double-double values, num − c·den and den + c·num in
// double-double, r in double-double (|r| ≤ 1/128 + a little), atan(r) by its Taylor series
// to r¹³, and B ∈ {0, π/2, π} in double-double. The last step rounds a double-double whose
// error is below 2⁻⁶⁸ of the result, so the result is within 0.5 + 2⁻¹⁵ ulp of the true
// value (correctly rounded except when the true value lies within 2⁻¹⁵ ulp of a midpoint;
// tests/atan2_test.cpp measures both against libquadmath's atan2q).
//
// The estimate of u that picks k is a float division, exactly rounded, so every lane type
// picks the same k. Inputs outside the range the error bound covers (x = ±0, an infinity
// or NaN, |x| or |y| above 2¹⁰⁰, the larger of |x|, |y| below 2⁻¹⁰⁰, the smaller nonzero
// and below 2⁻⁹⁰⁰) are left to std::atan2, whose results there are fixed by C (zeros,
// infinities, NaN) or lie outside any hopper.
#include <cmath>
#include <cstdint>
#include <cstring>

namespace hopslope::leg_atan2 {

// atan(k/64), k = 0..64, as hi + lo (hi the double nearest the value, lo the double nearest
// the rest), from Python's decimal module at 90 digits (tools/gen_atan_table.py).
struct Dd {
  double hi, lo;
};
extern const Dd kAtanK64[65];

constexpr double kPiOver2Hi = 0x1.921fb54442d18p+0, kPiOver2Lo = 0x1.1a62633145c07p-54;
constexpr double kPiHi = 0x1.921fb54442d18p+1, kPiLo = 0x1.1a62633145c07p-53;

// out = atan2(y, x) in the lanes where `in_range` comes back set; the other lanes' `out`
// is meaningless and the caller computes them with std::atan2. O is a kernel lane type
// with fma() and quotient_estimate() (a float division).
#define HOPSLOPE_TWO_SUM(s_, e_, a_, b_)      \
  {                                          \
    const V a__ = (a_), b__ = (b_);          \
    s_ = a__ + b__;                          \
    const V bb__ = s_ - a__;                 \
    e_ = (a__ - (s_ - bb__)) + (b__ - bb__); \
  }
template <class O>
[[gnu::always_inline]] inline void atan2_lanes(typename O::V& out, typename O::M& in_range, const typename O::V& y,
                                               const typename O::V& x) {
  using V = typename O::V;
  using M = typename O::M;
  const V zero{};
  const V ay = O::abs(y), ax = O::abs(x);
  const M swap = ay > ax;
  const V num = O::sel(swap, ax, ay), den = O::sel(swap, ay, ax);
  in_range = O::mand(O::mand(O::mand(ax > 0.0, ax <= 0x1p100), O::mand(ay <= 0x1p100, den >= 0x1p-100)),
                     O::mor(num == 0.0, num >= 0x1p-900));
  // k = round(64·u), from the float quotient; the bits of 64·u + 2⁵² hold k.
  V est;
  O::quotient_estimate(est, num, den);
  const V kk = (zero + 0x1p52) + est * 64.0;
  const V c = (kk - 0x1p52) * (1.0 / 64.0);
  V ahi, alo;
  if constexpr (O::width == 1) {
    std::uint64_t bits;
    std::memcpy(&bits, &kk, sizeof bits);
    const Dd& t = kAtanK64[in_range ? (bits & 127) : 0];
    ahi = t.hi, alo = t.lo;
  } else {
    for (int l = 0; l < O::width; ++l) {
      std::uint64_t bits;
      const double kl = kk[l];
      std::memcpy(&bits, &kl, sizeof bits);
      const unsigned idx = static_cast<unsigned>(bits & 127);
      const Dd& t = kAtanK64[idx <= 64 ? idx : 0];
      ahi[l] = t.hi, alo[l] = t.lo;
    }
  }
  // n = num − c·den and d = den + c·num, each as hi + lo.
  const V p = c * den, pl = O::fma(c, den, -p);
  V nh, e1;
  HOPSLOPE_TWO_SUM(nh, e1, num, -p)
  const V nl = e1 - pl;
  const V q = c * num, ql = O::fma(c, num, -q);
  V dh, e2;
  HOPSLOPE_TWO_SUM(dh, e2, den, q)
  const V dl = e2 + ql;
  // r = n/d as rh + rl.
  const V inv = (zero + 1.0) / dh;
  const V rh = nh * inv;
  const V res = O::fma(-rh, dh, nh);
  const V rl = ((res + nl) - rh * dl) * inv;
  // atan(r) = rh + (rl·(1 − rh²) + rh³·(−1/3 + rh²/5 − …)).
  const V r2 = rh * rh;
  const V poly =
      rh * r2 *
      (-1.0 / 3.0 + r2 * (1.0 / 5.0 + r2 * (-1.0 / 7.0 + r2 * (1.0 / 9.0 + r2 * (-1.0 / 11.0 + r2 * (1.0 / 13.0))))));
  const V lowr = (rl - r2 * rl) + poly;
  // atan(u) = atan(c) + atan(r) as s + low.
  V s, e3;
  HOPSLOPE_TWO_SUM(s, e3, ahi, rh)
  const V low = (e3 + alo) + lowr;
  // B ± atan(u): x > 0: 0 + a, or π/2 − a when swapped; x < 0: π − a, or π/2 + a when swapped.
  const M neg_x = x < 0.0;
  const M minus = O::mor(O::mand(swap, O::mnot(neg_x)), O::mand(O::mnot(swap), neg_x));
  const V bhi = O::sel(swap, zero + kPiOver2Hi, O::sel(neg_x, zero + kPiHi, zero));
  const V blo = O::sel(swap, zero + kPiOver2Lo, O::sel(neg_x, zero + kPiLo, zero));
  const V ss = O::sel(minus, -s, s), sl = O::sel(minus, -low, low);
  V t, e4;
  HOPSLOPE_TWO_SUM(t, e4, bhi, ss)
  const V z = t + ((e4 + blo) + sl);
  // The sign of y, as atan2 gives it (z ≥ 0 here).
  if constexpr (O::width == 1) {
    out = std::signbit(y) ? -z : z;
  } else {
    M zb, yb;
    std::memcpy(&zb, &z, sizeof zb);
    std::memcpy(&yb, &y, sizeof yb);
    zb |= yb & (M{} + static_cast<long long>(0x8000000000000000ULL));
    std::memcpy(&out, &zb, sizeof out);
  }
}
#undef HOPSLOPE_TWO_SUM

// atan2(y, x) at every lane where `need` is set, as hopslope::atan2_dd() gives it: the
// lanes outside atan2_lanes()'s range go to std::atan2.
template <class O>
[[gnu::always_inline]] inline typename O::V atan2_full(const typename O::V& y, const typename O::V& x,
                                                       const typename O::M& need) {
  typename O::V out;
  typename O::M in_range;
  atan2_lanes<O>(out, in_range, y, x);
  if constexpr (O::width == 1) {
    if (need && !in_range) out = std::atan2(y, x);
  } else if (O::any(O::mand(need, O::mnot(in_range)))) {
    for (int l = 0; l < O::width; ++l)
      if (need[l] != 0 && in_range[l] == 0) out[l] = std::atan2(y[l], x[l]);
  }
  return out;
}

}  // namespace hopslope::leg_atan2
