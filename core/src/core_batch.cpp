// Fast, bitwise-identical paths for core_step() (see core_batch.hpp).
//
// The physics is core_kernel.hpp's step_lane(), the same template core_step() runs on a
// `double` lane. Here it runs on a `double` lane kept in registers over many samples
// (core_run) and on GCC vectors of 2, 4 or 8 doubles (SSE2, AVX2, AVX-512) for the batch.
// The ISA-specific wrappers carry a target attribute and `flatten`, so the generic kernel
// is compiled inside each with that ISA's registers; the CPU is asked at run time which
// one to use.
#include "hopslope/core_batch.hpp"
#include "hopslope/thread_pool.hpp"

#include <immintrin.h>

#include <algorithm>
#include <cstring>

// The kernel passes GCC vectors between inline functions that are compiled for a wider
// ISA than the translation unit's default; the psABI note about that is moot (everything
// is inlined into the target-specific wrappers, nothing crosses a library boundary).
#pragma GCC diagnostic ignored "-Wpsabi"
// After the pragma: the kernel templates are instantiated with the vector lanes below.
#include "core_kernel.hpp"
#include "hopslope/detail/simd_lanes.hpp"

namespace hopslope {
namespace {

// ---- Vector lanes (the `double` lane, ScalarOps, is in core_kernel.hpp). ----
using core_kernel::Consts;
using core_kernel::Lane;
using core_kernel::ScalarOps;
using core_kernel::consts_of;
using core_kernel::step_lane;
using simd_lanes::Avx2Ops;
using simd_lanes::Avx512Ops;
using simd_lanes::Sse2Ops;

// `steps` samples on J interleaved vectors (independent dependency chains that the
// out-of-order core overlaps); the diagnostics only on the last sample.
template <class O, bool kEq1, int J>
inline void run_lanes(const Consts& c, Lane<O> (&s)[J], long long steps) {
  for (long long n = 1; n < steps; ++n)
    for (int j = 0; j < J; ++j) step_lane<O, kEq1, false>(c, s[j]);
  if (steps > 0)
    for (int j = 0; j < J; ++j) step_lane<O, kEq1, true>(c, s[j]);
}

// ---- Batch kernels over SoA arrays. ----
struct Soa {
  double *bpx, *bpz, *bvx, *bvz, *fpx, *fpz, *fvx, *fvz, *actx, *actz, *normal;
  long long *stance, *touchdown, *sliding;
};

template <class O>
void load_lane(const Soa& a, std::size_t i, Lane<O>& s) {
  constexpr std::size_t n = sizeof(typename O::V);
  std::memcpy(&s.bpx, a.bpx + i, n);
  std::memcpy(&s.bpz, a.bpz + i, n);
  std::memcpy(&s.bvx, a.bvx + i, n);
  std::memcpy(&s.bvz, a.bvz + i, n);
  std::memcpy(&s.fpx, a.fpx + i, n);
  std::memcpy(&s.fpz, a.fpz + i, n);
  std::memcpy(&s.fvx, a.fvx + i, n);
  std::memcpy(&s.fvz, a.fvz + i, n);
  std::memcpy(&s.actx, a.actx + i, n);
  std::memcpy(&s.actz, a.actz + i, n);
  std::memcpy(&s.normal, a.normal + i, n);
  s.stance = O::load_mask(a.stance + i);
  s.touchdown = O::load_mask(a.touchdown + i);
  s.sliding = O::load_mask(a.sliding + i);
}

template <class O>
void store_lane(const Soa& a, std::size_t i, const Lane<O>& s) {
  constexpr std::size_t n = sizeof(typename O::V);
  std::memcpy(a.bpx + i, &s.bpx, n);
  std::memcpy(a.bpz + i, &s.bpz, n);
  std::memcpy(a.bvx + i, &s.bvx, n);
  std::memcpy(a.bvz + i, &s.bvz, n);
  std::memcpy(a.fpx + i, &s.fpx, n);
  std::memcpy(a.fpz + i, &s.fpz, n);
  std::memcpy(a.fvx + i, &s.fvx, n);
  std::memcpy(a.fvz + i, &s.fvz, n);
  std::memcpy(a.normal + i, &s.normal, n);
  O::store_mask(a.stance + i, s.stance);
  O::store_mask(a.touchdown + i, s.touchdown);
  O::store_mask(a.sliding + i, s.sliding);
}

// Lanes [first, last) (multiples of width*J), every group of J vectors for all steps
// with its state in registers.
template <class O, int J>
inline void batch_kernel(const Consts& c, const Soa& a, std::size_t first, std::size_t last, long long steps) {
  constexpr std::size_t group = static_cast<std::size_t>(O::width * J);
  for (std::size_t i = first; i < last; i += group) {
    Lane<O> s[J];
    for (int j = 0; j < J; ++j) load_lane<O>(a, i + static_cast<std::size_t>(j * O::width), s[j]);
    if (c.eq1()) run_lanes<O, true, J>(c, s, steps);
    else run_lanes<O, false, J>(c, s, steps);
    for (int j = 0; j < J; ++j) store_lane<O>(a, i + static_cast<std::size_t>(j * O::width), s[j]);
  }
}

#ifndef HOPSLOPE_BATCH_INTERLEAVE
#define HOPSLOPE_BATCH_INTERLEAVE 2
#endif
constexpr int kInterleave = HOPSLOPE_BATCH_INTERLEAVE;
constexpr std::size_t kMaxGroup = 8 * kInterleave;  // widest vector times the interleave

[[gnu::flatten]] void batch_scalar(const Consts& c, const Soa& a, std::size_t f, std::size_t l, long long n) {
  batch_kernel<ScalarOps, kInterleave>(c, a, f, l, n);
}
[[gnu::flatten]] void batch_sse2(const Consts& c, const Soa& a, std::size_t f, std::size_t l, long long n) {
  batch_kernel<Sse2Ops, kInterleave>(c, a, f, l, n);
}
[[gnu::target("avx2"), gnu::flatten]] void batch_avx2(const Consts& c, const Soa& a, std::size_t f, std::size_t l,
                                                        long long n) {
  batch_kernel<Avx2Ops, kInterleave>(c, a, f, l, n);
}
[[gnu::target(HOPSLOPE_AVX512_TARGET), gnu::flatten]] void batch_avx512(const Consts& c, const Soa& a, std::size_t f,
                                                             std::size_t l, long long n) {
  batch_kernel<Avx512Ops, kInterleave>(c, a, f, l, n);
}

}  // namespace

// ---- One hopper. ----
void core_run(const CoreModel& m, CoreState& st, const Actuation& act, long long steps) {
  if (steps <= 0) return;
  const Consts c = consts_of(m);
  Lane<ScalarOps> s[1] = {core_kernel::lane_of(st, act)};
  if (c.eq1()) run_lanes<ScalarOps, true, 1>(c, s, steps);
  else run_lanes<ScalarOps, false, 1>(c, s, steps);
  core_kernel::store_lane(s[0], st);
  st.sample += steps;
  st.time_s = static_cast<double>(st.sample) * m.dt_s;
}

// ---- ISA selection. ----
const char* to_string(SimdIsa isa) {
  switch (isa) {
    case SimdIsa::best: return "best";
    case SimdIsa::scalar: return "scalar";
    case SimdIsa::sse2: return "sse2";
    case SimdIsa::avx2: return "avx2";
    case SimdIsa::avx512: return "avx512";
  }
  return "?";
}

bool simd_isa_supported(SimdIsa isa) {
  switch (isa) {
    case SimdIsa::best:
    case SimdIsa::scalar:
    case SimdIsa::sse2: return true;
#if defined(__OPTIMIZE__)
    // The sweep's quiet passes on AVX2 use fused multiply-adds (hopslope::atan2_dd).
    case SimdIsa::avx2: return __builtin_cpu_supports("avx2") != 0 && __builtin_cpu_supports("fma") != 0;
    case SimdIsa::avx512: return __builtin_cpu_supports("avx512f") != 0 && __builtin_cpu_supports("avx512dq") != 0;
#else
    // The AVX kernels depend on `flatten` inlining the generic kernel into the
    // target-specific wrapper, which GCC does only when optimising. Unoptimised (Debug,
    // sanitizer) builds would pass 32/64-byte vectors between functions of different
    // ISAs — a psABI mismatch that corrupts them — so those builds offer SSE2 at most.
    case SimdIsa::avx2:
    case SimdIsa::avx512: return false;
#endif
  }
  return false;
}

SimdIsa best_simd_isa() {
  // The widest the CPU has. AVX-512 measured 2.2 times AVX2 for the kernel and 1.6 times
  // for the sweep's core lanes on one core (bench/README.md), once its selects and mask
  // operations stopped being split into single lanes (simd_lanes.hpp).
  if (simd_isa_supported(SimdIsa::avx512)) return SimdIsa::avx512;
  if (simd_isa_supported(SimdIsa::avx2)) return SimdIsa::avx2;
  return SimdIsa::sse2;
}

int simd_width(SimdIsa isa) {
  switch (isa == SimdIsa::best ? best_simd_isa() : isa) {
    case SimdIsa::avx512: return 8;
    case SimdIsa::avx2: return 4;
    case SimdIsa::sse2: return 2;
    default: return 1;
  }
}

// ---- The batch. ----
CoreBatch::CoreBatch(const CoreModel& m, std::size_t lanes) : model_(m), lanes_(lanes) {
  if (lanes == 0) throw ParamError("lanes", "a batch needs at least one hopper");
  padded_ = (lanes + kMaxGroup - 1) / kMaxGroup * kMaxGroup;
  for (LaneArray<double>* v : {&bpx_, &bpz_, &bvx_, &bvz_, &fpx_, &fpz_, &fvx_, &fvz_, &actx_, &actz_, &normal_})
    v->assign(padded_, 0.0);
  for (LaneArray<long long>* v : {&stance_, &touchdown_, &sliding_}) v->assign(padded_, 0);
  sample_.assign(lanes_, 0);
  // Padding lanes run a harmless copy of lane 0 (finite numbers, no NaN or subnormal
  // slow paths); set_state() keeps them in step with it.
  const CoreState zero;
  for (std::size_t i = 0; i < lanes_; ++i) set_state(i, zero);
}

void CoreBatch::set_state(std::size_t lane, const CoreState& st) {
  auto put = [&](std::size_t i) {
    bpx_[i] = x_of(st.s.body_pos_m);
    bpz_[i] = z_of(st.s.body_pos_m);
    bvx_[i] = x_of(st.s.body_vel_m_s);
    bvz_[i] = z_of(st.s.body_vel_m_s);
    fpx_[i] = x_of(st.s.foot_pos_m);
    fpz_[i] = z_of(st.s.foot_pos_m);
    fvx_[i] = x_of(st.s.foot_vel_m_s);
    fvz_[i] = z_of(st.s.foot_vel_m_s);
    normal_[i] = st.normal_force_N;
    stance_[i] = st.phase == ContactPhase::stance ? ~0LL : 0LL;
    touchdown_[i] = st.touchdown ? ~0LL : 0LL;
    sliding_[i] = st.sliding ? ~0LL : 0LL;
  };
  if (lane >= padded_) throw ParamError("lane", "out of range");
  put(lane);
  if (lane < lanes_) sample_[lane] = st.sample;
  if (lane == 0)
    for (std::size_t i = lanes_; i < padded_; ++i) put(i);
}

CoreState CoreBatch::state(std::size_t lane) const {
  if (lane >= lanes_) throw ParamError("lane", "out of range");
  CoreState st;
  st.s = {Vec3{bpx_[lane], 0.0, bpz_[lane]}, Vec3{bvx_[lane], 0.0, bvz_[lane]}, Vec3{fpx_[lane], 0.0, fpz_[lane]}, Vec3{fvx_[lane], 0.0, fvz_[lane]}};
  st.phase = stance_[lane] != 0 ? ContactPhase::stance : ContactPhase::flight;
  st.normal_force_N = normal_[lane];
  st.touchdown = touchdown_[lane] != 0;
  st.sliding = sliding_[lane] != 0;
  st.sample = sample_[lane];
  st.time_s = static_cast<double>(st.sample) * model_.dt_s;
  return st;
}

void CoreBatch::set_actuation(std::size_t lane, const Actuation& act) {
  if (lane >= lanes_) throw ParamError("lane", "out of range");
  actx_[lane] = x_of(act.force_on_body_N);
  actz_[lane] = z_of(act.force_on_body_N);
}

void CoreBatch::run_range(std::size_t first, std::size_t last, long long steps, SimdIsa isa) {
  const Consts c = consts_of(model_);
  const Soa a{bpx_.data(),    bpz_.data(),       bvx_.data(),     bvz_.data(),  fpx_.data(),
              fpz_.data(),    fvx_.data(),       fvz_.data(),     actx_.data(), actz_.data(),
              normal_.data(), stance_.data(),    touchdown_.data(), sliding_.data()};
  switch (isa) {
    case SimdIsa::avx512: batch_avx512(c, a, first, last, steps); break;
    case SimdIsa::avx2: batch_avx2(c, a, first, last, steps); break;
    case SimdIsa::sse2: batch_sse2(c, a, first, last, steps); break;
    default: batch_scalar(c, a, first, last, steps); break;
  }
}

void CoreBatch::run(long long steps, int threads, SimdIsa isa) {
  if (isa == SimdIsa::best) isa = best_simd_isa();
  if (!simd_isa_supported(isa)) throw ParamError("isa", std::string(to_string(isa)) + " is not supported by this CPU");
  if (steps <= 0) return;
  if (threads <= 0) threads = hardware_jobs();
  // Contiguous ranges of whole groups, one per thread (thread_pool.hpp: one thread runs
  // them all, without a pool, when threads or groups are 1; a lane's result never depends
  // on which range or thread ran it).
  const std::size_t groups = padded_ / kMaxGroup;
  const std::size_t n_ranges = std::min<std::size_t>(static_cast<std::size_t>(threads), groups);
  parallel_for(n_ranges, static_cast<int>(n_ranges), [&](std::size_t t) {
    run_range(groups * t / n_ranges * kMaxGroup, groups * (t + 1) / n_ranges * kMaxGroup, steps, isa);
  });
  for (long long& s : sample_) s += steps;
}

}  // namespace hopslope
