#include "geometry/segmentation/patch_assessment.h"

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <cmath>
#include <limits>

namespace rotpatch::geometry {

// Faces per corner above which a patch that cannot be split into quads is not "too small".
constexpr int kRoomyFacesPerCorner = 64;

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
// Taubin's lambda and mu of taubinSmooth: |mu| a little above lambda, so that a pair of steps
// removes the zigzag without shrinking the polyline.
constexpr double kTaubinLambda = 0.5;
constexpr double kTaubinMu = -0.53;
}  // namespace

double quadDeltaB(const QuadRegion& region, const PatchFitOptions& options, PatchFit* fit,
                  std::string* why) {
  auto r = fitPatch(region, options);
  if (!r) {
    if (why) *why = r.status().message();
    return kInf;
  }
  if (fit) *fit = r.value();
  return std::isfinite(r->deltaB) ? r->deltaB : kInf;
}

void taubinSmooth(std::vector<Vec3>& x, int iterations, const std::vector<Vec3>& normals) {
  const size_t n = x.size();
  if (n < 3) return;
  std::vector<Vec3> y(n);
  for (int it = 0; it < iterations; ++it)
    for (double step : {kTaubinLambda, kTaubinMu}) {
      y = x;
      for (size_t i = 1; i + 1 < n; ++i) {
        Vec3 d = step * (0.5 * (x[i - 1] + x[i + 1]) - x[i]);
        if (!normals.empty()) {
          // Only across the side within the surface (the zigzag), not along the normal (the
          // surface's own shape) nor along the side.
          const Vec3 t = (x[i + 1] - x[i - 1]).normalized();
          Vec3 b = normals[i].cross(t);
          const double bl = b.norm();
          d = bl > 0 ? Vec3((d.dot(b) / (bl * bl)) * b) : Vec3::Zero();
        }
        y[i] = x[i] + d;
      }
      x.swap(y);
    }
}

void smoothRegionSides(QuadRegion& region, int iterations, const std::array<bool, 4>& smooth) {
  // Area-weighted vertex normals of the region.
  std::vector<Vec3> vn(region.vertices.rows(), Vec3::Zero());
  for (int f = 0; f < region.faces.rows(); ++f) {
    const Vec3 a = region.vertices.row(region.faces(f, 0)),
               b = region.vertices.row(region.faces(f, 1)),
               c = region.vertices.row(region.faces(f, 2));
    const Vec3 n = (b - a).cross(c - a);
    for (int k = 0; k < 3; ++k) vn[region.faces(f, k)] += n;
  }
  for (auto& n : vn)
    if (n.norm() > 0) n.normalize();
  for (int k = 0; k < 4; ++k) {
    if (!smooth[k]) continue;
    const auto& side = region.sides[k];
    std::vector<Vec3> x, normals;
    for (int v : side) {
      x.push_back(region.vertices.row(v).transpose());
      normals.push_back(vn[v]);
    }
    taubinSmooth(x, iterations, normals);
    for (size_t i = 1; i + 1 < side.size(); ++i) region.vertices.row(side[i]) = x[i].transpose();
  }
}

size_t PatchAssessor::KeyHash::operator()(const std::vector<int>& k) const {
  uint64_t h = 1469598103934665603ULL;
  for (int x : k) {
    h ^= static_cast<uint64_t>(static_cast<uint32_t>(x));
    h *= 1099511628211ULL;
  }
  return static_cast<size_t>(h);
}

PatchAssessor::PatchAssessor(const TriMesh& mesh, std::vector<char> surfaceCorners,
                             std::vector<char> singular, const AssessmentOptions& options)
    : mesh_(mesh),
      surfaceCorners_(std::move(surfaceCorners)),
      singular_(std::move(singular)),
      options_(options) {}

std::vector<int> PatchAssessor::key(const PatchTopology& p) {
  std::vector<int> k = p.faces;
  k.push_back(-1);
  for (int c : p.corners) k.push_back(p.nodes[c].vertex);
  return k;
}

namespace {
// Sides of a patch that are not on the mesh boundary (traced paths, to be smoothed).
std::array<bool, 4> innerSides(const TriMesh& mesh, const std::array<std::vector<int>, 4>& sides) {
  std::array<bool, 4> inner{};
  for (int k = 0; k < 4; ++k) {
    inner[k] = true;
    if (sides[k].size() < 2) continue;
    auto h = mesh.find_halfedge(OpenMesh::VertexHandle(sides[k][0]),
                                OpenMesh::VertexHandle(sides[k][1]));
    inner[k] = !(h.is_valid() && mesh.is_boundary(mesh.edge_handle(h)));
  }
  return inner;
}
}  // namespace

PatchAssessment PatchAssessor::compute(const std::vector<int>& edgeCut, const LayoutTopology& topo,
                                       int id) const {
  const PatchTopology& p = topo.patches[id];
  PatchAssessment a;
  a.deltaB = kInf;
  if (static_cast<int>(p.faces.size()) < options_.minFaces) {
    a.why = "too small";
    a.tooSmall = true;
    return a;
  }
  if (!p.properDisk) {
    a.why = "not a disk";
    return a;
  }
  if (p.isQuad) {
    a.quad = true;
    a.subQuads = 1;
    QuadRegion region = toQuadRegion(mesh_, p);
    auto sides = p.sides();
    smoothRegionSides(region, options_.sideSmoothing,
                      innerSides(mesh_, {sides[0], sides[1], sides[2], sides[3]}));
    a.deltaB = quadDeltaB(region, options_.fit, &a.fit, &a.why);
    a.pass = a.deltaB <= options_.epsS;
    return a;
  }
  std::vector<std::string> failures;
  auto plans =
      planQuadSubdivision(mesh_, edgeCut, topo, {id}, singular_, options_.virtualSplit, &failures);
  if (plans.empty()) {
    a.why = failures.empty() ? "cannot be split into quads" : failures[0];
    // A disk with enough corners but no room for spokes; a large one (many faces per corner, as
    // the pieces of a band's second cut with a ragged boundary) is left to later paths instead.
    a.tooSmall = p.corners.size() >= 3 &&
                 p.faces.size() < static_cast<size_t>(kRoomyFacesPerCorner) * p.corners.size();
    return a;
  }
  std::vector<std::array<std::vector<int>, 4>> meshSides;
  auto regions = subQuadRegions(mesh_, edgeCut, surfaceCorners_, topo, plans[0], &meshSides);
  if (!regions) {
    a.why = regions.status().message();
    a.tooSmall = true;
    return a;
  }
  a.splittable = true;
  a.subQuads = static_cast<int>(regions->size());
  double worst = 0;
  for (size_t i = 0; i < regions->size(); ++i) {
    QuadRegion& r = (*regions)[i];
    smoothRegionSides(r, options_.sideSmoothing, innerSides(mesh_, meshSides[i]));
    if (r.faces.rows() < options_.minFaces) {
      worst = kInf;
      a.why = "a sub-quad is too small";
      a.tooSmall = true;
      break;
    }
    worst = std::max(worst, quadDeltaB(r, options_.fit, nullptr, &a.why));
    if (worst > options_.epsS) break;  // already failing: the other sub-quads do not matter
  }
  a.deltaB = worst;
  a.pass = worst <= options_.epsS;
  return a;
}

std::vector<PatchAssessment> PatchAssessor::assess(const std::vector<int>& edgeCut,
                                                   const LayoutTopology& topo,
                                                   const std::vector<int>& idsIn) {
  std::vector<int> ids = idsIn;
  if (ids.empty())
    for (int i = 0; i < static_cast<int>(topo.patches.size()); ++i) ids.push_back(i);
  std::vector<std::vector<int>> keys(ids.size());
  std::vector<int> missing;
  for (size_t i = 0; i < ids.size(); ++i) {
    keys[i] = key(topo.patches[ids[i]]);
    if (!cache_.count(keys[i]) && std::find_if(missing.begin(), missing.end(), [&](int j) {
                                    return keys[j] == keys[i];
                                  }) == missing.end())
      missing.push_back(static_cast<int>(i));
  }
  std::vector<PatchAssessment> computed(missing.size());
  auto run = [&] {
    tbb::parallel_for(size_t(0), missing.size(),
                      [&](size_t m) { computed[m] = compute(edgeCut, topo, ids[missing[m]]); });
  };
  if (options_.threads > 0) {
    tbb::task_arena arena(options_.threads);
    arena.execute(run);
  } else {
    run();
  }
  for (size_t m = 0; m < missing.size(); ++m) {
    fits_ += computed[m].subQuads;
    cache_.emplace(keys[missing[m]], std::move(computed[m]));
  }
  std::vector<PatchAssessment> out;
  out.reserve(ids.size());
  for (size_t i = 0; i < ids.size(); ++i) out.push_back(cache_.at(keys[i]));
  return out;
}

}  // namespace rotpatch::geometry
