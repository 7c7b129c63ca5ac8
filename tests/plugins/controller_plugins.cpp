// Controller plugins for tests/controller_cli_test.sh, one per compile definition:
//   ZERO         a valid controller "zero": no actuation, at zero.rate_hz (every sample by
//                default); telemetry: its ticks
//   THROWER      a valid controller "thrower" whose command() throws after 0.05 s
//   CTL_LAYOUT   the entry point reports another controller layout fingerprint
//   CTL_CLASH    a valid controller named like a built-in engine ("core")
//   CTL_NEITHER  an entry point with neither an engine nor a controller
//   CTL_BOTH     one plugin with an engine (the example core_plugin's) and a controller
//                ("zero_both")
#include <memory>
#include <vector>

#include "hopslope/controller_plugin.hpp"
#include "hopslope/engine_options.hpp"

namespace {

using namespace hopslope;

constexpr OptionSpec kZeroOptions[] = {
    {"rate_hz", 0.0, 0.0, 1e6, OptionType::number, "Hz", "control rate (0 = every sample)"},
};

// No actuation: a run with it is the passive hopper, as the paper controller's mode none.
class Zero final : public Controller {
 public:
  Zero(const char* name, const ModelPtr& model) : options_(name, kZeroOptions, *model) {}
  double rate_hz() const override { return options_.number("rate_hz"); }
  Actuation command(const Observation& obs) override {
    ++ticks_;
#if defined(THROWER)
    if (obs.time_s >= 0.05) throw ControllerError("thrower: gave up at t = 0.05 s");
#else
    (void)obs;
#endif
    return {};
  }
  std::vector<ControllerValue> telemetry() const override { return {{"ticks", static_cast<double>(ticks_), true, "1"}}; }
  std::vector<EngineSetting> settings() const override { return options_.settings(); }

 private:
  EngineOptions options_;
  long long ticks_ = 0;
};

#if defined(THROWER)
constexpr const char* kControllerName = "thrower";
#elif defined(CTL_CLASH)
constexpr const char* kControllerName = "core";
#elif defined(CTL_BOTH)
constexpr const char* kControllerName = "zero_both";
#else
constexpr const char* kControllerName = "zero";
#endif

std::unique_ptr<Controller> make_zero(ModelPtr model) { return std::make_unique<Zero>(kControllerName, model); }

}  // namespace

#if defined(CTL_BOTH)
// The example engine plugin's engine, with this controller beside it in one entry point.
#undef HOPSLOPE_ENGINE_PLUGIN
#define HOPSLOPE_ENGINE_PLUGIN(info) \
  HOPSLOPE_PLUGIN(info, (hopslope::ControllerInfo{kControllerName, "no actuation (test, beside an engine)", &make_zero, kZeroOptions}))
#include "../../examples/core-plugin/core_plugin.cpp"
#elif defined(CTL_LAYOUT)
extern "C" __attribute__((visibility("default"))) const hopslope::PluginEntry* hopslope_engine_plugin() {
  static const hopslope::ControllerInfo info{kControllerName, "another layout (test)", &make_zero, kZeroOptions};
  static const hopslope::PluginEntry entry{HOPSLOPE_PLUGIN_ABI_VERSION, 0u, hopslope::plugin_layout(), HOPSLOPE_VERSION_STRING,
                                           nullptr, &info, hopslope::controller_plugin_layout() + 1};
  return &entry;
}
#elif defined(CTL_NEITHER)
extern "C" __attribute__((visibility("default"))) const hopslope::PluginEntry* hopslope_engine_plugin() {
  static const hopslope::PluginEntry entry{HOPSLOPE_PLUGIN_ABI_VERSION, 0u, hopslope::plugin_layout(), HOPSLOPE_VERSION_STRING,
                                           nullptr, nullptr, 0u};
  return &entry;
}
#else
HOPSLOPE_CONTROLLER_PLUGIN((hopslope::ControllerInfo{kControllerName, "no actuation (test)", &make_zero, kZeroOptions}))
#endif
