#pragma once
// The closest point of one triangle or one segment to a point (exact, by Voronoi regions of the
// triangle's vertices, edges and face). Used for the small per-patch target sets of the
// optimisation; large queries use an AABB tree.

#include "geometry/mesh.h"

namespace rotpatch {

/// The point of triangle (a, b, c) closest to p (degenerate triangles allowed).
Vec3 closestPointOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

/// The point of segment [a, b] closest to p.
Vec3 closestPointOnSegment(const Vec3& p, const Vec3& a, const Vec3& b);

/// The point of a polyline (#N x 3, N >= 1) closest to p; `tangent`, if given, receives the
/// unit direction of the segment it lies on (zero for a single point).
Vec3 closestPointOnPolyline(const Vec3& p, const MatX3& polyline, Vec3* tangent = nullptr);

}  // namespace rotpatch
