// The names written once: the result-field table (report.hpp, metrics.hpp's metric table)
// is every top-level key of run.json and every column of summary.csv and of a sweep's
// results.csv; docs/model.md defines every metric of it; the schemas under docs/schema
// name the control modes once, as params.hpp's table does.
#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "hopslope/params.hpp"
#include "hopslope/report.hpp"

namespace hopslope {
namespace {

std::string read_text(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

TEST(ResultFields, KeysAreUniqueAndColumnsContiguous) {
  std::set<std::string> keys;
  for (const ResultField& f : result_fields()) EXPECT_TRUE(keys.insert(f.key).second) << f.key << " twice";
  const auto contiguous = [](const std::vector<const ResultField*>& cols, int ResultField::*col, int first) {
    for (std::size_t i = 0; i < cols.size(); ++i) EXPECT_EQ(cols[i]->*col, first + static_cast<int>(i)) << cols[i]->key;
  };
  contiguous(summary_columns(), &ResultField::summary_col, 2);  // after "label"
  contiguous(sweep_columns(), &ResultField::sweep_col, 1);
  EXPECT_EQ(summary_columns().size(), 22u);
  EXPECT_EQ(sweep_columns().size(), 14u);
}

// run.json's top-level keys are the table's (with a value) and the four nested blocks:
// no key is written outside the table.
TEST(ResultFields, RunJsonIsTheTable) {
  RunResult r;
  r.engine = "core";
  const nlohmann::json j = run_json(r);
  std::set<std::string> from_table{"compensator", "params", "engine_settings", "health"};
  for (const ResultField& f : result_fields())
    if (f.value != nullptr) from_table.insert(f.key);
  std::set<std::string> written;
  for (const auto& [k, v] : j.items()) written.insert(k);
  EXPECT_EQ(written, from_table);
  // A column read back from run.json gives what the run gave.
  for (const ResultField& f : result_fields())
    if (f.value != nullptr) {
      EXPECT_EQ(field_of(f, j), f.value(r)) << f.key;
    }
}

TEST(ResultFields, SummaryCsvHeaderIsTheTablesColumns) {
  const std::string csv = summary_csv({RunResult{}}, {"x"});
  const std::string header = csv.substr(0, csv.find('\n'));
  std::string want = "label";
  for (const ResultField* f : summary_columns()) want += std::string(",") + f->key;
  EXPECT_EQ(header, want);
}

TEST(ResultFields, CsvBooleansAreZeroOneAndProvenanceLinesLead) {
  EXPECT_STREQ(csv_bool(true), "1");
  EXPECT_STREQ(csv_bool(false), "0");
  // The schema first, then the keys in order; a line break in a value never starts a new line.
  const nlohmann::json p = {{"schema", "hopslope-x-1"}, {"command", {"hopslope", "a\nb"}}, {"host", "h\nx"}};
  EXPECT_EQ(csv_provenance(p), "# schema: hopslope-x-1\n# command: [\"hopslope\",\"a\\nb\"]\n# host: h x\n");
  // summary.csv spells a boolean as csv_bool does (fell of a default result: 0).
  const std::string csv = summary_csv({RunResult{}}, {"x"});
  const std::vector<const ResultField*> cols = summary_columns();
  std::size_t fell = 0;
  for (std::size_t i = 0; i < cols.size(); ++i)
    if (std::string(cols[i]->key) == "fell") fell = i + 1;
  ASSERT_NE(fell, 0U);
  std::string row = csv.substr(csv.find('\n') + 1);
  for (std::size_t i = 0; i < fell; ++i) row = row.substr(row.find(',') + 1);
  EXPECT_EQ(row.substr(0, row.find(',')), "0");
}

TEST(ResultFields, DocsModelDefinesEveryMetric) {
  const std::string doc = read_text(std::string(HOPSLOPE_SOURCE_DIR) + "/docs/model.md");
  ASSERT_FALSE(doc.empty());
#define HOPSLOPE_CHECK_DOC(type, key, ...) EXPECT_NE(doc.find("`" #key "`"), std::string::npos) << #key " is not in docs/model.md";
  HOPSLOPE_RUN_METRICS(HOPSLOPE_CHECK_DOC)
#undef HOPSLOPE_CHECK_DOC
}

nlohmann::json schema(const char* id) {
  const std::string text = read_text(std::string(HOPSLOPE_SOURCE_DIR) + "/docs/schema/" + id + ".schema.json");
  return text.empty() ? nlohmann::json() : nlohmann::json::parse(text);
}

// The schemas name the control modes once (hopslope-run-1's $defs), as params.hpp's table
// does, in its order; every other schema's "control" refers there; no other "enum" lists a mode.
TEST(ControlModes, SchemasNameTheTablesModes) {
  nlohmann::json want = nlohmann::json::array();
  for (const ControlModeName& m : kControlModes) want.push_back(m.name);
  const nlohmann::json run = schema("hopslope-run-1");
  ASSERT_TRUE(run.is_object());
  EXPECT_EQ(run["$defs"]["control"]["enum"], want);
  int refs = 0;
  for (const char* id : {"hopslope-run-1", "hopslope-runs-1", "hopslope-paper-1", "hopslope-summary-1", "hopslope-sweep-1"}) {
    const nlohmann::json s = schema(id);
    ASSERT_TRUE(s.is_object()) << id;
    std::vector<const nlohmann::json*> todo{&s};
    while (!todo.empty()) {
      const nlohmann::json* n = todo.back();
      todo.pop_back();
      if (n->is_object() && n->contains("control") && (*n)["control"].is_object() && (*n)["control"].contains("$ref")) {
        EXPECT_EQ((*n)["control"]["$ref"], std::string(id) == "hopslope-run-1" ? "#/$defs/control" : "hopslope-run-1#/$defs/control") << id;
        ++refs;
      }
      const bool the_definition = std::string(id) == "hopslope-run-1" && *n == run["$defs"]["control"];
      if (n->is_object() && n->contains("enum") && !the_definition) {
        for (const ControlModeName& m : kControlModes)
          EXPECT_EQ((*n)["enum"].dump().find(std::string("\"") + m.name + "\""), std::string::npos) << id << ": " << (*n)["enum"].dump();
      }
      if (n->is_structured())
        for (const auto& c : *n) todo.push_back(&c);
    }
  }
  EXPECT_EQ(refs, 4);
  for (const ControlModeName& m : kControlModes) EXPECT_EQ(parse_control_mode(m.name), m.mode);
  EXPECT_EQ(control_mode_names(), "none | step1 | damping | both");
}

}  // namespace
}  // namespace hopslope
