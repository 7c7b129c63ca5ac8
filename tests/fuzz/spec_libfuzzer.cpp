// libFuzzer target for sweep specs (load_spec, then make_plan), the coverage-guided twin of
// tests/spec_fuzz.cpp: every input must load (and, when it has at most kPlanCases cases,
// expand into a plan) or be refused with a ParamError whose message is one line, the
// CLI's exit 0 or exit 2 with one line. Any other exception, a sanitizer report or a hang
// (-timeout) is a crash. This build has the core engine only (tests/fuzz/CMakeLists.txt):
// a spec naming another engine is refused as unknown, as a binary without it would.
#include <fcntl.h>
#include <stdlib.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "hopslope/sweep.hpp"

namespace {

constexpr double kPlanCases = 64;  // expand only small plans (each case creates its engine once)

// The spec is read from a file (load_spec takes a path): one file, rewritten per input.
const std::string& spec_path() {
  static const std::string path = [] {
    char dir[] = "/tmp/spec_libfuzzer.XXXXXX";
    if (::mkdtemp(dir) == nullptr) std::abort();
    return std::string(dir) + "/spec.json";
  }();
  return path;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = spec_path();
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
  if (fd < 0) std::abort();
  for (std::size_t done = 0; done < size;) {
    const ssize_t n = ::write(fd, data + done, size - done);
    if (n <= 0) std::abort();
    done += static_cast<std::size_t>(n);
  }
  ::close(fd);
  try {
    const hopslope::sweep::Spec spec = hopslope::sweep::load_spec(path, {});
    double n = 1;
    for (const auto& a : spec.axes) n *= static_cast<double>(a.values.size());
    if (!spec.sampling.method.empty()) n *= static_cast<double>(spec.sampling.count);
    if (n <= kPlanCases) (void)hopslope::sweep::make_plan(spec, false);
  } catch (const hopslope::ParamError& e) {
    const std::string m = e.what();
    if (m.empty() || m.find('\n') != std::string::npos || m.find('\r') != std::string::npos) {
      std::fprintf(stderr, "bad message: %s\n", m.c_str());
      std::abort();
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "not a ParamError (the CLI would exit 1, not 2): %s\n", e.what());
    std::abort();
  }
  return 0;
}
