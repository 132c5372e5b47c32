#pragma once
// Parts of a quad mesh in millimetres (issue 5, items 1 and 3): panels (faces), nodes (vertices
// with their members in counter-clockwise order and the node normal), members (edges with
// length, end-cut planes and section frames) and, for double-layer space frames, the bottom
// layer and the webs.

#include <tuple>
#include <vector>

#include "fabrication/congruence.h"
#include "fabrication/quad_topology.h"
#include "fabrication/structure.h"

namespace rotpatch::fabrication {

/// Which mesh entities a part is made from: a tag and one or two faces or vertices. The shift of
/// a row maps the entities and so the part to its image (rows.h).
struct PartKey {
  enum Tag {
    kPanel,        ///< a: face
    kTopNode,      ///< a: vertex
    kBottomNode,   ///< a: vertex (square frames)
    kFaceNode,     ///< a: face (diagonal frames)
    kTopChord,     ///< a, b: vertices, unordered
    kBottomChord,  ///< a, b: vertices, unordered (square frames)
    kDualChord,    ///< a, b: faces, unordered (diagonal frames)
    kVertical,     ///< a: vertex
    kDiagonal,     ///< a: top vertex, b: vertex of the bottom node
    kFaceWeb,      ///< a: face (bottom node), b: vertex
  };
  Tag tag = kPanel;
  int a = -1, b = -1;
  bool faceA() const {
    return tag == kPanel || tag == kFaceNode || tag == kDualChord || tag == kFaceWeb;
  }
  bool faceB() const { return tag == kDualChord; }
  bool operator==(const PartKey& o) const { return tag == o.tag && a == o.a && b == o.b; }
  bool operator<(const PartKey& o) const { return std::tie(tag, a, b) < std::tie(o.tag, o.a, o.b); }
};

/// The structure before classification: the model's panels (corners, normals), nodes and
/// members, plus what the classification and the rows need per node and member.
struct StructureParts {
  std::vector<Vec3> vertices;  ///< mesh vertices, mm
  std::vector<PartKey> nodeKeys, memberKeys;
  std::vector<int> nodeFixed, nodeGroup;  ///< per node: star ordering (congruence.h)
};

/// Fills model.panels (vertices, centre, normal; surfaces are set by panel_surface.h),
/// model.nodes and model.members for the frame in `model` (frame, depthMm, diagonals,
/// nodeSetbackMm). `verticesMm`: mesh vertices in mm.
StructureParts buildStructure(const QuadTopology& topology, const std::vector<Vec3>& verticesMm,
                              FabricationModel& model);

/// The part points (issue 5, item 6) and the ordering rules of a node or member.
std::vector<Vec3> nodePoints(const FabricationModel& model, int node);
std::vector<Vec3> memberPoints(const Member& member);
/// The panel points: corners, and the 3 x 3 surface grid for curved surfaces.
std::vector<Vec3> panelPoints(const Panel& panel);

/// Distance of the member points from the ends along the node normals and of the node points
/// along the members, mm (issue 5, item 6).
constexpr double kPointOffsetMm = 100.0;

}  // namespace rotpatch::fabrication
