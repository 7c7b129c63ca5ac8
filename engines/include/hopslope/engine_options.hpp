#pragma once
// An engine's settings as one declarative table: each row is a key, its default, its
// bounds, its unit and its note. The table drives the validation of every
// "<engine>.<key>" the scenario sets, the reading of the values and the rows of
// settings(); adding a setting to an engine is one row (and its use in the scene).
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "hopslope/engine.hpp"

namespace hopslope {

// The values of one engine's table for one model, validated when made.
class EngineOptions {
 public:
  // Throws ParamError for a "<engine>.*" key that is not in `table` (listing the known
  // keys), and for a value outside its row's type or bounds.
  EngineOptions(std::string_view engine, std::span<const OptionSpec> table, const Model& model);

  // The value of a row (set or default); throws std::logic_error for a key not in the table.
  double number(std::string_view key) const;
  int integer(std::string_view key) const { return static_cast<int>(number(key)); }
  bool flag(std::string_view key) const { return number(key) != 0.0; }
  // One EngineSetting per row: "<engine>.<key>", the value (or its name), the note.
  std::vector<EngineSetting> settings() const;

 private:
  std::string engine_;
  std::vector<OptionSpec> table_;
  std::vector<double> values_;
};

// "must be in [lo, hi] unit" and the like: a row's bounds, as messages and listings say them.
std::string option_bounds_text(const OptionSpec& o);
// A row's default as text: the number, its name for an enumerated integer, or
// "<fallback> x dt_s" for a per-dt row.
std::string option_default_text(const OptionSpec& o);

}  // namespace hopslope
