#pragma once
// delta_b: the best-fit untrimmed rotational patch of a quad region (paper Section 3.1.2, Eq. 7).

#include <array>
#include <vector>

#include "geometry/rotational_patch.h"
#include "geometry/status.h"

namespace rotpatch {

/// A triangulated disk bounded by four sides. Corners c_k = sides[k].front(), listed
/// counter-clockwise seen from the side the face normals point to; side k runs from c_k to
/// c_{k+1} and sides[k].back() == sides[(k + 1) % 4].front().
struct QuadRegion {
  MatX3 vertices;                          ///< #V x 3
  Eigen::Matrix<int, Eigen::Dynamic, 3> faces;  ///< #F x 3, indices into vertices
  std::array<std::vector<int>, 4> sides;   ///< vertex chains, corner to corner, inclusive
};

/// Options of fitPatch; defaults are the paper's (Section 3.1.2).
struct PatchFitOptions {
  int profileControlPoints = 4;
  int nu = 5;                 ///< samples (nu + 1) along u
  int nv = 5;                 ///< samples (nv + 1) along v
  double ws = 0.01;           ///< smoothness weight of the profile (Eq. 7)
  int outerIterations = 8;    ///< target updates (closest points), each followed by a solve
  bool bothOrientations = true;  ///< try both assignments of arcs to sides, keep the better
};

/// Result of fitPatch.
struct PatchFit {
  /// The patch. Orientation 0: P(0,0) = c0, P(1,0) = c1, P(1,1) = c2, P(0,1) = c3 (u along side
  /// 0, the arcs are sides 0 and 2). Orientation 1: P(0,0) = c1, P(1,0) = c2, P(1,1) = c3,
  /// P(0,1) = c0 (u along side 1). Either way du x dv agrees with the face normals.
  RotationalPatch patch;
  int orientation = 0;
  double deltaB = 0.0;     ///< mean squared distance of the samples to their targets
  double deltaBOther = 0.0;  ///< the same for the other orientation (if tried)
};

/// The best-fit untrimmed rotational patch of a quad region and its delta_b (Eq. 7): a profile
/// of 4 control points and the arc as design variables, a (nu + 1) x (nv + 1) grid of samples;
/// corners matched to the region's corners, boundary samples to their nearest points on the
/// corresponding side, interior samples to their closest points on the region; targets updated
/// at each outer iteration; solved with Ceres. Fails (kInvalidInput) on a malformed region.
Result<PatchFit> fitPatch(const QuadRegion& region, const PatchFitOptions& options = {});

}  // namespace rotpatch
