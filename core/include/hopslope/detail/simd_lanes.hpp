#pragma once
// The kernel's vector lanes: GCC vectors of 2, 4 or 8 doubles (SSE2, AVX2, AVX-512) with
// the operations the per-sample templates ask of a lane type (the `double` lane,
// ScalarOps, is in lane_ops.hpp). A detail header: for hopslope_core's batch, the sweep's
// core lanes, tests/atan2_test.cpp and bench/simd_bound.cpp, not for applications.
//
// The AVX types carry target attributes on their intrinsic wrappers; every caller that
// instantiates the kernel with them must be compiled inside a function with that target
// and `flatten` (core_batch.cpp), so that nothing passes a 32- or 64-byte vector across a
// call between functions of different ISAs.
#include <immintrin.h>

#include <cmath>
#include <cstring>

// The instruction sets the AVX-512 lanes are compiled for: AVX-512F and DQ (with DQ, GCC
// moves a compare's result from a mask register into a vector in one vpmovm2q; every
// AVX-512 CPU but the Xeon Phi has it). simd_isa_supported() checks both.
#define HOPSLOPE_AVX512_TARGET "avx512f,avx512dq"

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
  // Per lane, as ScalarOps does (the AVX types have their instructions).
  static V fma(V a, V b, V c) {
    V r;
    for (int i = 0; i < width; ++i) r[i] = std::fma(a[i], b[i], c[i]);
    return r;
  }
  static void quotient_estimate(V& out, const V& num, const V& den) {
    for (int i = 0; i < width; ++i)
      out[i] = static_cast<double>(static_cast<float>(num[i]) / static_cast<float>(den[i]));
  }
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

// The selects and mask operations again, compiled for the AVX types' own instruction sets.
// GCC lowers a generic vector operation inside the function that holds it, before
// inlining: in VecOpsBase (no target) a 32- or 64-byte select or mask operation would be
// split into 16-byte or single-lane pieces that stay split once inlined into the AVX
// caller (-Wvector-operation-performance shows them).
#define HOPSLOPE_TARGET_LANE_OPS(target_)                                                  \
  [[gnu::target(target_)]] static V splat(double x) { return V{} + x; }                  \
  [[gnu::target(target_)]] static V abs(V x) {                                           \
    M bits;                                                                              \
    std::memcpy(&bits, &x, sizeof bits);                                                 \
    bits &= ~static_cast<long long>(1ULL << 63);                                         \
    std::memcpy(&x, &bits, sizeof x);                                                    \
    return x;                                                                            \
  }                                                                                      \
  [[gnu::target(target_)]] static M load_mask(const long long* p) {                      \
    M m;                                                                                 \
    std::memcpy(&m, p, sizeof m);                                                        \
    return m;                                                                            \
  }                                                                                      \
  [[gnu::target(target_)]] static void store_mask(long long* p, M m) { std::memcpy(p, &m, sizeof m); }
#define HOPSLOPE_TARGET_SELECT_OPS(target_)                                       \
  [[gnu::target(target_)]] static V sel(M m, V a, V b) { return m ? a : b; }    \
  [[gnu::target(target_)]] static M mand(M a, M b) { return a & b; }            \
  [[gnu::target(target_)]] static M mor(M a, M b) { return a | b; }             \
  [[gnu::target(target_)]] static M mnot(M a) { return ~a; }

typedef double v2d __attribute__((vector_size(16)));
typedef double v4d __attribute__((vector_size(32)));
typedef double v8d __attribute__((vector_size(64)));

struct Sse2Ops : VecOpsBase<v2d> {
  static V sqrt(V x) { return reinterpret_cast<V>(_mm_sqrt_pd(reinterpret_cast<__m128d>(x))); }
  static bool any(M m) { return _mm_movemask_pd(reinterpret_cast<__m128d>(m)) != 0; }
};
struct Avx2Ops : VecOpsBase<v4d> {
  HOPSLOPE_TARGET_LANE_OPS("avx2")
  HOPSLOPE_TARGET_SELECT_OPS("avx2")
  [[gnu::target("avx2")]] static V sqrt(V x) {
    return reinterpret_cast<V>(_mm256_sqrt_pd(reinterpret_cast<__m256d>(x)));
  }
  [[gnu::target("avx2")]] static bool any(M m) { return _mm256_movemask_pd(reinterpret_cast<__m256d>(m)) != 0; }
  // Callers that use fma() are compiled with target("avx2,fma").
  [[gnu::target("avx2,fma")]] static V fma(V a, V b, V c) {
    return reinterpret_cast<V>(_mm256_fmadd_pd(reinterpret_cast<__m256d>(a), reinterpret_cast<__m256d>(b),
                                               reinterpret_cast<__m256d>(c)));
  }
  [[gnu::target("avx2")]] static void quotient_estimate(V& out, const V& num, const V& den) {
    const __m128 q = _mm_div_ps(_mm256_cvtpd_ps(reinterpret_cast<__m256d>(num)),
                                _mm256_cvtpd_ps(reinterpret_cast<__m256d>(den)));
    out = reinterpret_cast<V>(_mm256_cvtps_pd(q));
  }
};
struct Avx512Ops : VecOpsBase<v8d> {
  HOPSLOPE_TARGET_LANE_OPS(HOPSLOPE_AVX512_TARGET)
  // Selects and mask operations as intrinsics: GCC 12 splits `m ? a : b` and `a & b` of
  // 64-byte mask vectors into single lanes even with AVX-512F and DQ (wherever the mask
  // was not formed by a compare in the same function).
  [[gnu::target(HOPSLOPE_AVX512_TARGET)]] static V sel(M m, V a, V b) {
    const __m512i mi = reinterpret_cast<__m512i>(m);
    return reinterpret_cast<V>(_mm512_mask_blend_pd(_mm512_test_epi64_mask(mi, mi), reinterpret_cast<__m512d>(b),
                                                    reinterpret_cast<__m512d>(a)));
  }
  [[gnu::target(HOPSLOPE_AVX512_TARGET)]] static M mand(M a, M b) {
    return reinterpret_cast<M>(_mm512_and_epi64(reinterpret_cast<__m512i>(a), reinterpret_cast<__m512i>(b)));
  }
  [[gnu::target(HOPSLOPE_AVX512_TARGET)]] static M mor(M a, M b) {
    return reinterpret_cast<M>(_mm512_or_epi64(reinterpret_cast<__m512i>(a), reinterpret_cast<__m512i>(b)));
  }
  [[gnu::target(HOPSLOPE_AVX512_TARGET)]] static M mnot(M a) {
    const __m512i x = reinterpret_cast<__m512i>(a);
    return reinterpret_cast<M>(_mm512_ternarylogic_epi64(x, x, x, 0x55));  // ~x
  }
  // p[l] = v[l] where m[l] is set, one masked store.
  [[gnu::target(HOPSLOPE_AVX512_TARGET)]] static void store_where(double* p, M m, V v) {
    const __m512i mi = reinterpret_cast<__m512i>(m);
    _mm512_mask_storeu_pd(p, _mm512_test_epi64_mask(mi, mi), reinterpret_cast<__m512d>(v));
  }
  [[gnu::target(HOPSLOPE_AVX512_TARGET)]] static V sqrt(V x) {
    const __m512d v = reinterpret_cast<__m512d>(x);
    return reinterpret_cast<V>(_mm512_mask_sqrt_pd(v, static_cast<__mmask8>(0xFF), v));
  }
  [[gnu::target(HOPSLOPE_AVX512_TARGET)]] static bool any(M m) {
    const __m512i v = reinterpret_cast<__m512i>(m);
    return _mm512_test_epi64_mask(v, v) != 0;
  }
  [[gnu::target(HOPSLOPE_AVX512_TARGET)]] static V fma(V a, V b, V c) {
    return reinterpret_cast<V>(_mm512_fmadd_pd(reinterpret_cast<__m512d>(a), reinterpret_cast<__m512d>(b),
                                               reinterpret_cast<__m512d>(c)));
  }
  [[gnu::target(HOPSLOPE_AVX512_TARGET)]] static void quotient_estimate(V& out, const V& num, const V& den) {
    // The masked forms: the plain ones start from an undefined vector, which GCC 12 flags.
    const __mmask8 all = 0xFF;
    const __m256 q = _mm256_div_ps(_mm512_mask_cvtpd_ps(_mm256_setzero_ps(), all, reinterpret_cast<__m512d>(num)),
                                   _mm512_mask_cvtpd_ps(_mm256_setzero_ps(), all, reinterpret_cast<__m512d>(den)));
    out = reinterpret_cast<V>(_mm512_mask_cvtps_pd(_mm512_setzero_pd(), all, q));
  }
};

#undef HOPSLOPE_TARGET_LANE_OPS
#undef HOPSLOPE_TARGET_SELECT_OPS

}  // namespace hopslope::simd_lanes
