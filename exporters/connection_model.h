#pragma once
// The one connection model of the exports (issue 20, item 1). STEP, the DXF beam sheet, the
// glTF view, the clash check and the schedules all read the model this returns, so they agree:
//   - hubs: each node's member facets lie at its hub radius from the node, large enough that the
//     sections of any two of its members (as cylinders of the section's circumradius) do not
//     meet beyond it, rho / tan(angle / 2) for members at `angle`, and at least 0.75 of the
//     section size plus 10 mm; rounded up to 5 mm and taken per node class (the largest of the
//     class), or --node-setback when it is given (the hub sized to the setback);
//   - spigots are half the hub radius long, shorter where a member is too short for the two
//     spigots in it (each at most 45 % of its cut length), the shortest of the node class;
//   - members stop at the hubs: the end cut of a member is the hub facet it meets (through the
//     point at the hub radius along the member, normal to it), so the end angles are 0 and the
//     cut length is the node-to-node length less both hub radii;
//   - hubs are capped along the node normal where the members' sections end (half the section
//     height for members in the tangent plane), so they stay under the panels and clear of the
//     neighbouring hubs;
//   - panels sit on their supports: offset from the node-centre surface by half the section
//     height plus a bearing, more where a panel's fold against a member's top face (over half the
//     section's width) or a curved edge's sagitta toward its member would bring it closer than the
//     bearing: one offset for the structure, so the least gap between a panel and a member under
//     its edge is the bearing (bilinear and planar panels: corners moved along the node normals,
//     so edges stay straight above the members; rotational and smoothed panels: the exact offset
//     surface);
//   - crossing diagonals (the two of a square frame's side face) pass each other: every class
//     with a member whose axis crosses another's is moved along its sections' y by half the
//     section's width plus half the bearing (both run from the top layer down, so the two of a
//     crossing move apart), its spigots with it;
//   - hubs are cut to the undersides of their panels (a plane half the bearing below each
//     panel's tangent plane at its corner), so a hub never reaches into the panels over it.
// The fabrication stage's own end cuts (planes through the node normal at --node-setback) stay
// in parts.json; this model is what is built.

#include "exporters/step_writer.h"
#include "fabrication/structure.h"

namespace rotpatch::exporters {

/// Options of the connection model.
struct ConnectionOptions {
  /// Gap between a member's top face and the panel on it (setting blocks, gasket), mm.
  double bearingMm = 5.0;
  /// Hub radius for every node, mm (0: derived as above).
  double hubRadiusMm = 0.0;
};

/// Figures of the connection model.
struct ConnectionSummary {
  double minHubRadiusMm = 0.0, maxHubRadiusMm = 0.0;
  double panelOffsetMm = 0.0;
  double shortestClearMm = 0.0;  ///< smallest cut length of a member
  std::string shortestMember;    ///< its part id
  int crossingMembers = 0;       ///< diagonals moved aside where they cross another
  BeamSection section;           ///< the section built
  bool sectionFitted = false;    ///< a standard section replaced one that did not fit
};

/// The hub radius each node needs for `section` (see above), mm, per node.
std::vector<double> requiredHubRadii(const fabrication::FabricationModel& model,
                                     const BeamSection& section, const ConnectionOptions& options);

/// The least length of a member between its end cuts, mm: shorter, its hubs overlap.
constexpr double kMinClearMm = 1.0;

/// The smallest cut length of a member (node to node less both hub radii) under `section`, mm;
/// `id` (optional) receives its part id (empty without members).
double shortestCut(const fabrication::FabricationModel& model, const BeamSection& section,
                   const ConnectionOptions& options, std::string* id = nullptr);

/// The standard sections a section that does not fit is replaced by, smallest first: rectangular
/// hollow sections of proportion 1:2, width x height 10x20 and 15x30 (EN 10305-5), 20x40, 25x50, 30x60,
/// 40x80, 50x100, 60x120, 80x160 and 100x200 mm (EN 10219); circular hollow sections of 21.3,
/// 26.9, 33.7, 42.4, 48.3, 60.3, 76.1, 88.9 and 114.3 mm (EN 10219).
std::vector<BeamSection> standardSections(BeamSection::Shape shape);

/// The largest standard section of the shape of `largest` and no larger in either extent whose
/// hubs leave at least kMinClearMm of every member; kInvalidInput when none does.
Result<BeamSection> fittingSection(const fabrication::FabricationModel& model,
                                   const BeamSection& largest, const ConnectionOptions& options);

/// A copy of `model` with the connection model applied: nodes' hubRadiusMm set,
/// members' end cuts at the hub facets (end angles 0, also in the class dimensions), panels
/// offset. `summary` (optional) receives its figures.
fabrication::FabricationModel connectedModel(const fabrication::FabricationModel& model,
                                             const BeamSection& section,
                                             const ConnectionOptions& options,
                                             ConnectionSummary* summary = nullptr);

}  // namespace rotpatch::exporters
