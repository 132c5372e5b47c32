#pragma once
// Exact inputs for the fabrication tests: tessellated rotational patches in the format of
// `rotpatch run` (docs/formats.md), after random rigid motions.

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "examples/generators/sampling.h"
#include "fabrication/fabricate.h"
#include "fabrication/run_input.h"

namespace rotpatch::testing {

/// A generic (asymmetric) profile: no two rows of its tessellation are congruent.
inline MatX3 genericProfile(double scale = 1.0) {
  MatX3 c(6, 3);
  c << 4.0, 0, 0.0,  //
      4.6, 0, 1.1,   //
      4.4, 0, 2.5,   //
      3.5, 0, 3.6,   //
      2.4, 0, 4.1,   //
      1.6, 0, 4.6;
  return c * scale;
}

/// A patch sweeping `angle` about the z axis, moved rigidly.
inline fabrication::RunPatch revolutionPatch(int id, int nU, int nV, double angle,
                                             const examples::RigidMotion& motion,
                                             double scale = 1.0) {
  fabrication::RunPatch rp;
  rp.id = id;
  rp.nU = nU;
  rp.nV = nV;
  MatX3 ctrl = genericProfile(scale);
  for (int i = 0; i < ctrl.rows(); ++i) ctrl.row(i) = motion.apply(ctrl.row(i).transpose()).transpose();
  rp.patch.profile = CubicBSpline(ctrl);
  rp.patch.axisPoint = motion.apply(Vec3::Zero());
  rp.patch.axisDir = motion.R * Vec3::UnitZ();
  rp.patch.angle0 = 0.3;
  rp.patch.angle1 = 0.3 + angle;
  return rp;
}

/// A closed band (a full turn) as `rotpatch run` would write it, read back as input.
inline fabrication::FabricationInput closedBand(int nU, int nV, unsigned seed) {
  const auto motion = examples::randomRigidMotion(seed, 20.0);
  std::vector<fabrication::RunPatch> patches{
      revolutionPatch(0, nU, nV, 2 * 3.14159265358979323846, motion)};
  auto soup = fabrication::tessellatePatches(patches, 1e-9, true);
  auto in = fabrication::makeFabricationInput(soup, patches, "band.obj");
  EXPECT_TRUE(in.isOk()) << in.status().message();
  return std::move(in.value());
}

}  // namespace rotpatch::testing
