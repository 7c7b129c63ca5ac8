// A seeded mutation fuzzer for the scenario parser (parse_scenario, parse_scenario_set).
// Each case is a mutation of a valid scenario (the embedded ones and a few hand-written
// seeds): bytes flipped, inserted, deleted, duplicated, or JSON tokens spliced in. Every
// case must either load or throw a ParamError whose message is one line naming a key or a
// file position; anything else (another exception, a sanitizer report, a hang) fails.
// Deterministic: the same seed gives the same cases.
//
//   scenario_fuzz [--cases N] [--seconds S] [--seed X] [--write DIR COUNT]
//
// --write stores the first COUNT cases as DIR/case_<k>.json (the CLI test runs the
// hopslope binary on them) and exits.
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <fstream>
#include <random>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "hopslope/scenario_io.hpp"

namespace hopslope::detail {
const std::vector<std::pair<std::string_view, std::string_view>>& embedded_scenarios();  // scenarios/
}

namespace {

using hopslope::ParamError;

const char* const kTokens[] = {"{", "}", "[", "]", ":", ",", "\"", "\\", "\\u0000", "\\ud800", "1e400", "-1e308",
                               "5e-324", "-0", "0.0", "true", "false", "null", "\"params\"", "\"runs\"", "\"name\"",
                               "\"base\"", "\"tilt_deg\"", "\"dt_s\"", "\"duration_s\"", "\"ode.erp\"", "\"control\"",
                               "\n", "\t", "\xff", "\xc3\xa9", "18446744073709551616", "1e-400", "NaN", "\"/dev/zero\""};

std::string mutate(std::string s, std::mt19937_64& rng) {
  auto pick = [&](std::size_t n) { return n == 0 ? 0 : static_cast<std::size_t>(rng() % n); };
  const int ops = 1 + static_cast<int>(rng() % 4);
  for (int k = 0; k < ops; ++k) {
    const std::size_t at = pick(s.size() + 1);
    switch (rng() % 6) {
      case 0:  // flip a byte
        if (!s.empty()) s[pick(s.size())] = static_cast<char>(rng() & 0xff);
        break;
      case 1:  // insert a byte
        s.insert(at, 1, static_cast<char>(rng() & 0xff));
        break;
      case 2:  // delete a range
        if (!s.empty()) s.erase(at > 0 ? at - 1 : 0, 1 + pick(8));
        break;
      case 3:  // duplicate a range
        if (!s.empty()) {
          const std::size_t from = pick(s.size());
          s.insert(at, s.substr(from, 1 + pick(32)));
        }
        break;
      default:  // splice a token
        s.insert(at, kTokens[pick(sizeof kTokens / sizeof kTokens[0])]);
        break;
    }
  }
  return s;
}

bool one_line(const std::string& m) { return m.find('\n') == std::string::npos && m.find('\r') == std::string::npos; }

// A position message, or one that starts with the key the error names.
bool names_key_or_position(const ParamError& e) {
  const std::string m = e.what();
  if (m.rfind("scenario ", 0) == 0 && m.find(": line ") != std::string::npos && m.find(", column ") != std::string::npos)
    return true;
  return !e.key().empty() && m.rfind(e.key() + ": ", 0) == 0;
}

}  // namespace

int main(int argc, char** argv) {
  long long cases = 10000;
  double seconds = 60.0;
  std::uint64_t seed = 20240611;
  std::string write_dir;
  long long write_count = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--cases" && i + 1 < argc) cases = std::atoll(argv[++i]);
    else if (a == "--seconds" && i + 1 < argc) seconds = std::atof(argv[++i]);
    else if (a == "--seed" && i + 1 < argc) seed = std::strtoull(argv[++i], nullptr, 10);
    else if (a == "--write" && i + 2 < argc) {
      write_dir = argv[++i];
      write_count = std::atoll(argv[++i]);
    } else {
      std::fprintf(stderr, "usage: scenario_fuzz [--cases N] [--seconds S] [--seed X] [--write DIR COUNT]\n");
      return 2;
    }
  }
  std::vector<std::string> seeds = {
      R"({"name": "s", "description": "d", "params": {"slope_deg": 20, "tilt_deg": 0.006, "control": "both",
          "duration_s": 0.01, "ode.erp": 0.5, "decimation": 10}})",
      R"({"name": "set", "base": "slope30", "runs": [{"label": "a", "title": "t", "paper_drift_m": 0.79,
          "params": {"tilt_deg": 0, "control": "none"}}]})",
  };
  for (const auto& [name, text] : hopslope::detail::embedded_scenarios()) seeds.emplace_back(text);

  std::mt19937_64 rng(seed);
  const auto t0 = std::chrono::steady_clock::now();
  long long loaded = 0, refused = 0, failures = 0, k = 0;
  for (; k < cases; ++k) {
    const std::string text = mutate(seeds[static_cast<std::size_t>(rng() % seeds.size())], rng);
    if (!write_dir.empty()) {
      if (k >= write_count) break;
      std::ofstream f(write_dir + "/case_" + std::to_string(k) + ".json", std::ios::binary);
      f << text;
      if (!f) {
        std::fprintf(stderr, "scenario_fuzz: cannot write into %s\n", write_dir.c_str());
        return 1;
      }
      continue;
    }
    const bool is_set = text.find("\"runs\"") != std::string::npos;
    try {
      if (is_set) hopslope::parse_scenario_set("case.json", text);
      else hopslope::parse_scenario("case.json", text);
      ++loaded;
    } catch (const ParamError& e) {
      ++refused;
      if (!one_line(e.what()) || !names_key_or_position(e)) {
        ++failures;
        std::fprintf(stderr, "case %lld: bad message: %s\n", k, e.what());
      }
    } catch (const std::exception& e) {
      ++failures;
      std::fprintf(stderr, "case %lld: not a ParamError: %s\n", k, e.what());
    }
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > seconds) {
      ++k;
      break;
    }
  }
  if (!write_dir.empty()) {
    std::printf("scenario_fuzz: wrote %lld cases (seed %llu) to %s\n", k, static_cast<unsigned long long>(seed),
                write_dir.c_str());
    return 0;
  }
  std::printf("scenario_fuzz: %lld cases (seed %llu): %lld loaded, %lld refused with a message, %lld failures\n", k,
              static_cast<unsigned long long>(seed), loaded, refused, failures);
  return failures == 0 ? 0 : 1;
}
