#pragma once
// The fabrication stage (issue 5): parts in millimetres, congruence classes, double-layer space
// frames and panel surfaces from a quad mesh.

#include <string>

#include "fabrication/run_input.h"
#include "fabrication/structure.h"
#include "geometry/core/progress.h"

namespace rotpatch::fabrication {

/// Options of `rotpatch fabricate`. Defaults as in issue 5.
struct FabricationOptions {
  /// Unit of the input coordinates: "m", "cm" or "mm".
  std::string units = "mm";
  /// Factor applied on top of the unit (input * unit * scale = mm).
  double scale = 1.0;
  /// Congruence tolerance, mm: a part is in a class when a rigid motion takes the prototype to
  /// it with every point within this distance.
  double toleranceMm = 0.5;
  /// Allow mirror images (improper motions, det -1) in a class.
  bool allowMirror = false;
  FrameType frame = FrameType::kNone;
  /// Distance between the layers, mm (required > 0 for a frame).
  double depthMm = 0.0;
  /// Square frames: diagonal webs in each side (from each top node to the bottom node under the
  /// other end of each top chord).
  bool diagonals = true;
  PanelType panels = PanelType::kBilinear;
  /// Joint width between panels, mm: panel edges are offset inward by half of it.
  double jointWidthMm = 0.0;
  /// Distance of a member's end-cut plane from the node centre, mm.
  double nodeSetbackMm = 0.0;
  /// Transition panels: each face is subdivided n x n for the third-order Laplacian smoothing
  /// (paper Section 4.1, Paneling); even, >= 2.
  int transitionSubdivision = 4;
  /// Asked between the stages (topology, structure, surfaces, parts, rows, classification):
  /// when cancelled, fabricate returns Status::interrupted. Null: never cancelled.
  const Progress* progress = nullptr;
};

/// Millimetres per unit for "m", "cm", "mm"; 0 for anything else.
double unitToMillimetres(const std::string& units);

/// Builds the parts (issue 5, items 1, 3, 4), classifies them (item 2) and labels them (item 5).
/// Input failures (bad options, a row that is not one class, a fixed face off its patch) are
/// kInvalidInput with one line naming `input.name`.
Result<FabricationModel> fabricate(const FabricationInput& input,
                                   const FabricationOptions& options = {});

}  // namespace rotpatch::fabrication
