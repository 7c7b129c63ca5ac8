#pragma once
// Fast paths for the core model, bit-for-bit identical to core_step() because they run
// its kernel (core/src/core_kernel.hpp, the one place the physics is written):
//  - core_run(): many samples of one hopper with the actuation held, the state kept
//    in registers instead of going through memory every sample.
//  - CoreBatch: many independent hoppers of one CoreModel, stored as structure of
//    arrays and stepped with SIMD (AVX-512, AVX2 or SSE2, chosen at run time) on
//    several threads. Each lane does exactly the IEEE operations of core_step(), in
//    the same order (no FMA, no reciprocals, correctly rounded sqrt and divide), so
//    every lane's trajectory equals a single run's bit for bit (tests/core_batch_test.cpp
//    checks both against an independent reference).
// Nothing here allocates while stepping.
#include <cstddef>
#include <new>
#include <vector>

#include "hopslope/core_model.hpp"

namespace hopslope {

// An allocator whose arrays start on a 64-byte boundary (a cache line, and one AVX-512
// vector), so that no vector load or store of the SoA arrays straddles two cache lines.
template <class T>
struct CacheLineAllocator {
  using value_type = T;
  static constexpr std::align_val_t kAlign{64};
  CacheLineAllocator() = default;
  template <class U>
  CacheLineAllocator(const CacheLineAllocator<U>&) {}
  T* allocate(std::size_t n) { return static_cast<T*>(::operator new(n * sizeof(T), kAlign)); }
  void deallocate(T* p, std::size_t n) { ::operator delete(p, n * sizeof(T), kAlign); }
  template <class U>
  bool operator==(const CacheLineAllocator<U>&) const {
    return true;
  }
};
template <class T>
using LaneArray = std::vector<T, CacheLineAllocator<T>>;

// `steps` samples of core_step(m, st, act), bitwise identical, faster.
void core_run(const CoreModel& m, CoreState& st, const Actuation& act, long long steps);

// The instruction set a batch kernel uses. `best` = the widest this CPU supports.
enum class SimdIsa { best, scalar, sse2, avx2, avx512 };
const char* to_string(SimdIsa isa);
SimdIsa best_simd_isa();             // never `best`
bool simd_isa_supported(SimdIsa isa);
int simd_width(SimdIsa isa);         // doubles per vector (scalar: 1)

class CoreBatch {
 public:
  // `lanes` hoppers sharing the model `m`. Lanes start as a default CoreState; give each
  // its start with set_state() (e.g. make_core_state() of one scenario per lane, as an
  // alpha0 sweep does). Throws ParamError if lanes == 0.
  CoreBatch(const CoreModel& m, std::size_t lanes);

  std::size_t size() const { return lanes_; }
  const CoreModel& model() const { return model_; }

  void set_state(std::size_t lane, const CoreState& st);
  CoreState state(std::size_t lane) const;
  // Held over every sample of the next run() calls (default: zero).
  void set_actuation(std::size_t lane, const Actuation& act);

  // The arrays themselves, size() rounded up to `padded` (a multiple of 16) entries each;
  // the phase as a mask (0, or ~0 in stance). For callers that keep per-lane work of their
  // own beside the batch on the same vector lanes (the sweep's core lanes): they read the
  // state and write the actuation here instead of through state() and set_actuation().
  // Every lane's time is its sample count times dt, as state() gives it.
  struct View {
    const double *bpx, *bpz, *bvx, *bvz, *fpx, *fpz, *fvx, *fvz;
    const long long* stance;
    double *actx, *actz;
    std::size_t padded;
  };
  View view() {
    return {bpx_.data(), bpz_.data(), bvx_.data(), bvz_.data(), fpx_.data(), fpz_.data(), fvx_.data(), fvz_.data(),
            stance_.data(), actx_.data(), actz_.data(), padded_};
  }

  // Advances every lane `steps` samples. threads <= 0: std::thread::hardware_concurrency().
  // Throws ParamError if `isa` is not supported here.
  void run(long long steps, int threads = 0, SimdIsa isa = SimdIsa::best);

 private:
  void run_range(std::size_t first, std::size_t last, long long steps, SimdIsa isa);

  CoreModel model_;
  std::size_t lanes_;
  std::size_t padded_;  // a multiple of the widest vector times the interleave
  // One array per state component (SoA), `padded_` long. Phase and the flags are
  // 0 or ~0 (all bits set), the mask form of a vector compare.
  LaneArray<double> bpx_, bpz_, bvx_, bvz_, fpx_, fpz_, fvx_, fvz_, actx_, actz_, normal_;
  LaneArray<long long> stance_, touchdown_, sliding_, sample_;
};

}  // namespace hopslope
