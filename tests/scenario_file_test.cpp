// Scenario files as a user may hand them over: syntax errors name the line and column in
// the project's words (never the JSON library's text), wrong types and out-of-range
// numbers name the key, and anything but a regular file of bounded size is refused
// without being read.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <string>

#include "hopslope/scenario_io.hpp"

namespace hopslope {
namespace {

std::string error_of(const std::string& text) {
  try {
    parse_scenario("f.json", text);
  } catch (const ParamError& e) {
    return e.what();
  }
  return "";
}

TEST(ScenarioFile, SyntaxErrorsGiveLineAndColumn) {
  EXPECT_EQ(error_of("{\n  \"params\": {\"tilt_deg\": tru}\n}"),
            "scenario f.json: line 2, column 26: invalid literal 'tru' (expected a number, a string, true, false or "
            "null)");
  EXPECT_EQ(error_of("{\"params\": {\"tilt_deg\": 1e400}}"),
            "scenario f.json: line 1, column 25: number out of range of a double: 1e400");
  EXPECT_EQ(error_of("{\"params\": {\"tilt_deg\" 1}}"),
            "scenario f.json: line 1, column 24: unexpected '1' here (a missing comma, colon or bracket?)");
  EXPECT_EQ(error_of("{\"params\": {"), "scenario f.json: line 1, column 13: unexpected end of the file (an unfinished value, object or array)");
  const std::string e = error_of("{\"name\": \"a\x01\"}");
  EXPECT_EQ(e.rfind("scenario f.json: line 1, column ", 0), 0u) << e;
  EXPECT_EQ(e.find("json.exception"), std::string::npos) << e;
}

TEST(ScenarioFile, WrongTypesNameTheKey) {
  EXPECT_EQ(error_of("{\"name\": 5}").rfind("name: must be a string", 0), 0u);
  EXPECT_EQ(error_of("{\"params\": {\"tilt_deg\": [1]}}").rfind("tilt_deg: must be a number or a string", 0), 0u);
  EXPECT_EQ(error_of("{\"params\": 3}").rfind("params: must be a JSON object", 0), 0u);
  EXPECT_EQ(error_of("[1, 2]").rfind("scenario: ", 0), 0u);
  EXPECT_EQ(error_of("{\"bogus\": 1}").rfind("bogus: unknown key", 0), 0u);
  EXPECT_EQ(error_of("{\"params\": {\"tilt_deg\": 1e300}}").rfind("tilt_deg: ", 0), 0u);
  try {
    parse_scenario_set("s.json", "{\"runs\": [{\"\": 1}]}");  // found by libFuzzer: an empty key
    ADD_FAILURE();
  } catch (const ParamError& e) {
    EXPECT_EQ(e.key(), "scenario");
    EXPECT_EQ(std::string(e.what()).rfind("scenario: an empty key", 0), 0u) << e.what();
  }
  try {
    parse_scenario_set("s.json", "{\"runs\": [{\"paper_drift_m\": \"x\"}]}");
    ADD_FAILURE();
  } catch (const ParamError& e) {
    EXPECT_EQ(e.key(), "paper_drift_m");
  }
}

TEST(ScenarioFile, MessagesAreOneLine) {
  for (const char* text : {"{\"params\": {\"a\\nb\": 1}}", "{\"params\": {\"control\": \"x\\ny\"}}", "{\"x\\ny\": 1}"}) {
    const std::string e = error_of(text);
    EXPECT_FALSE(e.empty()) << text;
    EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  }
}

TEST(ScenarioFile, OnlyRegularFilesOfBoundedSize) {
  for (const char* path : {"/dev/zero", "/dev/null", "/tmp"}) {
    try {
      load_scenario(path);
      ADD_FAILURE() << path;
    } catch (const ParamError& e) {
      EXPECT_NE(std::string(e.what()).find("not a regular file"), std::string::npos) << e.what();
    }
  }
  char dir[] = "/tmp/hopslope_scenario_XXXXXX";
  ASSERT_NE(mkdtemp(dir), nullptr);
  const std::string fifo = std::string(dir) + "/fifo.json";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_THROW(load_scenario(fifo), ParamError);  // refused without blocking on the FIFO
  const std::string big = std::string(dir) + "/big.json";
  {
    std::ofstream f(big);
    f << "{\"description\": \"" << std::string(kMaxScenarioBytes, 'x') << "\"}";
  }
  try {
    load_scenario(big);
    ADD_FAILURE();
  } catch (const ParamError& e) {
    EXPECT_NE(std::string(e.what()).find("larger than"), std::string::npos) << e.what();
  }
  std::remove(fifo.c_str());
  std::remove(big.c_str());
  rmdir(dir);
}

}  // namespace
}  // namespace hopslope
