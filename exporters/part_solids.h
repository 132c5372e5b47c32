#pragma once
// The solids of the parts as plain geometry (issue 20, one joint construction): the node hub (a
// convex polyhedron with a facet normal to each member and a round spigot on each), the member
// prism between its end cuts, and the panel surface as facets. The STEP writer builds its
// OpenCASCADE shapes from these, and the clash check (clash_check.h) uses the same pieces, so the
// two never disagree. Millimetres, in the prototype's local frame.

#include <array>
#include <string>
#include <vector>

#include "exporters/step_writer.h"

namespace rotpatch::exporters {

/// A node's hub and spigots.
struct NodeHub {
  Vec3 centre = Vec3::Zero();
  Vec3 normal = Vec3::UnitZ();
  std::vector<Vec3> directions;  ///< unit, one per member (the first facets)
  /// Facet normals: the members' directions, then the closing facets (+-n and two tangent
  /// directions, where no member is near).
  std::vector<Vec3> facetNormals;
  /// Per facet its polygon (counter-clockwise seen from outside), empty for a closing facet that
  /// touches the hub in less than a face.
  std::vector<std::vector<Vec3>> facets;
  double facetDistanceMm = 0.0;  ///< distance of every facet from the centre (h)
  /// Per member, the spigot's axis off the line centre + t * direction (StepPrototype::
  /// nodeSpigotOffsets; zero vectors when not given).
  std::vector<Vec3> spigotOffsets;
  double spigotRadiusMm = 0.0;
  double spigotLengthMm = 0.0;
};

/// The hub of a node prototype for the options' section, hub radius and stub length (see
/// StepOptions). Errors (kInvalidInput, the reason alone): a node without a normal, two members
/// pointing the same way, members too close for stubs, a degenerate hub.
Result<NodeHub> nodeHub(const StepPrototype& node, const StepOptions& options);

/// The section axes of a member prototype: x from end 0 to end 1, z the frame's z made normal to
/// x, y = z x x; and its length. Error when it has zero length.
Status memberAxes(const StepPrototype& member, Vec3& x, Vec3& y, Vec3& z, double& length);

/// The corners of a member's prism cut by its two end planes: per end, the points of the
/// section outline `outline` (offsets in the y, z plane of memberAxes) projected along x onto the
/// end's cut plane. Errors (kInvalidInput): an end cut parallel to the member, end cuts that cross
/// inside the member (the message gives the largest section of the same proportions that fits).
Result<std::array<std::vector<Vec3>, 2>> memberPrism(const StepPrototype& member,
                                                     const std::vector<Vec2>& outline,
                                                     const BeamSection& section);

/// The section outline as offsets (y, z): the rectangle's four corners, or a regular polygon of
/// `sides` sides circumscribing the circle.
std::vector<Vec2> sectionOutline(const BeamSection& section, int sides = 16);

/// The panel surface as a grid of (n + 1) x (n + 1) points (row-major, PanelSurface::point), or,
/// for a panel that is not a quad, its corners.
std::vector<Vec3> panelGrid(const StepPrototype& panel, int n);

}  // namespace rotpatch::exporters
