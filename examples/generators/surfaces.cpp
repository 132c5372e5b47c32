#include "examples/generators/surfaces.h"

#include <cmath>

#include "examples/generators/c1_sweep.h"

namespace rotpatch::examples {

Vec3 RevolutionSurface::point(double u, double v) const {
  double th = angle0 + u * (angle1 - angle0);
  return axisPoint + geometry::rotationAbout(axisDir, th) * (profile(v) - axisPoint);
}

Vec3 RevolutionSurface::normal(double u, double v) const {
  double th = angle0 + u * (angle1 - angle0);
  Mat3 R = geometry::rotationAbout(axisDir, th);
  Vec3 q = R * (profile(v) - axisPoint);
  Vec3 du = (angle1 - angle0) * axisDir.cross(q);
  Vec3 dv = R * profileD1(v);
  return du.cross(dv).normalized();
}

RevolutionSurface RevolutionSurface::moved(const RigidMotion& m) const {
  RevolutionSurface s = *this;
  s.axisPoint = m.apply(axisPoint);
  s.axisDir = m.applyToVector(axisDir);
  auto g = profile;
  auto g1 = profileD1;
  s.profile = [g, m](double v) -> Vec3 { return m.apply(g(v)); };
  s.profileD1 = [g1, m](double v) -> Vec3 { return m.applyToVector(g1(v)); };
  return s;
}

RevolutionSurface cylinderSurface(double r, double h, double angle) {
  RevolutionSurface s;
  s.profile = [r, h](double v) -> Vec3 { return Vec3(r, 0, h * v); };
  s.profileD1 = [h](double) -> Vec3 { return Vec3(0, 0, h); };
  s.angle1 = angle;
  return s;
}

RevolutionSurface coneSurface(double r0, double r1, double h, double angle) {
  RevolutionSurface s;
  s.profile = [=](double v) -> Vec3 { return Vec3(r0 + (r1 - r0) * v, 0, h * v); };
  s.profileD1 = [=](double) -> Vec3 { return Vec3(r1 - r0, 0, h); };
  s.angle1 = angle;
  return s;
}

RevolutionSurface torusSurface(double R, double r, double phi0, double phi1, double angle) {
  RevolutionSurface s;
  s.profile = [=](double v) -> Vec3 {
    double p = phi0 + v * (phi1 - phi0);
    return Vec3(R + r * std::cos(p), 0, r * std::sin(p));
  };
  s.profileD1 = [=](double v) -> Vec3 {
    double p = phi0 + v * (phi1 - phi0);
    return Vec3(-r * std::sin(p), 0, r * std::cos(p)) * (phi1 - phi0);
  };
  s.angle1 = angle;
  return s;
}

RevolutionSurface sphereSurface(double r, double lat0, double lat1, double angle) {
  RevolutionSurface s;
  s.profile = [=](double v) -> Vec3 {
    double p = lat0 + v * (lat1 - lat0);
    return Vec3(r * std::cos(p), 0, r * std::sin(p));
  };
  s.profileD1 = [=](double v) -> Vec3 {
    double p = lat0 + v * (lat1 - lat0);
    return Vec3(-r * std::sin(p), 0, r * std::cos(p)) * (lat1 - lat0);
  };
  s.angle1 = angle;
  return s;
}

RevolutionSurface planarProfileSurface(double angle) {
  RevolutionSurface s;
  // x = 1.2 + 0.35 sin(2.5 v) - 0.2 v^2, z = 2 v + 0.15 sin(4 v)
  s.profile = [](double v) -> Vec3 {
    return Vec3(1.2 + 0.35 * std::sin(2.5 * v) - 0.2 * v * v, 0, 2 * v + 0.15 * std::sin(4 * v));
  };
  s.profileD1 = [](double v) -> Vec3 {
    return Vec3(0.875 * std::cos(2.5 * v) - 0.4 * v, 0, 2 + 0.6 * std::cos(4 * v));
  };
  s.angle1 = angle;
  return s;
}

RevolutionSurface spatialProfileSurface(double angle) {
  RevolutionSurface s;
  s.profile = [](double v) -> Vec3 {
    return Vec3(1.3 + 0.3 * std::cos(2 * v), 0.5 * std::sin(1.5 * v), 1.8 * v);
  };
  s.profileD1 = [](double v) -> Vec3 {
    return Vec3(-0.6 * std::sin(2 * v), 0.75 * std::cos(1.5 * v), 1.8);
  };
  s.angle1 = angle;
  return s;
}

geometry::RotationalPatch bsplinePatch(bool spatial, double angle) {
  MatX3 ctrl(4, 3);
  ctrl << 1.6, 0.0, -0.4,  //
      1.1, spatial ? 0.35 : 0.0, 0.5,  //
      1.4, spatial ? -0.2 : 0.0, 1.3,  //
      0.9, spatial ? 0.3 : 0.0, 2.2;
  geometry::RotationalPatch p;
  p.axisPoint = Vec3::Zero();
  p.axisDir = Vec3::UnitZ();
  p.profile = geometry::CubicBSpline(ctrl);
  p.angle0 = 0;
  p.angle1 = angle;
  return p;
}

SurfaceFn waveRoof(double length, double width, double amplitude) {
  return [=](double u, double v) -> Vec3 {
    double x = length * (u - 0.5), y = width * (v - 0.5);
    double z = amplitude * (std::sin(2.2 * M_PI * u + 0.7 * v) * (0.6 + 0.4 * v) +
                            0.5 * std::cos(1.3 * M_PI * v + 1.1 * u * u));
    return Vec3(x, y, z + 0.04 * x * y);
  };
}

SurfaceFn skewedDome(double size, double height) {
  // Bilinear map of the unit square onto a skewed quadrilateral, lifted by a bump that vanishes
  // on the boundary only approximately (a dome with an irregular edge).
  const Vec3 c0(0, 0, 0), c1(size, 0.15 * size, 0), c2(1.2 * size, 0.95 * size, 0),
      c3(-0.1 * size, 0.8 * size, 0);
  return [=](double u, double v) -> Vec3 {
    Vec3 p = (1 - u) * (1 - v) * c0 + u * (1 - v) * c1 + u * v * c2 + (1 - u) * v * c3;
    double bump = 16 * u * (1 - u) * v * (1 - v);
    p.z() = height * (0.15 + 0.85 * bump) * (1 + 0.25 * std::sin(3 * u + 2 * v));
    return p;
  };
}

SurfaceFn saddle(double size, double height) {
  return [=](double u, double v) -> Vec3 {
    double x = u - 0.5, y = v - 0.5;
    double z = height * 4 * (x * x - y * y) + 0.8 * height * x * x * y;
    return Vec3(size * x, size * y, z);
  };
}

SurfaceFn twistedTower(double radius, double height, double twist) {
  return [=](double u, double v) -> Vec3 {
    double th = 2 * M_PI * u + twist * v;
    // A rounded-square section, tapering with height.
    double r = radius * (1 + 0.12 * std::cos(4 * 2 * M_PI * u)) * (1 - 0.25 * v + 0.1 * v * v);
    return Vec3(r * std::cos(th), r * std::sin(th), height * v);
  };
}

SurfaceFn eggCrate(double size, double amplitude, double periods) {
  return [=](double u, double v) -> Vec3 {
    return Vec3(size * u, size * v,
                amplitude * std::sin(2 * M_PI * periods * u) * std::sin(2 * M_PI * periods * v));
  };
}

SurfaceFn monkeySaddle(double size, double height) {
  return [=](double u, double v) -> Vec3 {
    const double x = 2 * u - 1, y = 2 * v - 1;
    return Vec3(0.5 * size * x, 0.5 * size * y, height * (x * x * x - 3 * x * y * y));
  };
}

SurfaceFn twistedRibbon(double length, double width, double twist) {
  return [=](double u, double v) -> Vec3 {
    const double t = twist * (u - 0.5), w = width * (v - 0.5);
    return Vec3(length * u, w * std::cos(t), w * std::sin(t));
  };
}

SurfaceFn enneperSaddle(double size, double extent) {
  return [=](double u, double v) -> Vec3 {
    const double a = extent * (2 * u - 1), b = extent * (2 * v - 1);
    return size * Vec3(a - a * a * a / 3 + a * b * b, b - b * b * b / 3 + b * a * a, a * a - b * b);
  };
}

SurfaceFn flatSheet(double size) {
  return [=](double u, double v) -> Vec3 { return Vec3(size * u, 0.7 * size * v, 0.0); };
}

SurfaceFn bentTube(double k, double L, double r) {
  return [=](double u, double v) -> Vec3 {
    const double s = 2 * L * v;
    double th, x, y;
    if (s <= L) {
      th = k * s;
      x = std::sin(th) / k;
      y = (1 - std::cos(th)) / k;
    } else {
      // The second arc turns the other way from the end of the first.
      const double th1 = k * L;
      const double cx = 2 * std::sin(th1) / k, cy = (1 - 2 * std::cos(th1)) / k;
      th = th1 - k * (s - L);
      x = cx - std::sin(th) / k;
      y = cy + std::cos(th) / k;
    }
    const Vec3 n(-std::sin(th), std::cos(th), 0);  // left normal of the spine
    const double a = 2 * M_PI * u;
    return Vec3(x, y, 0) + r * (std::cos(a) * n + std::sin(a) * Vec3::UnitZ());
  };
}

std::vector<std::string> exampleNames() {
  return {"revolution", "cylinder", "torus", "roof", "dome", "saddle", "tower", "canopy", "ring"};
}

bool makeExample(const std::string& name, int triangles, unsigned seed,
                 geometry::PolygonSoup& out) {
  int n = std::max(2, static_cast<int>(std::lround(std::sqrt(triangles / 2.0))));
  GridOptions g;
  g.nu = n;
  g.nv = n;
  g.seed = seed;
  if (name == "revolution") out = sampleSurface(planarProfileSurface().fn(), g);
  else if (name == "cylinder") out = sampleSurface(cylinderSurface().fn(), g);
  else if (name == "torus") out = sampleSurface(torusSurface().fn(), g);
  else if (name == "roof") out = sampleSurface(waveRoof(), g);
  else if (name == "dome") out = sampleSurface(skewedDome(), g);
  else if (name == "saddle") out = sampleSurface(saddle(), g);
  else if (name == "tower") {
    g.periodicU = true;
    g.nu = 2 * n;
    g.nv = std::max(2, n / 2);
    out = sampleSurface(twistedTower(), g);
  } else if (name == "canopy") {
    out = c1Canopy().sample(triangles, seed);
  } else if (name == "ring") {
    out = c1Ring().sample(triangles, seed);
  } else {
    return false;
  }
  return true;
}

}  // namespace rotpatch::examples
