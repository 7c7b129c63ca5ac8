#pragma once
// The one snapshot format of every engine, and its one error type.
//
// EngineSnapshot::data is laid out as
//   [0] kSnapshotFormat   [1] the engine's tag (a hash of its name)
//   [2] samples taken     [3] the foot's normal force of the last sample (N)
//   [4] body touched the ground in the last sample (0/1)
//   [5] n, the number of engine-specific values that follow   [6 .. 6+n) those values
// and EngineSnapshot::time_s = samples x dt. restore() refuses anything else with a
// SnapshotError: another engine's snapshot, a truncated or padded one, an inconsistent time.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "hopslope/engine.hpp"

namespace hopslope {

class SnapshotError : public std::runtime_error {
 public:
  explicit SnapshotError(const std::string& why) : std::runtime_error("snapshot: " + why) {}
};

inline constexpr double kSnapshotFormat = 1.0;
inline constexpr std::size_t kSnapshotHeader = 6;

// What every engine keeps besides its engine-specific values.
struct SnapshotHeader {
  long long sample = 0;
  double foot_normal_N = 0.0;
  bool body_touched = false;
};

// Appends the engine-specific values after the header.
class SnapshotWriter {
 public:
  SnapshotWriter(std::string_view engine, double dt_s, const SnapshotHeader& h, std::size_t reserve = 0);
  void put(double v) { snap_.data.push_back(v); }
  void put(std::initializer_list<double> vs) { snap_.data.insert(snap_.data.end(), vs); }
  // Room for n values, returned for a bytewise copy.
  double* grow(std::size_t n);
  EngineSnapshot finish();

 private:
  EngineSnapshot snap_;
};

// Checks the header (format, engine, count, time) and hands out the values in order;
// finish() checks that all were read.
class SnapshotReader {
 public:
  SnapshotReader(const EngineSnapshot& snap, std::string_view engine, double dt_s);
  const SnapshotHeader& header() const { return header_; }
  double next();
  const double* take(std::size_t n);
  void finish() const;

 private:
  const std::vector<double>& d_;
  std::string engine_;
  SnapshotHeader header_;
  std::size_t at_ = kSnapshotHeader;
};

}  // namespace hopslope
