// The conformance check of `hopslope export --engine mujoco` (docs/export.md): the exported
// MJCF, written to a real file and loaded with MuJoCo's own mj_loadXML (no VFS, nothing of
// hopslope in the loop), stepped natively from qpos0 with no controller, against the
// MuJoCo adapter's run of the same scenario in mode none, over the first stance:
// touchdown time, liftoff time, the next apex height. The tolerances are declared in
// docs/export.md with their reason.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "hopslope/engine.hpp"
#include "hopslope/scenario_io.hpp"
#include "hopslope/scene_export.hpp"

namespace hopslope::testing {
namespace {

// Declared in docs/export.md, "Conformance": the file's scene is the adapter's, except
// that the leg force comes from MuJoCo's tendon (mj_passive, J^T f) instead of
// internal_forces() in qfrc_applied, and the bodies' frames are pos + (qpos - ref): the
// two differ by rounding only, so the events must fall on the same sample and the apex
// agree to 1e-12 m (rounding of the leg force, one part in 1e16 per step, over ~110 000
// steps; measured 4e-15 m).
constexpr double kTimeTolSamples = 0.0;
constexpr double kApexTol_m = 1e-12;

struct FirstStance {
  double touchdown_s = -1.0, liftoff_s = -1.0, apex_m = -1.0;
};

// Fed one sample at a time (after the step): stance flag and the body's height above the slope.
class Tracker {
 public:
  bool feed(double t, bool stance, double h) {
    if (r_.touchdown_s < 0) {
      if (stance) r_.touchdown_s = t;
    } else if (r_.liftoff_s < 0) {
      if (!stance) {
        r_.liftoff_s = t;
        prev_ = h;
      }
    } else {
      if (h < prev_ || stance) {
        r_.apex_m = prev_;
        return true;
      }
      prev_ = h;
    }
    return false;
  }
  const FirstStance& result() const { return r_; }

 private:
  FirstStance r_;
  double prev_ = 0.0;
};

FirstStance adapter_run(const ModelPtr& model, long max_steps) {
  auto engine = EngineSet::builtin().create("mujoco", model);
  Tracker tr;
  for (long i = 0; i < max_steps; ++i) {
    engine->step(Actuation{});
    const Observation o = engine->observe();
    if (tr.feed(o.time_s, o.phase == ContactPhase::stance, model->slope().normal.dot(o.state.body_pos_m))) break;
  }
  EXPECT_TRUE(engine->fault().empty()) << engine->fault();
  return tr.result();
}

FirstStance native_run(const std::string& path, const ModelPtr& model, long max_steps) {
  std::array<char, 1000> err{};
  mjModel* m = mj_loadXML(path.c_str(), nullptr, err.data(), static_cast<int>(err.size()));
  EXPECT_NE(m, nullptr) << err.data();
  if (m == nullptr) return {};
  mjData* d = mj_makeData(m);
  mj_resetData(m, d);  // qpos0: the start state
  const int key = mj_name2id(m, mjOBJ_KEY, "start");
  EXPECT_GE(key, 0);
  for (int i = 0; i < m->nq; ++i) EXPECT_EQ(m->key_qpos[key * m->nq + i], d->qpos[i]);  // keyframe = qpos0
  const int foot = mj_name2id(m, mjOBJ_GEOM, "foot"), plane = mj_name2id(m, mjOBJ_GEOM, "slope");
  const int body_z = m->nq == 4 ? 1 : 2;
  const Vec3 n = model->slope().normal;
  Tracker tr;
  for (long i = 0; i < max_steps; ++i) {
    mj_step(m, d);
    double normal = 0.0;
    for (int c = 0; c < d->ncon; ++c) {
      const mjContact& con = d->contact[c];
      if (con.exclude != 0 || con.efc_address < 0) continue;
      if ((con.geom1 == foot && con.geom2 == plane) || (con.geom1 == plane && con.geom2 == foot)) {
        mjtNum f6[6];
        mj_contactForce(m, d, c, f6);
        normal += f6[0];
      }
    }
    const Vec3 body = m->nq == 4 ? Vec3{d->qpos[0], 0.0, d->qpos[1]} : Vec3{d->qpos[0], d->qpos[1], d->qpos[body_z]};
    // Time as the adapter counts it, samples x dt (d->time sums dt: 1e-13 s off by 0.35 s).
    if (tr.feed(static_cast<double>(i + 1) * model->dt_s(), normal > 0.0, n.dot(body))) break;
  }
  mj_deleteData(d);
  mj_deleteModel(m);
  return tr.result();
}

void check(const std::string& scenario, const std::vector<std::string>& sets) {
  Scenario sc = load_scenario(scenario);
  std::vector<std::string> all = sets;
  all.push_back("control=none");
  apply_overrides(sc, all);
  const ModelPtr model = make_model(sc);
  // The writer hopslope export calls, from the generated table.
  const SceneExporter* ex = nullptr;
  for (const SceneExporter& e : scene_exporters())
    if (std::string(e.engine) == "mujoco") ex = &e;
  ASSERT_NE(ex, nullptr) << "no MJCF exporter registered";
  const std::string xml = ex->write(model, " test ");
  const std::string path = ::testing::TempDir() + "hopslope_export_" + std::to_string(::getpid()) + ".xml";
  {
    std::ofstream f(path);
    f << xml;
    ASSERT_TRUE(f.good());
  }
  const long max_steps = static_cast<long>(1.5 / model->dt_s());
  const FirstStance a = adapter_run(model, max_steps);
  const FirstStance b = native_run(path, model, max_steps);
  std::remove(path.c_str());
  ASSERT_GT(a.touchdown_s, 0.0);
  ASSERT_GT(a.liftoff_s, a.touchdown_s);
  ASSERT_GT(a.apex_m, 0.0) << "the adapter's run has no apex after the first liftoff within 1.5 s";
  const double dt = model->dt_s();
  std::string label = scenario;
  for (const std::string& k : sets) label += " " + k;
  std::printf("[export %s] adapter: touchdown %.9f s liftoff %.9f s apex %.12f m; file: %.9f %.9f %.12f; "
              "diff %.3g s %.3g s %.3g m\n",
              label.c_str(), a.touchdown_s, a.liftoff_s, a.apex_m, b.touchdown_s, b.liftoff_s, b.apex_m,
              b.touchdown_s - a.touchdown_s, b.liftoff_s - a.liftoff_s, b.apex_m - a.apex_m);
  EXPECT_LE(std::abs(b.touchdown_s - a.touchdown_s), kTimeTolSamples * dt + 1e-9 * dt);
  EXPECT_LE(std::abs(b.liftoff_s - a.liftoff_s), kTimeTolSamples * dt + 1e-9 * dt);
  EXPECT_LE(std::abs(b.apex_m - a.apex_m), kApexTol_m);
}

TEST(MujocoExport, FirstStanceMatchesAdapterSlope30) { check("slope30", {}); }
TEST(MujocoExport, FirstStanceMatchesAdapterSlope10Tilt) { check("slope30", {"slope_deg=10", "tilt_deg=3"}); }
TEST(MujocoExport, FirstStanceMatchesAdapterInSpace) { check("slope30_3d", {}); }

}  // namespace
}  // namespace hopslope::testing
