#include "geometry/meshing/post_process.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <set>

#include "geometry/core/mesh_connectivity.h"
#include "geometry/core/union_find.h"
#include "geometry/meshing/laplacian_smoothing.h"

namespace rotpatch::geometry {

int QuadMesh::numTransitionFaces() const {
  return static_cast<int>(std::count(faceFixed.begin(), faceFixed.end(), 0));
}

int QuadMesh::numFixedRows() const {
  std::set<std::pair<int, int>> rows;
  for (size_t f = 0; f < faces.size(); ++f)
    if (faceFixed[f]) rows.insert({facePatch[f], faceRow[f]});
  return static_cast<int>(rows.size());
}

int foldedEdges(const QuadMesh& mesh) {
  auto normal = [&](int f) -> Vec3 {
    const auto& q = mesh.faces[f];
    const Vec3 a = mesh.vertices.row(q[2]) - mesh.vertices.row(q[0]);
    const Vec3 b = mesh.vertices.row(q[3]) - mesh.vertices.row(q[1]);
    return a.cross(b);
  };
  const auto edgeFaces = edgeFaceMap(mesh.faces);
  int n = 0;
  for (const auto& [e, fs] : edgeFaces)
    if (fs.size() == 2 && normal(fs[0]).dot(normal(fs[1])) < 0) ++n;
  return n;
}

std::vector<std::array<int, 2>> seamEdges(const QuadMesh& mesh) {
  const auto edgeFaces = edgeFaceMap(mesh.faces);
  std::vector<std::array<int, 2>> out;
  for (const auto& [e, fs] : edgeFaces)
    if (fs.size() == 2 && mesh.facePatch[fs[0]] != mesh.facePatch[fs[1]])
      out.push_back({e.first, e.second});
  return out;
}

int growthRounds(int maxIterations, int numFaces) {
  if (maxIterations > 0) return maxIterations;
  return static_cast<int>(std::ceil(30.0 * std::sqrt(std::max(1.0, numFaces / 3500.0))));
}

namespace {

// The mesh being post-processed and what the steps share about it.
struct Merged {
  QuadMesh qm;
  /// Per mesh vertex: the (patch, grid index) pairs merged into it.
  std::vector<std::vector<std::pair<int, int>>> members;
  double tol = 0.0;                          ///< the merge tolerance in the mesh's units
  std::vector<std::vector<int>> ring;        ///< per vertex: its neighbours along edges
  std::vector<std::vector<int>> umbrellaNb;  ///< per vertex: its umbrella (boundary: along it)
  std::vector<int> faceCount;                ///< per vertex: the faces around it
  std::vector<std::vector<int>> vertexFaces;

  int numVertices() const { return static_cast<int>(members.size()); }
};

// Step 1: the tessellations' vertices identified through the contacts (union-find) and
// compacted in patch and grid order (deterministic); each merged vertex at the average of its
// counterparts, or, on a closed seam, at its first patch's position; the faces of every grid.
Status mergeTessellations(const PatchAssembly& as, const SideCounts& counts,
                          const std::vector<PatchGrid>& grids, const PostProcessOptions& options,
                          Merged& m) {
  const int np = as.numPatches();
  std::vector<int> offset(np + 1, 0);
  for (int p = 0; p < np; ++p) offset[p + 1] = offset[p] + static_cast<int>(grids[p].points.rows());
  const int total = offset[np];
  UnionFind uf(total);
  // Where each contact's pieces sit in the side partitions.
  const int nc = static_cast<int>(as.contacts.size());
  const auto where = counts.contactEntries(nc);
  for (int c = 0; c < nc; ++c) {
    const SideContact& ct = as.contacts[c];
    const auto [pa, ka, ea] = where[c][0];
    const auto [pb, kb, eb] = where[c][1];
    const int n = counts.count[pa][ka][ea];
    ROTPATCH_ASSERT(n == counts.count[pb][kb][eb], "the two pieces of a contact share a count");
    const int sa = counts.entryStart(pa, ka, ea), sb = counts.entryStart(pb, kb, eb);
    for (int k = 0; k <= n; ++k) {
      int ia = ct.a.t0 <= ct.a.t1 ? sa + k : sa + n - k;
      int ib = ct.b.t0 <= ct.b.t1 ? sb + k : sb + n - k;
      uf.unite(offset[pa] + grids[pa].sideIndex(ka, ia), offset[pb] + grids[pb].sideIndex(kb, ib));
    }
  }
  QuadMesh& qm = m.qm;
  auto& members = m.members;
  std::vector<int> idOfRoot(total, -1);
  qm.gridVertex.resize(np);
  for (int p = 0; p < np; ++p) {
    qm.gridVertex[p].resize(grids[p].points.rows());
    for (int i = 0; i < grids[p].points.rows(); ++i) {
      int r = uf.find(offset[p] + i);
      if (idOfRoot[r] < 0) {
        idOfRoot[r] = static_cast<int>(members.size());
        members.emplace_back();
      }
      qm.gridVertex[p][i] = idOfRoot[r];
      members[idOfRoot[r]].emplace_back(p, i);
    }
  }
  const int nv = m.numVertices();
  qm.vertices.resize(nv, 3);
  qm.vertexMerged.assign(nv, 0);
  qm.vertexMoved.assign(nv, 0);
  Eigen::AlignedBox3d box;
  for (int p = 0; p < np; ++p)
    for (int i = 0; i < grids[p].points.rows(); ++i) box.extend(grids[p].points.row(i).transpose());
  const double diag = box.diagonal().norm();
  m.tol = options.mergeTolerance * diag;
  std::vector<double> moved(nv, 0.0);
  for (int v = 0; v < nv; ++v) {
    Vec3 avg = Vec3::Zero();
    for (auto [p, i] : members[v]) avg += grids[p].points.row(i).transpose();
    avg /= static_cast<double>(members[v].size());
    // An unmerged vertex keeps its exact tessellation position.
    if (members[v].size() == 1)
      avg = grids[members[v][0].first].points.row(members[v][0].second).transpose();
    for (auto [p, i] : members[v])
      moved[v] = std::max(moved[v], (grids[p].points.row(i).transpose() - avg).norm());
    qm.vertices.row(v) = avg.transpose();
    qm.vertexMerged[v] = members[v].size() > 1;
    qm.vertexMoved[v] = moved[v] > m.tol;
    // A closed seam keeps the position of its first patch (exact for that patch's faces).
    if (qm.vertexMerged[v] && !qm.vertexMoved[v])
      qm.vertices.row(v) = grids[members[v][0].first].points.row(members[v][0].second);
  }
  for (int p = 0; p < np; ++p) {
    const PatchGrid& g = grids[p];
    for (int j = 0; j < g.nv; ++j)
      for (int i = 0; i < g.nu; ++i) {
        std::array<int, 4> f = {
            qm.gridVertex[p][g.index(i, j)], qm.gridVertex[p][g.index(i + 1, j)],
            qm.gridVertex[p][g.index(i + 1, j + 1)], qm.gridVertex[p][g.index(i, j + 1)]};
        std::set<int> distinct(f.begin(), f.end());
        if (distinct.size() != 4)
          return Status::internal("post-processing: merging collapsed face (" + std::to_string(i) +
                                  ", " + std::to_string(j) + ") of patch " + std::to_string(p));
        qm.faces.push_back(f);
        qm.facePatch.push_back(p);
        qm.faceRow.push_back(j);
        qm.faceColumn.push_back(i);
      }
  }
  return Status::ok();
}

// The merged mesh's adjacency: rings, umbrellas (along the boundary on the boundary), boundary
// flags, faces per vertex; fails (kInternal) unless the mesh is an oriented 2-manifold.
Status buildAdjacency(Merged& m) {
  QuadMesh& qm = m.qm;
  const int nv = m.numVertices();
  // Edges: each used by at most two faces, in opposite directions.
  std::set<std::pair<int, int>> directed;
  for (const auto& f : qm.faces)
    for (int k = 0; k < 4; ++k)
      if (!directed.insert({f[k], f[(k + 1) % 4]}).second)
        return Status::internal("post-processing: the merged mesh is not consistently oriented");
  m.ring.assign(nv, {});
  std::vector<std::vector<int>> boundaryNb(nv);
  for (const auto& [e, fs] : edgeFaceMap(qm.faces)) {
    const size_t n = fs.size();
    if (n > 2) return Status::internal("post-processing: the merged mesh has a non-manifold edge");
    m.ring[e.first].push_back(e.second);
    m.ring[e.second].push_back(e.first);
    if (n == 1) {
      boundaryNb[e.first].push_back(e.second);
      boundaryNb[e.second].push_back(e.first);
    }
  }
  m.faceCount.assign(nv, 0);
  for (const auto& f : qm.faces)
    for (int v : f) ++m.faceCount[v];
  qm.vertexBoundary.assign(nv, 0);
  m.umbrellaNb.assign(nv, {});
  for (int v = 0; v < nv; ++v) {
    if (!boundaryNb[v].empty()) {
      if (boundaryNb[v].size() != 2)
        return Status::internal("post-processing: the merged mesh has a non-manifold vertex");
      qm.vertexBoundary[v] = 1;
      m.umbrellaNb[v] = boundaryNb[v];
    } else {
      m.umbrellaNb[v] = m.ring[v];
    }
  }
  m.vertexFaces.assign(nv, {});
  for (size_t f = 0; f < qm.faces.size(); ++f)
    for (int v : qm.faces[f]) m.vertexFaces[v].push_back(static_cast<int>(f));
  return Status::ok();
}

// The mirror partner of every vertex (grid (i, j) of p <-> (nu - i, j) of its mirror image);
// empty without symmetry.
std::vector<int> mirrorPartners(const PatchAssembly& as, const std::vector<PatchGrid>& grids,
                                const Merged& m) {
  std::vector<int> mirrorVertex;
  if (!as.symmetry.enabled) return mirrorVertex;
  mirrorVertex.assign(m.numVertices(), -1);
  for (int p = 0; p < as.numPatches(); ++p) {
    const int q = as.symmetry.mirrorOf[p];
    const PatchGrid& g = grids[p];
    for (int j = 0; j <= g.nv; ++j)
      for (int i = 0; i <= g.nu; ++i)
        mirrorVertex[m.qm.gridVertex[p][g.index(i, j)]] =
            m.qm.gridVertex[q][grids[q].index(g.nu - i, j)];
  }
  return mirrorVertex;
}

// Boundary preservation at the surface's corners (an addition to Section 4.1): a patch corner
// on a corner of the surface goes to its target there, the design's corner (the optimisation's
// boundary weight alone leaves it off the corner; see docs/design.md, meshing), so that the
// smoothing blends the move in. Returns the corners moved.
std::vector<int> pinSurfaceCorners(const PatchAssembly& as, const std::vector<PatchGrid>& grids,
                                   const PostProcessOptions& options, Merged& m) {
  std::vector<int> pinned;
  if (!options.preserveBoundary || !options.closestOnBoundary || as.targets.size() != grids.size())
    return pinned;
  QuadMesh& qm = m.qm;
  for (int p = 0; p < as.numPatches(); ++p) {
    const PatchGrid& g = grids[p];
    const std::array<int, 4> corner = {g.index(0, 0), g.index(g.nu, 0), g.index(g.nu, g.nv),
                                       g.index(0, g.nv)};  // corner k starts side k
    for (int k = 0; k < 4; ++k) {
      const int v = qm.gridVertex[p][corner[k]];
      if (m.faceCount[v] != 1 || !qm.vertexBoundary[v]) continue;
      const Vec3 target = as.targets[p].corners[k];
      if ((qm.vertices.row(v).transpose() - target).norm() <= m.tol) continue;
      qm.vertices.row(v) = target.transpose();
      qm.vertexMoved[v] = 1;
      pinned.push_back(v);
    }
  }
  return pinned;
}

// The smoothness test of Step 3 (see PostProcessOptions::deltaS): for an unmerged vertex, how
// far its distance vector to its neighbours' average moved from its own tessellation's (as a
// whole, or split into its normal and tangential parts: GrowthTest); for a seam vertex, the
// normal part of that vector beyond what its unmerged neighbours have.
class SmoothnessTest {
 public:
  SmoothnessTest(const Merged& m, const std::vector<PatchGrid>& grids, double deltaS,
                 GrowthTest test, double tangentialFactor)
      : m_(m), deltaS_(deltaS), test_(test), tangentialFactor_(tangentialFactor) {
    const int nv = m.numVertices();
    // An unmerged vertex has all its neighbours in its own patch: its umbrella vector there.
    ownUmbrella_.assign(nv, Vec3::Zero());
    ownEdge_.assign(nv, 1.0);
    for (int v = 0; v < nv; ++v) {
      if (m.members[v].size() != 1 || m.umbrellaNb[v].empty()) continue;
      const int p = m.members[v][0].first;
      auto inPatch = [&](int w) -> Vec3 {
        for (auto [pp, ii] : m.members[w])
          if (pp == p) return grids[p].points.row(ii).transpose();
        ROTPATCH_ASSERT(false, "a neighbour of an unmerged vertex lies in its patch");
        return Vec3::Zero();
      };
      const Vec3 x = inPatch(v);
      Vec3 sum = Vec3::Zero();
      double e = 0.0;
      for (int w : m.umbrellaNb[v]) {
        sum += inPatch(w);
        e += (inPatch(w) - x).norm();
      }
      ownUmbrella_[v] = sum / static_cast<double>(m.umbrellaNb[v].size()) - x;
      ownEdge_[v] = e / static_cast<double>(m.umbrellaNb[v].size());
    }
    // A merged vertex is compared with the unmerged vertices around it.
    seamReference_.assign(nv, 0.0);
    for (int v = 0; v < nv; ++v) {
      if (m.members[v].size() == 1) continue;
      for (int w : m.ring[v])
        if (m.members[w].size() == 1 && ownEdge_[w] > 0)
          seamReference_[v] =
              std::max(seamReference_[v], std::abs(ownUmbrella_[w].norm()) / ownEdge_[w]);
    }
  }

  /// Whether vertex v fails delta_s at the mesh's current positions.
  bool fails(int v) const {
    if (m_.members[v].size() == 1) {
      if (m_.umbrellaNb[v].empty() || !(ownEdge_[v] > 0)) return false;
      const Vec3 d = umbrella(m_.umbrellaNb, m_.qm.vertices, v) - ownUmbrella_[v];
      if (test_ == GrowthTest::kNormal && !m_.qm.vertexBoundary[v]) {
        const Vec3 n = normal(v);
        const double dn = d.dot(n);
        return std::abs(dn) / ownEdge_[v] > deltaS_ ||
               (d - dn * n).norm() / ownEdge_[v] > tangentialFactor_ * deltaS_;
      }
      return d.norm() / ownEdge_[v] > deltaS_;
    }
    return roughness(v) - seamReference_[v] > deltaS_;
  }

 private:
  // Roughness of a vertex: the part of its umbrella vector that is not a spacing change, i.e.
  // its component along the vertex normal (inside) or across the boundary curve (on the
  // boundary), over the mean length of its umbrella edges.
  double roughness(int v) const {
    const auto& nb = m_.umbrellaNb[v];
    if (nb.empty()) return 0.0;
    auto pos = [&](int w) -> Vec3 { return m_.qm.vertices.row(w).transpose(); };
    Vec3 mean = Vec3::Zero();
    double e = 0.0;
    const Vec3 x = pos(v);
    for (int w : nb) {
      mean += pos(w);
      e += (pos(w) - x).norm();
    }
    mean /= static_cast<double>(nb.size());
    e /= static_cast<double>(nb.size());
    if (!(e > 0)) return 0.0;
    Vec3 U = mean - x;
    if (m_.qm.vertexBoundary[v]) {
      Vec3 t = pos(nb[1]) - pos(nb[0]);
      if (t.norm() > 0) t.normalize();
      return (U - U.dot(t) * t).norm() / e;
    }
    return std::abs(U.dot(normal(v))) / e;
  }

  // The unit normal at vertex v: the sum of its faces' diagonal cross products.
  Vec3 normal(int v) const {
    auto pos = [&](int w) -> Vec3 { return m_.qm.vertices.row(w).transpose(); };
    Vec3 n = Vec3::Zero();
    for (int f : m_.vertexFaces[v]) {
      const auto& q = m_.qm.faces[f];
      n += (pos(q[2]) - pos(q[0])).cross(pos(q[3]) - pos(q[1]));
    }
    if (n.norm() > 0) n.normalize();
    return n;
  }

  const Merged& m_;
  double deltaS_;
  GrowthTest test_;
  double tangentialFactor_;
  std::vector<Vec3> ownUmbrella_;
  std::vector<double> ownEdge_;
  std::vector<double> seamReference_;
};

// The closeness of the smoothing (SmoothingCloseness): to the design, to its boundary curve
// with boundary preservation, both made mirror-equivariant with symmetry.
SmoothingCloseness smoothingCloseness(const PatchAssembly& as, const PostProcessOptions& options,
                                      const QuadMesh& qm) {
  SmoothingCloseness closeness;
  closeness.closest = options.closest;
  closeness.lambda = options.closeness;
  closeness.rounds = options.closenessRounds;
  if (options.preserveBoundary && options.closestOnBoundary) {
    closeness.onBoundary = qm.vertexBoundary;
    closeness.closestOnBoundary = options.closestOnBoundary;
    closeness.boundaryLambda = options.boundaryCloseness;
  }
  if (as.symmetry.enabled) {
    // The mean of the design's closest point and its mirror image's: mirror-equivariant, so the
    // smoothing keeps the mesh symmetric on a design that is symmetric only to its tolerance.
    const Vec3 o = as.symmetry.planePoint, nrm = as.symmetry.planeNormal.normalized();
    auto reflect = [o, nrm](const Vec3& x) { return Vec3(x - 2.0 * (x - o).dot(nrm) * nrm); };
    auto symmetric =
        [reflect](std::function<Vec3(const Vec3&)> f) -> std::function<Vec3(const Vec3&)> {
      if (!f) return f;
      return [reflect, f](const Vec3& x) { return Vec3(0.5 * (f(x) + reflect(f(reflect(x))))); };
    };
    closeness.closest = symmetric(closeness.closest);
    closeness.closestOnBoundary = symmetric(closeness.closestOnBoundary);
  }
  return closeness;
}

// The bookkeeping of the growth rounds (Steps 3-4): the free vertices in ascending order, the
// window of a round (the free vertices within `window` rings of those it freed, through the free
// region: beyond it the new constraint's effect on the smoothing has decayed, see
// PostProcessOptions::solveWindow), and the vertices whose test a round's solve can change.
class GrowthRounds {
 public:
  GrowthRounds(const Merged& m, const std::vector<char>& free, int window)
      : m_(m),
        free_(free),
        window_(window),
        depth_(m.numVertices(), -1),
        mark_(m.numVertices(), 0) {}

  bool windowed() const { return window_ > 0; }

  std::vector<int> freeVertices() const {
    std::vector<int> list;
    for (int v = 0; v < m_.numVertices(); ++v)
      if (free_[v]) list.push_back(v);
    return list;
  }

  /// The free vertices within window_ rings of `seeds` (free), walking through free vertices.
  std::vector<int> window(const std::vector<int>& seeds) {
    std::vector<int> out;
    for (int v : seeds)
      if (free_[v] && depth_[v] < 0) {
        depth_[v] = 0;
        out.push_back(v);
      }
    for (size_t k = 0; k < out.size(); ++k) {
      const int v = out[k];
      if (depth_[v] >= window_) continue;
      for (int w : m_.ring[v])
        if (free_[w] && depth_[w] < 0) {
          depth_[w] = depth_[v] + 1;
          out.push_back(w);
        }
    }
    for (int v : out) depth_[v] = -1;
    std::sort(out.begin(), out.end());
    return out;
  }

  /// The vertices that share a face with one of `moved`: those whose delta_s test reads a
  /// moved position (SmoothnessTest reads the umbrella and the faces around a vertex).
  std::vector<int> touching(const std::vector<int>& moved) {
    std::vector<int> out;
    for (int v : moved)
      for (int f : m_.vertexFaces[v])
        for (int w : m_.qm.faces[f])
          if (!mark_[w]) {
            mark_[w] = 1;
            out.push_back(w);
          }
    for (int v : out) mark_[v] = 0;
    std::sort(out.begin(), out.end());
    return out;
  }

 private:
  const Merged& m_;
  const std::vector<char>& free_;
  int window_;
  std::vector<int> depth_;
  std::vector<char> mark_;
};

}  // namespace

Result<QuadMesh> postProcess(const PatchAssembly& as, const SideCounts& counts,
                             const std::vector<PatchGrid>& grids,
                             const PostProcessOptions& options) {
  ROTPATCH_ASSERT(static_cast<int>(grids.size()) == as.numPatches(), "one grid per patch");
  Merged m;
  ROTPATCH_RETURN_IF_ERROR(mergeTessellations(as, counts, grids, options, m));
  ROTPATCH_RETURN_IF_ERROR(buildAdjacency(m));
  QuadMesh& qm = m.qm;
  const int nv = m.numVertices();
  const std::vector<int> mirrorVertex = mirrorPartners(as, grids, m);
  auto mayFree = [&](int v) {
    if (m.faceCount[v] == 1 && qm.vertexBoundary[v]) return false;  // a corner of the surface
    if (options.preserveBoundary && qm.vertexBoundary[v] && !options.closestOnBoundary)
      return false;
    return true;
  };
  const std::vector<int> pinnedCorners = pinSurfaceCorners(as, grids, options, m);
  const SmoothnessTest smoothness(m, grids, options.deltaS, options.growthTest,
                                  options.tangentialFactor);
  qm.growthTest = options.growthTest;
  qm.vertexFree.assign(nv, 0);
  auto setFree = [&](int v) {
    qm.vertexFree[v] = 1;
    if (!mirrorVertex.empty() && mirrorVertex[v] >= 0 && mayFree(mirrorVertex[v]))
      qm.vertexFree[mirrorVertex[v]] = 1;
  };
  // The first transition region: the merged vertices that moved or are not smooth, and the
  // neighbours of the corners pinned.
  {
    std::vector<int> init;
    for (int v = 0; v < nv; ++v)
      if (qm.vertexMerged[v] && mayFree(v) && (qm.vertexMoved[v] || smoothness.fails(v)))
        init.push_back(v);
    for (int v : pinnedCorners)
      for (int w : m.ring[v])
        if (mayFree(w)) init.push_back(w);
    for (int v : init) setFree(v);
  }
  ThirdOrderSmoother smoother(m.umbrellaNb, smoothingCloseness(as, options, qm));
  GrowthRounds rounds(m, qm.vertexFree, options.solveWindow);
  auto nextToFree = [&](int v) {
    for (int w : m.ring[v])
      if (qm.vertexFree[w]) return true;
    return false;
  };
  // The fixed vertices next to the free region that fail delta_s, among `candidates`.
  auto failing = [&](const std::vector<int>& candidates) {
    std::vector<int> grow;
    for (int v : candidates)
      if (!qm.vertexFree[v] && mayFree(v) && nextToFree(v) && smoothness.fails(v))
        grow.push_back(v);
    return grow;
  };
  std::vector<int> allVertices(nv);
  std::iota(allVertices.begin(), allVertices.end(), 0);
  // Steps 2-4: smooth the free vertices, free the fixed neighbours that fail delta_s, repeat.
  // A round after the first solves only near the vertices it freed (GrowthRounds) and tests
  // only the vertices next to those it moved; once no vertex fails, the whole free region is
  // solved and every vertex tested again, so the result is the full solve of the final region.
  const int maxIterations = growthRounds(options.maxIterations, static_cast<int>(qm.faces.size()));
  std::vector<int> freed;
  for (int it = 0;; ++it) {
    options.progress.report(std::min(1.0, static_cast<double>(it) / std::max(1, maxIterations)));
    ROTPATCH_RETURN_IF_ERROR(options.progress.check());
    bool whole = it == 0 || !rounds.windowed();
    std::vector<int> grow;
    if (whole) {
      ROTPATCH_RETURN_IF_ERROR(smoother.solve(rounds.freeVertices(), qm.vertices));
      grow = failing(allVertices);
    } else {
      const std::vector<int> window = rounds.window(freed);
      ROTPATCH_RETURN_IF_ERROR(smoother.solve(window, qm.vertices));
      grow = failing(rounds.touching(window));
      if (grow.empty()) {
        whole = true;
        ROTPATCH_RETURN_IF_ERROR(smoother.solve(rounds.freeVertices(), qm.vertices));
        grow = failing(allVertices);
      }
    }
    qm.iterations = it;
    if (grow.empty()) {
      qm.converged = true;
      break;
    }
    if (it >= maxIterations) {
      if (!whole) ROTPATCH_RETURN_IF_ERROR(smoother.solve(rounds.freeVertices(), qm.vertices));
      break;
    }
    freed.clear();
    for (int v : grow) {
      const int w = mirrorVertex.empty() ? -1 : mirrorVertex[v];
      if (!qm.vertexFree[v]) freed.push_back(v);
      if (w >= 0 && !qm.vertexFree[w] && mayFree(w)) freed.push_back(w);
      setFree(v);
    }
  }
  qm.faceFixed.assign(qm.faces.size(), 1);
  for (size_t f = 0; f < qm.faces.size(); ++f)
    for (int v : qm.faces[f])
      if (qm.vertexFree[v] || qm.vertexMoved[v]) qm.faceFixed[f] = 0;
  return std::move(m.qm);
}

}  // namespace rotpatch::geometry
