#include "exporters/connection_model.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <array>
#include <map>

namespace rotpatch::exporters {

using fabrication::PanelSurfaceType;
using fabrication::PartKind;

namespace {

constexpr double kHubStepMm = 5.0;

double circumradius(const BeamSection& s) {
  return s.shape == BeamSection::Shape::kCircular
             ? 0.5 * s.diameterMm
             : 0.5 * std::sqrt(s.widthMm * s.widthMm + s.heightMm * s.heightMm);
}

double halfHeight(const BeamSection& s) {
  return s.shape == BeamSection::Shape::kCircular ? 0.5 * s.diameterMm : 0.5 * s.heightMm;
}

Vec3 memberDirection(const fabrication::FabricationModel& model, int node, int member) {
  const auto& m = model.members[member];
  const Vec3 other = m.nodes[0] == node ? m.ends[1] : m.ends[0];
  return (other - model.nodes[node].position).normalized();
}

/// Whether PanelSurface::point can be evaluated (a quad; a grid with its points). A panel that
/// cannot is left as it is, and the export lists it as not built.
bool evaluable(const fabrication::PanelSurface& s) {
  if (s.corners.size() != 4) return false;
  if (s.type == PanelSurfaceType::kGrid)
    return s.gridSize >= 2 && s.grid.size() == static_cast<size_t>(s.gridSize) * s.gridSize;
  return true;
}

/// The corners of a quad panel in its (s, t) parameters (PanelSurface::point).
constexpr double kCorner[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};

/// The offset of the panels from the node-centre surface: at least half the section height plus
/// the bearing, more where a panel, sampled along each edge that has a member under it, comes
/// closer than the bearing to that member's top face (its slope across the edge over half the
/// section's width, its edge's distance from the member's axis).
double panelOffset(const fabrication::FabricationModel& model, const BeamSection& section,
                   double bearingMm) {
  const double hh = halfHeight(section);
  const double hw = section.shape == BeamSection::Shape::kCircular ? 0.5 * section.diameterMm
                                                                    : 0.5 * section.widthMm;
  std::map<std::pair<int, int>, int> memberOf;
  for (size_t i = 0; i < model.members.size(); ++i) {
    const auto& m = model.members[i];
    memberOf[{std::min(m.nodes[0], m.nodes[1]), std::max(m.nodes[0], m.nodes[1])}] =
        static_cast<int>(i);
  }
  double need = hh + bearingMm;
  constexpr int kSamples = 8;
  constexpr double kStep = 1e-3;  // parameter step across the edge for the panel's slope
  for (const auto& p : model.panels) {
    const auto& surf = p.surface;
    if (!evaluable(surf) || p.vertices.size() != 4) continue;
    for (int k = 0; k < 4; ++k) {
      const int l = (k + 1) % 4, j = (k + 3) % 4;
      auto it = memberOf.find({std::min(p.vertices[k], p.vertices[l]),
                               std::max(p.vertices[k], p.vertices[l])});
      if (it == memberOf.end()) continue;
      const auto& m = model.members[it->second];
      const Vec3 x = (m.ends[1] - m.ends[0]).normalized();
      Vec3 z = m.sectionFrame.col(2) - m.sectionFrame.col(2).dot(x) * x;
      if (!(z.norm() > 1e-9)) continue;
      z.normalize();
      const Vec3 y = z.cross(x);
      // Along the offset direction (the node normals) the panel rises by this much per mm.
      const double rise = std::min(model.nodes[p.vertices[k]].normal.dot(z),
                                   model.nodes[p.vertices[l]].normal.dot(z));
      if (!(rise > 0.1)) continue;
      const double is = kCorner[j][0] - kCorner[k][0], it2 = kCorner[j][1] - kCorner[k][1];
      for (int i = 0; i <= kSamples; ++i) {
        const double f = static_cast<double>(i) / kSamples;
        const double ps = (1 - f) * kCorner[k][0] + f * kCorner[l][0];
        const double pt = (1 - f) * kCorner[k][1] + f * kCorner[l][1];
        const Vec3 q0 = surf.point(ps, pt);
        const Vec3 q1 = surf.point(ps + kStep * is, pt + kStep * it2);
        const Vec3 u = q1 - q0;
        double height = z.dot(q0 - m.ends[0]);
        const double across = std::abs(u.dot(y));
        if (across > 1e-12) height = std::min(height, height + hw * u.dot(z) / across);
        need = std::max(need, (hh + bearingMm - height) / rise);
      }
    }
  }
  return need;
}

}  // namespace

std::vector<double> requiredHubRadii(const fabrication::FabricationModel& model,
                                     const BeamSection& section, const ConnectionOptions& options) {
  const size_t nN = model.nodes.size();
  std::vector<double> h(nN, 0.0);
  const double fixed = options.hubRadiusMm > 0 ? options.hubRadiusMm : model.nodeSetbackMm;
  if (fixed > 0) {
    std::fill(h.begin(), h.end(), fixed);
    return h;
  }
  const double rho = circumradius(section), least = 0.75 * section.size() + 10.0;
  for (size_t v = 0; v < nN; ++v) {
    const auto& ms = model.nodes[v].members;
    double need = least;
    for (size_t i = 0; i < ms.size(); ++i)
      for (size_t j = i + 1; j < ms.size(); ++j) {
        const Vec3 a = memberDirection(model, static_cast<int>(v), ms[i]);
        const Vec3 b = memberDirection(model, static_cast<int>(v), ms[j]);
        const double angle = std::acos(std::clamp(a.dot(b), -1.0, 1.0));
        const double t = std::tan(0.5 * angle);
        need = std::max(need, t > 1e-9 ? rho / t : std::numeric_limits<double>::infinity());
      }
    h[v] = std::ceil(need / kHubStepMm - 1e-9) * kHubStepMm;
  }
  // One radius for the structure, the largest any node needs: congruent members, cut back by
  // the radii of the hubs at their ends, then stay congruent (per node class they would not: the
  // members of one class meet hubs of different classes).
  const double r = h.empty() ? 0.0 : *std::max_element(h.begin(), h.end());
  std::fill(h.begin(), h.end(), r);
  return h;
}

double shortestCut(const fabrication::FabricationModel& model, const BeamSection& section,
                   const ConnectionOptions& options, std::string* id) {
  const std::vector<double> h = requiredHubRadii(model, section, options);
  double best = std::numeric_limits<double>::infinity();
  if (id) id->clear();
  for (const auto& part : model.parts) {
    if (part.kind != PartKind::kBeam && part.kind != PartKind::kWeb) continue;
    if (part.element < 0 || part.element >= static_cast<int>(model.members.size())) continue;
    const auto& m = model.members[part.element];
    const double clear = m.length - h[m.nodes[0]] - h[m.nodes[1]];
    if (clear < best) {
      best = clear;
      if (id) *id = part.id;
    }
  }
  return best;
}

std::vector<BeamSection> standardSections(BeamSection::Shape shape) {
  std::vector<BeamSection> out;
  if (shape == BeamSection::Shape::kCircular) {
    for (double d : {21.3, 26.9, 33.7, 42.4, 48.3, 60.3, 76.1, 88.9, 114.3}) {
      BeamSection s;
      s.shape = shape;
      s.diameterMm = d;
      out.push_back(s);
    }
    return out;
  }
  for (double w : {10.0, 15.0, 20.0, 25.0, 30.0, 40.0, 50.0, 60.0, 80.0, 100.0}) {
    BeamSection s;
    s.widthMm = w;
    s.heightMm = 2 * w;
    out.push_back(s);
  }
  return out;
}

Result<BeamSection> fittingSection(const fabrication::FabricationModel& model,
                                   const BeamSection& largest, const ConnectionOptions& options) {
  const auto table = standardSections(largest.shape);
  for (auto it = table.rbegin(); it != table.rend(); ++it) {
    const bool smaller = largest.shape == BeamSection::Shape::kCircular
                             ? it->diameterMm <= largest.diameterMm
                             : it->widthMm <= largest.widthMm && it->heightMm <= largest.heightMm;
    if (smaller && shortestCut(model, *it, options) >= kMinClearMm) return *it;
  }
  return Status::invalidInput("no standard section fits the shortest member");
}

fabrication::FabricationModel connectedModel(const fabrication::FabricationModel& model,
                                             const BeamSection& section,
                                             const ConnectionOptions& options,
                                             ConnectionSummary* summary) {
  fabrication::FabricationModel out = model;
  const std::vector<double> h = requiredHubRadii(model, section, options);
  const double hh = halfHeight(section);
  for (size_t v = 0; v < out.nodes.size(); ++v) {
    auto& n = out.nodes[v];
    n.hubRadiusMm = h[v];
  }
  ConnectionSummary s;
  s.minHubRadiusMm = h.empty() ? 0.0 : *std::min_element(h.begin(), h.end());
  s.maxHubRadiusMm = h.empty() ? 0.0 : *std::max_element(h.begin(), h.end());
  s.shortestClearMm = std::numeric_limits<double>::infinity();
  for (auto& m : out.members) {
    const Vec3 x = (m.ends[1] - m.ends[0]).normalized();
    const double r0 = h[m.nodes[0]], r1 = h[m.nodes[1]];
    m.endCuts[0].point = m.ends[0] + r0 * x;
    m.endCuts[0].normal = -x;
    m.endCuts[1].point = m.ends[1] - r1 * x;
    m.endCuts[1].normal = x;
    m.endAngles = {0.0, 0.0};
  }
  // Crossing diagonals (square frames: the two diagonals of a side face cross at its middle):
  // each class of them moved along its sections' y by half the section's width plus half the
  // bearing, so the two of a crossing pass each other (both run from the top layer down, so their
  // y point opposite ways across the face); their spigots move with them.
  {
    const double sizeMm = section.size();
    std::vector<int> webs;
    double cell = 0;
    for (size_t i = 0; i < out.members.size(); ++i)
      if (out.members[i].kind == PartKind::kWeb) {
        webs.push_back(static_cast<int>(i));
        cell = std::max(cell, out.members[i].length);
      }
    std::vector<char> crossing(out.members.size(), 0);
    if (cell > 0) {
      std::map<std::array<long, 3>, std::vector<int>> grid;
      auto key = [&](const Vec3& p) {
        return std::array<long, 3>{static_cast<long>(std::floor(p.x() / cell)),
                                   static_cast<long>(std::floor(p.y() / cell)),
                                   static_cast<long>(std::floor(p.z() / cell))};
      };
      for (int i : webs)
        grid[key(0.5 * (out.members[i].ends[0] + out.members[i].ends[1]))].push_back(i);
      for (int i : webs) {
        const auto& a = out.members[i];
        const auto k = key(0.5 * (a.ends[0] + a.ends[1]));
        for (long dx = -1; dx <= 1; ++dx)
          for (long dy = -1; dy <= 1; ++dy)
            for (long dz = -1; dz <= 1; ++dz) {
              auto it = grid.find({k[0] + dx, k[1] + dy, k[2] + dz});
              if (it == grid.end()) continue;
              for (int j : it->second) {
                if (j <= i) continue;
                const auto& b = out.members[j];
                if (a.nodes[0] == b.nodes[0] || a.nodes[0] == b.nodes[1] ||
                    a.nodes[1] == b.nodes[0] || a.nodes[1] == b.nodes[1])
                  continue;
                // The closest points of the two axes, inside both and nearer than the section.
                const Vec3 u = a.ends[1] - a.ends[0], v = b.ends[1] - b.ends[0];
                const Vec3 w = a.ends[0] - b.ends[0];
                const double A = u.dot(u), B = u.dot(v), C = v.dot(v), D = u.dot(w), E = v.dot(w);
                const double den = A * C - B * B;
                if (!(den > 1e-9 * A * C)) continue;
                const double sa = (B * E - C * D) / den, sb = (A * E - B * D) / den;
                if (sa <= 0.05 || sa >= 0.95 || sb <= 0.05 || sb >= 0.95) continue;
                if (((a.ends[0] + sa * u) - (b.ends[0] + sb * v)).norm() >= 2 * sizeMm) continue;
                crossing[i] = crossing[j] = 1;
              }
            }
      }
    }
    const double aside = (section.shape == BeamSection::Shape::kCircular ? 0.5 * section.diameterMm
                                                                          : 0.5 * section.widthMm) +
                         0.5 * options.bearingMm;
    for (const auto& c : out.classes) {
      if (c.kind != PartKind::kWeb) continue;
      bool any = false;
      for (const auto& cm : c.members) any = any || crossing[out.parts[cm.part].element];
      if (!any) continue;
      for (const auto& cm : c.members) {
        auto& m = out.members[out.parts[cm.part].element];
        const Vec3 shift = aside * m.sectionFrame.col(1);
        for (int e = 0; e < 2; ++e) {
          m.ends[e] += shift;
          m.endCuts[e].point += shift;
        }
        ++s.crossingMembers;
      }
    }
  }
  // Spigots: half the hub radius, shorter where a member is too short for the two spigots in it
  // (each at most 45 % of the member's cut length); the shortest of the node's class.
  std::vector<double> spigot(out.nodes.size());
  for (size_t v = 0; v < out.nodes.size(); ++v) {
    spigot[v] = 0.5 * h[v];
    for (int mi : out.nodes[v].members) {
      const auto& m = out.members[mi];
      spigot[v] = std::min(spigot[v], 0.45 * (m.length - h[m.nodes[0]] - h[m.nodes[1]]));
    }
  }
  for (const auto& c : out.classes) {
    if (c.kind != PartKind::kNode) continue;
    double r = std::numeric_limits<double>::infinity();
    for (const auto& m : c.members) r = std::min(r, spigot[out.parts[m.part].element]);
    for (const auto& m : c.members) spigot[out.parts[m.part].element] = r;
  }
  for (size_t v = 0; v < out.nodes.size(); ++v)
    out.nodes[v].spigotLengthMm = std::max(spigot[v], 1e-3);
  for (const auto& part : out.parts)
    if (part.kind == PartKind::kBeam || part.kind == PartKind::kWeb) {
      const auto& m = out.members[part.element];
      const double clear = m.length - h[m.nodes[0]] - h[m.nodes[1]];
      if (clear < s.shortestClearMm) {
        s.shortestClearMm = clear;
        s.shortestMember = part.id;
      }
    }
  for (auto& c : out.classes)
    if (c.kind == PartKind::kBeam || c.kind == PartKind::kWeb) c.dimensions.endAngles = {0.0, 0.0};
  // Panels on their supports: offset so that the least gap between a panel and the top face of
  // a member under one of its edges is the bearing (the panel's fold against the top face and a
  // curved edge's sagitta toward the member take more than half the section height).
  s.panelOffsetMm = panelOffset(out, section, options.bearingMm);
  for (auto& p : out.panels) {
    auto& surf = p.surface;
    if (surf.type == PanelSurfaceType::kBilinear || surf.type == PanelSurfaceType::kPlanar) {
      for (size_t k = 0; k < surf.corners.size() && k < p.vertices.size(); ++k) {
        const Vec3 d = s.panelOffsetMm * out.nodes[p.vertices[k]].normal;
        surf.corners[k] += d;
        if (k < p.jointOutline.size()) p.jointOutline[k] += d;
      }
    } else if (evaluable(surf)) {
      surf.offsetMm = s.panelOffsetMm;
      if (p.jointOutline.size() == p.vertices.size())
        for (size_t k = 0; k < p.jointOutline.size(); ++k)
          p.jointOutline[k] += s.panelOffsetMm * out.nodes[p.vertices[k]].normal;
      for (size_t k = 0; k < surf.corners.size(); ++k) {
        static const double st[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
        if (evaluable(surf)) surf.corners[k] = surf.point(st[k][0], st[k][1]);
      }
    }
    Vec3 c = Vec3::Zero();
    for (const Vec3& q : surf.corners) c += q;
    if (!surf.corners.empty()) p.centre = c / static_cast<double>(surf.corners.size());
  }
  // Hubs cut to the undersides of their panels, half the bearing below the panel's tangent plane
  // at its corner (the members' top faces are at least the bearing below it).
  for (const auto& p : out.panels) {
    const auto& surf = p.surface;
    if (!evaluable(surf) || p.vertices.size() != 4) continue;
    for (int k = 0; k < 4; ++k) {
      auto& node = out.nodes[p.vertices[k]];
      const Vec3 c = surf.point(kCorner[k][0], kCorner[k][1]);
      const int l = (k + 1) % 4, j = (k + 3) % 4;
      const double d = 1e-3;
      const Vec3 a = surf.point(kCorner[k][0] + d * (kCorner[l][0] - kCorner[k][0]),
                                kCorner[k][1] + d * (kCorner[l][1] - kCorner[k][1]));
      const Vec3 b = surf.point(kCorner[k][0] + d * (kCorner[j][0] - kCorner[k][0]),
                                kCorner[k][1] + d * (kCorner[j][1] - kCorner[k][1]));
      Vec3 nrm = (a - c).cross(b - c);
      if (!(nrm.norm() > 0)) continue;
      nrm.normalize();
      if (nrm.dot(node.normal) < 0) nrm = -nrm;
      node.capNormals.push_back(nrm);
      node.capDistancesMm.push_back(nrm.dot(c - node.position) - 0.5 * options.bearingMm);
    }
  }
  if (summary) *summary = s;
  return out;
}

}  // namespace rotpatch::exporters
