// hopslope::atan2_dd() (core/include/hopslope/detail/leg_atan2.hpp) against libquadmath's atan2q (113-bit),
// on every lane type, and at the inputs it leaves to std::atan2.
#pragma GCC diagnostic ignored "-Wpsabi"
#include <gtest/gtest.h>
#include <quadmath.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "core_kernel.hpp"
#include "hopslope/atan2.hpp"
#include "hopslope/core_batch.hpp"
#include "hopslope/detail/leg_atan2.hpp"
#include "hopslope/detail/simd_lanes.hpp"
#include "every_isa.hpp"

namespace hopslope {
namespace {

std::uint64_t bits(double x) {
  std::uint64_t b;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

// Inputs of several kinds: leg vectors (|y| < x, x ~ 0.2 m), every quadrant, near 45°,
// near the table's points k/64, on both sides of x = 0, and magnitudes from 2^-90 to 2^90.
std::vector<std::pair<double, double>> inputs(std::size_t n) {
  std::mt19937_64 g(20261220);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  std::vector<std::pair<double, double>> v;
  v.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    double y = 0.0, x = 0.0;
    switch (i % 6) {
      case 0: x = 0.2 + 0.1 * U(g), y = 0.15 * U(g); break;
      case 1: x = U(g), y = U(g); break;
      case 2: x = U(g), y = x * (1.0 + 1e-3 * U(g)) * (g() & 1 ? 1.0 : -1.0); break;
      case 3: x = U(g), y = static_cast<double>(g() % 65) / 64.0 * x * (1.0 + 1e-9 * U(g)); break;
      case 4: x = -0.2 + 0.1 * U(g), y = 0.3 * U(g); break;
      default:
        x = std::ldexp(U(g), static_cast<int>(g() % 180) - 90);
        y = std::ldexp(U(g), static_cast<int>(g() % 180) - 90);
    }
    v.emplace_back(y, x);
  }
  return v;
}

TEST(Atan2Dd, WithinItsErrorBoundOfTheTrueValue) {
  const auto in = inputs(600000);
  double max_ulps = 0.0;
  std::size_t not_nearest = 0, checked = 0;
  for (const auto& [y, x] : in) {
    const double z = atan2_dd(y, x);
    const __float128 t = atan2q(static_cast<__float128>(y), static_cast<__float128>(x));
    const double nearest = static_cast<double>(t);
    const double ulp = std::abs(std::nextafter(nearest, std::numeric_limits<double>::infinity()) - nearest);
    const double err = static_cast<double>(fabsq(t - static_cast<__float128>(z))) / ulp;
    max_ulps = std::max(max_ulps, err);
    if (z != nearest) ++not_nearest;
    ++checked;
  }
  // The documented bound: the last rounding (0.5 ulp) plus 2^-68 of the result (2^-15 ulp).
  EXPECT_LE(max_ulps, 0.5 + std::ldexp(1.0, -15)) << "max error " << max_ulps << " ulp";
  EXPECT_GT(max_ulps, 0.49);  // the measure itself: rounding to double costs up to 0.5 ulp
  // Not the nearest double only where the true value lies within 2^-15 ulp of a midpoint
  // between two doubles, about 2^-14 of uniformly placed values.
  EXPECT_LT(static_cast<double>(not_nearest), 4e-4 * static_cast<double>(checked)) << not_nearest;
  std::printf("atan2_dd: %zu inputs, max error %.6f ulp, %zu not the nearest double\n", checked, max_ulps,
              not_nearest);
}

// The table itself: hi is the double nearest atan(k/64), hi + lo within 2^-104 of it
// (the method's error bound assumes 2^-106 relative; libquadmath's atan2q is good to ~2^-112).
TEST(Atan2Dd, TableHoldsAtanOfKOver64InDoubleDouble) {
  for (int k = 0; k <= 64; ++k) {
    const __float128 t = atan2q(static_cast<__float128>(k), static_cast<__float128>(64));
    const leg_atan2::Dd& e = leg_atan2::kAtanK64[k];
    EXPECT_EQ(e.hi, static_cast<double>(t)) << "k " << k;
    const double err = static_cast<double>(fabsq(static_cast<__float128>(e.hi) + static_cast<__float128>(e.lo) - t));
    EXPECT_LE(err, std::ldexp(1.0, -104) * static_cast<double>(t)) << "k " << k;
  }
}

TEST(Atan2Dd, LeavesZerosInfinitiesNanAndExtremeMagnitudesToStdAtan2) {
  const double inf = std::numeric_limits<double>::infinity(), nan = std::numeric_limits<double>::quiet_NaN();
  const double vals[] = {0.0, -0.0, 1.0, -1.0, inf, -inf, nan, 0x1p-1074, 0x1p-1000, 0x1p-200, 0x1p200, 1e300, 0.25};
  for (double y : vals)
    for (double x : vals) {
      const double z = atan2_dd(y, x);
      if (std::isnan(std::atan2(y, x))) {
        EXPECT_TRUE(std::isnan(z)) << y << ", " << x;
        continue;
      }
      const bool ordinary = std::isfinite(x) && std::isfinite(y) && x != 0.0 && std::abs(x) <= 0x1p100 &&
                            std::abs(y) <= 0x1p100 && std::max(std::abs(x), std::abs(y)) >= 0x1p-100 &&
                            (y == 0.0 || std::min(std::abs(x), std::abs(y)) >= 0x1p-900);
      if (!ordinary) EXPECT_EQ(bits(z), bits(std::atan2(y, x))) << y << ", " << x;
      else EXPECT_LE(std::abs(z - std::atan2(y, x)), 2.5e-16 * std::abs(z)) << y << ", " << x;
    }
  // Signed zeros and the half-turn, as C gives them.
  EXPECT_EQ(bits(atan2_dd(0.0, 1.0)), bits(0.0));
  EXPECT_EQ(bits(atan2_dd(-0.0, 1.0)), bits(-0.0));
  EXPECT_EQ(atan2_dd(0.0, -1.0), std::atan2(0.0, -1.0));
  EXPECT_EQ(atan2_dd(-0.0, -1.0), std::atan2(-0.0, -1.0));
  EXPECT_EQ(atan2_dd(1.0, 1.0), std::atan2(1.0, 1.0));  // pi/4, correctly rounded by both
}

// Every lane type gives atan2_dd()'s bits, and the same in-range flags.
template <class O>
void lanes(const std::vector<std::pair<double, double>>& in, std::vector<double>& out, std::vector<int>& ok) {
  typename O::V y, x, z;
  typename O::M m;
  for (std::size_t i = 0; i + O::width <= in.size(); i += O::width) {
    for (int l = 0; l < O::width; ++l) y[l] = in[i + l].first, x[l] = in[i + l].second;
    leg_atan2::atan2_lanes<O>(z, m, y, x);
    for (int l = 0; l < O::width; ++l) out[i + l] = z[l], ok[i + l] = m[l] != 0;
  }
}
[[gnu::flatten]] void lanes_sse2(const std::vector<std::pair<double, double>>& in, std::vector<double>& out,
                                 std::vector<int>& ok) {
  lanes<simd_lanes::Sse2Ops>(in, out, ok);
}
[[gnu::target("avx2,fma"), gnu::flatten]] void lanes_avx2(const std::vector<std::pair<double, double>>& in,
                                                           std::vector<double>& out, std::vector<int>& ok) {
  lanes<simd_lanes::Avx2Ops>(in, out, ok);
}
[[gnu::target(HOPSLOPE_AVX512_TARGET), gnu::flatten]] void lanes_avx512(
    const std::vector<std::pair<double, double>>& in, std::vector<double>& out, std::vector<int>& ok) {
  lanes<simd_lanes::Avx512Ops>(in, out, ok);
}

// The atan2 inputs of the lane test and the `double` lane's results (computed once per
// process): out-of-range lanes among them: x = 0, an infinity, a NaN, a tiny and a huge value.
struct LaneInputs {
  std::vector<std::pair<double, double>> in;
  std::vector<double> want;
  std::vector<int> want_ok;
};

const LaneInputs& lane_inputs() {
  static const LaneInputs li = [] {
    LaneInputs r;
    r.in = inputs(80000);
    const double inf = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < r.in.size(); i += 97) r.in[i].second = (i / 97) % 2 ? 0.0 : inf;
    for (std::size_t i = 5; i < r.in.size(); i += 89) r.in[i].first = std::numeric_limits<double>::quiet_NaN();
    for (std::size_t i = 7; i < r.in.size(); i += 83) r.in[i].first = 0x1p-950;
    for (std::size_t i = 9; i < r.in.size(); i += 79) r.in[i].second = 0x1p120;
    r.want.resize(r.in.size());
    r.want_ok.resize(r.in.size());
    for (std::size_t i = 0; i < r.in.size(); ++i) {
      double z;
      bool m;
      leg_atan2::atan2_lanes<core_kernel::ScalarOps>(z, m, r.in[i].first, r.in[i].second);
      r.want_ok[i] = m;
      r.want[i] = m ? z : 0.0;
    }
    return r;
  }();
  return li;
}

TEST(Atan2Dd, DoubleLaneIsAtan2Dd) {
  const LaneInputs& li = lane_inputs();
  for (std::size_t i = 0; i < li.in.size(); ++i)
    if (li.want_ok[i]) {
      EXPECT_EQ(bits(li.want[i]), bits(atan2_dd(li.in[i].first, li.in[i].second))) << i;
    }
}

// Every vector lane type (SSE2, AVX2, AVX-512), each forced in turn (every_isa.hpp: one test
// per ISA, skipped with the reason where this run cannot use it), against the `double` lane.
class Atan2OnEveryIsa : public EveryIsa {};

TEST_P(Atan2OnEveryIsa, LanesGiveTheDoubleLanesBits) {
  using Lanes = void (*)(const std::vector<std::pair<double, double>>&, std::vector<double>&, std::vector<int>&);
  Lanes f = nullptr;
  switch (GetParam()) {
    case SimdIsa::sse2: f = &lanes_sse2; break;
    case SimdIsa::avx2: f = &lanes_avx2; break;
    case SimdIsa::avx512: f = &lanes_avx512; break;
    default: FAIL() << "not a vector lane type: " << to_string(GetParam());
  }
  const LaneInputs& li = lane_inputs();
  std::vector<double> got(li.in.size());
  std::vector<int> got_ok(li.in.size());
  f(li.in, got, got_ok);
  std::size_t diff = 0;
  for (std::size_t i = 0; i < li.in.size(); ++i) {
    EXPECT_EQ(got_ok[i], li.want_ok[i]) << to_string(GetParam()) << " lane " << i;
    if (li.want_ok[i] && bits(got[i]) != bits(li.want[i])) ++diff;
  }
  EXPECT_EQ(diff, 0U) << to_string(GetParam());
}

INSTANTIATE_TEST_SUITE_P(EveryIsa, Atan2OnEveryIsa, vector_isas(), isa_name);

}  // namespace
}  // namespace hopslope
