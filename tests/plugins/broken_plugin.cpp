// Deliberately broken engine plugins for tests/plugin_test.sh, one per compile definition:
//   BROKEN_ABI      the entry point reports another plugin ABI version
//   BROKEN_LAYOUT   the entry point reports another layout fingerprint
//   NO_ENTRY        no entry point at all (a shared library, but not a plugin)
//   THROWING        a valid plugin whose factory throws (an SDK that fails to start)
//   CLASH           a valid plugin whose engine is named like a built-in one ("core")
//   FROZEN          a valid plugin whose engine never moves: it loads, and fails conformance
// and, for case isolation (tests/isolation_test.sh), frozen engines that misbehave in step()
// when the scenario's slope_deg lies in [4.5, 5.5) (one case of a 0..9 degree sweep):
//   SEGV_STEP       dereferences a null pointer (SIGSEGV)
//   ABORT_STEP      calls std::abort() (SIGABRT)
//   EXIT0_STEP      calls std::exit(0) in the middle of the run
//   HANG_STEP       never returns (sleeps forever; SIGINT/SIGTERM are blocked in hopslope's threads)
#include <unistd.h>

#include <cstdlib>
#include <memory>
#include <stdexcept>
#include <string_view>
#include <vector>

#include "hopslope/engine_options.hpp"
#include "hopslope/plugin.hpp"

namespace {

#if defined(SEGV_STEP)
// A real SIGSEGV also in the sanitizer build: UBSan would report the null store and exit 1
// before it faults, so this one function is not instrumented.
__attribute__((noinline, no_sanitize("address", "undefined"))) void store_through_null() {
  volatile int* volatile null = nullptr;
  *null = 1;
}
#endif

// An engine that stays where it starts (FROZEN): a loadable plugin that is not conforming.
class FrozenEngine final : public hopslope::Engine {
 public:
  explicit FrozenEngine(const hopslope::Model& m)
      : obs_{0.0, m.start(), hopslope::ContactPhase::flight},
        misbehave_(m.ground().slope_deg >= 4.5 && m.ground().slope_deg < 5.5) {
    const hopslope::EngineOptions no_options("frozen", {}, m);
  }
  std::string_view name() const override { return "frozen"; }
  void step(const hopslope::Actuation&) override {
    obs_.time_s += 5e-6;
#if defined(SEGV_STEP) || defined(ABORT_STEP) || defined(EXIT0_STEP) || defined(HANG_STEP)
    if (misbehave_ && obs_.time_s > 1e-3) {
#if defined(SEGV_STEP)
      store_through_null();
#elif defined(ABORT_STEP)
      std::abort();
#elif defined(EXIT0_STEP)
      std::exit(0);
#else
      for (;;) ::sleep(1);
#endif
    }
#endif
  }
  hopslope::Observation observe() const override { return obs_; }
  hopslope::ContactReport contact() const override { return {}; }
  hopslope::EngineSnapshot save() const override { return {obs_.time_s, {}}; }
  void restore(const hopslope::EngineSnapshot& s) override { obs_.time_s = s.time_s; }
  std::vector<hopslope::EngineSetting> settings() const override { return {{"frozen.model", "does not move", ""}}; }

 private:
  hopslope::Observation obs_;
  bool misbehave_;
};

std::unique_ptr<hopslope::Engine> make_engine([[maybe_unused]] hopslope::ModelPtr model) {
#if defined(FROZEN) || defined(SEGV_STEP) || defined(ABORT_STEP) || defined(EXIT0_STEP) || defined(HANG_STEP)
  return std::make_unique<FrozenEngine>(*model);
#endif
#ifdef THROWING
  throw std::runtime_error("simulated failure: the engine library could not start");
#else
  return nullptr;  // never called: the other plugins are refused when loaded
#endif
}

constexpr const char* kName =
#if defined(CLASH)
    "core";
#elif defined(FROZEN)
    "frozen";
#elif defined(SEGV_STEP)
    "segv";
#elif defined(ABORT_STEP)
    "abort";
#elif defined(EXIT0_STEP)
    "exit0";
#elif defined(HANG_STEP)
    "hang";
#else
    "broken";
#endif

hopslope::EngineInfo info() {
  return {kName, "a deliberately broken plugin (tests)",
          {hopslope::Integrator::paper_eq1, hopslope::FrictionModel::static_and_kinetic, false, "not modelled", false},
          &make_engine, hopslope::ConformanceTolerances{}};
}

}  // namespace

#if defined(NO_ENTRY)
extern "C" __attribute__((visibility("default"))) int hopslope_not_the_entry_point() { return 1; }
#elif defined(BROKEN_ABI) || defined(BROKEN_LAYOUT)
extern "C" __attribute__((visibility("default"))) const hopslope::PluginEntry* hopslope_engine_plugin() {
  static const hopslope::EngineInfo engine = info();
#ifdef BROKEN_ABI
  static const hopslope::PluginEntry entry{HOPSLOPE_PLUGIN_ABI_VERSION + 1u, 0u, hopslope::plugin_layout(), "9.9.9", &engine};
#else
  static const hopslope::PluginEntry entry{HOPSLOPE_PLUGIN_ABI_VERSION, 0u, hopslope::plugin_layout() + 1u,
                                           HOPSLOPE_VERSION_STRING, &engine};
#endif
  return &entry;
}
#else
HOPSLOPE_ENGINE_PLUGIN(info())
#endif
