#include "geometry/segmentation/path_embedding.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <unordered_map>

#include "geometry/segmentation/layout_simplification.h"
#include "geometry/segmentation/patch_parameterization.h"

namespace rotpatch::geometry {

namespace {

// Taubin's mu of the side smoothing is -(lambda + this): |mu| a little above lambda, so that a
// pair of steps does not shrink the side.
constexpr double kTaubinMuExcess = 0.03;

using Pair = std::pair<int, int>;
Pair key(int a, int b) { return a < b ? Pair(a, b) : Pair(b, a); }

struct Event {
  int vertex = -1;  // an existing vertex, or -1 for a split
  int a = -1, b = -1;
  double t = 0;  // split point (1 - t) a + t b
};

// The strip of a side: the faces around its interior vertices, as a disk mesh with local
// vertex indices.
struct Strip {
  std::set<int> faces;
  std::unordered_map<int, int> local;  // mesh vertex -> disk vertex
  std::vector<int> verts;              // disk vertex -> mesh vertex
  DiskMesh disk;
  std::set<Pair> borderEdges;
};

// Builds the strip of the side `chain` (m edges) with its border loop (the faces lie to its
// left); false if the strip touches itself or its border is not one loop (not a disk).
bool buildStrip(const TriMesh& mesh, const std::vector<int>& chain, int m, Strip& strip) {
  std::set<int>& stripFaces = strip.faces;
  std::unordered_map<int, int>& local = strip.local;
  std::vector<int>& verts = strip.verts;
  DiskMesh& disk = strip.disk;
  for (int i = 1; i < m; ++i)
    for (auto f : mesh.vf_range(OpenMesh::VertexHandle(chain[i]))) stripFaces.insert(f.idx());
  disk.faces.resize(stripFaces.size(), 3);
  int fi = 0;
  for (int f : stripFaces) {
    int k = 0;
    for (auto v : mesh.fv_range(OpenMesh::FaceHandle(f))) {
      auto it = local.emplace(v.idx(), static_cast<int>(verts.size())).first;
      if (it->second == static_cast<int>(verts.size())) verts.push_back(v.idx());
      disk.faces(fi, k++) = it->second;
    }
    ++fi;
  }
  disk.vertices.resize(verts.size(), 3);
  for (size_t i = 0; i < verts.size(); ++i)
    disk.vertices.row(i) = toEigen(mesh.point(OpenMesh::VertexHandle(verts[i]))).transpose();
  // Border loop of the strip (its faces lie to the left).
  std::unordered_map<int, int> nextOnBorder;
  for (int f : stripFaces)
    for (auto h : mesh.fh_range(OpenMesh::FaceHandle(f))) {
      auto g = mesh.opposite_face_handle(h);
      if (g.is_valid() && stripFaces.count(g.idx())) continue;
      const int a = mesh.from_vertex_handle(h).idx(), b = mesh.to_vertex_handle(h).idx();
      if (!nextOnBorder.emplace(a, b).second) return false;  // the strip touches itself
      strip.borderEdges.insert(key(a, b));
    }
  {
    int start = nextOnBorder.begin()->first, v = start;
    for (size_t s = 0; s <= nextOnBorder.size(); ++s) {
      disk.border.push_back(local.at(v));
      v = nextOnBorder.at(v);
      if (v == start) break;
    }
    if (disk.border.size() != nextOnBorder.size()) return false;  // several loops: not a disk
  }
  return true;
}

// The side in the strip's map uv, smoothed with fixed ends (Taubin: lambda, mu).
std::vector<Vec2> smoothedSide(const Eigen::MatrixX2d& uv, const Strip& strip,
                               const std::vector<int>& chain, int m, const EmbeddingOptions& o) {
  std::vector<Vec2> x(m + 1);
  for (int i = 0; i <= m; ++i) x[i] = uv.row(strip.local.at(chain[i])).transpose();
  for (int it = 0; it < o.smoothingIterations; ++it)
    for (double step : {o.smoothingStep, -o.smoothingStep - kTaubinMuExcess}) {
      std::vector<Vec2> y = x;
      for (int i = 1; i < m; ++i) y[i] = x[i] + step * (0.5 * (x[i - 1] + x[i + 1]) - x[i]);
      x = y;
    }
  return x;
}

// A crossing of the smoothed polyline with a strip edge (a, b) at (1 - t) a + t b.
struct Crossing {
  double sigma;  // segment index + position on it
  int a, b;
  double t;
};

// Crossings of the smoothed polyline x (away from its ends) with the strip's edges in the map,
// ordered along the polyline.
std::vector<Crossing> crossingsOf(const TriMesh& mesh, const Strip& strip,
                                  const Eigen::MatrixX2d& uv, const std::vector<Vec2>& x, int m) {
  std::vector<Crossing> crossings;
  std::set<Pair> stripEdges;
  for (int f : strip.faces)
    for (auto h : mesh.fh_range(OpenMesh::FaceHandle(f)))
      stripEdges.insert(key(mesh.from_vertex_handle(h).idx(), mesh.to_vertex_handle(h).idx()));
  double scale = 0;
  for (int i = 0; i < m; ++i) scale = std::max(scale, (x[i + 1] - x[i]).norm());
  const double eps = 1e-9 * (scale > 0 ? scale : 1.0);
  for (const Pair& e : stripEdges) {
    const Vec2 A = uv.row(strip.local.at(e.first)).transpose(),
               B = uv.row(strip.local.at(e.second)).transpose();
    for (int j = 0; j < m; ++j) {
      const Vec2 P = x[j], Q = x[j + 1];
      const Vec2 d1 = Q - P, d2 = B - A;
      const double det = d1.x() * (-d2.y()) - d1.y() * (-d2.x());
      if (std::abs(det) < 1e-14 * (d1.norm() * d2.norm() + 1e-300)) continue;
      const Vec2 r = A - P;
      const double s = (r.x() * (-d2.y()) - r.y() * (-d2.x())) / det;
      const double t = (d1.x() * r.y() - d1.y() * r.x()) / det;
      if (s < 0 || s > 1 || t < 0 || t > 1) continue;
      const Vec2 X = P + s * d1;
      if ((X - x[0]).norm() < eps || (X - x[m]).norm() < eps) continue;
      crossings.push_back({j + s, e.first, e.second, t});
    }
  }
  std::sort(crossings.begin(), crossings.end(),
            [](const Crossing& p, const Crossing& q) { return p.sigma < q.sigma; });
  return crossings;
}

// Events of the crossings, snapped to vertices near the crossing's ends; false if the new side
// would run over a node, the boundary or another path, leave the strip or cross an edge twice.
bool sideEvents(const TriMesh& mesh, const std::vector<Crossing>& crossings,
                const std::vector<int>& chain, int m, const Strip& strip,
                const std::map<Pair, int>& pairs, int owner, const std::vector<char>& isNode,
                const EmbeddingOptions& o, std::vector<Event>& events) {
  std::set<Pair> splitEdges;
  for (const Crossing& c : crossings) {
    Event ev;
    if (c.t < o.snap)
      ev.vertex = c.a;
    else if (c.t > 1 - o.snap)
      ev.vertex = c.b;
    else
      ev.a = c.a, ev.b = c.b, ev.t = c.t;
    if (ev.vertex >= 0) {
      if (ev.vertex == chain[0] || ev.vertex == chain[m]) continue;
      if (!events.empty() && events.back().vertex == ev.vertex) continue;
      if (isNode[ev.vertex] || mesh.is_boundary(OpenMesh::VertexHandle(ev.vertex))) return false;
      for (auto w : mesh.vv_range(OpenMesh::VertexHandle(ev.vertex))) {
        auto it = pairs.find(key(ev.vertex, w.idx()));
        if (it != pairs.end() && it->second != owner) return false;  // on another path
      }
    } else {
      const Pair k = key(ev.a, ev.b);
      if (strip.borderEdges.count(k)) return false;  // the curve leaves the strip
      auto it = pairs.find(k);
      if (it != pairs.end() && it->second != owner) return false;  // crosses another path
      if (!splitEdges.insert(k).second) return false;              // crosses an edge twice
    }
    events.push_back(ev);
  }
  return true;
}

// Applies the events on trial (a copy of the mesh): the new side from chain[0] to chain[m]
// through the event vertices and the split points; false if an edge to split is gone or the
// new side is not a chain of distinct vertices joined by edges.
bool applyEvents(TriMesh& trial, const std::vector<Event>& events, const std::vector<int>& chain,
                 int m, std::vector<int>& side) {
  side = {chain[0]};
  for (const Event& ev : events) {
    if (ev.vertex >= 0) {
      side.push_back(ev.vertex);
      continue;
    }
    auto h = trial.find_halfedge(OpenMesh::VertexHandle(ev.a), OpenMesh::VertexHandle(ev.b));
    if (!h.is_valid()) return false;
    const Vec3 p = (1 - ev.t) * toEigen(trial.point(OpenMesh::VertexHandle(ev.a))) +
                   ev.t * toEigen(trial.point(OpenMesh::VertexHandle(ev.b)));
    auto vh = trial.split(trial.edge_handle(h), toOpenMesh(p));
    side.push_back(vh.idx());
  }
  side.push_back(chain[m]);
  {
    std::vector<int> sorted = side;
    std::sort(sorted.begin(), sorted.end());
    if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) return false;
  }
  for (size_t i = 0; i + 1 < side.size(); ++i)
    if (!trial.find_halfedge(OpenMesh::VertexHandle(side[i]), OpenMesh::VertexHandle(side[i + 1]))
             .is_valid())
      return false;
  return true;
}

// Embeds one side (Section 3.3: paths smoothed and re-projected): the side is smoothed in the
// ARAP map of its strip and re-embedded along the smoothed curve, splitting the edges it
// crosses; returns false (mesh unchanged) when it cannot be done safely.
bool embedSide(TriMesh& mesh, const std::vector<int>& chain, std::map<Pair, int>& pairs,
               std::vector<char>& isNode, const EmbeddingOptions& o) {
  const int m = static_cast<int>(chain.size()) - 1;
  if (m < 2) return false;
  const int owner = pairs.at(key(chain[0], chain[1]));
  // The strip: faces around the side's interior vertices.
  Strip strip;
  if (!buildStrip(mesh, chain, m, strip)) return false;
  auto uv = arapMap(strip.disk);
  if (!uv) return false;
  // The side in the map, smoothed with fixed ends.
  const std::vector<Vec2> x = smoothedSide(*uv, strip, chain, m, o);
  // Crossings of the smoothed polyline with the strip's edges.
  const std::vector<Crossing> crossings = crossingsOf(mesh, strip, *uv, x, m);
  // Events, snapped to vertices near the crossing's ends.
  std::vector<Event> events;
  if (!sideEvents(mesh, crossings, chain, m, strip, pairs, owner, isNode, o, events)) return false;
  // Apply on a copy, then check that the new side is a chain of edges.
  TriMesh trial = mesh;
  std::vector<int> side;
  if (!applyEvents(trial, events, chain, m, side)) return false;
  mesh = std::move(trial);
  for (int i = 0; i < m; ++i) pairs.erase(key(chain[i], chain[i + 1]));
  for (size_t i = 0; i + 1 < side.size(); ++i) pairs[key(side[i], side[i + 1])] = owner;
  isNode.resize(mesh.n_vertices(), 0);
  return true;
}

}  // namespace

EmbeddedLayout embedPaths(const LayoutState& state, const EmbeddingOptions& options) {
  EmbeddedLayout out;
  out.mesh = state.mesh();
  const TriMesh& mesh = state.mesh();
  std::map<Pair, int> pairs;
  for (auto e : mesh.edges()) {
    const int c = state.edgeCut()[e.idx()];
    if (c < 0 || mesh.is_boundary(e)) continue;
    auto h = mesh.halfedge_handle(e, 0);
    pairs[key(mesh.from_vertex_handle(h).idx(), mesh.to_vertex_handle(h).idx())] = c;
  }
  std::vector<char> isNode = state.topology().isNode;
  for (const PatchSide& side : patchSides(state)) {
    if (embedSide(out.mesh, side.vertices, pairs, isNode, options))
      ++out.sidesSmoothed;
    else
      ++out.sidesKept;
  }
  out.lineOf = state.lineOf();
  out.surfaceCorners = state.surfaceCorners();
  out.surfaceCorners.resize(out.mesh.n_vertices(), 0);
  out.edgeCut.assign(out.mesh.n_edges(), kNoCut);
  for (auto e : out.mesh.edges()) {
    if (out.mesh.is_boundary(e)) {
      out.edgeCut[e.idx()] = kBoundaryCut;
      continue;
    }
    auto h = out.mesh.halfedge_handle(e, 0);
    auto it =
        pairs.find(key(out.mesh.from_vertex_handle(h).idx(), out.mesh.to_vertex_handle(h).idx()));
    if (it != pairs.end()) out.edgeCut[e.idx()] = it->second;
  }
  return out;
}

}  // namespace rotpatch::geometry
