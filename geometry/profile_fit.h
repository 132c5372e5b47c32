#pragma once
// Fitting the profile curve for a given axis and delta_g (paper Section 3.1.1, Eq. 4-6, 13).

#include "geometry/axis_fit.h"
#include "geometry/rotational_patch.h"

namespace rotpatch {

/// Options of the profile fit; defaults are the paper's (Section 3.1.1).
struct ProfileFitOptions {
  int controlPoints = 8;   ///< of the uniform cubic B-spline profile
  double wd = 1.0;         ///< distance term (Eq. 13)
  double wn = 1.0;         ///< normal term (Eq. 5); 0 gives distance-only fitting
  double ws = 0.01;        ///< smoothness term (Eq. 6)
  int maxIterations = 20;  ///< outer iterations (closest points, then one linear solve)
  double tolerance = 1e-12;  ///< stop when delta_g changes less than this (relative)
};

/// Result of fitProfile.
struct ProfileFit {
  /// The fitted surface of revolution: axis, planar profile (in a half-plane through the axis)
  /// and the angle range covered by the points.
  RotationalPatch surface;
  /// delta_g: mean squared distance of the points to their closest points on the profile in the
  /// half-plane (units of the input, squared).
  double deltaG = 0.0;
  int iterations = 0;
};

/// Rotates `points` (#N x 3) with their unit `normals` onto a half-plane through `axis` and fits
/// the profile there (Eq. 4). `normals` may be empty (then wn is ignored).
ProfileFit fitProfile(const Line3& axis, const MatX3& points, const MatX3& normals,
                      const ProfileFitOptions& options = {});

/// Inputs of the general fit of a mesh region: face normal lines for the axis, vertices with
/// normals for the profile.
struct GeneralFitInput {
  MatX3 faceCenters;    ///< #F x 3
  MatX3 faceNormals;    ///< #F x 3, unit
  MatX3 vertices;       ///< #V x 3
  MatX3 vertexNormals;  ///< #V x 3, unit
};

/// Options of fitGeneral.
struct GeneralFitOptions {
  AxisFitOptions axis;
  ProfileFitOptions profile;
  bool uniqueness = false;  ///< also compute the axis-uniqueness measure u (3 more fits)
};

/// Result of fitGeneral.
struct GeneralFit {
  AxisFit axis;
  ProfileFit profile;
  double deltaG = 0.0;      ///< = profile.deltaG
  /// u of Section 3.2: largest over smallest fitting error of the three typical axes
  /// (0 when not computed).
  double uniqueness = 0.0;
};

/// delta_g of a region (Section 3.1.1): axis from the face normal lines, profile from the
/// vertices; and optionally u (Section 3.2).
GeneralFit fitGeneral(const GeneralFitInput& input, const GeneralFitOptions& options = {});

}  // namespace rotpatch
