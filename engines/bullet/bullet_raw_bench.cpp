// Adapter overhead, Bullet: the slope30 scene stepped straight against Bullet's API. The
// scene is the adapter's own (bullet_scene.hpp, every bullet.* option at its default), so
// the final state must equal the adapter's bit for bit (counter same_state_as_adapter).
// The raw loop does what any user of Bullet must do for this hopper each sample: read the
// state, compute the leg spring (hopslope::internal_forces), apply the two forces and step.
// What the adapter adds: the virtual call, the manifold scan for the stance impulse (foot
// and body) and the time bookkeeping.
#include "bench_common.hpp"
#include "bullet_scene.hpp"

namespace hopslope::bench {
namespace {

HopperState raw_run(long long steps) {
  const ModelPtr model = make_model(slope30("none"));
  const EngineOptions defaults("bullet", bullet::kOptions, *model);
  bullet::Scene scene(*model, defaults, model->ground().mu_static);
  for (long long n = 0; n < steps; ++n) scene.step(internal_forces(model->hopper(), scene.state(), Actuation{}));
  return scene.state();
}

void raw_bench(benchmark::State& state, long long steps) {
  HopperState last{};
  for (auto _ : state) last = raw_run(steps);
  set_rate_counters(state, static_cast<double>(steps) * static_cast<double>(state.iterations()), 5e-6);
  check_same_state(state, "bullet", steps, last);
}

}  // namespace

void register_raw_bullet() {
  benchmark::RegisterBenchmark("overhead/bullet/raw/flight", raw_bench, kFlightSteps)->Unit(benchmark::kMillisecond)->MinTime(0.3);
  benchmark::RegisterBenchmark("overhead/bullet/raw/mixed", raw_bench, kMixedSteps)->Unit(benchmark::kMillisecond)->MinTime(0.3);
  register_interface_overhead("bullet");
}

}  // namespace hopslope::bench
