// A study, not the product's path: how fast could the sweep's core lanes go with the whole
// per-sample pipeline on SIMD lanes beside the kernel? This is the question behind the
// sweep target of 1e8 hopper-steps/s on 2 cores (bench/README.md, "The SIMD bound").
//
// The sweep's lanes (run/src/sweep_core_lanes.cpp) now do that for real, with glibc's
// atan2 per lane; this sketch came first and stays as the bound to compare them with. Here
// the real kernel (core/src/core_kernel.hpp, two interleaved vectors of 4 lanes with AVX2
// or of 8 with AVX-512F, state in registers) runs beside a sketch of the per-sample work
// on the same lanes:
//  - the compensator: step 1's flight servo (flight-time prediction, leg angle, leg rate,
//    the couple, the force limit) in flight, eq. (14) damping in stance;
//  - the health check: finiteness of the state and the command, actuator work, mechanical
//    energy against its maximum, penetration;
//  - two hop cycles' per-sample arithmetic: contact transitions, the leg-tilt bound, the
//    body's clearance;
//  - the metrics' per-sample accumulators: apex height, peak force, peak couple, impulse.
// Left out, so that this is a lower bound on the cost of the real thing: the events
// (touchdown, liftoff, flight planning: rare), the stance pre-couple window and the
// friction-cone limit, the slip metric, the exact tilt, lanes that end, the SoA loads and
// stores. The numbers it computes are not the compensator's (its constants are slope30's,
// its command is scaled down and its target angle made up): its lanes do not hop as the
// real hopper does, but they spend about the same share of samples in flight (95 %;
// slope30 with both steps 93 %), the phase with the most divides. Only the work counts.
//
// The leg angle needs atan2 on every lane and every sample. Three variants:
//  - none: no atan2 at all (the floor);
//  - glibc: std::atan2 per lane, as the compensator calls it today (a SIMD pipeline that
//    must give single runs' bits has to keep it, or replace it on both paths);
//  - vector: an atan2 of the shape a vectorised one has (octant reduction, one divide, an
//    odd polynomial of degree 19, quadrant fix-up), as a cost stand-in: its accuracy is
//    not checked and nothing uses it.
// Counter steps_per_s: lane-steps (hopper-steps) per second; with Threads(2) both threads'.
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>
#include <utility>

// The kernel's lanes pass GCC vectors between inline functions compiled for a wider ISA
// than the translation unit's default; everything is inlined into one AVX2 function.
#pragma GCC diagnostic ignored "-Wpsabi"
#include "core_kernel.hpp"
#include "hopslope/core_batch.hpp"
#include "hopslope/detail/simd_lanes.hpp"

namespace hopslope::bench {
namespace {

using core_kernel::Consts;
using core_kernel::Lane;

enum class Atan { none, glibc, vector };

// Vectors by reference: the template carries no target attribute, so it must not pass
// or return a 32- or 64-byte vector by value (GCC's -Wpsabi); it is inlined anyway.
template <class O>
[[gnu::always_inline]] inline void vector_atan2(const typename O::V& y, const typename O::V& x, typename O::V& out) {
  using V = typename O::V;
  using M = typename O::M;
  const V ax = O::abs(x), ay = O::abs(y);
  const M swap = ay > ax;
  const V q = O::sel(swap, ax, ay) / O::sel(swap, ay, ax);
  const V q2 = q * q;
  V p = V{} + -1.0 / 19.0;  // broadcasts as V{} + x: O::splat, emitted out of line here, trips -Wpsabi
  for (int i = 17; i >= 3; i -= 2) p = (((i / 2) % 2 == 0) ? 1.0 : -1.0) / i + q2 * p;
  p = q + q * q2 * p;
  V r = O::sel(swap, std::numbers::pi / 2.0 - p, p);
  r = O::sel(x < 0.0, std::numbers::pi - r, r);
  out = O::sel(y < 0.0, -r, r);
}

// `groups` groups of 2 vectors of lanes, `steps` samples each; returns a sum of the
// results so that nothing is optimised away. Inlined into the ISA's wrapper below.
template <class O, Atan kAtan>
[[gnu::always_inline]] inline double pipeline(const Consts& c, long long steps, int groups) {
  using V = typename O::V;
  using M = typename O::M;
  constexpr double mb = 0.095, mf = 0.005, mtot = mb + mf, mu = mb * mf / mtot, g = 9.81;
  constexpr double gamma = 7.0, servo = 0.005, max_force = 2.0, k = 500.0, d0 = 0.1, body_radius = 0.01;
  const double nx = c.nx(), nz = c.nz(), rho = c.rho(), tan_phi = -nx / nz;
  const V zero{};
  double sink = 0.0;
  for (int gi = 0; gi < groups; ++gi) {
    Lane<O> s[2];
    V work[2], energy_max[2], apex[2], peak_force[2], peak_couple[2], impulse[2], penetration[2];
    M was_stance[2], bad[2];
    V contact_start[2];
    for (int j = 0; j < 2; ++j) {
      // slope30's start: the foot 0.6 m above the surface point under it, the leg upright,
      // each lane a few micrometres apart.
      s[j] = {zero, (zero + 0.7), zero, zero, zero, (zero + 0.6), zero, zero, zero, zero, M{}, zero, M{}, M{}};
      for (int l = 0; l < O::width; ++l) s[j].bpx[l] = 1e-6 * (4 * j + l);
      work[j] = energy_max[j] = apex[j] = peak_force[j] = peak_couple[j] = impulse[j] = penetration[j] = zero;
      contact_start[j] = zero;
      was_stance[j] = bad[j] = M{};
    }
    const V target = (zero + -0.3);
    for (long long n = 0; n < steps; ++n) {
      for (int j = 0; j < 2; ++j) {
        Lane<O>& L = s[j];
        // The compensator.
        const V dx = L.bpx - L.fpx, dz = L.bpz - L.fpz, ddx = L.bvx - L.fvx, ddz = L.bvz - L.fvz;
        const V c0 = (nx * L.fpx + nz * L.fpz) - rho;
        const V vcx = (mb * L.bvx + mf * L.fvx) / mtot, vcz = (mb * L.bvz + mf * L.fvz) / mtot;
        const V vn = nx * vcx + nz * vcz;
        const V gn = (zero + g * nz);
        const V disc = vn * vn + 2.0 * gn * c0;
        const V t_flight = O::sel(disc <= 0.0, zero, (vn + O::sqrt(O::abs(disc))) / gn);
        const V t_rem = O::sel(t_flight - 0.05 < 0.01, (zero + 0.01), t_flight - 0.05);
        V angle = dx;
        if constexpr (kAtan == Atan::glibc) {
          for (int l = 0; l < O::width; ++l) angle[l] = std::atan2(dx[l], dz[l]);
        } else if constexpr (kAtan == Atan::vector) {
          vector_atan2<O>(dx, dz, angle);
        }
        const V d2 = dx * dx + dz * dz;
        const V rate = (dz * ddx - dx * ddz) / d2;
        const V couple = mu * d2 * ((target - angle) / t_rem - rate) / servo;
        const V len = O::sqrt(d2);
        const V across = couple / len / len;
        V fx = O::sel(L.stance, -gamma * L.bvx, across * dz);
        V fz = O::sel(L.stance, zero, -across * dx);
        const V mag = O::sqrt(fx * fx + fz * fz);
        const V scale = O::sel(mag > max_force, max_force / mag, (zero + 1.0));
        fx = fx * scale;
        fz = fz * scale;
        bad[j] = O::mor(bad[j], O::mor((fx - fx) != 0.0, (fz - fz) != 0.0));
        L.actx = 1e-3 * fx;
        L.actz = 1e-3 * fz;
        // The sample.
        core_kernel::step_lane<O, false, true>(c, L);
        // The health check.
        const V ex = L.bpx - L.fpx, ez = L.bpz - L.fpz;
        const V rvx = 0.5 * ((L.bvx - L.fvx) + ddx), rvz = 0.5 * ((L.bvz - L.fvz) + ddz);
        work[j] = work[j] + (L.actx * rvx + L.actz * rvz) * c.dt();
        const V stretch = O::sqrt(ex * ex + ez * ez) - d0;
        const V energy = 0.5 * mb * (L.bvx * L.bvx + L.bvz * L.bvz) + 0.5 * mf * (L.fvx * L.fvx + L.fvz * L.fvz) +
                         mb * g * L.bpz + mf * g * L.fpz + 0.5 * k * stretch * stretch - work[j];
        energy_max[j] = O::sel(energy > energy_max[j], energy, energy_max[j]);
        const V finite = ((L.bpx - L.bpx) + (L.bpz - L.bpz)) + ((L.bvx - L.bvx) + (L.bvz - L.bvz)) +
                         ((L.fpx - L.fpx) + (L.fpz - L.fpz)) + ((L.fvx - L.fvx) + (L.fvz - L.fvz));
        bad[j] = O::mor(bad[j], finite != 0.0);
        const V pen = rho - (nx * L.fpx + nz * L.fpz);
        penetration[j] = O::sel(pen > penetration[j], pen, penetration[j]);
        // Two hop cycles.
        for (int h = 0; h < 2; ++h) {
          const M changed = L.stance != was_stance[j];
          if (O::any(changed)) contact_start[j] = O::sel(changed, (zero + static_cast<double>(n)), contact_start[j]);
          const V u = nx * ex + nz * ez, v = nz * ex - nx * ez;
          const V r = O::abs(ex) + O::abs(ez);
          const M below = O::mand(u > 0.0, O::abs(v) + 1e-9 * r <= u * 1.7 * (1.0 - 1e-9));
          const V clearance = (nx * L.bpx + nz * L.bpz) - body_radius;
          bad[j] = O::mor(bad[j], O::mor(O::mnot(below), clearance <= 0.0));
        }
        was_stance[j] = L.stance;
        // The metrics.
        const V height = L.bpz - L.bpx * tan_phi;
        apex[j] = O::sel(height > apex[j], height, apex[j]);
        const V force = O::sqrt(L.actx * L.actx + L.actz * L.actz);
        peak_force[j] = O::sel(force > peak_force[j], force, peak_force[j]);
        impulse[j] = impulse[j] + force * c.dt();
        const V moment = O::abs(ez * L.actx - ex * L.actz);
        peak_couple[j] = O::sel(moment > peak_couple[j], moment, peak_couple[j]);
      }
    }
    for (int j = 0; j < 2; ++j)
      for (int l = 0; l < O::width; ++l)
        sink += s[j].bpx[l] + work[j][l] + energy_max[j][l] + apex[j][l] + peak_force[j][l] + peak_couple[j][l] +
                impulse[j][l] + penetration[j][l] + contact_start[j][l] + (bad[j][l] != 0 ? 1.0 : 0.0);
  }
  return sink;
}

template <Atan kAtan>
[[gnu::target("avx2"), gnu::flatten]] double pipeline_avx2(const Consts& c, long long steps, int groups) {
  return pipeline<simd_lanes::Avx2Ops, kAtan>(c, steps, groups);
}
template <Atan kAtan>
[[gnu::target(HOPSLOPE_AVX512_TARGET), gnu::flatten]] double pipeline_avx512(const Consts& c, long long steps, int groups) {
  return pipeline<simd_lanes::Avx512Ops, kAtan>(c, steps, groups);
}

// kWidth: 4 (AVX2) or 8 (AVX-512F) doubles a vector.
template <int kWidth, Atan kAtan>
void simd_bound(benchmark::State& state) {
  if (kWidth == 8 ? !simd_isa_supported(SimdIsa::avx512) : !__builtin_cpu_supports("avx2")) {
    state.SkipWithError(kWidth == 8 ? "this CPU has no AVX-512F and DQ" : "this CPU has no AVX2");
    return;
  }
  CoreModel m;
  m.hopper.body_mass_kg = 0.095;
  m.hopper.foot_mass_kg = 0.005;
  m.hopper.spring_k_N_per_m = 500.0;
  m.hopper.rest_length_m = 0.1;
  m.hopper.foot_radius_m = 0.005;
  m.slope = Slope::from_degrees(30.0);
  m.dt_s = 5e-6;
  m.gravity_m_s2 = 9.81;
  m.mu_static = 0.6;
  m.mu_kinetic = 0.42;
  m.integrator = Integrator::semi_implicit_euler;
  const Consts c = core_kernel::consts_of(m);
  constexpr long long kSteps = 600000;  // 3 s at 200 kHz: flights and stances
  constexpr int kGroups = 2;            // 2 × 2 vectors: 16 lanes per thread (AVX2), 32 (AVX-512)
  for (auto _ : state)
    benchmark::DoNotOptimize(kWidth == 8 ? pipeline_avx512<kAtan>(c, kSteps, kGroups) : pipeline_avx2<kAtan>(c, kSteps, kGroups));
  const double lane_steps = static_cast<double>(kSteps) * kGroups * 2 * kWidth * static_cast<double>(state.iterations());
  state.counters["steps_per_s"] = benchmark::Counter(lane_steps, benchmark::Counter::kIsRate);
}

}  // namespace
}  // namespace hopslope::bench

int main(int argc, char** argv) {
  using hopslope::bench::Atan;
  using hopslope::bench::simd_bound;
  const std::pair<const char*, void (*)(benchmark::State&)> cases[] = {
      {"simd_bound/avx2/atan2:none", &simd_bound<4, Atan::none>},
      {"simd_bound/avx2/atan2:glibc", &simd_bound<4, Atan::glibc>},
      {"simd_bound/avx2/atan2:vector", &simd_bound<4, Atan::vector>},
      {"simd_bound/avx512/atan2:none", &simd_bound<8, Atan::none>},
      {"simd_bound/avx512/atan2:glibc", &simd_bound<8, Atan::glibc>},
      {"simd_bound/avx512/atan2:vector", &simd_bound<8, Atan::vector>},
  };
  for (const auto& [name, fn] : cases)
    benchmark::RegisterBenchmark(name, fn)->Unit(benchmark::kMillisecond)->Threads(1)->Threads(2)->UseRealTime();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
