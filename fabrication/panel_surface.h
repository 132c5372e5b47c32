#pragma once
// Panel surfaces (paper Section 4.1, Paneling; issue 5, item 4): bilinear (the hyperbolic
// paraboloid through the four corners) or rotational (fixed faces: the exact piece of the patch's
// surface of revolution; transition faces: a smooth grid from third-order Laplacian smoothing on
// a finer mesh), with each panel's planarity deviation and joint outline.

#include "fabrication/quad_topology.h"
#include "fabrication/run_input.h"
#include "fabrication/structure.h"

namespace rotpatch::fabrication {

/// Options of the panel surfaces.
struct PanelSurfaceOptions {
  PanelType type = PanelType::kBilinear;
  double jointWidthMm = 0.0;  ///< edges offset inward by half of it
  /// Faces are subdivided n x n for the smoothing of transition faces (even, >= 2).
  int transitionSubdivision = 4;
  /// A fixed face's corners must lie within this distance of its patch (mm).
  double toleranceMm = 0.5;
};

/// Sets model.panels[f].surface, planarityDeviation and jointOutline for every panel. Rotational
/// pieces need the patches (input.patches, scaled by mmPerUnit); faces of rows without patch
/// data, and every face of a mesh without rows, get smoothed grids. Error (kInvalidInput): a
/// fixed face whose corners are not on its patch.
Status buildPanelSurfaces(const QuadTopology& topology, const FabricationInput& input,
                          double mmPerUnit, const PanelSurfaceOptions& options,
                          FabricationModel& model);

/// Largest distance of the points from their least-squares plane.
double planarityDeviation(const std::vector<Vec3>& points);

/// Area of a panel's surface (mm^2): an 8 x 8 triangulated sample of a quad's surface, the
/// Newell area of another polygon.
double panelArea(const Panel& panel);

}  // namespace rotpatch::fabrication
