#pragma once
// Third-order Laplacian smoothing with uniform weights (Botsch and Kobbelt 2004), as used by the
// post-processing of paper Section 3.6 (Step 2): the free vertices solve L^3 x = 0, the others
// stay fixed, in one sparse linear solve.

#include <functional>
#include <memory>
#include <vector>

#include "geometry/core/mesh.h"
#include "geometry/core/status.h"

namespace rotpatch::geometry {

/// The uniform Laplacian L x_v = mean of x over neighbours[v] - x_v (a vertex with no neighbours
/// has L x_v = 0). Smoothing solves (L^3 X)_v = 0 for every free vertex v with the other rows of
/// X fixed; X (#V x 3) is updated in place. neighbours[v] lists the umbrella of v (on a mesh
/// boundary, callers pass the two boundary neighbours so that the boundary curve is smoothed
/// along itself). Fails (kNotConverged) if the system is singular and the regularised
/// least-squares fallback fails too.
Status smoothThirdOrder(const std::vector<std::vector<int>>& neighbours,
                        const std::vector<bool>& free, MatX3& X);

/// Closeness to the design surface added to the smoothing (an addition to paper Section 3.6):
/// the free vertices minimise |(L^3 X)_v|^2 + lambda |x_v - c(x_v)|^2 summed over the free
/// vertices, c the closest point on the design, re-evaluated `rounds` times. On a uniform grid
/// L^3 damps a wave of k vertices per wavelength by about (pi / k)^6, so the closeness wins for
/// waves longer than k_c = pi lambda^(-1/12) vertices: the transition stays smooth at the scale of
/// a few rings and follows the design beyond it. lambda = 0 is the plain smoothing.
struct SmoothingCloseness {
  std::function<Vec3(const Vec3&)> closest;  ///< the design's closest point (same units as X)
  double lambda = 0.0;
  int rounds = 3;
  /// Vertices pulled instead to the design's boundary curve with weight boundaryLambda (boundary
  /// preservation, Section 4.1): per vertex, empty for none.
  std::vector<char> onBoundary;
  std::function<Vec3(const Vec3&)> closestOnBoundary;
  double boundaryLambda = 0.0;
};

/// smoothThirdOrder with closeness (see SmoothingCloseness); with lambda 0 or no closest-point
/// function it is smoothThirdOrder.
Status smoothThirdOrder(const std::vector<std::vector<int>>& neighbours,
                        const std::vector<bool>& free, MatX3& X,
                        const SmoothingCloseness& closeness);

/// Repeated smoothing solves on one mesh (the growth rounds of the post-processing): each solve
/// is smoothThirdOrder with the given vertices free and every other vertex fixed, at a cost in
/// proportion to the vertices solved for, not to the mesh (the scratch space of the rows of L^3
/// is kept). The same free set gives the same bits as smoothThirdOrder.
class ThirdOrderSmoother {
 public:
  /// neighbours: as for smoothThirdOrder; kept by reference, so it must outlive the smoother.
  explicit ThirdOrderSmoother(const std::vector<std::vector<int>>& neighbours,
                              SmoothingCloseness closeness = {});
  ~ThirdOrderSmoother();
  ThirdOrderSmoother(const ThirdOrderSmoother&) = delete;
  ThirdOrderSmoother& operator=(const ThirdOrderSmoother&) = delete;
  /// Solves for the rows of X of `unknowns` (distinct vertex indices in ascending order), the
  /// other rows fixed; fails as smoothThirdOrder does.
  Status solve(const std::vector<int>& unknowns, MatX3& X);

 private:
  struct Scratch;
  const std::vector<std::vector<int>>& neighbours_;
  SmoothingCloseness closeness_;
  std::unique_ptr<Scratch> scratch_;
};

/// The umbrella vector mean(neighbours) - x_v of one vertex.
Vec3 umbrella(const std::vector<std::vector<int>>& neighbours, const MatX3& X, int v);

}  // namespace rotpatch::geometry
