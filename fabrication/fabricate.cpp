#include "fabrication/fabricate.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <future>
#include <map>
#include <numeric>
#include <sstream>
#include <tuple>
#include <unordered_map>

#include "fabrication/congruence.h"
#include "fabrication/panel_surface.h"
#include "fabrication/parts.h"
#include "fabrication/quad_topology.h"
#include "fabrication/rows.h"

namespace rotpatch::fabrication {

namespace {

/// The smallest tolerance accepted: exact duplicates are merged at 1 um before the
/// classification (congruence.cpp), so the tolerance must leave room above it.
constexpr double kMinToleranceMm = 0.01;

/// A frame's depth must be at least the panel size (median edge) over this.
constexpr double kMinDepthPerPanel = 10.0;

std::string fmt(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
}

Vec3 unitOr(const Vec3& v, const Vec3& fallback) {
  const double n = v.norm();
  return n > 1e-300 ? Vec3(v / n) : fallback;
}

Vec3 anyNormal(const Vec3& x) {
  const Vec3 t = std::abs(x.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  return x.cross(t).normalized();
}

/// A right-handed frame with z along `z` and x along `x` made normal to z.
Placement frameOf(const Vec3& origin, const Vec3& z, const Vec3& xHint) {
  Placement f;
  const Vec3 zz = unitOr(z, Vec3::UnitZ());
  Vec3 x = xHint - xHint.dot(zz) * zz;
  x = x.norm() > 1e-6 * xHint.norm() && x.norm() > 1e-300 ? Vec3(x.normalized()) : anyNormal(zz);
  x = (x - x.dot(zz) * zz).normalized();
  f.R.col(0) = x;
  f.R.col(1) = zz.cross(x);
  f.R.col(2) = zz;
  f.t = origin;
  return f;
}

double residualUnder(const std::vector<Vec3>& from, const std::vector<Vec3>& to, const Placement& p,
                     const std::vector<int>& perm,
                     double stopAbove = std::numeric_limits<double>::infinity()) {
  double r2 = 0.0;
  const double stop2 = stopAbove * stopAbove;
  for (size_t k = 0; k < from.size() && r2 <= stop2; ++k)
    r2 = std::max(r2, (p.apply(from[k]) - to[perm[k]]).squaredNorm());
  return std::sqrt(r2);
}

/// The proper orderings of a shape, cached per kind of ordering and size.
const std::vector<Ordering>& properOrderings(const ShapeInput& s) {
  thread_local std::map<std::tuple<int, int, int, int, int>, std::vector<Ordering>> cache;
  const auto key = std::make_tuple(static_cast<int>(s.ordering), static_cast<int>(s.points.size()),
                                   s.cycleLength, s.fixedCount, s.groupSize);
  auto it = cache.find(key);
  if (it == cache.end()) it = cache.emplace(key, admissibleOrderings(s, false)).first;
  return it->second;
}

/// Smallest residual of a fixed motion over the proper orderings of a shape (and the ordering).
double residualOverOrderings(const ShapeInput& from, const ShapeInput& to, const Placement& p,
                             std::vector<int>* bestPerm = nullptr) {
  double best = std::numeric_limits<double>::infinity();
  if (from.points.size() != to.points.size()) return best;
  for (const auto& o : properOrderings(from)) {
    const double r = residualUnder(from.points, to.points, p, o.perm, best);
    if (r < best) {
      best = r;
      if (bestPerm) *bestPerm = o.perm;
      if (best <= 1e-6) break;  // exact to rounding: no ordering does better in fact
    }
  }
  return best;
}

struct PartKeyHash {
  size_t operator()(const PartKey& k) const {
    return (static_cast<size_t>(k.tag) * 0x9E3779B97F4A7C15ULL) ^
           (static_cast<size_t>(k.a) * 0xC2B2AE3D27D4EB4FULL) ^ static_cast<size_t>(k.b + 1);
  }
};

struct Labels {
  int patch = -1, row = -1;
};

Labels vertexLabel(const RowStructure& rs, int v) { return {rs.vertexPatch[v], rs.vertexRow[v]}; }

Labels faceLabel(const FabricationInput& in, int f) {
  if (in.facePatch.empty()) return {};
  return {in.facePatch[f], in.faceRow[f]};
}

Labels pairLabel(Labels a, Labels b) {
  if (a.patch < 0 || a.patch != b.patch) return {};
  return {a.patch, std::min(a.row, b.row)};
}

Labels keyLabel(const PartKey& k, const RowStructure& rs, const FabricationInput& in) {
  switch (k.tag) {
    case PartKey::kPanel:
    case PartKey::kFaceNode:
    case PartKey::kFaceWeb:
      return faceLabel(in, k.a);
    case PartKey::kTopNode:
    case PartKey::kBottomNode:
    case PartKey::kVertical:
      return vertexLabel(rs, k.a);
    case PartKey::kTopChord:
    case PartKey::kBottomChord:
    case PartKey::kDiagonal:
      return pairLabel(vertexLabel(rs, k.a), vertexLabel(rs, k.b));
    case PartKey::kDualChord:
      return pairLabel(faceLabel(in, k.a), faceLabel(in, k.b));
  }
  return {};
}

/// Whether the shift maps everything that determines the part's points: the stars of the
/// vertices (their normals, their members) and the corners of the faces it is made from.
bool shiftDetermined(const PartKey& k, const QuadTopology& topo, const RowStructure& rs,
                     const FabricationModel& model) {
  auto starAndNeighbours = [&](int v) {
    if (!rs.vertexShifts[v]) return false;
    for (int w : topo.neighbours[v])
      if (!rs.vertexShifts[w]) return false;
    return true;
  };
  switch (k.tag) {
    case PartKey::kPanel:
      return rs.faceShifts[k.a];
    case PartKey::kTopNode:
      // With diagonal webs a top node's members reach the bottom nodes of its neighbours.
      return model.diagonals ? starAndNeighbours(k.a) : static_cast<bool>(rs.vertexShifts[k.a]);
    case PartKey::kBottomNode:
      return starAndNeighbours(k.a);
    case PartKey::kFaceNode: {
      // The faces across its edges shift, onto the faces across the edges of the image.
      if (!rs.faceShifts[k.a]) return false;
      std::vector<int> image, across;
      const int f2 = rs.nextFace[k.a];
      for (size_t e = 0; e < topo.faces[k.a].size(); ++e) {
        const int g = topo.faceAcross(k.a, static_cast<int>(e));
        if (g >= 0 && !rs.faceShifts[g]) return false;
        image.push_back(g >= 0 ? rs.nextFace[g] : -1);
        across.push_back(topo.faceAcross(f2, static_cast<int>(e)));
      }
      std::sort(image.begin(), image.end());
      std::sort(across.begin(), across.end());
      return image == across;
    }
    case PartKey::kTopChord:
    case PartKey::kBottomChord:
    case PartKey::kDiagonal:
      return rs.vertexShifts[k.a] && rs.vertexShifts[k.b];
    case PartKey::kVertical:
      return rs.vertexShifts[k.a];
    case PartKey::kDualChord:
      return rs.faceShifts[k.a] && rs.faceShifts[k.b];
    case PartKey::kFaceWeb:
      return rs.faceShifts[k.a] && rs.vertexShifts[k.b];
  }
  return false;
}

/// The image of a key under the shift by one column, or false where it is undefined.
bool shiftKey(const PartKey& k, const RowStructure& rs, PartKey& out) {
  out = k;
  auto mapEntity = [&](int x, bool face) { return face ? rs.nextFace[x] : rs.sigma[x]; };
  out.a = mapEntity(k.a, k.faceA());
  if (out.a < 0) return false;
  if (k.b >= 0) {
    out.b = mapEntity(k.b, k.faceB());
    if (out.b < 0) return false;
  }
  const bool unordered =
      k.tag == PartKey::kTopChord || k.tag == PartKey::kBottomChord || k.tag == PartKey::kDualChord;
  if (unordered && out.a > out.b) std::swap(out.a, out.b);
  return true;
}

/// The options' checks: an error naming the input and the option, or ok.
Status checkOptions(const std::string& name, double unit, const FabricationOptions& options) {
  if (unit <= 0)
    return Status::invalidInput(name + ": unknown unit '" + options.units + "' (m, cm or mm)");
  if (!(options.scale > 0) || !std::isfinite(options.scale))
    return Status::invalidInput(name + ": --scale must be positive");
  if (!(options.toleranceMm >= kMinToleranceMm) || !std::isfinite(options.toleranceMm))
    return Status::invalidInput(name + ": --tol must be at least " + fmt(kMinToleranceMm) + " mm");
  if (options.frame != FrameType::kNone && !(options.depthMm > 0 && std::isfinite(options.depthMm)))
    return Status::invalidInput(name + ": a space frame needs --depth > 0 (mm)");
  if (!(options.jointWidthMm >= 0) || !std::isfinite(options.jointWidthMm))
    return Status::invalidInput(name + ": --joint-width must be >= 0");
  if (!(options.nodeSetbackMm >= 0) || !std::isfinite(options.nodeSetbackMm))
    return Status::invalidInput(name + ": the node setback must be >= 0");
  if (options.transitionSubdivision < 2)
    return Status::invalidInput(name + ": the transition subdivision must be >= 2");
  return Status::ok();
}

/// The panel size of a mesh: the median length of its face edges, mm.
double medianEdgeMm(const geometry::PolygonSoup& mesh, double mm) {
  std::vector<double> lengths;
  for (const auto& f : mesh.faces)
    for (size_t k = 0; k < f.size(); ++k)
      lengths.push_back((mesh.points[f[(k + 1) % f.size()]] - mesh.points[f[k]]).norm() * mm);
  if (lengths.empty()) return 0.0;
  std::nth_element(lengths.begin(), lengths.begin() + lengths.size() / 2, lengths.end());
  return lengths[lengths.size() / 2];
}

/// A frame depth below a tenth of the panel size is a slip of units (the depth is in mm), refused
/// before any fabrication work with the smallest depth that is accepted.
Status checkDepth(const std::string& name, const geometry::PolygonSoup& mesh, double mm,
                  const FabricationOptions& options) {
  if (options.frame == FrameType::kNone) return Status::ok();
  const double panel = medianEdgeMm(mesh, mm);
  const double least = panel / kMinDepthPerPanel;
  if (options.depthMm >= least) return Status::ok();
  std::ostringstream s;
  s << name << ": --depth " << options.depthMm
    << " mm is less than a tenth of the panel size (median edge " << std::lround(panel)
    << " mm); use at least " << std::ceil(least) << " mm (the depth is in millimetres)";
  return Status::invalidInput(s.str());
}

/// An empty model carrying the options it is made with.
FabricationModel emptyModel(const FabricationOptions& options, double unit) {
  FabricationModel model;
  model.units = "mm";
  model.inputUnitMm = unit;
  model.scale = options.scale;
  model.toleranceMm = options.toleranceMm;
  model.allowMirror = options.allowMirror;
  model.frame = options.frame;
  model.depthMm = options.frame == FrameType::kNone ? 0.0 : options.depthMm;
  model.diagonals = options.frame == FrameType::kSquare && options.diagonals;
  model.panelType = options.panels;
  model.jointWidthMm = options.jointWidthMm;
  model.nodeSetbackMm = options.nodeSetbackMm;
  return model;
}

/// The wall-clock time of each stage, appended to the model's stageSeconds.
struct StageClock {
  std::chrono::steady_clock::time_point clock = std::chrono::steady_clock::now();
  void stage(FabricationModel& model, const char* name) {
    const auto now = std::chrono::steady_clock::now();
    model.stageSeconds.emplace_back(name, std::chrono::duration<double>(now - clock).count());
    clock = now;
  }
};

/// The classification's input: shapes per kind, each part's place among them, and its key.
struct PartShapes {
  std::array<std::vector<ShapeInput>, 4> kindShapesOf;
  std::array<std::vector<int>, 4> kindIdx;
  std::vector<int> localIndex;
  std::vector<PartKey> keys;

  void add(PartKind kind, ShapeInput&& s) {
    const int q = static_cast<int>(kind);
    localIndex.push_back(static_cast<int>(kindShapesOf[q].size()));
    kindIdx[q].push_back(static_cast<int>(localIndex.size()) - 1);
    kindShapesOf[q].push_back(std::move(s));
  }
  ShapeInput& of(const FabricationModel& model, int part) {
    return kindShapesOf[static_cast<int>(model.parts[part].kind)][localIndex[part]];
  }
};

/// The model's parts, in the order panels, nodes, members, with their shapes and keys.
void collectParts(const StructureParts& sp, FabricationModel& model, PartShapes& shapes) {
  const int nP = static_cast<int>(model.panels.size());
  const int nN = static_cast<int>(model.nodes.size());
  const int nM = static_cast<int>(model.members.size());
  shapes.localIndex.reserve(nP + nN + nM);
  shapes.kindShapesOf[0].reserve(nP);
  shapes.kindShapesOf[1].reserve(nN);
  shapes.kindShapesOf[2].reserve(nM);
  model.parts.reserve(nP + nN + nM);
  for (int f = 0; f < nP; ++f) {
    Part p;
    p.kind = PartKind::kPanel;
    p.layer = Layer::kTop;
    p.element = f;
    ShapeInput s;
    s.points = panelPoints(model.panels[f]);
    s.ordering = OrderingKind::kCycle;
    s.cycleLength = static_cast<int>(model.panels[f].surface.corners.size());
    model.parts.push_back(std::move(p));
    shapes.add(PartKind::kPanel, std::move(s));
    shapes.keys.push_back({PartKey::kPanel, f, -1});
  }
  for (int n = 0; n < nN; ++n) {
    Part p;
    p.kind = PartKind::kNode;
    p.layer = model.nodes[n].layer;
    p.element = n;
    ShapeInput s;
    s.points = nodePoints(model, n);
    s.ordering = OrderingKind::kStar;
    s.fixedCount = sp.nodeFixed[n];
    s.groupSize = sp.nodeGroup[n];
    model.parts.push_back(std::move(p));
    shapes.add(PartKind::kNode, std::move(s));
    shapes.keys.push_back(sp.nodeKeys[n]);
  }
  for (int m = 0; m < nM; ++m) {
    Part p;
    p.kind = model.members[m].kind;
    p.layer = model.members[m].layer;
    p.element = m;
    ShapeInput s;
    s.points = memberPoints(model.members[m]);
    s.ordering = OrderingKind::kEnds;
    const PartKind kind = p.kind;
    model.parts.push_back(std::move(p));
    shapes.add(kind, std::move(s));
    shapes.keys.push_back(sp.memberKeys[m]);
  }
}

/// Panel rows: every face strip of a row group, the whole group one unit (unitOf per part).
void addPanelRows(const RowStructure& rs, FabricationModel& model, std::vector<int>& unitOf) {
  std::map<std::pair<int, int>, int> groupUnit;
  for (size_t s = 0; s < rs.strips.size(); ++s) {
    const FaceStrip& strip = rs.strips[s];
    auto it =
        groupUnit
            .emplace(std::make_pair(strip.patch, strip.row), static_cast<int>(groupUnit.size()))
            .first;
    for (int f : strip.faces) unitOf[f] = it->second;
    Row row;
    row.kind = PartKind::kPanel;
    row.layer = Layer::kTop;
    row.patch = strip.patch;
    row.row = strip.row;
    row.parts = strip.faces;
    row.closed = strip.closed && strip.faces.size() > 2;
    model.rows.push_back(std::move(row));
  }
}

/// Node and member rows: chains of parts (from part nP on) whose entities the shift maps to
/// another part's, each chain one unit (unitOf per part).
void addShiftRows(const QuadTopology& topo, const RowStructure& rs,
                  const std::vector<PartKey>& keys, int nP, FabricationModel& model,
                  std::vector<int>& unitOf) {
  const int nParts = static_cast<int>(model.parts.size());
  std::unordered_map<PartKey, int, PartKeyHash> partOfKey;
  partOfKey.reserve(static_cast<size_t>(nParts - nP) * 2);
  for (int i = nP; i < nParts; ++i) partOfKey[keys[i]] = i;
  std::vector<int> succ(nParts, -1), pred(nParts, -1);
  for (int i = nP; i < nParts; ++i) {
    if (!shiftDetermined(keys[i], topo, rs, model)) continue;
    PartKey shifted;
    if (!shiftKey(keys[i], rs, shifted)) continue;
    auto it = partOfKey.find(shifted);
    if (it == partOfKey.end() || it->second == i) continue;
    if (model.parts[it->second].kind != model.parts[i].kind) continue;
    succ[i] = it->second;
    pred[it->second] = i;
  }
  std::vector<bool> seen(nParts, false);
  auto emitChain = [&](int start) {
    Row row;
    int cur = start;
    while (cur >= 0 && !seen[cur]) {
      seen[cur] = true;
      row.parts.push_back(cur);
      cur = succ[cur];
    }
    row.closed = cur == start;
    if (row.parts.size() < 2) return;
    const Part& first = model.parts[row.parts.front()];
    row.kind = first.kind;
    row.layer = first.layer;
    row.patch = first.patch;
    row.row = first.row;
    if (row.closed && row.parts.size() <= 2) row.closed = false;
    const int unit = static_cast<int>(rs.strips.size() + model.rows.size());  // past the groups
    for (int p : row.parts) unitOf[p] = unit;
    model.rows.push_back(std::move(row));
  };
  for (int i = nP; i < nParts; ++i)
    if (!seen[i] && pred[i] < 0 && succ[i] >= 0) emitChain(i);
  for (int i = nP; i < nParts; ++i)
    if (!seen[i] && succ[i] >= 0) emitChain(i);
}

/// Each part's row index and position in its row.
void indexRows(FabricationModel& model) {
  for (size_t r = 0; r < model.rows.size(); ++r) {
    const Row& row = model.rows[r];
    for (size_t k = 0; k < row.parts.size(); ++k) {
      model.parts[row.parts[k]].rowIndex = static_cast<int>(r);
      model.parts[row.parts[k]].position = static_cast<int>(k);
    }
  }
}

/// The exact rotation of each row about its patch's axis (the step's sign that fits better).
void fitRowRotations(const FabricationInput& input, double mm, FabricationModel& model,
                     PartShapes& shapes) {
  for (auto& row : model.rows) {
    const RunPatch* rp = row.patch >= 0 ? input.findPatch(row.patch) : nullptr;
    if (!rp || row.parts.size() < 2) continue;
    row.hasRotation = true;
    row.axisPoint = rp->patch.axisPoint * mm;
    row.axisDir = rp->patch.axisDir;
    const double step = rp->patch.sweep() / rp->nU;
    const ShapeInput& s0 = shapes.of(model, row.parts[0]);
    const ShapeInput& s1 = shapes.of(model, row.parts[1]);
    row.stepAngle = step;
    const double plus = residualOverOrderings(s0, s1, row.rotation(1));
    row.stepAngle = -step;
    const double minus = residualOverOrderings(s0, s1, row.rotation(1));
    row.stepAngle = plus <= minus ? step : -step;
  }
}

/// The rows' rotations as the shapes' unit placements, which save the classification an
/// alignment per part: from the unit's first shape (lowest part index) to each part of the row.
void placeRowsInUnits(const std::vector<int>& unitOf, FabricationModel& model, PartShapes& shapes) {
  const int nParts = static_cast<int>(model.parts.size());
  int units = 0;
  for (int i = 0; i < nParts; ++i) units = std::max(units, unitOf[i] + 1);
  std::vector<int> unitRep(units, -1);
  for (int i = 0; i < nParts; ++i)
    if (unitOf[i] >= 0 && unitRep[unitOf[i]] < 0) unitRep[unitOf[i]] = i;
  for (auto& row : model.rows) {
    if (!row.hasRotation) continue;
    int rep = unitRep[unitOf[row.parts.front()]];
    auto at = std::find(row.parts.begin(), row.parts.end(), rep);
    if (at == row.parts.end()) {  // a strip of a group whose first face is elsewhere
      at = row.parts.begin();
      rep = *at;
    }
    const int k0 = static_cast<int>(at - row.parts.begin());
    double worst = 0.0;
    for (size_t k = 0; k < row.parts.size(); ++k) {
      const int part = row.parts[k];
      if (part == rep) continue;
      ShapeInput& s = shapes.of(model, part);
      s.unitPlacement = row.rotation(static_cast<int>(k) - k0);
      const double r =
          residualOverOrderings(shapes.of(model, rep), s, s.unitPlacement, &s.unitPerm);
      s.hasUnitPlacement = true;  // checked (tolerance-independently) by the classification
      worst = std::max(worst, r);
    }
    row.rotationResidualMm = worst;
  }
}

/// Rows and units: panel rows, then node and member rows; each shape's unit and each row's
/// rotation (the shapes' unit placements).
void buildRows(const QuadTopology& topo, const RowStructure& rs, const FabricationInput& input,
               double mm, FabricationModel& model, PartShapes& shapes) {
  const int nP = static_cast<int>(model.panels.size());
  const int nParts = static_cast<int>(model.parts.size());
  std::vector<int> unitOf(nParts, -1);
  addPanelRows(rs, model, unitOf);
  addShiftRows(topo, rs, shapes.keys, nP, model, unitOf);
  indexRows(model);
  for (int i = 0; i < nParts; ++i) shapes.of(model, i).unit = unitOf[i];
  fitRowRotations(input, mm, model, shapes);
  placeRowsInUnits(unitOf, model, shapes);
}

/// A class's local frame from its prototype part: a panel's centre and normal, a node's
/// position and normal, a member's section frame.
Placement classFrame(const FabricationModel& model, PartKind kind, const Part& proto) {
  Placement frame;
  switch (kind) {
    case PartKind::kPanel: {
      const Panel& p = model.panels[proto.element];
      frame = frameOf(p.centre, p.normal, p.surface.corners[1] - p.surface.corners[0]);
      break;
    }
    case PartKind::kNode: {
      const Node& n = model.nodes[proto.element];
      // x along the first member that is not along the normal.
      Vec3 x = Vec3::Zero();
      for (size_t q = 1; q < proto.points.size() && x.isZero(); ++q) {
        const Vec3 d = (proto.points[q] - n.position).normalized();
        if ((d - d.dot(n.normal) * n.normal).norm() > 1e-3) x = d;
      }
      frame = frameOf(n.position, n.normal, x);
      break;
    }
    default: {
      const Member& m = model.members[proto.element];
      frame.R = m.sectionFrame;
      frame.t = m.ends[0];
      break;
    }
  }
  return frame;
}

/// The classes of one kind's classification: ids, prototypes in their local frames; members
/// reserved (idx: the kind's parts).
void addKindClasses(PartKind kind, const std::vector<int>& idx, const Classification& cls,
                    FabricationModel& model) {
  const int base = static_cast<int>(model.classes.size());
  for (size_t c = 0; c < cls.prototypes.size(); ++c) {
    CongruenceClass cc;
    cc.kind = kind;
    cc.id = std::string(partKindPrefix(kind)) + "-" + std::to_string(c + 1);
    cc.prototypePart = idx[cls.prototypes[c]];
    const Part& proto = model.parts[cc.prototypePart];
    cc.localFrame = classFrame(model, kind, proto);
    for (const auto& q : proto.points)
      cc.prototype.push_back(cc.localFrame.R.transpose() * (q - cc.localFrame.t));
    model.classes.push_back(std::move(cc));
  }
  std::vector<int> sizes(cls.prototypes.size(), 0);
  for (int c : cls.classOf) ++sizes[c];
  for (size_t c = 0; c < sizes.size(); ++c) model.classes[base + c].members.reserve(sizes[c]);
}

/// The members of one kind's classes (from class `base` on), each placed from its class's
/// prototype; an error where a member is beyond the tolerance.
Status addKindMembers(const std::string& name, const FabricationOptions& options,
                      const std::vector<int>& idx, int base, Classification& cls,
                      FabricationModel& model) {
  for (size_t k = 0; k < idx.size(); ++k) {
    const int part = idx[k];
    const int c = base + cls.classOf[k];
    CongruenceClass& cc = model.classes[c];
    Alignment& a = cls.alignments[k];
    ClassMember m;
    m.part = part;
    m.placement.R = a.placement.R * cc.localFrame.R;
    m.placement.t = a.placement.R * cc.localFrame.t + a.placement.t;
    m.residualMm = a.valid && a.perm.size() == cc.prototype.size() &&
                           cc.prototype.size() == model.parts[part].points.size()
                       ? residualUnder(cc.prototype, model.parts[part].points, m.placement, a.perm)
                       : std::numeric_limits<double>::infinity();
    m.correspondence = std::move(a.perm);
    if (!(m.residualMm <= options.toleranceMm)) {
      const Part& p = model.parts[part];
      if (p.rowIndex >= 0) {
        const Row& row = model.rows[p.rowIndex];
        return Status::invalidInput(
            name + ": row_" + std::to_string(row.patch) + "_" + std::to_string(row.row) + " (" +
            partKindName(row.kind) + "s, " + layerName(row.layer) +
            ") is not one congruence class: a part is " + fmt(m.residualMm) +
            " mm from the row's shape (tolerance " + fmt(options.toleranceMm) + " mm)");
      }
      return Status::internal(name + ": a class member is " + fmt(m.residualMm) +
                              " mm from its prototype");
    }
    cc.maxResidualMm = std::max(cc.maxResidualMm, m.residualMm);
    model.parts[part].classIndex = c;
    cc.members.push_back(std::move(m));
  }
  return Status::ok();
}

/// Classification per kind: the kinds are independent, classified concurrently and assembled
/// in order (deterministic); the parts take their points back from the shapes.
Status classifyParts(const std::string& name, const FabricationOptions& options, PartShapes& shapes,
                     FabricationModel& model) {
  CongruenceOptions co;
  co.toleranceMm = options.toleranceMm;
  co.allowMirror = options.allowMirror;
  const std::array<PartKind, 4> kinds{PartKind::kPanel, PartKind::kNode, PartKind::kBeam,
                                      PartKind::kWeb};
  std::array<std::future<Classification>, 4> kindResult;
  for (int q = 0; q < 4; ++q) {
    if (shapes.kindIdx[q].empty()) continue;
    kindResult[q] = std::async(std::launch::async,
                               [&, q] { return classifyShapes(shapes.kindShapesOf[q], co); });
  }
  for (int q = 0; q < 4; ++q) {
    const PartKind kind = kinds[q];
    const std::vector<int>& idx = shapes.kindIdx[q];
    if (idx.empty()) continue;
    Classification cls = kindResult[q].get();
    std::vector<ShapeInput>& kindShapes = shapes.kindShapesOf[q];
    for (size_t k = 0; k < idx.size(); ++k)
      model.parts[idx[k]].points = std::move(kindShapes[k].points);
    kindShapes.clear();
    kindShapes.shrink_to_fit();
    const int base = static_cast<int>(model.classes.size());
    addKindClasses(kind, idx, cls, model);
    ROTPATCH_RETURN_IF_ERROR(addKindMembers(name, options, idx, base, cls, model));
  }
  return Status::ok();
}

/// Rows must each lie in one class (a unit is classified as one item; this checks it).
Status checkRowClasses(const std::string& name, FabricationModel& model) {
  for (auto& row : model.rows) {
    row.classIndex = model.parts[row.parts.front()].classIndex;
    for (int p : row.parts)
      if (model.parts[p].classIndex != row.classIndex)
        return Status::invalidInput(name + ": row_" + std::to_string(row.patch) + "_" +
                                    std::to_string(row.row) + " (" + partKindName(row.kind) +
                                    "s) falls into more than one congruence class");
  }
  return Status::ok();
}

/// Dimensions of a class from its prototype: a panel's edges, diagonals, area and planarity, a
/// node's member angles, a member's length, end angles and twist.
void measureClass(const FabricationModel& model, CongruenceClass& cc) {
  const Part& proto = model.parts[cc.prototypePart];
  ClassDimensions& d = cc.dimensions;
  switch (cc.kind) {
    case PartKind::kPanel: {
      const Panel& p = model.panels[proto.element];
      const auto& c = p.surface.corners;
      for (size_t i = 0; i < c.size(); ++i)
        d.edgeLengths.push_back((c[(i + 1) % c.size()] - c[i]).norm());
      if (c.size() == 4) d.diagonals = {(c[2] - c[0]).norm(), (c[3] - c[1]).norm()};
      d.area = panelArea(p);
      d.planarityDeviation = p.planarityDeviation;
      break;
    }
    case PartKind::kNode: {
      const Node& n = model.nodes[proto.element];
      const size_t k = proto.points.size() - 1;
      for (size_t i = 0; i < k; ++i) {
        const Vec3 a = (proto.points[1 + i] - n.position).normalized();
        const Vec3 b = (proto.points[1 + (i + 1) % k] - n.position).normalized();
        d.memberAngles.push_back(std::acos(std::clamp(a.dot(b), -1.0, 1.0)));
        d.memberNormalAngles.push_back(std::acos(std::clamp(a.dot(n.normal), -1.0, 1.0)));
      }
      break;
    }
    default: {
      const Member& m = model.members[proto.element];
      d.length = m.length;
      d.endAngles = m.endAngles;
      d.twist = m.twist;
      break;
    }
  }
}

}  // namespace

double unitToMillimetres(const std::string& units) {
  if (units == "m") return 1000.0;
  if (units == "cm") return 10.0;
  if (units == "mm") return 1.0;
  return 0.0;
}

Result<FabricationModel> fabricate(const FabricationInput& input,
                                   const FabricationOptions& options) {
  const std::string& name = input.name;
  const double unit = unitToMillimetres(options.units);
  ROTPATCH_RETURN_IF_ERROR(checkOptions(name, unit, options));
  const double mm = unit * options.scale;
  ROTPATCH_RETURN_IF_ERROR(checkDepth(name, input.mesh, mm, options));

  FabricationModel model = emptyModel(options, unit);
  StageClock clock;
  const Progress* progress = options.progress;
  const QuadTopology topo = buildQuadTopology(input.mesh);
  auto rowsOr = buildRowStructure(topo, input);
  if (!rowsOr) return rowsOr.status();
  const RowStructure& rs = *rowsOr;
  std::vector<Vec3> V(input.mesh.points.size());
  for (size_t i = 0; i < V.size(); ++i) V[i] = input.mesh.points[i] * mm;
  clock.stage(model, "topology");
  ROTPATCH_RETURN_IF_ERROR(checkCancelled(progress, "fabricate"));
  StructureParts sp = buildStructure(topo, V, model);
  clock.stage(model, "structure");
  ROTPATCH_RETURN_IF_ERROR(checkCancelled(progress, "fabricate"));
  PanelSurfaceOptions pso;
  pso.type = options.panels;
  pso.jointWidthMm = options.jointWidthMm;
  pso.transitionSubdivision = options.transitionSubdivision;
  pso.toleranceMm = options.toleranceMm;
  ROTPATCH_RETURN_IF_ERROR(buildPanelSurfaces(topo, input, mm, pso, model));

  clock.stage(model, "surfaces");
  ROTPATCH_RETURN_IF_ERROR(checkCancelled(progress, "fabricate"));
  PartShapes shapes;
  collectParts(sp, model, shapes);
  for (size_t i = 0; i < model.parts.size(); ++i) {
    const Labels l = keyLabel(shapes.keys[i], rs, input);
    model.parts[i].patch = l.patch;
    model.parts[i].row = l.row;
  }

  clock.stage(model, "parts");
  ROTPATCH_RETURN_IF_ERROR(checkCancelled(progress, "fabricate"));
  buildRows(topo, rs, input, mm, model, shapes);

  clock.stage(model, "rows");
  ROTPATCH_RETURN_IF_ERROR(checkCancelled(progress, "fabricate"));
  ROTPATCH_RETURN_IF_ERROR(classifyParts(name, options, shapes, model));
  ROTPATCH_RETURN_IF_ERROR(checkRowClasses(name, model));
  clock.stage(model, "classification");
  ROTPATCH_RETURN_IF_ERROR(checkCancelled(progress, "fabricate"));
  // Ids: class id and the position in the class.
  for (auto& cc : model.classes)
    for (size_t k = 0; k < cc.members.size(); ++k)
      model.parts[cc.members[k].part].id = cc.id + "-" + std::to_string(k + 1);
  for (auto& cc : model.classes) measureClass(model, cc);
  clock.stage(model, "labels");
  return model;
}

}  // namespace rotpatch::fabrication
