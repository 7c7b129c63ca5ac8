#pragma once
// The `double` lane and the pieces every per-sample template shares (core_kernel.hpp's
// step_lane(), the hop cycle's, the compensator's, the metrics' and the health check's
// samples). A lane type O has O::V (a double, or a GCC vector of doubles: simd_lanes.hpp)
// and O::M (a bool, or a vector of all-0/all-1 masks); a per-sample function written once
// as a template over O runs on a single hopper (ScalarOps: the scalar objects) and on many
// at once (the sweep's lanes), doing the same IEEE operations in the same order on both.
//
// A lane-state struct (e.g. HealthLane<O>) declares its fields and lists them once, in
// `template <class F, class... S> static void fields(F&& f, S&&... s)`, which calls
// f(s.field...) for each field of the structs s...: the generic load / store / gather /
// scatter below walk that list.
#include <cmath>
#include <cstring>
#include <type_traits>

namespace hopslope::lanes {

struct ScalarOps {
  using V = double;
  using M = bool;
  static constexpr int width = 1;
  static V splat(double x) { return x; }
  static V sqrt(V x) { return std::sqrt(x); }
  static V abs(V x) { return std::abs(x); }
  static V fma(V a, V b, V c) { return std::fma(a, b, c); }
  // num/den rounded to float, divided in float (leg_atan2.hpp's estimate).
  static void quotient_estimate(V& out, const V& num, const V& den) {
    out = static_cast<double>(static_cast<float>(num) / static_cast<float>(den));
  }
  static V sel(M m, V a, V b) { return m ? a : b; }
  static bool any(M m) { return m; }
  static M mand(M a, M b) { return a && b; }
  static M mor(M a, M b) { return a || b; }
  static M mnot(M a) { return !a; }
  static M load_mask(const long long* p) { return *p != 0; }
  static void store_mask(long long* p, M m) { *p = m ? ~0LL : 0LL; }
};

// std::max(a, b) = (a < b) ? b : a and std::min(a, b) = (b < a) ? b : a, per lane.
template <class O>
[[gnu::always_inline]] inline typename O::V vmax(const typename O::V& a, const typename O::V& b) {
  return O::sel(a < b, b, a);
}
template <class O>
[[gnu::always_inline]] inline typename O::V vmin(const typename O::V& a, const typename O::V& b) {
  return O::sel(b < a, b, a);
}
// A dot product of two 3-vectors as Eigen's Vec3 forms it: (x·x' + y·y') + z·z'.
template <class V, class A, class B, class C, class D, class E, class F>
[[gnu::always_inline]] inline V dot3(const A& ax, const B& ay, const C& az, const D& bx, const E& by, const F& bz) {
  return (ax * bx + ay * by) + az * bz;
}
// `cond ? a : sqrt(sq)` per lane, the square root taken only where a lane needs it.
template <class O>
[[gnu::always_inline]] inline typename O::V sel_sqrt(const typename O::M& cond, const typename O::V& a,
                                                     const typename O::V& sq) {
  if constexpr (O::width == 1) {
    return cond ? a : std::sqrt(sq);
  } else {
    return O::any(O::mnot(cond)) ? O::sel(cond, a, O::sqrt(sq)) : a;
  }
}
// All-false / all-true masks.
template <class O>
[[gnu::always_inline]] inline typename O::M no_lanes() {
  const typename O::V z{};
  return z != z;
}

// ---- A lane-state struct's fields: between a struct of vectors and arrays (one per field,
// indexed by lane), and between one lane of the arrays and a scalar object's struct. ----

// Where a struct of one lane type is kept for many lanes: each field an array.
// O::V = double* and O::M = long long* (masks are 0 or ~0).
struct ArrayRefs {
  using V = double*;
  using M = long long*;
};

// v = the vector at lane i of a (width lanes).
template <class O>
[[gnu::always_inline]] inline void load_at(typename O::V& v, const double* a, std::size_t i) {
  if constexpr (O::width == 1) v = a[i];
  else std::memcpy(&v, a + i, sizeof v);
}
template <class O>
[[gnu::always_inline]] inline void load_at(typename O::M& m, const long long* a, std::size_t i)
  requires(!std::is_same_v<typename O::V, typename O::M>)
{
  if constexpr (O::width == 1) m = a[i] != 0;
  else std::memcpy(&m, a + i, sizeof m);
}
// a[i..] = v where m is set.
template <class O>
[[gnu::always_inline]] inline void store_where(double* a, std::size_t i, const typename O::M& m, const typename O::V& v) {
  if constexpr (requires { O::store_where(a, m, v); }) {
    O::store_where(a + i, m, v);
  } else if constexpr (O::width == 1) {
    if (m) a[i] = v;
  } else {
    typename O::V old;
    std::memcpy(&old, a + i, sizeof old);
    const typename O::V x = O::sel(m, v, old);
    std::memcpy(a + i, &x, sizeof x);
  }
}
template <class O>
[[gnu::always_inline]] inline void store_where(long long* a, std::size_t i, const typename O::M& m, const typename O::M& v)
  requires(!std::is_same_v<typename O::V, typename O::M>)
{
  if constexpr (O::width == 1) {
    if (m) a[i] = v ? ~0LL : 0LL;
  } else {
    typename O::M old;
    std::memcpy(&old, a + i, sizeof old);
    const typename O::M x = (m & v) | (~m & old);
    std::memcpy(a + i, &x, sizeof x);
  }
}

// A struct S<O> of vectors loaded from the arrays at lane i.
template <template <class> class S, class O>
[[gnu::always_inline]] inline S<O> load_lanes(const S<ArrayRefs>& a, std::size_t i) {
  S<O> s;
  S<O>::fields([&](auto& v, auto* p) { load_at<O>(v, p, i); }, s, a);
  return s;
}
// Its fields stored back where m is set.
template <template <class> class S, class O>
[[gnu::always_inline]] inline void store_lanes(const S<ArrayRefs>& a, std::size_t i, const typename O::M& m, const S<O>& s) {
  S<O>::fields([&](const auto& v, auto* p) { store_where<O>(p, i, m, v); }, s, a);
}
// One lane of the arrays from a scalar object's struct, and back.
template <template <class> class S>
inline void gather_lane(const S<ArrayRefs>& a, std::size_t i, const S<ScalarOps>& s) {
  S<ScalarOps>::fields(
      [&](auto* p, const auto& x) {
        if constexpr (std::is_same_v<std::remove_cvref_t<decltype(x)>, bool>) p[i] = x ? ~0LL : 0LL;
        else p[i] = x;
      },
      a, s);
}
template <template <class> class S>
inline void scatter_lane(const S<ArrayRefs>& a, std::size_t i, S<ScalarOps>& s) {
  S<ScalarOps>::fields(
      [&](auto* p, auto& x) {
        if constexpr (std::is_same_v<std::remove_cvref_t<decltype(x)>, bool>) x = p[i] != 0;
        else x = p[i];
      },
      a, s);
}

}  // namespace hopslope::lanes
