// A seeded mutation fuzzer for sweep specs (load_spec, then make_plan), the spec-side twin
// of tests/scenario_fuzz.cpp: each case is a mutation of a bundled spec (bytes flipped,
// inserted, deleted, duplicated, JSON tokens spliced in). Every case must load (and, when
// it has at most kPlanCases cases, expand into a plan) or be refused with a ParamError
// whose message is one line: the CLI's exit 0 or exit 2 with one line. Anything else
// (another exception, a sanitizer report in the asan build, a hang) fails.
// Deterministic: the same seed gives the same cases.
//
//   spec_fuzz [--cases N] [--seconds S] [--seed X] SPEC...
//   spec_fuzz --write DIR N [--seed X] [SPEC...]   writes N mutated specs as DIR/spec_K.json
//     (for tests/spec_fuzz_cli.sh, which feeds them to the binary) and exits: every other one
//     mutated as above, the others with one number replaced (mutate_value)
#include <unistd.h>

#include <cctype>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "hopslope/sweep.hpp"

namespace {

const char* const kTokens[] = {"{", "}", "[", "]", ":", ",", "\"", "\\", "\\u0000", "1e400", "-1e308", "5e-324",
                               "-0", "0", "1e6", "true", "null", "\"axes\"", "\"key\"", "\"values\"", "\"lin\"",
                               "\"log\"", "\"also\"", "\"engines\"", "\"controls\"", "\"sample\"", "\"set\"",
                               "\"engine\"", "\"control\"", "\"ode.erp\"", "\"slope_deg\"", "\"mu_static\"",
                               "\"count\"", "\"from\"", "\"to\"", "\"lhs\"", "\"random\"", "//", "/*", "*/", "\n",
                               "\xff", std::string("\0", 1).c_str(), "\"core\"", "\"both\"", "\"plot\""};

std::string mutate(std::string s, std::mt19937_64& rng) {
  auto pick = [&](std::size_t n) { return n == 0 ? 0 : static_cast<std::size_t>(rng() % n); };
  const int ops = 1 + static_cast<int>(rng() % 4);
  for (int k = 0; k < ops; ++k) {
    const std::size_t at = pick(s.size() + 1);
    switch (rng() % 7) {
      case 0:
        if (!s.empty()) s[pick(s.size())] = static_cast<char>(rng() & 0xff);
        break;
      case 1:
        s.insert(at, 1, static_cast<char>(rng() & 0xff));
        break;
      case 2:
        if (!s.empty()) s.erase(at > 0 ? at - 1 : 0, 1 + pick(8));
        break;
      case 3:
        if (!s.empty()) {
          const std::size_t from = pick(s.size());
          s.insert(at, s.substr(from, 1 + pick(32)));
        }
        break;
      case 4:  // a NUL byte (nlohmann's lexer would stop there)
        s.insert(at, 1, '\0');
        break;
      default:
        s.insert(at, kTokens[pick(sizeof kTokens / sizeof kTokens[0])]);
        break;
    }
  }
  return s;
}

// A gentler mutation, for the files written for the binary: one number of the spec replaced
// by another (out of range, negative, huge, a denormal, a string), so that most specs parse
// and meet the value checks, and many run.
std::string mutate_value(std::string s, std::mt19937_64& rng) {
  static const char* const kValues[] = {"0", "-1", "1", "2", "3", "0.5", "64", "1e6", "1e9", "5e-324", "1e400",
                                        "-0", "0.001", "1e-9", "\"x\"", "null", "[]", "{}", "true", "0.02"};
  std::vector<std::pair<std::size_t, std::size_t>> numbers;  // [begin, end) of each number
  for (std::size_t i = 0; i < s.size();) {
    if ((s[i] >= '0' && s[i] <= '9') && (i == 0 || s[i - 1] == ' ' || s[i - 1] == ':' || s[i - 1] == '[' ||
                                         s[i - 1] == ',' || s[i - 1] == '-')) {
      std::size_t j = i;
      while (j < s.size() && (std::isdigit(static_cast<unsigned char>(s[j])) != 0 || s[j] == '.' || s[j] == 'e' ||
                              s[j] == '-'))
        ++j;
      numbers.emplace_back(i, j);
      i = j;
    } else {
      ++i;
    }
  }
  if (numbers.empty()) return s;
  const auto [b, e] = numbers[static_cast<std::size_t>(rng() % numbers.size())];
  s.replace(b, e - b, kValues[rng() % (sizeof kValues / sizeof kValues[0])]);
  return s;
}

constexpr double kPlanCases = 64;  // expand only small plans (each case creates its engine once)

}  // namespace

int main(int argc, char** argv) {
  long long cases = 10000;
  double seconds = 60.0;
  std::uint64_t seed = 20261221;
  std::vector<std::string> seeds;
  std::string write_dir;
  long long write_count = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--write" && i + 2 < argc) {
      write_dir = argv[++i];
      write_count = std::atoll(argv[++i]);
    } else if (a == "--cases" && i + 1 < argc) cases = std::atoll(argv[++i]);
    else if (a == "--seconds" && i + 1 < argc) seconds = std::atof(argv[++i]);
    else if (a == "--seed" && i + 1 < argc) seed = std::strtoull(argv[++i], nullptr, 10);
    else {
      std::ifstream f(a, std::ios::binary);
      std::stringstream ss;
      ss << f.rdbuf();
      if (!f) {
        std::fprintf(stderr, "usage: spec_fuzz [--cases N] [--seconds S] [--seed X] SPEC... (cannot read '%s')\n",
                     a.c_str());
        return 2;
      }
      seeds.push_back(ss.str());
    }
  }
  // Small seeds of their own too: a sample, an engine-setting axis, also, plot.
  seeds.push_back(R"({"name": "s", "set": {"duration_s": 0.01}, "engines": ["core"], "controls": ["none", "both"],
    "axes": [{"key": "mu_static", "values": [0.5, 1], "also": {"mu_kinetic": 0.7}}],
    "sample": {"method": "lhs", "count": 3, "seed": 1, "axes": [{"key": "tilt_deg", "from": 0, "to": 1}]},
    "plot": {"x": "mu_static", "y": "tilt_deg"}})");
  if (seeds.empty()) return 2;
  if (!write_dir.empty()) {
    std::mt19937_64 wrng(seed);
    for (long long k = 0; k < write_count; ++k) {
      const std::string& from = seeds[static_cast<std::size_t>(wrng() % seeds.size())];
      const std::string text = k % 2 == 0 ? mutate(from, wrng) : mutate_value(from, wrng);
      std::ofstream f(write_dir + "/spec_" + std::to_string(k) + ".json", std::ios::binary | std::ios::trunc);
      f << text;
      if (!f) return 1;
    }
    return 0;
  }
  char dir_template[] = "/tmp/spec_fuzz.XXXXXX";
  const char* dir = ::mkdtemp(dir_template);
  if (dir == nullptr) return 1;
  const std::string path = std::string(dir) + "/case.json";

  std::mt19937_64 rng(seed);
  const auto t0 = std::chrono::steady_clock::now();
  long long loaded = 0, planned = 0, refused = 0, failures = 0, k = 0;
  for (; k < cases; ++k) {
    const std::string text = mutate(seeds[static_cast<std::size_t>(rng() % seeds.size())], rng);
    {
      std::ofstream f(path, std::ios::binary | std::ios::trunc);
      f << text;
    }
    try {
      const hopslope::sweep::Spec spec = hopslope::sweep::load_spec(path, {});
      ++loaded;
      double n = 1;
      for (const auto& a : spec.axes) n *= static_cast<double>(a.values.size());
      if (!spec.sampling.method.empty()) n *= static_cast<double>(spec.sampling.count);
      if (n <= kPlanCases) {
        (void)hopslope::sweep::make_plan(spec, false);
        ++planned;
      }
    } catch (const hopslope::ParamError& e) {
      ++refused;
      const std::string m = e.what();
      if (m.find('\n') != std::string::npos || m.find('\r') != std::string::npos || m.empty()) {
        ++failures;
        std::fprintf(stderr, "case %lld: not one line: %s\n", k, m.c_str());
      }
    } catch (const std::exception& e) {
      ++failures;
      std::fprintf(stderr, "case %lld: not a ParamError (the CLI would exit 1, not 2): %s\n", k, e.what());
    }
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > seconds) {
      ++k;
      break;
    }
  }
  ::unlink(path.c_str());
  ::rmdir(dir);
  std::printf("spec_fuzz: %lld cases (seed %llu): %lld loaded (%lld expanded into plans), %lld refused in one line, "
              "%lld failures\n",
              k, static_cast<unsigned long long>(seed), loaded, planned, refused, failures);
  return failures == 0 ? 0 : 1;
}
