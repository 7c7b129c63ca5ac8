#include "hopslope/trajectory_file.hpp"

#include <algorithm>
#include <cstdint>

#include "hopslope/hopper.hpp"
#include "hopslope/output.hpp"

#if HOPSLOPE_HAVE_HDF5
#include <hdf5.h>
#endif

namespace hopslope {

std::vector<TrajectoryColumn> trajectory_columns(const RunResult& r) {
  // As trajectory_csv (report.cpp) writes them, column for column: drift_m along the fall
  // line's heading, drift_across_m across it, both from the first sample's body position.
  std::vector<TrajectoryColumn> c{
      {"t_s", "s", false, {}},           {"body_x_m", "m", false, {}},      {"body_z_m", "m", false, {}},
      {"foot_x_m", "m", false, {}},      {"foot_z_m", "m", false, {}},      {"body_vx_m_s", "m/s", false, {}},
      {"body_vz_m_s", "m/s", false, {}}, {"leg_angle_deg", "deg", false, {}}, {"stance", "1", true, {}},
      {"force_x_N", "N", false, {}},     {"force_z_N", "N", false, {}},     {"normal_force_N", "N", false, {}},
      {"drift_m", "m", false, {}},       {"body_y_m", "m", false, {}},      {"foot_y_m", "m", false, {}},
      {"body_vy_m_s", "m/s", false, {}}, {"force_y_N", "N", false, {}},     {"drift_across_m", "m", false, {}}};
  for (TrajectoryColumn& col : c) col.values.reserve(r.trajectory.size());
  const Slope sl = Slope::from_degrees(r.scenario.ground.slope_deg, r.scenario.ground.slope_heading_deg);
  const Vec3 b0 = r.trajectory.empty() ? Vec3(Vec3::Zero()) : r.trajectory.front().body_pos_m;
  for (const TrajectorySample& s : r.trajectory) {
    const Vec3 drift = s.body_pos_m - b0;
    const double v[] = {s.t_s,
                        x_of(s.body_pos_m),
                        z_of(s.body_pos_m),
                        x_of(s.foot_pos_m),
                        z_of(s.foot_pos_m),
                        x_of(s.body_vel_m_s),
                        z_of(s.body_vel_m_s),
                        rad_to_deg(s.leg_angle_rad),
                        static_cast<double>(s.stance),
                        x_of(s.force_on_body_N),
                        z_of(s.force_on_body_N),
                        s.normal_force_N,
                        sl.along_h(drift),
                        y_of(s.body_pos_m),
                        y_of(s.foot_pos_m),
                        y_of(s.body_vel_m_s),
                        y_of(s.force_on_body_N),
                        sl.across_h(drift)};
    for (std::size_t i = 0; i < c.size(); ++i) c[i].values.push_back(v[i]);
  }
  return c;
}

#if HOPSLOPE_HAVE_HDF5

namespace {

// One HDF5 identifier, closed with its own function when it goes.
class Handle {
 public:
  Handle(hid_t id, herr_t (*close)(hid_t), const char* what) : id_(id), close_(close) {
    if (id_ < 0) throw OutputError(std::string("HDF5: cannot create ") + what);
  }
  ~Handle() {
    if (id_ >= 0) close_(id_);
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  operator hid_t() const { return id_; }  // NOLINT(google-explicit-constructor)

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

void check(herr_t rc, const std::string& what) {
  if (rc < 0) throw OutputError("HDF5: cannot " + what);
}

// Shuffle + deflate at this level, where the library has both filters: the 17-digit
// doubles of a trajectory compress well (docs/schema/README.md has the measured sizes).
constexpr unsigned kDeflateLevel = 1;
constexpr hsize_t kChunkRows = 16384;

hid_t utf8_string_type() {
  const hid_t t = H5Tcopy(H5T_C_S1);
  if (t >= 0 && (H5Tset_size(t, H5T_VARIABLE) < 0 || H5Tset_cset(t, H5T_CSET_UTF8) < 0)) {
    H5Tclose(t);
    return -1;
  }
  return t;
}

void string_attribute(hid_t obj, const char* name, const std::string& value) {
  const Handle type(utf8_string_type(), H5Tclose, "a string type");
  const Handle space(H5Screate(H5S_SCALAR), H5Sclose, "a scalar dataspace");
  const Handle attr(H5Acreate2(obj, name, type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
                    (std::string("attribute ") + name).c_str());
  const char* p = value.c_str();
  check(H5Awrite(attr, type, &p), std::string("write attribute ") + name);
}

}  // namespace

bool hdf5_available() { return true; }

std::string trajectory_hdf5(const RunResult& r, const std::vector<std::pair<std::string, std::string>>& attributes,
                            const std::vector<std::string>& command) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // failures are thrown, not printed
  const std::vector<TrajectoryColumn> cols = trajectory_columns(r);
  const hsize_t rows = r.trajectory.size();

  const Handle fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose, "a file access list");
  check(H5Pset_fapl_core(fapl, 1 << 20, 0), "use the in-memory driver");  // no backing store: nothing on disk
  const Handle fcpl(H5Pcreate(H5P_FILE_CREATE), H5Pclose, "a file creation list");
  check(H5Pset_obj_track_times(fcpl, 0), "turn off object times");  // the same run gives the same bytes
  const Handle file(H5Fcreate("hopslope-trajectory.h5", H5F_ACC_TRUNC, fcpl, fapl), H5Fclose, "an in-memory file");

  for (const auto& [k, v] : attributes) string_attribute(file, k.c_str(), v);
  {
    const Handle type(utf8_string_type(), H5Tclose, "a string type");
    const hsize_t n = command.size();
    const Handle space(H5Screate_simple(1, &n, nullptr), H5Sclose, "a dataspace");
    const Handle attr(H5Acreate2(file, "command", type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose, "attribute command");
    std::vector<const char*> p;
    for (const std::string& s : command) p.push_back(s.c_str());
    if (n > 0) check(H5Awrite(attr, type, p.data()), "write attribute command");
  }

  const bool compress = rows > 0 && H5Zfilter_avail(H5Z_FILTER_DEFLATE) > 0 && H5Zfilter_avail(H5Z_FILTER_SHUFFLE) > 0;
  const Handle space(H5Screate_simple(1, &rows, nullptr), H5Sclose, "a dataspace");
  const Handle dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, "a dataset creation list");
  check(H5Pset_obj_track_times(dcpl, 0), "turn off object times");
  if (compress) {
    const hsize_t chunk = std::min(rows, kChunkRows);
    check(H5Pset_chunk(dcpl, 1, &chunk), "set the chunk size");
    check(H5Pset_shuffle(dcpl), "set the shuffle filter");
    check(H5Pset_deflate(dcpl, kDeflateLevel), "set the deflate filter");
  }
  std::vector<std::int8_t> flags;
  for (const TrajectoryColumn& c : cols) {
    const Handle ds(H5Dcreate2(file, c.name, c.integer ? H5T_STD_I8LE : H5T_IEEE_F64LE, space, H5P_DEFAULT, dcpl,
                               H5P_DEFAULT),
                    H5Dclose, (std::string("dataset ") + c.name).c_str());
    if (rows > 0) {
      if (c.integer) {
        flags.clear();
        for (const double v : c.values) flags.push_back(static_cast<std::int8_t>(v));
        check(H5Dwrite(ds, H5T_NATIVE_SCHAR, H5S_ALL, H5S_ALL, H5P_DEFAULT, flags.data()),
              std::string("write ") + c.name);
      } else {
        check(H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, c.values.data()),
              std::string("write ") + c.name);
      }
    }
    string_attribute(ds, "unit", c.unit);
  }
  check(H5Fflush(file, H5F_SCOPE_GLOBAL), "flush the in-memory file");
  const ssize_t size = H5Fget_file_image(file, nullptr, 0);
  if (size < 0) throw OutputError("HDF5: cannot size the in-memory file");
  std::string bytes(static_cast<std::size_t>(size), '\0');
  if (H5Fget_file_image(file, bytes.data(), bytes.size()) != size) throw OutputError("HDF5: cannot copy the in-memory file");
  return bytes;
}

#else  // a build without HDF5

bool hdf5_available() { return false; }

std::string trajectory_hdf5(const RunResult&, const std::vector<std::pair<std::string, std::string>>&,
                            const std::vector<std::string>&) {
  throw OutputError("--trajectory-format hdf5: this build of hopslope has no HDF5");
}

#endif

}  // namespace hopslope
