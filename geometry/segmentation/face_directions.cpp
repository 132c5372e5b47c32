#include "geometry/segmentation/face_directions.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>

#include "geometry/core/sampling.h"

namespace rotpatch::geometry {

namespace {

// FaceDirectionOptions::maxFitFaces is raised to at least this: fewer faces than this do not
// pin down an axis and a profile.
constexpr int kMinFitFaces = 8;
// The projected axis is a face's direction while it keeps at least this length (the normal at
// least 30 degrees from the axis); nearer the axis the arc direction is the steadier one.
constexpr double kMinProjectedAxis = 0.5;
// Sample faces per parallel task (the result does not depend on it).
constexpr size_t kFacesPerTask = 4;

// Faces in order of their ring (vertex-neighbourhood distance) from a seed face, up to maxRings:
// order[0, levelEnd[n]) is the n-ring region.
struct Rings {
  std::vector<int> order;
  std::vector<int> levelEnd;  // levelEnd[n] for n = 0..maxLevel
};

Rings faceRings(const TriMesh& mesh, const std::vector<std::vector<int>>& vertexFaces, int seed,
                int maxRings, std::vector<int>& mark, int stamp) {
  Rings r;
  r.order.push_back(seed);
  mark[seed] = stamp;
  r.levelEnd.push_back(1);
  size_t begin = 0;
  for (int level = 1; level <= maxRings; ++level) {
    const size_t end = r.order.size();
    for (size_t i = begin; i < end; ++i)
      for (auto v : mesh.fv_range(OpenMesh::FaceHandle(r.order[i])))
        for (int g : vertexFaces[v.idx()])
          if (mark[g] != stamp) {
            mark[g] = stamp;
            r.order.push_back(g);
          }
    if (r.order.size() == end) break;  // the whole component is reached
    begin = end;
    r.levelEnd.push_back(static_cast<int>(r.order.size()));
  }
  return r;
}

std::vector<int> thinned(const Rings& r, int n, int maxFaces) {
  const int count = r.levelEnd[n];
  std::vector<int> out;
  if (count <= maxFaces) return std::vector<int>(r.order.begin(), r.order.begin() + count);
  out.reserve(maxFaces);
  for (int i = 0; i < maxFaces; ++i)
    out.push_back(r.order[static_cast<size_t>(i) * count / maxFaces]);
  return out;
}

}  // namespace

std::vector<int> sampleFacesEvenly(const TriMesh& mesh, int count, unsigned seed) {
  const int F = static_cast<int>(mesh.n_faces());
  std::vector<int> all(F);
  for (int f = 0; f < F; ++f) all[f] = f;
  if (count <= 0 || count >= F) return all;
  std::vector<Vec3> c(F);
  double area = 0;
  for (auto f : mesh.faces()) {
    Vec3 p[3];
    int k = 0;
    for (auto v : mesh.fv_range(f)) p[k++] = toEigen(mesh.point(v));
    c[f.idx()] = (p[0] + p[1] + p[2]) / 3;
    area += 0.5 * (p[1] - p[0]).cross(p[2] - p[0]).norm();
  }
  // Spacing of a hexagonal packing of `count` points over the area.
  const double r = std::sqrt(2 * area / (std::sqrt(3.0) * count));
  shuffleWithSeed(all, seed);
  return poissonDiskSubset(c, all, r);
}

Result<std::vector<FaceDirection>> computeFaceDirections(const TriMesh& mesh,
                                                         const FaceDirectionOptions& options) {
  const int F = static_cast<int>(mesh.n_faces());
  if (F == 0) return Status::invalidInput("face directions: the mesh has no faces");
  const double tau = options.deltaGRatio * options.epsS;
  if (!(tau > 0))
    return Status::invalidInput("face directions: the delta_g threshold must be positive");
  std::vector<std::vector<int>> vertexFaces(mesh.n_vertices());
  for (auto f : mesh.faces())
    for (auto v : mesh.fv_range(f)) vertexFaces[v.idx()].push_back(f.idx());
  const std::vector<int> faces = sampleFacesEvenly(mesh, options.sampleFaces, options.seed);
  std::vector<FaceDirection> out(faces.size());
  GeneralFitOptions plain = options.fit;
  plain.uniqueness = false;
  GeneralFitOptions withU = options.fit;
  withU.uniqueness = true;
  const int maxRings = std::max(1, options.maxRings);
  const int maxFit = std::max(kMinFitFaces, options.maxFitFaces);

  auto work = [&](const tbb::blocked_range<size_t>& range) {
    std::vector<int> mark(F, -1);
    for (size_t i = range.begin(); i != range.end(); ++i) {
      const int f = faces[i];
      FaceDirection& d = out[i];
      d.face = f;
      Rings rings = faceRings(mesh, vertexFaces, f, maxRings, mark, static_cast<int>(i));
      const int maxLevel = static_cast<int>(rings.levelEnd.size()) - 1;
      if (maxLevel < 1) continue;
      auto deltaG = [&](int n) {
        return fitGeneral(makeGeneralFitInput(mesh, thinned(rings, n, maxFit)), plain).deltaG;
      };
      // The largest N within the threshold, searched from the top (halving until a region
      // passes, then bisection between it and the failing one above): small regions determine
      // the axis poorly and their delta_g is not monotonic in N, so a search from N = 1 up
      // would stop early on surfaces that a large region fits well.
      int lo = 0, hi = maxLevel + 1;
      for (int n = maxLevel; n >= 1; n /= 2) {
        if (deltaG(n) <= tau) {
          lo = n;
          break;
        }
        hi = n;
      }
      while (lo > 0 && hi > lo + 1) {
        int mid = (lo + hi) / 2;
        if (deltaG(mid) <= tau)
          lo = mid;
        else
          hi = mid;
      }
      d.nMax = lo;
      const int n = std::max(1, lo);
      d.regionFaces = rings.levelEnd[n];
      GeneralFit fit = fitGeneral(makeGeneralFitInput(mesh, thinned(rings, n, maxFit)), withU);
      d.deltaG = fit.deltaG;
      d.uniqueness = fit.uniqueness;
      if (!fit.axis.valid || !std::isfinite(fit.deltaG)) continue;
      Vec3 nf = toEigen(mesh.calc_face_normal(OpenMesh::FaceHandle(f)));
      const Line3& axis = fit.axis.axis;
      Vec3 t = axis.direction - axis.direction.dot(nf) * nf;
      // Where the face is nearly perpendicular to the axis the projected axis vanishes; the arc
      // direction a x (p - c), turned by a quarter (the same cross), is defined there.
      Vec3 centroid = Vec3::Zero();
      for (auto v : mesh.fv_range(OpenMesh::FaceHandle(f))) centroid += toEigen(mesh.point(v)) / 3;
      Vec3 arc = axis.direction.cross(centroid - axis.point);
      arc -= arc.dot(nf) * nf;
      if (arc.norm() > 0) arc = nf.cross(arc.normalized());
      if (t.norm() >= kMinProjectedAxis) {
        d.direction = t.normalized();
      } else if (arc.norm() > 0) {
        d.direction = arc;
      } else {
        continue;  // the face sits on the axis: no direction
      }
      d.weight = d.nMax * (std::isfinite(d.uniqueness) ? d.uniqueness : 0.0);
    }
  };
  const tbb::blocked_range<size_t> all(0, faces.size(), kFacesPerTask);
  if (options.threads > 0) {
    tbb::task_arena arena(options.threads);
    arena.execute([&] { tbb::parallel_for(all, work); });
  } else {
    tbb::parallel_for(all, work);
  }
  return out;
}

std::vector<FieldConstraint> toFieldConstraints(const std::vector<FaceDirection>& directions) {
  std::vector<FieldConstraint> out;
  for (const auto& d : directions)
    if (d.weight > 0) out.push_back({d.face, d.direction, d.weight});
  return out;
}

}  // namespace rotpatch::geometry
