// libFuzzer target for the scenario parser: every input must load, or be refused with a
// ParamError whose message is one line naming a key or a file position. Any other
// exception, a sanitizer report or a hang (-timeout) is a crash. The same contract as
// tests/scenario_fuzz.cpp, which runs in the GCC builds.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "hopslope/scenario_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    if (text.find("\"runs\"") != std::string::npos) hopslope::parse_scenario_set("fuzz.json", text);
    else hopslope::parse_scenario("fuzz.json", text);
  } catch (const hopslope::ParamError& e) {
    const std::string m = e.what();
    const bool position = m.rfind("scenario ", 0) == 0 && m.find(": line ") != std::string::npos &&
                          m.find(", column ") != std::string::npos;
    const bool key = !e.key().empty() && m.rfind(e.key() + ": ", 0) == 0;
    if (m.find('\n') != std::string::npos || m.find('\r') != std::string::npos || !(position || key)) {
      std::fprintf(stderr, "bad message: %s\n", m.c_str());
      std::abort();
    }
  }
  return 0;
}
