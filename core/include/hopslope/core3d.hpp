#pragma once
// The paper's discrete-time two-mass model in three dimensions (docs/model.md, "The core in
// 3-D"): the same two point masses and leg spring, eqs. (1)–(4) with vectors in space, the
// slope a plane through the origin given by its angle phi and the heading h of its fall
// line, Coulomb friction with a circular cone. x, y horizontal, z up; with h = 0 and a lean
// at azimuth 0 nothing leaves the x–z plane and every sample is bitwise the planar core's
// (core_model.hpp; tests/core3d_test.cpp runs the two side by side).
//
// It allocates nothing. It is a library entry point for now: the Observation the engines
// and the compensator share is planar, so no engine runs a 3-D scenario yet
// (EngineCapabilities::three_d, three_d_parameter() in params.hpp).
#include "hopslope/core_model.hpp"
#include "hopslope/hopper.hpp"
#include "hopslope/model.hpp"
#include "hopslope/vec.hpp"

namespace hopslope {

// One sample with the actuator pair +force_on_body_N on the body, its opposite on the foot.
void core3_step(const CoreModel& m, CoreState& st, const Vec3& force_on_body_N);
// `samples` samples with a constant actuator force (what core_run() is for the planar core).
void core3_run(const CoreModel& m, CoreState& st, const Vec3& force_on_body_N, long long samples);

}  // namespace hopslope
