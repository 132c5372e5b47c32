#include "geometry/segmentation/quad_subdivision.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <unordered_map>

#include "geometry/core/graph_search.h"
#include "geometry/segmentation/patch_parameterization.h"

namespace rotpatch::geometry {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// The angle error of a sub-quad that folds or degenerates in the map: far above any real quad's
// (at most pi^2), so that it rules out that centre.
constexpr double kDegenerateQuadError = 1e3;
// Cost per unit of squared distance (in mean map edges) from the straight line, centre to split
// point, of a spoke's first attempt: spokes stay near straight in the map.
constexpr double kSpokeOffLineWeight = 2;

Vec3 P(const TriMesh& m, int v) { return toEigen(m.point(OpenMesh::VertexHandle(v))); }

struct Neighbour {
  int to;  // local vertex
  double length;
  bool interior;  // the edge is not cut (inside the patch)
};

// Everything known about one patch being split.
struct Work {
  int patch = -1;
  const PatchTopology* topo = nullptr;
  std::vector<int> verts;              // local -> mesh vertex
  std::unordered_map<int, int> local;  // mesh vertex -> local
  std::vector<std::vector<Neighbour>> adj;
  std::vector<char> onBorder;
  std::vector<int> cornerNodes;
  std::vector<std::vector<int>> sides;     // mesh vertex chains
  std::vector<std::vector<double>> sideT;  // arc-length fraction along each side
  std::vector<Vec2> polygon;               // corners of the regular polygon
  Eigen::MatrixX2d lscm, arap;
  int centre = -1;           // local
  std::vector<int> split;    // per side: index into the side chain
  std::vector<double> dist;  // distance from the centre, per local vertex
  double angleError = 0;
  bool ok = false;
};

// Distances over the patch from local vertex s (Dijkstra); `interiorOnly` restricts to uncut
// edges.
std::vector<double> distances(const Work& w, int s, bool interiorOnly,
                              std::vector<int>* parent = nullptr,
                              const std::vector<char>* blocked = nullptr, int target = -1,
                              const std::function<double(int, int, double)>* weight = nullptr) {
  const int n = static_cast<int>(w.verts.size());
  GraphSearch search = newGraphSearch(n, parent != nullptr);
  auto settle = [&](int v, double) {
    if (v == target) return Settle::kStop;
    // Spokes touch the border only at the end.
    return interiorOnly && v != s && w.onBorder[v] ? Settle::kSkip : Settle::kExpand;
  };
  auto arcs = [&](int v, double, auto&& relax) {
    for (const Neighbour& nb : w.adj[v]) {
      if (interiorOnly && !nb.interior) continue;
      if (blocked && (*blocked)[nb.to] && nb.to != target) continue;
      if (interiorOnly && w.onBorder[nb.to] && nb.to != target) continue;
      relax(nb.to, weight ? (*weight)(v, nb.to, nb.length) : nb.length, 0);
    }
  };
  shortestPaths(search, {s}, settle, arcs);
  if (parent) *parent = std::move(search.parent);
  return std::move(search.dist);
}

double quadAngleError(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  const Vec2 q[4] = {a, b, c, d};
  double area = 0;
  for (int i = 0; i < 4; ++i) area += q[i].x() * q[(i + 1) % 4].y() - q[(i + 1) % 4].x() * q[i].y();
  if (!(area > 0)) return kDegenerateQuadError;  // folded or degenerate in the map
  double e = 0;
  for (int i = 0; i < 4; ++i) {
    Vec2 u = q[(i + 3) % 4] - q[i], v = q[(i + 1) % 4] - q[i];
    double nu = u.norm(), nv = v.norm();
    if (nu <= 0 || nv <= 0) return kDegenerateQuadError;
    double ang = std::acos(std::clamp(u.dot(v) / (nu * nv), -1.0, 1.0));
    e += (ang - M_PI / 2) * (ang - M_PI / 2);
  }
  return e;
}

// Index into side chain k of the interior vertex whose arc-length fraction is nearest t, within
// the margin if possible; -1 if the side has no interior vertex.
int nearestOnSide(const Work& w, int k, double t, double margin) {
  const auto& T = w.sideT[k];
  int best = -1;
  double bestD = kInf;
  for (int pass = 0; pass < 2 && best < 0; ++pass)
    for (size_t i = 1; i + 1 < T.size(); ++i) {
      if (pass == 0 && (T[i] < margin || T[i] > 1 - margin)) continue;
      double d = std::abs(T[i] - t);
      // Ties go to the smaller mesh vertex (the two patches of a shared side must agree).
      const bool tie = best >= 0 && std::abs(d - bestD) <= 1e-12;
      if ((d < bestD && !tie) || (tie && w.sides[k][i] < w.sides[k][best]))
        bestD = std::min(d, bestD), best = static_cast<int>(i);
    }
  return best;
}

Status prepare(const TriMesh& mesh, const std::vector<int>& edgeCut, const LayoutTopology& topo,
               int patchId, const std::vector<char>& singular,
               const QuadSubdivisionOptions& options, Work& w) {
  const PatchTopology& p = topo.patches[patchId];
  w.patch = patchId;
  w.topo = &p;
  if (!p.properDisk) return Status::infeasible("not a disk");
  if (p.corners.size() < 3)
    return Status::infeasible(std::to_string(p.corners.size()) + " corners");
  for (int f : p.faces)
    for (auto v : mesh.fv_range(OpenMesh::FaceHandle(f)))
      if (w.local.emplace(v.idx(), static_cast<int>(w.verts.size())).second)
        w.verts.push_back(v.idx());
  const int n = static_cast<int>(w.verts.size());
  w.adj.assign(n, {});
  w.onBorder.assign(n, 0);
  for (int v : p.loop) w.onBorder[w.local[v]] = 1;
  std::vector<char> seenEdge(mesh.n_edges(), 0);
  for (int f : p.faces)
    for (auto h : mesh.fh_range(OpenMesh::FaceHandle(f))) {
      auto e = mesh.edge_handle(h);
      if (seenEdge[e.idx()]) continue;
      seenEdge[e.idx()] = 1;
      int a = w.local[mesh.from_vertex_handle(h).idx()],
          b = w.local[mesh.to_vertex_handle(h).idx()];
      bool interior = !mesh.is_boundary(e) && edgeCut[e.idx()] == kNoCut;
      double len = mesh.calc_edge_length(e);
      w.adj[a].push_back({b, len, interior});
      w.adj[b].push_back({a, len, interior});
    }
  w.cornerNodes = p.corners;
  w.sides = p.sides();
  const int nc = static_cast<int>(w.sides.size());
  for (const auto& s : w.sides) {
    if (s.size() < 3) return Status::infeasible("a side without a vertex inside it");
    std::vector<double> T(s.size(), 0.0);
    for (size_t i = 1; i < s.size(); ++i)
      T[i] = T[i - 1] + (P(mesh, s[i]) - P(mesh, s[i - 1])).norm();
    for (double& t : T) t /= T.back();
    w.sideT.push_back(std::move(T));
  }
  // Maps.
  DiskMesh disk;
  disk.vertices.resize(n, 3);
  for (int i = 0; i < n; ++i) disk.vertices.row(i) = P(mesh, w.verts[i]).transpose();
  disk.faces.resize(p.faces.size(), 3);
  for (size_t i = 0; i < p.faces.size(); ++i) {
    int k = 0;
    for (auto v : mesh.fv_range(OpenMesh::FaceHandle(p.faces[i])))
      disk.faces(i, k++) = w.local[v.idx()];
  }
  for (int v : p.loop) disk.border.push_back(w.local[v]);
  std::vector<int> cornerPos;
  for (int c : p.corners) cornerPos.push_back(p.nodes[c].loopIndex);
  auto lscm = lscmOntoRegularPolygon(disk, cornerPos);
  if (!lscm) return lscm.status();
  w.lscm = std::move(lscm.value());
  if (options.useArap) {
    auto arap = arapMap(disk, options.arapIterations);
    if (!arap) return arap.status();
    w.arap = std::move(arap.value());
  } else {
    w.arap = w.lscm;  // the angle and distance criteria then use the LSCM map
  }
  for (int k = 0; k < nc; ++k)
    w.polygon.emplace_back(std::cos(2 * M_PI * k / nc), std::sin(2 * M_PI * k / nc));
  // Initial centre: the only singularity inside, else the vertex at the polygon's centre.
  std::vector<int> inside;
  for (int i = 0; i < n; ++i)
    if (!w.onBorder[i] && !singular.empty() && singular[w.verts[i]]) inside.push_back(i);
  if (inside.size() == 1) {
    w.centre = inside[0];
  } else {
    double best = kInf;
    for (int i = 0; i < n; ++i) {
      if (w.onBorder[i]) continue;
      double d = w.lscm.row(i).squaredNorm();
      if (d < best) best = d, w.centre = i;
    }
  }
  if (w.centre < 0) return Status::infeasible("no vertex inside");
  // Initial split points: the feet of the perpendiculars from the centre in the polygon.
  const Vec2 X = w.lscm.row(w.centre).transpose();
  w.split.assign(nc, -1);
  for (int k = 0; k < nc; ++k) {
    Vec2 a = w.polygon[k], b = w.polygon[(k + 1) % nc];
    double t = (X - a).dot(b - a) / (b - a).squaredNorm();
    t = std::clamp(t, options.sideMargin, 1 - options.sideMargin);
    w.split[k] = nearestOnSide(w, k, t, options.sideMargin);
    if (w.split[k] < 0) return Status::infeasible("a side without a vertex inside it");
  }
  return Status::ok();
}

// Key of a side chain independent of its direction, and whether the chain is reversed in it.
std::vector<int> sideKey(const std::vector<int>& s, bool& reversed) {
  reversed =
      s.front() > s.back() || (s.front() == s.back() && s.size() > 1 && s[1] > s[s.size() - 2]);
  std::vector<int> k = s;
  if (reversed) std::reverse(k.begin(), k.end());
  return k;
}

// Sum of squared deviations from 90 degrees of the quad angles for centre x (local vertex) in
// the ARAP map.
double angleErrorAt(const Work& w, int x, double bound = kInf) {
  const int nc = static_cast<int>(w.sides.size());
  auto uv = [&](int local) { return Vec2(w.arap.row(local).transpose()); };
  const Vec2 X = uv(x);
  double e = 0;
  for (int k = 0; k < nc && e < bound; ++k) {
    const int km = (k + nc - 1) % nc;
    e += quadAngleError(uv(w.local.at(w.sides[k].front())), uv(w.local.at(w.sides[k][w.split[k]])),
                        X, uv(w.local.at(w.sides[km][w.split[km]])));
  }
  return e;
}

void updateCentre(Work& w) {
  double best = kInf;
  int arg = w.centre;
  for (int i = 0; i < static_cast<int>(w.verts.size()); ++i) {
    if (w.onBorder[i]) continue;
    double e = angleErrorAt(w, i, best);
    if (e < best) best = e, arg = i;
  }
  w.centre = arg;
  w.angleError = best;
}

// The work of each patch of patchIds that can be prepared; a failure line for each other one.
std::vector<Work> prepareWorks(const TriMesh& mesh, const std::vector<int>& edgeCut,
                               const LayoutTopology& topo, const std::vector<int>& patchIds,
                               const std::vector<char>& singular,
                               const QuadSubdivisionOptions& options,
                               std::vector<std::string>* failures) {
  std::vector<Work> works;
  for (int id : patchIds) {
    Work w;
    Status st = prepare(mesh, edgeCut, topo, id, singular, options, w);
    if (!st) {
      if (failures) failures->push_back("patch " + std::to_string(id) + ": " + st.message());
      continue;
    }
    w.ok = true;
    works.push_back(std::move(w));
  }
  return works;
}

// The sides shared by two patches being split (Fig. 10, centre), keyed independently of the
// direction in which each patch walks them.
struct SharedSides {
  std::vector<Work>& works;
  const QuadSubdivisionOptions& options;
  std::map<std::vector<int>, std::vector<std::pair<int, int>>> shared;

  SharedSides(std::vector<Work>& ws, const QuadSubdivisionOptions& o) : works(ws), options(o) {
    for (int i = 0; i < static_cast<int>(works.size()); ++i)
      for (int k = 0; k < static_cast<int>(works[i].sides.size()); ++k) {
        bool rev;
        shared[sideKey(works[i].sides[k], rev)].emplace_back(i, k);
      }
  }
  // The other (work, side) on side k of work i, or (-1, -1) if the side is not shared.
  std::pair<int, int> partnerOf(int i, int k) {
    bool rev;
    const auto& list = shared[sideKey(works[i].sides[k], rev)];
    for (auto [j, l] : list)
      if (j != i) return {j, l};
    return {-1, -1};
  }
  // Fraction along the side in the key's direction.
  double keyT(int i, int k, int idx) const {
    bool rev;
    sideKey(works[i].sides[k], rev);
    double t = works[i].sideT[k][idx];
    return rev ? 1 - t : t;
  }
  // The split index on side k of work i nearest the key fraction tKey.
  int idxOfKeyT(int i, int k, double tKey) const {
    bool rev;
    sideKey(works[i].sides[k], rev);
    return nearestOnSide(works[i], k, rev ? 1 - tKey : tKey, options.sideMargin);
  }
};

// Moves the two split points of each shared side to the mean of their key fractions (Fig. 10,
// centre).
void averageSharedSplits(SharedSides& sides) {
  std::vector<Work>& works = sides.works;
  for (int i = 0; i < static_cast<int>(works.size()); ++i)
    for (int k = 0; k < static_cast<int>(works[i].sides.size()); ++k) {
      auto [j, l] = sides.partnerOf(i, k);
      if (j < i) continue;  // each pair once (j = -1: not shared)
      double t = 0.5 * (sides.keyT(i, k, works[i].split[k]) + sides.keyT(j, l, works[j].split[l]));
      works[i].split[k] = sides.idxOfKeyT(i, k, t);
      works[j].split[l] = sides.idxOfKeyT(j, l, t);
    }
}

// Moves each split point to the side vertex closest to the centre (summed over both patches of
// a shared side when averaging), within the side margin if possible.
void updateSplits(SharedSides& sides) {
  std::vector<Work>& works = sides.works;
  const QuadSubdivisionOptions& options = sides.options;
  for (int i = 0; i < static_cast<int>(works.size()); ++i) {
    Work& w = works[i];
    for (int k = 0; k < static_cast<int>(w.sides.size()); ++k) {
      auto [j, l] = sides.partnerOf(i, k);
      const auto& side = w.sides[k];
      double best = kInf;
      int arg = w.split[k];
      for (int pass = 0; pass < 2 && best == kInf; ++pass)
        for (size_t s = 1; s + 1 < side.size(); ++s) {
          double t = w.sideT[k][s];
          if (pass == 0 && (t < options.sideMargin || t > 1 - options.sideMargin)) continue;
          double c = w.dist[w.local.at(side[s])];
          if (j >= 0 && options.averageSharedSides) c += works[j].dist[works[j].local.at(side[s])];
          // Ties (frequent on regular meshes) go to the smaller mesh vertex, so that the two
          // patches of a shared side, which walk it in opposite directions, agree.
          const bool tie = best < kInf && std::abs(c - best) <= 1e-12 * (1 + std::abs(best));
          if ((c < best && !tie) || (tie && side[s] < side[arg]))
            best = std::min(best, c), arg = static_cast<int>(s);
        }
      w.split[k] = arg;
    }
  }
}

// Alternates centre updates (least angle error) and split updates (Fig. 10, right) for
// options.rounds rounds and leaves every work in the best state seen.
void refineCentresAndSplits(SharedSides& sides) {
  std::vector<Work>& works = sides.works;
  // The rounds alternate two different criteria (angles for the centres, distances for the split
  // points), which can drift on symmetric patches: keep the best state seen (least total angle
  // error).
  auto snapshot = [&]() {
    std::vector<std::pair<int, std::vector<int>>> s;
    for (const Work& w : works) s.emplace_back(w.centre, w.split);
    return s;
  };
  auto totalError = [&]() {
    double e = 0;
    for (Work& w : works) e += (w.angleError = angleErrorAt(w, w.centre));
    return e;
  };
  double bestTotal = totalError();
  auto bestState = snapshot();
  for (int round = 0; round < std::max(1, sides.options.rounds); ++round) {
    for (Work& w : works) {
      updateCentre(w);
      // Geodesic distance from the centre, approximated in the (nearly isometric) ARAP map:
      // graph distances on a mesh have plateaus that make the closest side vertex arbitrary.
      w.dist.assign(w.verts.size(), 0.0);
      for (size_t i = 0; i < w.verts.size(); ++i)
        w.dist[i] = (w.arap.row(i) - w.arap.row(w.centre)).norm();
    }
    updateSplits(sides);
    for (Work& w : works) updateCentre(w);
    const double total = totalError();
    if (total < bestTotal) bestTotal = total, bestState = snapshot();
  }
  for (size_t i = 0; i < works.size(); ++i) {
    works[i].centre = bestState[i].first;
    works[i].split = bestState[i].second;
    works[i].angleError = angleErrorAt(works[i], works[i].centre);
  }
}

// Spokes: shortest edge paths that follow the straight segments centre -> split point of the
// patch's map (disjoint but for the centre in a convex map), each kept off the others; if
// that fails, plain shortest paths. Fills plan.splitVertex and plan.spokes; false if no attempt
// finds disjoint spokes.
bool planSpokes(const Work& w, PatchSplitPlan& plan) {
  const int nc = static_cast<int>(w.sides.size());
  double uvEdge = 0;
  int uvEdges = 0;
  for (size_t a = 0; a < w.adj.size(); ++a)
    for (const Neighbour& nb : w.adj[a])
      uvEdge += (w.arap.row(a) - w.arap.row(nb.to)).norm(), ++uvEdges;
  uvEdge = uvEdges ? uvEdge / uvEdges : 1.0;
  bool ok = false;
  for (int attempt = 0; attempt < 2 && !ok; ++attempt) {
    ok = true;
    plan.splitVertex.clear();
    plan.spokes.clear();
    std::vector<char> used(w.verts.size(), 0);
    for (int k = 0; k < nc && ok; ++k) {
      const int target = w.local.at(w.sides[k][w.split[k]]);
      plan.splitVertex.push_back(w.verts[target]);
      const Vec2 A = w.arap.row(w.centre).transpose(), B = w.arap.row(target).transpose();
      std::function<double(int, int, double)> guided = [&](int a, int b, double len) {
        const Vec2 m = 0.5 * (w.arap.row(a) + w.arap.row(b)).transpose();
        const Vec2 d = B - A;
        const double t =
            d.squaredNorm() > 0 ? std::clamp((m - A).dot(d) / d.squaredNorm(), 0.0, 1.0) : 0.0;
        const double off = (A + t * d - m).norm() / uvEdge;
        return len * (1 + kSpokeOffLineWeight * off * off);
      };
      std::vector<int> parent;
      auto d =
          distances(w, w.centre, true, &parent, &used, target, attempt == 0 ? &guided : nullptr);
      if (d[target] == kInf) {
        ok = false;
        break;
      }
      std::vector<int> chain;
      for (int v = target; v >= 0; v = parent[v]) chain.push_back(v);
      std::reverse(chain.begin(), chain.end());
      for (size_t q = 1; q + 1 < chain.size(); ++q) used[chain[q]] = 1;
      std::vector<int> spoke;
      for (int v : chain) spoke.push_back(w.verts[v]);
      plan.spokes.push_back(std::move(spoke));
    }
  }
  return ok;
}

}  // namespace

std::vector<PatchSplitPlan> planQuadSubdivision(
    const TriMesh& mesh, const std::vector<int>& edgeCut, const LayoutTopology& topo,
    const std::vector<int>& patchIds, const std::vector<char>& singular,
    const QuadSubdivisionOptions& options, std::vector<std::string>* failures) {
  std::vector<Work> works =
      prepareWorks(mesh, edgeCut, topo, patchIds, singular, options, failures);
  // Sides shared by two patches being split.
  SharedSides sides(works, options);
  if (options.averageSharedSides) averageSharedSplits(sides);
  refineCentresAndSplits(sides);

  std::vector<PatchSplitPlan> plans;
  for (Work& w : works) {
    PatchSplitPlan plan;
    plan.patch = w.patch;
    plan.centre = w.verts[w.centre];
    plan.cornerNodes = w.cornerNodes;
    plan.angleError = w.angleError;
    if (!planSpokes(w, plan)) {
      if (failures)
        failures->push_back("patch " + std::to_string(w.patch) + ": no disjoint spokes");
      continue;
    }
    plans.push_back(std::move(plan));
  }
  return plans;
}

void cutSpokes(const TriMesh& mesh, const PatchSplitPlan& plan, int pathId,
               std::vector<int>& edgeCut) {
  for (const auto& spoke : plan.spokes)
    for (size_t i = 0; i + 1 < spoke.size(); ++i) {
      auto h = mesh.find_halfedge(OpenMesh::VertexHandle(spoke[i]),
                                  OpenMesh::VertexHandle(spoke[i + 1]));
      ROTPATCH_ASSERT(h.is_valid(), "spoke vertices are adjacent");
      edgeCut[mesh.edge_handle(h).idx()] = pathId;
    }
}

Result<std::vector<QuadRegion>> subQuadRegions(
    const TriMesh& mesh, const std::vector<int>& edgeCut, const std::vector<char>& surfaceCorners,
    const LayoutTopology& topo, const PatchSplitPlan& plan,
    std::vector<std::array<std::vector<int>, 4>>* meshSides) {
  if (meshSides) meshSides->clear();
  std::vector<int> cuts = edgeCut;
  int id = 0;
  for (int c : cuts) id = std::max(id, c + 1);
  cutSpokes(mesh, plan, id, cuts);
  LayoutTopology sub = extractPatches(mesh, cuts, surfaceCorners, {}, topo.lineOf);
  const PatchTopology& p = topo.patches[plan.patch];
  const int nc = static_cast<int>(plan.cornerNodes.size());
  std::vector<QuadRegion> out;
  std::vector<char> usedPatch(sub.patches.size(), 0);
  for (int k = 0; k < nc; ++k) {
    const int corner = p.nodes[plan.cornerNodes[k]].vertex;
    const int want[4] = {corner, plan.splitVertex[k], plan.centre,
                         plan.splitVertex[(k + nc - 1) % nc]};
    // The sub-patch of this patch with the corner on its loop.
    int found = -1;
    for (int f : p.faces) {
      int sp = sub.facePatch[f];
      if (usedPatch[sp]) continue;
      const auto& lp = sub.patches[sp].loop;
      if (std::find(lp.begin(), lp.end(), corner) != lp.end()) {
        found = sp;
        break;
      }
    }
    if (found < 0) return Status::infeasible("quad subdivision: no sub-patch at a corner");
    usedPatch[found] = 1;
    const PatchTopology& q = sub.patches[found];
    if (!q.properDisk) return Status::infeasible("quad subdivision: a sub-patch is not a disk");
    std::array<int, 4> nodes{};
    for (int a = 0; a < 4; ++a) {
      nodes[a] = -1;
      for (int m = 0; m < static_cast<int>(q.nodes.size()); ++m)
        if (q.nodes[m].vertex == want[a]) nodes[a] = m;
      if (nodes[a] < 0) return Status::infeasible("quad subdivision: a sub-patch misses a corner");
    }
    // The four must follow each other around the loop.
    int turns = 0;
    for (int a = 0; a < 4; ++a) turns += nodes[(a + 1) % 4] < nodes[a];
    if (turns != 1) return Status::infeasible("quad subdivision: spokes out of order");
    out.push_back(toQuadRegion(mesh, q, nodes));
    if (meshSides) {
      std::array<std::vector<int>, 4> ms;
      const int L = static_cast<int>(q.loop.size());
      for (int a = 0; a < 4; ++a) {
        int i = q.nodes[nodes[a]].loopIndex;
        const int b = q.nodes[nodes[(a + 1) % 4]].loopIndex;
        ms[a].push_back(q.loop[i]);
        do {
          i = (i + 1) % L;
          ms[a].push_back(q.loop[i]);
        } while (i != b);
      }
      meshSides->push_back(std::move(ms));
    }
  }
  // Every face of the patch is in one of the sub-quads.
  size_t faces = 0;
  for (const auto& r : out) faces += r.faces.rows();
  if (faces != p.faces.size())
    return Status::infeasible("quad subdivision: spokes do not cut the patch into quads");
  return out;
}

}  // namespace rotpatch::geometry
