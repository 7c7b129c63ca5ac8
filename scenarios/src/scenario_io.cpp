#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <nlohmann/json.hpp>
#include <string_view>

#include "hopslope/scenario_io.hpp"
#include "hopslope/json_input.hpp"
#include "hopslope/read_file.hpp"

namespace hopslope {
namespace detail {
const std::vector<std::pair<std::string_view, std::string_view>>& embedded_scenarios();
}

namespace {

using nlohmann::json;

bool is_path(const std::string& s) {
  return s.find('/') != std::string::npos || (s.size() > 5 && s.substr(s.size() - 5) == ".json");
}


bool has_control_char(std::string_view s) {
  for (const char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f) return true;
  }
  return false;
}

// Reads a scenario file: a regular file of at most kMaxScenarioBytes. Opened without
// blocking (a FIFO or a device is refused after fstat, never read).
std::string read_file(const std::string& path) {
  const std::string shown = printable(path);
  std::string text;
  const ReadFailure f = read_regular_file(path, text, {true, kMaxScenarioBytes});
  switch (f.kind) {
    case ReadFailure::none: return text;
    case ReadFailure::open: throw ParamError("scenario", "cannot open file '" + shown + "': " + std::strerror(f.err));
    case ReadFailure::not_regular: throw ParamError("scenario", "'" + shown + "' is not a regular file");
    case ReadFailure::too_large:
      throw ParamError("scenario", "'" + shown + "' is larger than " + std::to_string(kMaxScenarioBytes) + " bytes");
    case ReadFailure::read: break;
  }
  throw ParamError("scenario", "cannot read '" + shown + "': " + std::strerror(f.err));
}

// Builds the document like nlohmann's own parser, and keeps the position and cause of a
// syntax error for a message in the project's words.
class DomBuilder {
 public:
  explicit DomBuilder(json& root) : root_(root) {}

  bool null() { return put(json(nullptr)); }
  bool boolean(bool v) { return put(json(v)); }
  bool number_integer(json::number_integer_t v) { return put(json(v)); }
  bool number_unsigned(json::number_unsigned_t v) { return put(json(v)); }
  bool number_float(json::number_float_t v, const json::string_t&) { return put(json(v)); }
  bool string(json::string_t& v) { return put(json(std::move(v))); }
  bool binary(json::binary_t& v) { return put(json::binary(std::move(v))); }
  bool start_object(std::size_t) { return open(json::object()); }
  bool key(json::string_t& k) {
    if (!stack_.empty() && stack_.back()->is_object() && stack_.back()->contains(k)) {
      failed_ = true;
      duplicate_ = true;
      key_ = std::move(k);
      return false;  // a key given twice: an error, not "the last one wins"
    }
    key_ = std::move(k);
    return true;
  }
  bool end_object() { return close(); }
  bool start_array(std::size_t) { return open(json::array()); }
  bool end_array() { return close(); }
  bool parse_error(std::size_t position, const std::string&, const nlohmann::detail::exception& ex) {
    failed_ = true;
    position_ = position;
    overflow_ = ex.id == 406;  // out_of_range: a number too large for a double
    return false;
  }

  bool failed() const { return failed_; }
  bool duplicate() const { return duplicate_; }
  const std::string& duplicate_key() const { return key_; }
  std::size_t position() const { return position_; }
  bool overflow() const { return overflow_; }

 private:
  json* slot() {
    if (stack_.empty()) return &root_;
    json& top = *stack_.back();
    if (top.is_array()) {
      top.push_back(nullptr);
      return &top.back();
    }
    return &top[key_];
  }
  bool put(json&& v) {
    *slot() = std::move(v);
    return true;
  }
  bool open(json&& v) {
    json* s = slot();
    *s = std::move(v);
    stack_.push_back(s);
    return true;
  }
  bool close() {
    stack_.pop_back();
    return true;
  }

  json& root_;
  std::vector<json*> stack_;
  std::string key_;
  bool failed_ = false;
  bool duplicate_ = false;
  std::size_t position_ = 0;
  bool overflow_ = false;
};

// "scenario FILE: line L, column C: reason" for a syntax error at byte `position`
// (1-based: the character that failed; past the end for an unfinished document). The
// reason is read from the text itself, in the project's words; the column is that of the
// offending word or character.
[[noreturn]] void throw_at(const std::string& what, std::string_view text, std::size_t at, const std::string& reason) {
  std::size_t line = 1;
  std::size_t line_start = 0;
  for (std::size_t i = 0; i < at && i < text.size(); ++i)
    if (text[i] == '\n') {
      ++line;
      line_start = i + 1;
    }
  const std::size_t column = at - line_start + 1;
  throw ParamError(what, "line " + std::to_string(line) + ", column " + std::to_string(column) + ": " + reason);
}

[[noreturn]] void throw_syntax_error(const std::string& what, std::string_view text, const DomBuilder& b) {
  if (b.duplicate())
    throw ParamError(what, "the key '" + printable(b.duplicate_key(), 60) +
                               "' appears twice in one object (each key once: none silently wins)");
  std::size_t at = b.position() == 0 ? 0 : std::min(b.position() - 1, text.size());
  const auto word_char = [](char c) {
    return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '+' || c == '-' ||
           c == '.';
  };
  bool in_string = false;
  for (std::size_t i = 0; i < at && i < text.size(); ++i) {
    if (text[i] == '\\' && in_string) ++i;
    else if (text[i] == '"') in_string = !in_string;
  }
  std::string reason;
  if (at >= text.size()) {
    reason = "unexpected end of the file (an unfinished value, object or array)";
  } else if (in_string) {
    const auto c = static_cast<unsigned char>(text[at]);
    if (c < 0x20) reason = "invalid string: a control character (write it as an escape like \\n)";
    else if (c == '\\' || (at > 0 && text[at - 1] == '\\')) reason = "invalid string: a bad escape";
    else reason = "invalid string: not valid UTF-8";
  } else {
    std::size_t start = at;
    while (start > 0 && word_char(text[start - 1])) --start;
    std::size_t end = start;
    while (end < text.size() && word_char(text[end])) ++end;
    const std::string word = printable(text.substr(start, end - start), 40);
    if (b.overflow()) {
      reason = "number out of range of a double: " + word;
      at = start;
    } else if (!word.empty()) {
      char* stop = nullptr;
      std::strtod(word.c_str(), &stop);
      const bool valid = word == "true" || word == "false" || word == "null" || (stop != nullptr && *stop == '\0');
      if (valid) reason = "unexpected '" + word + "' here (a missing comma, colon or bracket?)";
      else if (word[0] == '-' || (word[0] >= '0' && word[0] <= '9')) reason = "invalid number '" + word + "'";
      else reason = "invalid literal '" + word + "' (expected a number, a string, true, false or null)";
      at = start;
    } else {
      const auto c = static_cast<unsigned char>(text[at]);
      char desc[48];
      if (c >= 0x21 && c < 0x7f) std::snprintf(desc, sizeof desc, "unexpected character '%c'", c);
      else std::snprintf(desc, sizeof desc, "unexpected byte 0x%02x", c);
      reason = desc;
    }
  }
  throw_at(what, text, at, reason);
}

json parse_json(const std::string& source, const std::string& text) {
  return parse_input_json("scenario " + printable(source), text, false);
}

}  // namespace

json parse_input_json(const std::string& what, const std::string& text, bool comments) {
  // nlohmann's lexer takes a NUL byte for the end of the input, so that whatever follows
  // it would be ignored: refused here, where it is.
  if (const std::size_t nul = text.find('\0'); nul != std::string::npos)
    throw_at(what, text, nul, "unexpected byte 0x00 (a NUL byte; nothing after it would be read)");
  json root;
  DomBuilder builder(root);
  const bool ok = json::sax_parse(text, &builder, json::input_format_t::json, /*strict=*/true, comments);
  if (!ok || builder.failed()) throw_syntax_error(what, text, builder);
  return root;
}

namespace {

json read_json(const std::string& name_or_path) {
  if (is_path(name_or_path)) return parse_json(name_or_path, read_file(name_or_path));
  for (const auto& [name, body] : detail::embedded_scenarios())
    if (name == name_or_path) return parse_json(name_or_path, std::string(body));
  std::string list;
  for (const auto& [name, body] : detail::embedded_scenarios()) list += (list.empty() ? "" : ", ") + std::string(name);
  throw ParamError("scenario", "unknown scenario '" + printable(name_or_path) + "' (built in: " + list +
                                   "; or a path to a .json file)");
}

std::string where_text(const std::string& where, const std::string& source) {
  return where + " of scenario file '" + printable(source) + "'";
}

std::string string_field(const json& j, const char* key, const std::string& fallback, const std::string& where) {
  if (!j.contains(key)) return fallback;
  const json& v = j.at(key);
  if (!v.is_string()) throw ParamError(key, "must be a string in " + where);
  return v.get<std::string>();
}

// One "key": value of a 'params' object. A number goes into its field as the double the
// parser read; a string (an enumerated value, or a number written as text) and a number
// for a key that takes no plain number go through set_param()'s text path, which names
// the key and why for anything it refuses.
void set_value(Scenario& sc, const std::string& key, const json& v, const std::string& where) {
  if (v.is_string()) {
    const auto& s = v.get_ref<const std::string&>();
    if (has_control_char(s)) throw ParamError(printable(key), "value contains a control character in " + where);
    set_param(sc, key, s);
    return;
  }
  if (!v.is_number()) throw ParamError(printable(key), "must be a number or a string in " + where);
  if (!set_number_param(sc, key, v.get<double>())) set_param(sc, key, v.dump());
}

void apply_params(Scenario& sc, const json& params, const std::string& where) {
  if (!params.is_object()) throw ParamError("params", "must be a JSON object of key: value in " + where);
  for (const auto& [key, value] : params.items()) {
    if (key.empty()) throw ParamError("params", "an empty key is not a parameter name (" + where + ")");
    if (has_control_char(key)) throw ParamError(printable(key), "is not a parameter name (" + where + ")");
    set_value(sc, key, value, where);
  }
}

void check_keys(const json& j, std::initializer_list<std::string_view> allowed, const std::string& where) {
  if (!j.is_object()) throw ParamError("scenario", where + " must be a JSON object");
  for (const auto& [key, value] : j.items()) {
    bool ok = false;
    for (auto a : allowed) ok = ok || key == a;
    if (!ok && key.empty()) throw ParamError("scenario", "an empty key in " + where);
    if (!ok) throw ParamError(printable(key), "unknown key in " + where);
  }
}

Scenario scenario_from_json(const json& j, const std::string& source) {
  const std::string where = where_text("the top level", source);
  check_keys(j, {"name", "description", "params"}, where);
  Scenario sc;
  sc.name = string_field(j, "name", source, where);
  sc.description = string_field(j, "description", "", where);
  if (j.contains("params")) apply_params(sc, j.at("params"), where_text("'params'", source));
  validate(sc);
  return sc;
}

ScenarioSet scenario_set_from_json(const json& j, const std::string& source, const std::vector<std::string>& overrides) {
  const std::string where = where_text("the top level", source);
  check_keys(j, {"name", "description", "base", "runs"}, where);
  if (!j.contains("runs") || !j.at("runs").is_array())
    throw ParamError("runs", "a scenario set needs an array 'runs' (" + where + ")");
  ScenarioSet set;
  set.name = string_field(j, "name", source, where);
  set.description = string_field(j, "description", "", where);
  const std::string base = string_field(j, "base", "slope30", where);
  int index = 0;
  for (const json& r : j.at("runs")) {
    const std::string rwhere = where_text("run " + std::to_string(index++), source);
    check_keys(r, {"label", "title", "paper_drift_m", "params"}, rwhere);
    ScenarioRun run;
    run.label = string_field(r, "label", "", rwhere);
    run.title = string_field(r, "title", "", rwhere);
    if (r.contains("paper_drift_m")) {
      if (!r.at("paper_drift_m").is_number()) throw ParamError("paper_drift_m", "must be a number in " + rwhere);
      run.paper_drift_m = r.at("paper_drift_m").get<double>();
    } else {
      run.paper_drift_m = std::numeric_limits<double>::quiet_NaN();
    }
    run.scenario = load_scenario(base);
    run.scenario.name = set.name + "/" + run.label;
    if (r.contains("params")) apply_params(run.scenario, r.at("params"), rwhere);
    apply_overrides(run.scenario, overrides);
    set.runs.push_back(std::move(run));
  }
  return set;
}

}  // namespace

std::vector<std::string> builtin_scenarios() {
  std::vector<std::string> names;
  for (const auto& [name, body] : detail::embedded_scenarios()) names.emplace_back(name);
  return names;
}

Scenario load_scenario(const std::string& name_or_path) {
  const json j = read_json(name_or_path);
  if (j.is_object() && j.contains("runs"))
    throw ParamError("scenario", "'" + printable(name_or_path) + "' is a scenario set; use 'hopslope paper' or a single scenario");
  return scenario_from_json(j, name_or_path);
}

Scenario parse_scenario(const std::string& source, const std::string& text) {
  const json j = parse_json(source, text);
  if (j.is_object() && j.contains("runs"))
    throw ParamError("scenario", "'" + printable(source) + "' is a scenario set; use 'hopslope paper' or a single scenario");
  return scenario_from_json(j, source);
}

ScenarioSet parse_scenario_set(const std::string& source, const std::string& text,
                               const std::vector<std::string>& overrides) {
  return scenario_set_from_json(parse_json(source, text), source, overrides);
}

void apply_overrides(Scenario& sc, const std::vector<std::string>& assignments) {
  for (const std::string& a : assignments) {
    const auto eq = a.find('=');
    if (eq == std::string::npos || eq == 0)
      throw ParamError(printable(a), "an override must be written key=value");
    set_param(sc, a.substr(0, eq), a.substr(eq + 1));
  }
  validate(sc);
}

ScenarioSet load_scenario_set(const std::string& name_or_path, const std::vector<std::string>& overrides) {
  return scenario_set_from_json(read_json(name_or_path), name_or_path, overrides);
}

std::string printable(std::string_view s, std::size_t max) {
  std::string out;
  for (const char c : s.substr(0, max)) {
    const auto u = static_cast<unsigned char>(c);
    out += (u < 0x20 || u == 0x7f) ? '?' : c;
  }
  if (s.size() > max) out += "...";
  return out;
}

}  // namespace hopslope
