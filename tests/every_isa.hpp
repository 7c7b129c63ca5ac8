#pragma once
// Tests of the SIMD lanes on every instruction set, each forced in turn: a test of this
// fixture runs once per SimdIsa (scalar, SSE2, AVX2, AVX-512), so that on an AVX-512 machine
// the AVX2 lanes are tested too and not only the widest ones. An instruction set this run
// cannot use is skipped with GTEST_SKIP and the reason, never passed silently.
//   class MyLanes : public EveryIsa {};
//   TEST_P(MyLanes, Something) { ... GetParam() ... }
//   INSTANTIATE_TEST_SUITE_P(EveryIsa, MyLanes, every_isa(), isa_name);
#include <gtest/gtest.h>

#include <ostream>
#include <string>

#include "hopslope/core_batch.hpp"

namespace hopslope {

inline auto every_isa() { return ::testing::Values(SimdIsa::scalar, SimdIsa::sse2, SimdIsa::avx2, SimdIsa::avx512); }
// The vector ones only, for tests whose reference is the `double` lane itself.
inline auto vector_isas() { return ::testing::Values(SimdIsa::sse2, SimdIsa::avx2, SimdIsa::avx512); }

inline std::string isa_name(const ::testing::TestParamInfo<SimdIsa>& info) { return to_string(info.param); }
// How GoogleTest prints the parameter (found by argument-dependent lookup).
inline void PrintTo(SimdIsa isa, std::ostream* os) { *os << to_string(isa); }

class EveryIsa : public ::testing::TestWithParam<SimdIsa> {
 protected:
  void SetUp() override {
    if (!simd_isa_supported(GetParam()))
      GTEST_SKIP() << to_string(GetParam())
                   << " is not available here: the CPU lacks it, or the build is unoptimised (the AVX kernels "
                      "need GCC's flatten inlining; simd_isa_supported() in core_batch.cpp)";
  }
};

}  // namespace hopslope
