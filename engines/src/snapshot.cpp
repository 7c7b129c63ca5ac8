#include "hopslope/snapshot.hpp"

#include <cmath>

namespace hopslope {
namespace {

// FNV-1a of the engine's name, 32 bits: exact in a double.
double engine_tag(std::string_view engine) {
  std::uint32_t h = 2166136261u;
  for (const char c : engine) h = (h ^ static_cast<unsigned char>(c)) * 16777619u;
  return static_cast<double>(h);
}

}  // namespace

SnapshotWriter::SnapshotWriter(std::string_view engine, double dt_s, const SnapshotHeader& h, std::size_t reserve) {
  snap_.time_s = static_cast<double>(h.sample) * dt_s;
  snap_.data.reserve(kSnapshotHeader + reserve);
  snap_.data = {kSnapshotFormat, engine_tag(engine), static_cast<double>(h.sample), h.foot_normal_N,
                h.body_touched ? 1.0 : 0.0, 0.0};
}

double* SnapshotWriter::grow(std::size_t n) {
  const std::size_t at = snap_.data.size();
  snap_.data.resize(at + n, 0.0);
  return snap_.data.data() + at;
}

EngineSnapshot SnapshotWriter::finish() {
  snap_.data[kSnapshotHeader - 1] = static_cast<double>(snap_.data.size() - kSnapshotHeader);
  return std::move(snap_);
}

SnapshotReader::SnapshotReader(const EngineSnapshot& snap, std::string_view engine, double dt_s)
    : d_(snap.data), engine_(engine) {
  if (d_.size() < kSnapshotHeader || d_[0] != kSnapshotFormat) throw SnapshotError("not a hopslope engine snapshot");
  if (d_[1] != engine_tag(engine)) throw SnapshotError("not a snapshot of engine '" + engine_ + "'");
  if (d_[5] != static_cast<double>(d_.size() - kSnapshotHeader))
    throw SnapshotError(engine_ + ": " + std::to_string(d_.size() - kSnapshotHeader) + " values where the header says " +
                        std::to_string(d_[5]));
  const double sample = d_[2];
  if (!(sample >= 0.0 && sample <= 1e15 && sample == std::floor(sample))) throw SnapshotError(engine_ + ": bad sample count");
  header_.sample = static_cast<long long>(sample);
  if (snap.time_s != static_cast<double>(header_.sample) * dt_s)
    throw SnapshotError(engine_ + ": time_s does not match the sample count");
  header_.foot_normal_N = d_[3];
  if (d_[4] != 0.0 && d_[4] != 1.0) throw SnapshotError(engine_ + ": bad contact flag");
  header_.body_touched = d_[4] != 0.0;
}

double SnapshotReader::next() { return *take(1); }

const double* SnapshotReader::take(std::size_t n) {
  if (n > d_.size() - at_) throw SnapshotError(engine_ + ": truncated");
  const double* p = d_.data() + at_;
  at_ += n;
  return p;
}

void SnapshotReader::finish() const {
  if (at_ != d_.size()) throw SnapshotError(engine_ + ": " + std::to_string(d_.size() - at_) + " values left over");
}

}  // namespace hopslope
