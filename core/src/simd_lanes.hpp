#pragma once
// The kernel's vector lanes: GCC vectors of 2, 4 or 8 doubles (SSE2, AVX2, AVX-512) with
// the operations core_kernel.hpp's templates ask of a lane type (its `double` lane,
// ScalarOps, is there). Private to hopslope_core, and to the one benchmark study that runs
// the kernel in registers beside a sketch of the per-sample pipeline
// (bench/simd_bound.cpp).
//
// The AVX types carry target attributes on their intrinsic wrappers; every caller that
// instantiates the kernel with them must be compiled inside a function with that target
// and `flatten` (core_batch.cpp), so that nothing passes a 32- or 64-byte vector across a
// call between functions of different ISAs.
#include <immintrin.h>

#include <cstring>

namespace hopslope::simd_lanes {

template <class Vec>
struct VecOpsBase {
  using V = Vec;
  using M = decltype(V{} < V{});
  static constexpr int width = static_cast<int>(sizeof(V) / sizeof(double));
  static V splat(double x) {
    V v;
    for (int i = 0; i < width; ++i) v[i] = x;
    return v;
  }
  static V abs(V x) {
    M bits;
    std::memcpy(&bits, &x, sizeof bits);
    bits &= ~static_cast<long long>(1ULL << 63);  // clear the sign, as std::abs does
    std::memcpy(&x, &bits, sizeof x);
    return x;
  }
  static V sel(M m, V a, V b) { return m ? a : b; }
  static bool any(M m) {
    long long r = 0;
    for (int i = 0; i < width; ++i) r |= m[i];
    return r != 0;
  }
  static M mand(M a, M b) { return a & b; }
  static M mor(M a, M b) { return a | b; }
  static M mnot(M a) { return ~a; }
  static M load_mask(const long long* p) {
    M m;
    std::memcpy(&m, p, sizeof m);
    return m;
  }
  static void store_mask(long long* p, M m) { std::memcpy(p, &m, sizeof m); }
};

typedef double v2d __attribute__((vector_size(16)));
typedef double v4d __attribute__((vector_size(32)));
typedef double v8d __attribute__((vector_size(64)));

struct Sse2Ops : VecOpsBase<v2d> {
  static V sqrt(V x) { return reinterpret_cast<V>(_mm_sqrt_pd(reinterpret_cast<__m128d>(x))); }
  static bool any(M m) { return _mm_movemask_pd(reinterpret_cast<__m128d>(m)) != 0; }
};
struct Avx2Ops : VecOpsBase<v4d> {
  [[gnu::target("avx2")]] static V sqrt(V x) {
    return reinterpret_cast<V>(_mm256_sqrt_pd(reinterpret_cast<__m256d>(x)));
  }
  [[gnu::target("avx2")]] static bool any(M m) { return _mm256_movemask_pd(reinterpret_cast<__m256d>(m)) != 0; }
};
struct Avx512Ops : VecOpsBase<v8d> {
  [[gnu::target("avx512f")]] static V sqrt(V x) {
    const __m512d v = reinterpret_cast<__m512d>(x);
    return reinterpret_cast<V>(_mm512_mask_sqrt_pd(v, static_cast<__mmask8>(0xFF), v));
  }
  [[gnu::target("avx512f")]] static bool any(M m) {
    const __m512i v = reinterpret_cast<__m512i>(m);
    return _mm512_test_epi64_mask(v, v) != 0;
  }
};

}  // namespace hopslope::simd_lanes
