#pragma once
// The in-memory fabrication model (issue 5): panels, nodes, beams and web members of a quad
// mesh in millimetres, their congruence classes with the rigid placement of every part, the
// panel surfaces (paper Section 4.1, Paneling) and the rows of the rotational patches along
// which parts repeat (paper Section 1, Fig. 2). Plain data: the exporters build STEP, DXF and
// schedules from it, and a test can build one by hand.
//
// Coordinates are in millimetres in the structure's frame (the input's frame scaled by the unit
// factor and --scale). Indices refer to the vectors of FabricationModel.

#include <Eigen/Geometry>
#include <array>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "geometry/core/mesh.h"

namespace rotpatch::fabrication {

/// The four kinds of parts. Top and bottom chords are beams; members between the two layers of
/// a space frame are webs.
enum class PartKind { kPanel = 0, kNode = 1, kBeam = 2, kWeb = 3 };

/// "panel", "node", "beam", "web".
const char* partKindName(PartKind kind);
/// The id prefix of a kind: "P", "N", "B", "W".
const char* partKindPrefix(PartKind kind);

/// Which layer of a (double-layer) structure a part belongs to. Webs join the two layers.
enum class Layer { kTop = 0, kBottom = 1, kWeb = 2 };
const char* layerName(Layer layer);

/// A rigid motion x -> R x + t (mm). det R = +1, or -1 for a mirror image (--allow-mirror).
struct Placement {
  Mat3 R = Mat3::Identity();
  Vec3 t = Vec3::Zero();
  Vec3 apply(const Vec3& p) const { return R * p + t; }
  bool isMirror() const { return R.determinant() < 0.0; }
};

/// How a panel's surface is defined (paper Section 4.1, Paneling).
enum class PanelSurfaceType {
  kPlanar = 0,      ///< a polygon that is not a quad: its corners, in their least-squares plane
  kBilinear = 1,    ///< the hyperbolic paraboloid through the four corners
  kRotational = 2,  ///< a piece of the patch's surface of revolution (fixed faces)
  kGrid = 3,        ///< a smooth grid from third-order Laplacian smoothing (transition faces)
};
const char* panelSurfaceTypeName(PanelSurfaceType type);

/// The surface of one panel. Corners are listed counter-clockwise seen from the front (the side
/// the mesh normal points to).
///
/// kRotational: the point at (u, v) is
///   c + R(a, angle0 + u (angle1 - angle0)) (profile(v) - c)
/// with profile the uniform cubic B-spline of `profileControlPoints`
/// (geometry/model/rotational_patch.h), restricted to u in [u0, u1], v in [v0, v1]; corner k has
/// the parameter `cornerUV[k]`. kGrid: `grid` holds (gridSize x gridSize) points row-major, point
/// (a, b) at the bilinear parameter (s, t) = (a, b) / (gridSize - 1) of the corners (corner 0 at
/// (0,0), 1 at (1,0), 2 at (1,1), 3 at (0,1)).
struct PanelSurface {
  PanelSurfaceType type = PanelSurfaceType::kBilinear;
  std::vector<Vec3> corners;  ///< mm
  // kRotational
  Vec3 axisPoint = Vec3::Zero();      ///< mm
  Vec3 axisDir = Vec3::UnitZ();       ///< unit
  MatX3 profileControlPoints;         ///< mm, #m x 3
  double angle0 = 0.0, angle1 = 0.0;  ///< radians
  double u0 = 0.0, u1 = 1.0, v0 = 0.0, v1 = 1.0;
  std::vector<Vec2> cornerUV;  ///< per corner, (u, v) of the patch
  // kGrid
  int gridSize = 0;
  std::vector<Vec3> grid;  ///< mm, gridSize^2 points
  /// kRotational and kGrid: the surface offset by this much along its front normal, mm. Set by
  /// the exporters' connection model (panels on their supports), never stored in FABDIR.
  double offsetMm = 0.0;

  /// The point at bilinear parameter (s, t) in [0, 1]^2 of the corners (quads only; for
  /// kRotational the patch point at the bilinear interpolation of cornerUV, for kGrid bilinear
  /// interpolation of the grid, of the corners when the grid is missing; with offsetMm, moved
  /// that far along the surface's front normal).
  Vec3 point(double s, double t) const;
};

/// A panel: one face of the quad mesh.
struct Panel {
  int face = -1;              ///< face of the input mesh
  std::vector<int> vertices;  ///< top nodes at its corners (indices into nodes), in order
  PanelSurface surface;
  Vec3 normal = Vec3::UnitZ();  ///< unit normal of the corners' least-squares plane, front side
  Vec3 centre = Vec3::Zero();   ///< centroid of the corners, mm
  /// Largest distance of the surface (corners and a 5 x 5 sample grid) from its least-squares
  /// plane, mm.
  double planarityDeviation = 0.0;
  /// The joint outline: each corner moved inward so that every edge is offset by half the joint
  /// width, in the plane at the corner normal to `normal` (equal to `surface.corners` for a zero
  /// joint width).
  std::vector<Vec3> jointOutline;
  bool transition = false;  ///< a transition face (not on a patch row)
};

/// A node: a vertex of the top layer or of the bottom layer.
struct Node {
  Layer layer = Layer::kTop;
  /// Top nodes: the mesh vertex. Bottom nodes of a square frame: the top node above it; of a
  /// diagonal frame: the panel (face) above it.
  int source = -1;
  Vec3 position = Vec3::Zero();  ///< mm
  Vec3 normal = Vec3::UnitZ();   ///< unit, pointing to the front (outside) of the structure
  /// The members meeting here (indices into FabricationModel::members), in counter-clockwise
  /// order about `normal`.
  std::vector<int> members;
  bool boundary = false;  ///< on the boundary of the mesh (top nodes)
  /// Distance of the hub's member facets from the node, mm; 0: not modelled. Set by the
  /// exporters' connection model, never stored in FABDIR.
  double hubRadiusMm = 0.0;
  /// Length of the hub's spigots, mm; 0: the default (half the hub radius). Set like hubRadiusMm.
  double spigotLengthMm = 0.0;
  /// Planes that cut the hub's top to the undersides of the panels at the node: the hub keeps
  /// to capNormals[k] . (x - position) <= capDistancesMm[k]. Set like hubRadiusMm.
  std::vector<Vec3> capNormals;
  std::vector<double> capDistancesMm;
};

/// The cut plane at one end of a member: points x with (x - point) . normal = 0; `normal` points
/// away from the member's body.
struct EndCut {
  Vec3 point = Vec3::Zero();    ///< mm
  Vec3 normal = Vec3::UnitX();  ///< unit
};

/// A straight member between two nodes: a top or bottom chord (kBeam) or a web (kWeb).
struct Member {
  PartKind kind = PartKind::kBeam;  ///< kBeam or kWeb
  Layer layer = Layer::kTop;        ///< kTop, kBottom (chords) or kWeb
  std::array<int, 2> nodes{};       ///< indices into FabricationModel::nodes
  std::array<Vec3, 2> ends;         ///< node positions, mm
  /// The node normals at the two ends (unit): they orient the member's section.
  std::array<Vec3, 2> endNormals;
  double length = 0.0;  ///< mm
  /// The end-cut planes at both nodes: they contain the node's normal line and are normal to the
  /// member's direction projected on the node's tangent plane, at FrameOptions::nodeSetbackMm
  /// from the node.
  std::array<EndCut, 2> endCuts;
  /// Angles (radians) between the member's axis and the normals of its end-cut planes.
  std::array<double, 2> endAngles{};
  /// Section frame: x along the member (ends[0] to ends[1]), z the mean of the end normals made
  /// normal to x, y = z x x. Columns of a rotation matrix; origin at ends[0].
  Mat3 sectionFrame = Mat3::Identity();
  /// Rotation (radians) of the end normals about the axis from end 0 to end 1 (twist).
  double twist = 0.0;
  int edge = -1;  ///< the mesh edge of a top chord (or the top edge a bottom chord lies under)
};

/// What a part is, and where it is.
struct Part {
  std::string id;  ///< "P-<class>-<n>", "N-...", "B-...", "W-..." (stable)
  PartKind kind = PartKind::kPanel;
  Layer layer = Layer::kTop;
  int element = -1;     ///< index into panels, nodes or members (by kind)
  int classIndex = -1;  ///< index into FabricationModel::classes
  int patch = -1;       ///< patch of the pipeline, -1 where unknown
  int row = -1;         ///< row of that patch (profile index v), -1 where unknown
  int position = -1;    ///< position along its row (0, 1, ...), -1 where unknown
  int rowIndex = -1;    ///< index into FabricationModel::rows, -1 if in none
  /// The points that define the part, mm (issue 5, item 6): a panel's corners in order and, for
  /// curved surfaces (rotational, grid), the 3 x 3 grid of surface points (row-major, as in
  /// PanelSurface::point at s, t in {0, 1/2, 1}); a node's position followed by the points
  /// 100 mm along each member in order; a member's two ends followed by the points 100 mm along
  /// the node normal at each end.
  std::vector<Vec3> points;
};

/// A member of a congruence class: the part and the rigid motion that takes the class prototype
/// (in its local frame) to it.
struct ClassMember {
  int part = -1;  ///< index into FabricationModel::parts
  Placement placement;
  /// correspondence[k]: the index of the part's point that prototype point k goes to.
  std::vector<int> correspondence;
  double residualMm = 0.0;  ///< largest distance |placement(prototype_k) - point|, mm
};

/// Key dimensions of a class prototype (issue 5, item 5), mm and radians.
struct ClassDimensions {
  std::vector<double> edgeLengths;    ///< panels: corner to corner, in order
  std::vector<double> diagonals;      ///< panels (quads): 0-2, 1-3
  double area = 0.0;                  ///< panels: mm^2 (of the surface)
  double planarityDeviation = 0.0;    ///< panels, mm
  double length = 0.0;                ///< members, mm
  std::array<double, 2> endAngles{};  ///< members, radians
  double twist = 0.0;                 ///< members, radians
  /// Nodes: angles between consecutive members (in order), radians; then each member's angle to
  /// the node normal in `memberNormalAngles`.
  std::vector<double> memberAngles;
  std::vector<double> memberNormalAngles;
};

/// A congruence class: parts of one kind that are one shape within the tolerance, proven by a
/// rigid alignment of each member to the prototype (issue 5, item 2).
struct CongruenceClass {
  std::string id;  ///< "P-<n>", "N-<n>", "B-<n>", "W-<n>" (stable)
  PartKind kind = PartKind::kPanel;
  int prototypePart = -1;  ///< the part the prototype was taken from
  /// The prototype's points in its local frame (mm): origin and axes as in `localFrame`.
  std::vector<Vec3> prototype;
  /// The local frame in the structure: prototype points p map to the prototype part's points
  /// by localFrame.apply(p).
  Placement localFrame;
  std::vector<ClassMember> members;  ///< in part order
  ClassDimensions dimensions;
  double maxResidualMm = 0.0;
  int count() const { return static_cast<int>(members.size()); }
};

/// A row: parts of one kind on one patch that follow each other along the arc (u) and are images
/// of one another under the patch's rotation (paper Fig. 2). With the patch known, element i
/// goes to element i + k by the rotation about the axis by k * stepAngle:
///   x -> R(axisDir, k stepAngle) (x - axisPoint) + axisPoint.
struct Row {
  PartKind kind = PartKind::kPanel;
  Layer layer = Layer::kTop;
  int patch = -1;
  int row = -1;                   ///< the profile index of the faces it derives from
  std::vector<int> parts;         ///< indices into parts, in order along the arc
  bool closed = false;            ///< the last element is followed by the first
  int classIndex = -1;            ///< the one class all its parts belong to
  bool hasRotation = false;       ///< the patch's axis is known (patches.json)
  Vec3 axisPoint = Vec3::Zero();  ///< mm
  Vec3 axisDir = Vec3::UnitZ();   ///< unit
  double stepAngle = 0.0;         ///< radians, element i to i + 1
  /// Largest distance between the points of element i + k and the rotated points of element i
  /// (from one element, the first of its class unit, to every other), mm.
  double rotationResidualMm = 0.0;

  /// The rigid motion that takes element i to element i + k.
  Placement rotation(int k) const;
};

/// Kinds of double-layer space frames (issue 5, item 3).
enum class FrameType {
  kNone = 0,      ///< the top layer only
  kSquare = 1,    ///< square-on-square: bottom nodes under the nodes, verticals (+ diagonals)
  kDiagonal = 2,  ///< square-on-diagonal: bottom nodes under the face centres
};
const char* frameTypeName(FrameType type);

/// Kinds of panel surfaces (paper Section 4.1, Paneling).
enum class PanelType {
  kBilinear = 0,    ///< hyperbolic paraboloids through the corners
  kRotational = 1,  ///< rotational pieces (fixed faces) and smoothed grids (transition faces)
};
const char* panelTypeName(PanelType type);

/// Everything `rotpatch fabricate` computes, in millimetres.
struct FabricationModel {
  std::string units = "mm";
  double inputUnitMm = 1.0;  ///< millimetres per input unit (m: 1000, cm: 10, mm: 1)
  double scale = 1.0;        ///< --scale, applied on top of the unit
  double toleranceMm = 0.5;
  bool allowMirror = false;
  FrameType frame = FrameType::kNone;
  double depthMm = 0.0;
  bool diagonals = false;  ///< square frames: diagonal webs in each side
  PanelType panelType = PanelType::kBilinear;
  double jointWidthMm = 0.0;
  double nodeSetbackMm = 0.0;

  std::vector<Panel> panels;
  std::vector<Node> nodes;      ///< top nodes first (index = mesh vertex), then bottom nodes
  std::vector<Member> members;  ///< top chords, bottom chords, webs
  std::vector<Part> parts;      ///< panels, nodes, members (in that order)
  std::vector<CongruenceClass> classes;
  std::vector<Row> rows;

  /// Wall-clock seconds of the stages of fabricate() ("topology", "structure", "surfaces",
  /// "parts", "rows", "classification", "labels"), in order. Not written to FABDIR (it is not
  /// deterministic); for benchmarks and progress reports.
  std::vector<std::pair<std::string, double>> stageSeconds;

  /// Parts of a kind.
  int count(PartKind kind) const;
  /// Classes of a kind.
  int classCount(PartKind kind) const;
  /// Index of the part with this id, or -1.
  int findPart(const std::string& id) const;
};

}  // namespace rotpatch::fabrication
