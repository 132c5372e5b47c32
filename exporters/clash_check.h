#pragma once
// The clash check of `rotpatch export` (issue 20, item 3): every pair of parts in the assembly
// that overlaps by more than a small contact tolerance. Each part is the union of convex pieces
// built from the same geometry as its STEP solid (part_solids.h): a member's prism between its
// end cuts, a node's hub polyhedron and spigots, a panel's surface as triangles (prisms when the
// panels have a thickness). A bounding-box sweep finds the candidate pairs; the narrow phase is
// exact for the pieces: the penetration depth of two convex polytopes (the least translation that
// separates them) is the smallest overlap of their projections over the separating-axis
// candidates (face normals of both, cross products of their edges). A spigot inside the member it
// carries is the connection, not a clash.

#include <vector>

#include "exporters/export_checks.h"
#include "exporters/step_parts.h"
#include "fabrication/structure.h"

namespace rotpatch::exporters {

/// A convex polytope: its vertices, face normals and edge directions (unit).
struct ConvexPiece {
  std::vector<Vec3> vertices;
  std::vector<Vec3> normals;
  std::vector<Vec3> edges;
  /// A node's spigot: the unit direction of the member it carries (zero for other pieces).
  Vec3 spigot = Vec3::Zero();
  Vec3 lo = Vec3::Zero(), hi = Vec3::Zero();  ///< bounding box
};

/// A convex piece from its face polygons (each a closed loop; the normals' signs do not matter).
ConvexPiece convexPiece(const std::vector<std::vector<Vec3>>& faces);

/// The piece moved by x -> R x + t.
ConvexPiece movedPiece(const ConvexPiece& piece, const Mat3& R, const Vec3& t);

/// Penetration depth of two convex pieces, mm: 0 when they are apart or touch.
double penetrationDepth(const ConvexPiece& a, const ConvexPiece& b);

/// Options of the clash check.
struct ClashOptions {
  /// Overlaps up to this depth are contact (touching parts, sampling of curved panels), mm.
  double contactToleranceMm = 1.0;
  /// Curved and bilinear panels are sampled as n x n cells of two triangles.
  int panelCells = 6;
};

/// The convex pieces of a prototype in its local frame (empty when it cannot be built).
std::vector<ConvexPiece> prototypePieces(const StepPrototype& prototype, const StepOptions& options,
                                         int panelCells);

/// Checks every pair of instances of `parts` whose prototype is not in `failed` (indices into
/// parts.prototypes); fills checks.clashes (sorted by part ids), clashPairsTested,
/// contactToleranceMm and clashesChecked.
void checkClashes(const fabrication::FabricationModel& model, const StepParts& parts,
                  const StepOptions& stepOptions, const std::vector<int>& failed,
                  const ClashOptions& options, ExportChecks& checks);

}  // namespace rotpatch::exporters
