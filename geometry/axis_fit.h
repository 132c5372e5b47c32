#pragma once
// Fitting a rotational axis to normal lines (paper Section 3.1.1, Eq. 1-3; Pottmann and Randrup
// 1998): the axis is the line as coplanar as possible with all normal lines.

#include <array>

#include "geometry/line3.h"

namespace rotpatch {

/// Options of the axis fit. The paper's penalty weight is 1000.
struct AxisFitOptions {
  double penaltyWeight = 1000.0;  ///< weight of the squared constraints (2) and (3)
  int maxIterations = 50;         ///< quasi-Newton iterations of the full system
};

/// Result of fitAxis.
struct AxisFit {
  Line3 axis;                       ///< the fitted axis (a valid line)
  double residual = 0.0;            ///< F_axis of Eq. 1 at the solution (|x| = 1)
  Eigen::Matrix<double, 6, 1> plucker = Eigen::Matrix<double, 6, 1>::Zero();  ///< (x, x_bar)
  bool valid = false;               ///< false if the normal lines do not determine a line
};

/// Fits the axis to the normal lines through `centers` along unit `normals` (#N x 3 each, any
/// units): the generalised eigenvalue problem of Eq. 1-2 for the start, then the penalty method
/// (weight 1000) with a quasi-Newton solver for Eq. 1-3.
AxisFit fitAxis(const MatX3& centers, const MatX3& normals, const AxisFitOptions& options = {});

/// The three "typical" axes of Section 3.2 (uniqueness): the eigenvectors of the three
/// non-trivial eigenvalues of Eq. 1-2, each made a valid line (Eq. 3) and refined; the first is
/// the best-fit axis.
std::array<Line3, 3> typicalAxes(const MatX3& centers, const MatX3& normals,
                                 const AxisFitOptions& options = {});

}  // namespace rotpatch
