#include "geometry/segmentation/layout_topology.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <unordered_map>

#include "geometry/core/status.h"
#include "geometry/core/union_find.h"

namespace rotpatch::geometry {

namespace {

Vec3 P(const TriMesh& m, int v) { return toEigen(m.point(OpenMesh::VertexHandle(v))); }

// A corner node whose interior angle exceeds this turns by three quarters (concave), below by
// one: halfway between a straight pass (pi) and a concave right angle (3 pi / 2).
constexpr double kConcaveCornerAngle = 1.25 * M_PI;

}  // namespace

std::vector<std::vector<int>> PatchTopology::sides() const {
  std::vector<std::vector<int>> out;
  const int n = static_cast<int>(corners.size());
  const int L = static_cast<int>(loop.size());
  for (int k = 0; k < n; ++k) {
    int a = nodes[corners[k]].loopIndex, b = nodes[corners[(k + 1) % n]].loopIndex;
    std::vector<int> side;
    int i = a;
    side.push_back(loop[i]);
    do {
      i = (i + 1) % L;
      side.push_back(loop[i]);
    } while (i != b);
    out.push_back(std::move(side));
  }
  return out;
}

std::vector<int> boundaryCuts(const TriMesh& mesh) {
  std::vector<int> cut(mesh.n_edges(), kNoCut);
  for (auto e : mesh.edges())
    if (mesh.is_boundary(e)) cut[e.idx()] = kBoundaryCut;
  return cut;
}

std::vector<char> boundaryCorners(const TriMesh& mesh, double angle) {
  const int V = static_cast<int>(mesh.n_vertices());
  std::vector<char> corner(V, 0);
  std::vector<int> nextB(V, -1), prevB(V, -1);
  for (auto h : mesh.halfedges()) {
    if (!mesh.is_boundary(h)) continue;
    int a = mesh.from_vertex_handle(h).idx(), b = mesh.to_vertex_handle(h).idx();
    nextB[a] = b;
    prevB[b] = a;
  }
  std::vector<double> turn(V, 0.0);
  auto turning = [&](int a, int v, int b) {
    Vec3 t1 = (P(mesh, v) - P(mesh, a)).normalized(), t2 = (P(mesh, b) - P(mesh, v)).normalized();
    return std::acos(std::clamp(t1.dot(t2), -1.0, 1.0));
  };
  for (int v = 0; v < V; ++v)
    if (nextB[v] >= 0 && prevB[v] >= 0) turn[v] = turning(prevB[v], v, nextB[v]);
  for (int v = 0; v < V; ++v) {
    if (nextB[v] < 0 || prevB[v] < 0) continue;
    int a = prevB[prevB[v]], b = nextB[nextB[v]];
    double wide = (a >= 0 && b >= 0 && a != v && b != v) ? turning(a, v, b) : turn[v];
    if (std::max(wide, turn[v]) <= angle) continue;
    // The sharpest vertex of the window.
    bool sharpest = true;
    int x = v, y = v;
    for (int s = 0; s < 2; ++s) {
      x = prevB[x];
      y = nextB[y];
      if (x >= 0 && (turn[x] > turn[v] || (turn[x] == turn[v] && x < v))) sharpest = false;
      if (y >= 0 && (turn[y] > turn[v] || (turn[y] == turn[v] && y < v))) sharpest = false;
    }
    if (sharpest) corner[v] = 1;
  }
  return corner;
}

namespace {

// The mesh with its cuts, as extractPatches' steps see it.
struct CutMesh {
  const TriMesh& mesh;
  const std::vector<int>& edgeCut;
  const std::vector<int>& lineOf;
  // A path or the mesh boundary runs along edge e.
  bool isCut(OpenMesh::EdgeHandle e) const {
    return edgeCut[e.idx()] != kNoCut || mesh.is_boundary(e);
  }
  // The line of the cut along e (kBoundaryCut on the mesh boundary).
  int lineOfEdge(OpenMesh::EdgeHandle e) const {
    return mesh.is_boundary(e) ? kBoundaryCut : cutLine(edgeCut[e.idx()], lineOf);
  }
};

// Marks the layout nodes in topo.isNode: vertices on cuts whose cut valence is not 2, where two
// lines meet, or at a corner of the surface.
void markNodes(const CutMesh& cm, const std::vector<char>& surfaceCorners, LayoutTopology& topo) {
  const TriMesh& mesh = cm.mesh;
  const int V = static_cast<int>(mesh.n_vertices());
  topo.isNode.assign(V, 0);
  std::vector<int> valence(V, 0), firstId(V, kNoCut);
  std::vector<char> mixed(V, 0);
  for (auto e : mesh.edges()) {
    if (!cm.isCut(e)) continue;
    int id = cm.lineOfEdge(e);
    for (int s = 0; s < 2; ++s) {
      int v = mesh.to_vertex_handle(mesh.halfedge_handle(e, s)).idx();
      ++valence[v];
      if (firstId[v] == kNoCut)
        firstId[v] = id;
      else if (firstId[v] != id)
        mixed[v] = 1;
    }
  }
  for (int v = 0; v < V; ++v) {
    if (valence[v] == 0) continue;
    if (valence[v] != 2 || mixed[v] || (!surfaceCorners.empty() && surfaceCorners[v]))
      topo.isNode[v] = 1;
  }
}

// Joins faces into patches and corners (halfedges pointing to their vertex) into wedges across
// the uncut edges; fills topo.facePatch and the patches' faces, patches ordered by their
// smallest face.
void groupFacesAndWedges(const CutMesh& cm, UnionFind& faces, UnionFind& wedges,
                         LayoutTopology& topo) {
  const TriMesh& mesh = cm.mesh;
  const int F = static_cast<int>(mesh.n_faces());
  for (auto e : mesh.edges()) {
    if (cm.isCut(e)) continue;
    auto h = mesh.halfedge_handle(e, 0), o = mesh.halfedge_handle(e, 1);
    faces.unite(mesh.face_handle(h).idx(), mesh.face_handle(o).idx());
    wedges.unite(h.idx(), mesh.prev_halfedge_handle(o).idx());
    wedges.unite(mesh.prev_halfedge_handle(h).idx(), o.idx());
  }
  std::vector<int> patchOf(F, -1);
  topo.facePatch.assign(F, -1);
  for (int f = 0; f < F; ++f) {
    int r = faces.find(f);
    if (patchOf[r] < 0) {
      patchOf[r] = static_cast<int>(topo.patches.size());
      topo.patches.emplace_back();
    }
    topo.facePatch[f] = patchOf[r];
    topo.patches[patchOf[r]].faces.push_back(f);
  }
}

// Per halfedge: the interior angle of its face at the vertex it points to.
std::vector<double> cornerAngles(const TriMesh& mesh) {
  std::vector<double> cornerAngle(mesh.n_halfedges(), 0.0);
  for (auto f : mesh.faces())
    for (auto h : mesh.fh_range(f)) {
      Vec3 p = toEigen(mesh.point(mesh.to_vertex_handle(h)));
      Vec3 a = toEigen(mesh.point(mesh.from_vertex_handle(h))) - p;
      Vec3 b = toEigen(mesh.point(mesh.to_vertex_handle(mesh.next_halfedge_handle(h)))) - p;
      cornerAngle[h.idx()] = std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0));
    }
  return cornerAngle;
}

// The wedges of one patch and its boundary halfedges.
struct PatchWedges {
  std::unordered_map<int, double> angle;  // wedge -> sum of its corner angles
  std::unordered_map<int, Vec3> normal;   // wedge -> angle-weighted sum of its face normals
  // Boundary halfedges: start wedge -> (halfedge, end wedge).
  std::unordered_map<int, std::pair<int, int>> outgoing;
  int boundaryHalfedges = 0;
  bool manifold = true;  // no wedge starts two boundary halfedges
};

// Collects the wedges of `patch` with their angle sums and normals, and its boundary halfedges.
PatchWedges patchWedges(const CutMesh& cm, UnionFind& wedges,
                        const std::vector<double>& cornerAngle, const PatchTopology& patch) {
  const TriMesh& mesh = cm.mesh;
  PatchWedges pw;
  for (int f : patch.faces) {
    auto fh = OpenMesh::FaceHandle(f);
    Vec3 n = toEigen(mesh.calc_face_normal(fh));
    for (auto h : mesh.fh_range(fh)) {
      int w = wedges.find(h.idx());
      pw.angle[w] += cornerAngle[h.idx()];
      auto it = pw.normal.try_emplace(w, Vec3::Zero()).first;  // Eigen does not zero on []
      it->second += cornerAngle[h.idx()] * n;
    }
  }
  for (int f : patch.faces)
    for (auto h : mesh.fh_range(OpenMesh::FaceHandle(f))) {
      if (!cm.isCut(mesh.edge_handle(h))) continue;
      ++pw.boundaryHalfedges;
      int from = wedges.find(mesh.prev_halfedge_handle(h).idx()), to = wedges.find(h.idx());
      if (!pw.outgoing.emplace(from, std::make_pair(h.idx(), to)).second) pw.manifold = false;
    }
  return pw;
}

// The boundary loops of a patch as wedge sequences, each walked from its smallest unvisited
// start wedge.
std::vector<std::vector<int>> wedgeLoops(
    const std::unordered_map<int, std::pair<int, int>>& outgoing) {
  std::vector<std::vector<int>> loops;
  std::unordered_map<int, char> done;
  std::vector<int> starts;
  for (auto& [w, _] : outgoing) starts.push_back(w);
  std::sort(starts.begin(), starts.end());
  for (int s : starts) {
    if (done[s]) continue;
    std::vector<int> lp;
    int w = s;
    while (!done[w]) {
      done[w] = 1;
      lp.push_back(w);
      auto it = outgoing.find(w);
      if (it == outgoing.end()) break;
      w = it->second.second;
    }
    loops.push_back(std::move(lp));
  }
  return loops;
}

// The single boundary loop `loopWedges` as mesh vertices (lp) and wedges (wl), both started at
// its smallest vertex for determinism; false if the loop meets a vertex twice.
bool loopFromSmallestVertex(const TriMesh& mesh, const std::vector<int>& loopWedges,
                            std::vector<int>& lp, std::vector<int>& wl) {
  auto vertexOfWedge = [&](int w) {
    return mesh.to_vertex_handle(OpenMesh::HalfedgeHandle(w)).idx();
  };
  lp = loopWedges;
  for (int& w : lp) w = vertexOfWedge(w);
  {
    std::vector<int> sorted = lp;
    std::sort(sorted.begin(), sorted.end());
    if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) return false;
  }
  wl = loopWedges;
  size_t first = std::min_element(lp.begin(), lp.end()) - lp.begin();
  std::rotate(lp.begin(), lp.begin() + first, lp.end());
  std::rotate(wl.begin(), wl.begin() + first, wl.end());
  return true;
}

// The nodes on the loop of a proper disk: their interior angles (the angle between the side
// directions over `reach`, in the wedge's tangent plane) and quarter turns (2 where the loop
// goes straight on, 1 at a convex corner, 3 at a reflex one); patch.loop must be set.
void addLoopNodes(const CutMesh& cm, const std::vector<char>& isNode,
                  const std::vector<char>& surfaceCorners, PatchWedges& pw,
                  const std::vector<int>& wl, double reach, PatchTopology& patch) {
  const TriMesh& mesh = cm.mesh;
  const std::vector<int>& lp = patch.loop;
  // The line of the loop's edge leaving each position.
  std::vector<int> outLine(wl.size());
  for (size_t i = 0; i < wl.size(); ++i)
    outLine[i] =
        cm.lineOfEdge(mesh.edge_handle(OpenMesh::HalfedgeHandle(pw.outgoing.at(wl[i]).first)));
  const int L = static_cast<int>(lp.size());
  auto sideDirection = [&](int i, int step) {
    const Vec3 p0 = P(mesh, lp[i]);
    double len = 0;
    int j = i;
    Vec3 last = p0;
    for (int s = 0; s < L; ++s) {
      j = ((j + step) % L + L) % L;
      Vec3 p = P(mesh, lp[j]);
      len += (p - last).norm();
      last = p;
      if (len >= reach || isNode[lp[j]]) break;
    }
    return Vec3(last - p0);
  };
  for (int i = 0; i < L; ++i) {
    if (!isNode[lp[i]]) continue;
    PatchNode node;
    node.loopIndex = i;
    node.vertex = lp[i];
    Vec3 n = pw.normal[wl[i]];
    n = n.norm() > 0 ? Vec3(n.normalized()) : Vec3::UnitZ();
    Vec3 a = sideDirection(i, +1), b = sideDirection(i, -1);
    a -= a.dot(n) * n;
    b -= b.dot(n) * n;
    double phi = (a.norm() > 0 && b.norm() > 0)
                     ? std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0))
                     : M_PI;
    double coarse = pw.angle[wl[i]];
    node.angle = coarse > M_PI ? 2 * M_PI - phi : phi;
    const int lineIn = outLine[(i + L - 1) % L], lineOut = outLine[i];
    bool corner;
    if (lineIn != lineOut)
      corner = true;
    else if (lineIn == kBoundaryCut)
      corner = !surfaceCorners.empty() && surfaceCorners[lp[i]];
    else
      corner = false;
    node.quarterTurns = !corner ? 2 : (node.angle > kConcaveCornerAngle ? 3 : 1);
    patch.nodes.push_back(node);
  }
}

// Fills in one patch of `faces`: Euler characteristic, interior vertices, boundary loops and,
// for a proper disk, its loop, nodes, corners and whether it is a quad.
void describePatch(const CutMesh& cm, UnionFind& wedges, const std::vector<double>& cornerAngle,
                   const std::vector<char>& isNode, const std::vector<char>& surfaceCorners,
                   double reach, PatchTopology& patch) {
  PatchWedges pw = patchWedges(cm, wedges, cornerAngle, patch);
  const int nF = static_cast<int>(patch.faces.size());
  const int nW = static_cast<int>(pw.angle.size());
  patch.eulerCharacteristic = nW - (3 * nF + pw.boundaryHalfedges) / 2 + nF;
  patch.numInteriorVertices = nW - static_cast<int>(pw.outgoing.size());
  const std::vector<std::vector<int>> loops = wedgeLoops(pw.outgoing);
  patch.boundaryLoops = static_cast<int>(loops.size());
  if (!pw.manifold || loops.size() != 1 || patch.eulerCharacteristic != 1) return;
  std::vector<int> lp, wl;
  if (!loopFromSmallestVertex(cm.mesh, loops[0], lp, wl)) return;
  patch.properDisk = true;
  patch.loop = lp;
  addLoopNodes(cm, isNode, surfaceCorners, pw, wl, reach, patch);
  for (int k = 0; k < static_cast<int>(patch.nodes.size()); ++k)
    if (patch.nodes[k].quarterTurns != 2) patch.corners.push_back(k);
  patch.isQuad = patch.corners.size() == 4 &&
                 std::all_of(patch.corners.begin(), patch.corners.end(),
                             [&](int k) { return patch.nodes[k].quarterTurns == 1; });
}

}  // namespace

LayoutTopology extractPatches(const TriMesh& mesh, const std::vector<int>& edgeCut,
                              const std::vector<char>& surfaceCorners,
                              const LayoutTopologyOptions& options,
                              const std::vector<int>& lineOf) {
  const int F = static_cast<int>(mesh.n_faces());
  const int H = static_cast<int>(mesh.n_halfedges());
  ROTPATCH_ASSERT(static_cast<int>(edgeCut.size()) == static_cast<int>(mesh.n_edges()),
                  "one cut entry per edge");
  const CutMesh cm{mesh, edgeCut, lineOf};

  // Nodes.
  LayoutTopology topo;
  topo.lineOf = lineOf;
  markNodes(cm, surfaceCorners, topo);

  // Faces into patches, corners (halfedges pointing to their vertex) into wedges.
  UnionFind faces(F), wedges(H);
  groupFacesAndWedges(cm, faces, wedges, topo);

  // Corner angles and the mean edge length.
  const std::vector<double> cornerAngle = cornerAngles(mesh);
  double meanEdge = 0;
  for (auto e : mesh.edges()) meanEdge += mesh.calc_edge_length(e);
  meanEdge /= std::max<size_t>(1, mesh.n_edges());
  const double reach = options.sideDirectionEdges * meanEdge;

  for (auto& patch : topo.patches)
    describePatch(cm, wedges, cornerAngle, topo.isNode, surfaceCorners, reach, patch);
  return topo;
}

QuadRegion toQuadRegion(const TriMesh& mesh, const PatchTopology& patch,
                        const std::array<int, 4>& cornerNodes) {
  ROTPATCH_ASSERT(patch.properDisk, "quad regions are made of proper disks");
  const int L = static_cast<int>(patch.loop.size());
  std::array<std::vector<int>, 4> sides;
  for (int k = 0; k < 4; ++k) {
    const int a = patch.nodes[cornerNodes[k]].loopIndex,
              b = patch.nodes[cornerNodes[(k + 1) % 4]].loopIndex;
    int i = a;
    sides[k].push_back(patch.loop[i]);
    do {
      i = (i + 1) % L;
      sides[k].push_back(patch.loop[i]);
    } while (i != b);
  }
  return quadRegionOfFaces(mesh, patch.faces, sides);
}

QuadRegion toQuadRegion(const TriMesh& mesh, const PatchTopology& patch) {
  ROTPATCH_ASSERT(patch.isQuad, "toQuadRegion(patch) needs a quad patch");
  return toQuadRegion(mesh, patch,
                      {patch.corners[0], patch.corners[1], patch.corners[2], patch.corners[3]});
}

}  // namespace rotpatch::geometry
