#pragma once
// Fabrication models for the exporter tests, built in code: exact rotational patches tessellated
// as `rotpatch run` writes them (rows of congruent faces), after a random rigid motion, with an
// optional column of transition faces and an optional double-layer frame.

#include <gtest/gtest.h>

#include "examples/generators/sampling.h"
#include "fabrication/fabricate.h"
#include "fabrication/run_input.h"

namespace rotpatch::testing {

/// An asymmetric profile (metres): no two rows of its tessellation are congruent.
inline MatX3 exporterProfile() {
  MatX3 c(6, 3);
  c << 4.0, 0, 0.0, 4.6, 0, 1.1, 4.4, 0, 2.5, 3.5, 0, 3.6, 2.4, 0, 4.1, 1.6, 0, 4.6;
  return c;
}

/// A profile symmetric about the plane z = 2.3 (metres): rows v and 1 - v are mirror images.
inline MatX3 symmetricProfile() {
  MatX3 c(6, 3);
  c << 3.0, 0, 0.0, 4.2, 0, 1.0, 4.6, 0, 1.9, 4.6, 0, 2.7, 4.2, 0, 3.6, 3.0, 0, 4.6;
  return c;
}

struct ModelSpec {
  bool symmetric = false;  ///< symmetricProfile() instead of exporterProfile()
  bool allowMirror = false;
  int nU = 8;
  int nV = 4;
  double angle = 0.7;             ///< radians swept by the patch
  bool transitionColumn = false;  ///< the last column of faces in a `transition` group
  fabrication::FrameType frame = fabrication::FrameType::kNone;
  double depthMm = 400.0;
  bool diagonals = true;  ///< square frames: diagonal webs in the side faces
  fabrication::PanelType panels = fabrication::PanelType::kRotational;
  unsigned seed = 3;
};

/// The patch of the spec (input units: metres).
inline fabrication::RunPatch specPatch(const ModelSpec& spec) {
  const auto motion = examples::randomRigidMotion(spec.seed, 20.0);
  fabrication::RunPatch rp;
  rp.id = 0;
  rp.nU = spec.nU;
  rp.nV = spec.nV;
  MatX3 ctrl = spec.symmetric ? symmetricProfile() : exporterProfile();
  for (int i = 0; i < ctrl.rows(); ++i)
    ctrl.row(i) = motion.apply(ctrl.row(i).transpose()).transpose();
  rp.patch.profile = geometry::CubicBSpline(ctrl);
  rp.patch.axisPoint = motion.apply(Vec3::Zero());
  rp.patch.axisDir = motion.R * Vec3::UnitZ();
  rp.patch.angle0 = 0.2;
  rp.patch.angle1 = 0.2 + spec.angle;
  return rp;
}

inline fabrication::FabricationInput specInput(const ModelSpec& spec) {
  std::vector<fabrication::RunPatch> patches{specPatch(spec)};
  geometry::PolygonSoup soup = fabrication::tessellatePatches(patches);
  if (spec.transitionColumn) {
    soup.groups.push_back("transition");
    const int g = static_cast<int>(soup.groups.size()) - 1;
    for (int j = 0; j < spec.nV; ++j) soup.faceGroup[j * spec.nU + spec.nU - 1] = g;
  }
  auto in = fabrication::makeFabricationInput(soup, patches, "patch.obj");
  EXPECT_TRUE(in.isOk()) << in.status().message();
  return std::move(in.value());
}

inline fabrication::FabricationOptions specOptions(const ModelSpec& spec) {
  fabrication::FabricationOptions o;
  o.units = "m";
  o.frame = spec.frame;
  o.depthMm = spec.frame == fabrication::FrameType::kNone ? 0.0 : spec.depthMm;
  o.panels = spec.panels;
  o.allowMirror = spec.allowMirror;
  o.diagonals = spec.diagonals;
  return o;
}

inline fabrication::FabricationModel specModel(const ModelSpec& spec) {
  auto model = fabrication::fabricate(specInput(spec), specOptions(spec));
  EXPECT_TRUE(model.isOk()) << model.status().message();
  return std::move(model.value());
}

}  // namespace rotpatch::testing
