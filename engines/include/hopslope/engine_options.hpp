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

enum class OptionType { number, integer, flag };

struct OptionSpec {
  const char* key;          // after "<engine>."
  double fallback;          // the default (times dt_s with per_dt)
  double lo;                // bounds, inclusive unless lo_open
  double hi;
  OptionType type = OptionType::number;
  const char* unit = "";    // of the value, for messages and docs
  const char* note = "";    // written beside the value in settings()
  bool lo_open = false;     // the value must be > lo
  bool per_dt = false;      // the default is fallback x sim.dt_s (a time in samples)
  // For an enumerated integer: the names of 0, 1, 2, ... separated by spaces; settings()
  // writes the name instead of the number.
  const char* names = nullptr;
};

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

}  // namespace hopslope
