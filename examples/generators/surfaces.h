#pragma once
// Exact test surfaces: surfaces of revolution with known axes, and free-form surfaces with no
// rotational symmetry. All in model units of about 1 to 10; apply a RigidMotion for tests.

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "examples/generators/sampling.h"
#include "geometry/model/rotational_patch.h"

namespace rotpatch::examples {

/// A surface of revolution with an analytic profile: P(u, v) = c + R(a, theta(u)) (g(v) - c),
/// theta(u) = angle0 + u (angle1 - angle0), with exact normals.
struct RevolutionSurface {
  Vec3 axisPoint = Vec3::Zero();
  Vec3 axisDir = Vec3::UnitZ();  ///< unit
  std::function<Vec3(double)> profile;     ///< g(v), v in [0, 1]
  std::function<Vec3(double)> profileD1;   ///< g'(v)
  double angle0 = 0.0, angle1 = 1.0;

  Vec3 point(double u, double v) const;
  Vec3 normal(double u, double v) const;  ///< unit, du x dv
  SurfaceFn fn() const {
    return [s = *this](double u, double v) { return s.point(u, v); };
  }
  /// The same surface moved rigidly (axis and profile move with it).
  RevolutionSurface moved(const RigidMotion& m) const;
};

/// Cylinder piece: radius r, height h, angle range [0, angle].
RevolutionSurface cylinderSurface(double r = 1.0, double h = 2.0, double angle = 2.0);
/// Cone piece: radius from r0 to r1 over height h.
RevolutionSurface coneSurface(double r0 = 0.6, double r1 = 1.4, double h = 1.5, double angle = 2.0);
/// Torus piece: major radius R, minor radius r, tube angles [phi0, phi1], sweep angle.
RevolutionSurface torusSurface(double R = 2.0, double r = 0.7, double phi0 = -0.9,
                               double phi1 = 0.9, double angle = 1.8);
/// Sphere piece of radius r (latitudes lat0..lat1, radians).
RevolutionSurface sphereSurface(double r = 1.0, double lat0 = -0.6, double lat1 = 0.7,
                                double angle = 1.6);
/// A planar free-form profile (in a plane through the axis), swept by `angle`.
RevolutionSurface planarProfileSurface(double angle = 1.7);
/// A non-planar (3D) profile that leaves the axis plane, swept by `angle`.
RevolutionSurface spatialProfileSurface(double angle = 1.7);

/// An exact rotational patch whose profile is a 4-control-point cubic B-spline (the delta_b
/// model), planar (spatial = false) or 3D.
geometry::RotationalPatch bsplinePatch(bool spatial = false, double angle = 1.5);

/// Free-form surfaces without rotational symmetry (over the unit square unless noted):
/// a wave roof, a dome over a skewed quadrilateral, a hyperbolic-paraboloid-like saddle with a
/// cubic term, and a twisted tower facade (u periodic: sample with periodicU).
SurfaceFn waveRoof(double length = 12.0, double width = 8.0, double amplitude = 1.2);
SurfaceFn skewedDome(double size = 10.0, double height = 3.0);
SurfaceFn saddle(double size = 10.0, double height = 2.0);
SurfaceFn twistedTower(double radius = 4.0, double height = 20.0, double twist = 1.0);
/// Strongly non-rotational pieces (far from any rotational patch: delta_g, delta_b >> 0.0025):
/// an egg crate z = A sin(2 pi k u) sin(2 pi k v) over a size x size square, and a monkey
/// saddle z = h (x^3 - 3 x y^2) over [-1, 1]^2 scaled to size x size.
SurfaceFn eggCrate(double size = 10.0, double amplitude = 2.5, double periods = 1.0);
SurfaceFn monkeySaddle(double size = 10.0, double height = 3.0);
/// A ribbon (length x width) twisted by `twist` radians about its centre line (a helicoid
/// piece): its cross-sections turn along it, which no rotational patch follows.
SurfaceFn twistedRibbon(double length = 10.0, double width = 6.0, double twist = 1.5 * M_PI);
/// A piece of Enneper's minimal surface over the parameter square [-extent, extent]^2, scaled
/// by `size`: a saddle of zero mean curvature whose boundary curves wave in and out (the image
/// of the square's sides), like the minimal-surface designs of form finding.
SurfaceFn enneperSaddle(double size = 5.0, double extent = 1.2);
/// A flat rectangle (size x 0.7 size) in the plane z = 0.
SurfaceFn flatSheet(double size = 10.0);

/// A tube of radius `radius` swept along two tangent arcs in the xy-plane (curvature +k, then
/// -k, each of length `length`): two torus pieces that meet with a common tangent plane along the
/// meridian circle at v = 0.5, each an exact surface of revolution about a vertical axis through
/// its arc's centre. u runs around the tube (sample with periodicU: cylinder topology), v along it.
SurfaceFn bentTube(double curvature = 0.5, double length = 3.0, double radius = 0.7);

/// Names of the built-in surfaces for the CLI (`rotpatch example NAME`).
std::vector<std::string> exampleNames();
/// The built-in example `name` as a triangle mesh of about `triangles` faces; false if unknown.
bool makeExample(const std::string& name, int triangles, unsigned seed, geometry::PolygonSoup& out);

}  // namespace rotpatch::examples
