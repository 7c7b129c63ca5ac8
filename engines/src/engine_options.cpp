// EngineOptions: an engine's declarative option table (engine_options.hpp).
#include "hopslope/engine_options.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace hopslope {
namespace {

// The name of value v of an enumerated row (o.names), or v as a number.
std::string value_text(const OptionSpec& o, double v) {
  if (o.names == nullptr) return format_double(v);
  std::string_view names = o.names;
  for (int n = static_cast<int>(v); n > 0 && names.find(' ') != std::string_view::npos; --n)
    names.remove_prefix(names.find(' ') + 1);
  return std::string(names.substr(0, names.find(' ')));
}

bool within(const OptionSpec& o, double v) {
  if (o.type == OptionType::flag) return v == 0.0 || v == 1.0;
  if (!(o.lo_open ? v > o.lo : v >= o.lo) || !(v <= o.hi)) return false;
  return o.type != OptionType::integer || v == std::floor(v);
}

}  // namespace

std::string option_bounds_text(const OptionSpec& o) {
  const std::string unit = *o.unit != '\0' ? std::string(" ") + o.unit : std::string();
  if (o.type == OptionType::flag) return "must be 0 or 1";
  const std::string what = o.type == OptionType::integer ? "an integer " : "";
  if (std::isinf(o.hi)) return "must be " + what + (o.lo_open ? "> " : ">= ") + format_double(o.lo) + unit;
  std::string names;
  if (o.names != nullptr) {
    for (int n = static_cast<int>(o.lo); n <= static_cast<int>(o.hi); ++n)
      names += (names.empty() ? " (" : ", ") + std::to_string(n) + ": " + value_text(o, n);
    names += ")";
  }
  return "must be " + what + "in " + (o.lo_open ? "(" : "[") + format_double(o.lo) + ", " + format_double(o.hi) + "]" +
         unit + names;
}

std::string option_default_text(const OptionSpec& o) {
  if (o.per_dt) return format_double(o.fallback) + " x dt_s";
  return value_text(o, o.fallback);
}

EngineOptions::EngineOptions(std::string_view engine, std::span<const OptionSpec> table, const Model& model)
    : engine_(engine), table_(table.begin(), table.end()) {
  const std::string pre = engine_ + ".";
  for (const auto& [key, value] : model.scenario().engine_options) {
    if (key.rfind(pre, 0) != 0) continue;
    const std::string_view rest = std::string_view(key).substr(pre.size());
    bool known = false;
    for (const OptionSpec& o : table_) known = known || rest == o.key;
    if (!known) {
      std::string list;
      for (const OptionSpec& o : table_) list += (list.empty() ? "" : ", ") + pre + o.key;
      throw ParamError(key, "unknown " + engine_ + " setting (known: " + list + ")");
    }
  }
  values_.reserve(table_.size());
  for (const OptionSpec& o : table_) {
    const double* set = model.engine_option(engine_, o.key);
    const double v = set != nullptr ? *set : (o.per_dt ? o.fallback * model.dt_s() : o.fallback);
    if (set != nullptr && !within(o, v)) throw ParamError(pre + o.key, option_bounds_text(o));
    values_.push_back(v);
  }
}

double EngineOptions::number(std::string_view key) const {
  for (std::size_t i = 0; i < table_.size(); ++i)
    if (key == table_[i].key) return values_[i];
  throw std::logic_error("engine option '" + engine_ + "." + std::string(key) + "' is not in the engine's table");
}

std::vector<EngineSetting> EngineOptions::settings() const {
  std::vector<EngineSetting> out;
  for (std::size_t i = 0; i < table_.size(); ++i) {
    const OptionSpec& o = table_[i];
    out.push_back({engine_ + "." + o.key, value_text(o, values_[i]), o.note});
  }
  return out;
}

}  // namespace hopslope
