#include "fabrication/structure.h"

#include <algorithm>
#include <cmath>

#include "geometry/model/rotational_patch.h"

namespace rotpatch::fabrication {

const char* partKindName(PartKind kind) {
  switch (kind) {
    case PartKind::kPanel:
      return "panel";
    case PartKind::kNode:
      return "node";
    case PartKind::kBeam:
      return "beam";
    case PartKind::kWeb:
      return "web";
  }
  return "?";
}

const char* partKindPrefix(PartKind kind) {
  switch (kind) {
    case PartKind::kPanel:
      return "P";
    case PartKind::kNode:
      return "N";
    case PartKind::kBeam:
      return "B";
    case PartKind::kWeb:
      return "W";
  }
  return "?";
}

const char* layerName(Layer layer) {
  switch (layer) {
    case Layer::kTop:
      return "top";
    case Layer::kBottom:
      return "bottom";
    case Layer::kWeb:
      return "web";
  }
  return "?";
}

const char* panelSurfaceTypeName(PanelSurfaceType type) {
  switch (type) {
    case PanelSurfaceType::kPlanar:
      return "planar";
    case PanelSurfaceType::kBilinear:
      return "bilinear";
    case PanelSurfaceType::kRotational:
      return "rotational";
    case PanelSurfaceType::kGrid:
      return "grid";
  }
  return "?";
}

const char* frameTypeName(FrameType type) {
  switch (type) {
    case FrameType::kNone:
      return "none";
    case FrameType::kSquare:
      return "square";
    case FrameType::kDiagonal:
      return "diagonal";
  }
  return "?";
}

const char* panelTypeName(PanelType type) {
  return type == PanelType::kBilinear ? "bilinear" : "rotational";
}

Vec3 PanelSurface::point(double s, double t) const {
  if (corners.size() != 4) {
    Vec3 c = Vec3::Zero();
    for (const auto& p : corners) c += p;
    return corners.empty() ? c : Vec3(c / static_cast<double>(corners.size()));
  }
  if (offsetMm != 0.0 && (type == PanelSurfaceType::kRotational || type == PanelSurfaceType::kGrid)) {
    // The base surface's front normal from central differences (corners are counter-clockwise
    // seen from the front, so ds x dt points to the front).
    PanelSurface base = *this;
    base.offsetMm = 0.0;
    const double h = 1e-4;
    const double s0 = std::max(0.0, s - h), s1 = std::min(1.0, s + h);
    const double t0 = std::max(0.0, t - h), t1 = std::min(1.0, t + h);
    const Vec3 n = (base.point(s1, t) - base.point(s0, t)).cross(base.point(s, t1) - base.point(s, t0));
    const Vec3 p = base.point(s, t);
    return n.norm() > 0 ? Vec3(p + offsetMm * n.normalized()) : p;
  }
  const double w0 = (1 - s) * (1 - t), w1 = s * (1 - t), w2 = s * t, w3 = (1 - s) * t;
  switch (type) {
    case PanelSurfaceType::kRotational: {
      const Vec2 uv = w0 * cornerUV[0] + w1 * cornerUV[1] + w2 * cornerUV[2] + w3 * cornerUV[3];
      geometry::CubicBSpline profile(profileControlPoints);
      const double theta = angle0 + uv.x() * (angle1 - angle0);
      return axisPoint +
             geometry::rotationAbout(axisDir, theta) * (profile.eval(uv.y()) - axisPoint);
    }
    case PanelSurfaceType::kGrid: {
      if (gridSize < 2 || grid.size() != static_cast<size_t>(gridSize) * gridSize)
        return w0 * corners[0] + w1 * corners[1] + w2 * corners[2] + w3 * corners[3];
      const int n = gridSize - 1;
      const double x = std::clamp(s, 0.0, 1.0) * n, y = std::clamp(t, 0.0, 1.0) * n;
      const int a = std::min(n - 1, static_cast<int>(x)), b = std::min(n - 1, static_cast<int>(y));
      const double fx = x - a, fy = y - b;
      auto g = [&](int i, int j) { return grid[static_cast<size_t>(j * gridSize + i)]; };
      return (1 - fx) * (1 - fy) * g(a, b) + fx * (1 - fy) * g(a + 1, b) +
             fx * fy * g(a + 1, b + 1) + (1 - fx) * fy * g(a, b + 1);
    }
    default:
      return w0 * corners[0] + w1 * corners[1] + w2 * corners[2] + w3 * corners[3];
  }
}

Placement Row::rotation(int k) const {
  Placement p;
  p.R = geometry::rotationAbout(axisDir, k * stepAngle);
  p.t = axisPoint - p.R * axisPoint;
  return p;
}

int FabricationModel::count(PartKind kind) const {
  int n = 0;
  for (const auto& p : parts) n += p.kind == kind;
  return n;
}

int FabricationModel::classCount(PartKind kind) const {
  int n = 0;
  for (const auto& c : classes) n += c.kind == kind;
  return n;
}

int FabricationModel::findPart(const std::string& id) const {
  for (size_t i = 0; i < parts.size(); ++i)
    if (parts[i].id == id) return static_cast<int>(i);
  return -1;
}

}  // namespace rotpatch::fabrication
