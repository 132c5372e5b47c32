#include "exporters/step_parts.h"

namespace rotpatch::exporters {

using fabrication::PanelSurfaceType;
using fabrication::PartKind;

namespace {

/// x -> M (R^-1 (x - t)): from the structure into the local frame, then the optional mirror.
struct ToLocal {
  Mat3 Rinv = Mat3::Identity();
  Vec3 t = Vec3::Zero();
  Mat3 M = Mat3::Identity();
  Vec3 point(const Vec3& x) const { return M * (Rinv * (x - t)); }
  Vec3 vector(const Vec3& v) const { return M * (Rinv * v); }
  bool mirror() const { return M.determinant() < 0; }
};

fabrication::PanelSurface localSurface(const fabrication::PanelSurface& s, const ToLocal& f) {
  fabrication::PanelSurface out = s;
  for (Vec3& p : out.corners) p = f.point(p);
  for (Vec3& p : out.grid) p = f.point(p);
  out.axisPoint = f.point(s.axisPoint);
  out.axisDir = f.vector(s.axisDir).normalized();
  for (int i = 0; i < out.profileControlPoints.rows(); ++i)
    out.profileControlPoints.row(i) =
        f.point(s.profileControlPoints.row(i).transpose()).transpose();
  if (f.mirror()) {
    // M R(a, theta) M^-1 = R(M a, -theta) for a reflection M.
    out.angle0 = -s.angle0;
    out.angle1 = -s.angle1;
  }
  return out;
}

}  // namespace

Result<StepPrototype> classPrototype(const fabrication::FabricationModel& model, int classIndex,
                                     bool mirror, const std::array<double, 3>& colour) {
  const auto& c = model.classes[classIndex];
  if (c.prototypePart < 0 || c.prototypePart >= static_cast<int>(model.parts.size()))
    return Status::invalidInput("class " + c.id + ": no prototype part");
  const auto& part = model.parts[c.prototypePart];
  ToLocal f;
  f.Rinv = c.localFrame.R.inverse();
  f.t = c.localFrame.t;
  if (mirror) f.M = Vec3(1, 1, -1).asDiagonal();
  StepPrototype p;
  p.name = mirror ? c.id + "-mirror" : c.id;
  p.colour = colour;
  const int e = part.element;
  switch (c.kind) {
    case PartKind::kPanel: {
      if (e < 0 || e >= static_cast<int>(model.panels.size()))
        return Status::invalidInput("class " + c.id + ": prototype part " + part.id +
                                    " is no panel");
      const auto& panel = model.panels[e];
      p.kind = StepShapeKind::kPanel;
      fabrication::PanelSurface s = panel.surface;
      const bool joint = model.jointWidthMm > 0 && panel.jointOutline.size() == s.corners.size();
      if (joint && (s.type == PanelSurfaceType::kBilinear || s.type == PanelSurfaceType::kPlanar))
        s.corners = panel.jointOutline;
      else if (joint)
        p.panelInsetMm = 0.5 * model.jointWidthMm;
      p.panel = localSurface(s, f);
      p.panelFront = f.vector(panel.normal).normalized();
      break;
    }
    case PartKind::kBeam:
    case PartKind::kWeb: {
      if (e < 0 || e >= static_cast<int>(model.members.size()))
        return Status::invalidInput("class " + c.id + ": prototype part " + part.id +
                                    " is no member");
      const auto& m = model.members[e];
      p.kind = StepShapeKind::kBeam;
      p.beamEnds = {f.point(m.ends[0]), f.point(m.ends[1])};
      for (int k = 0; k < 3; ++k) p.beamFrame.col(k) = f.vector(m.sectionFrame.col(k));
      for (int k = 0; k < 2; ++k) {
        p.beamCuts[k].point = f.point(m.endCuts[k].point);
        p.beamCuts[k].normal = f.vector(m.endCuts[k].normal).normalized();
      }
      break;
    }
    case PartKind::kNode: {
      if (e < 0 || e >= static_cast<int>(model.nodes.size()))
        return Status::invalidInput("class " + c.id + ": prototype part " + part.id +
                                    " is no node");
      const auto& n = model.nodes[e];
      p.kind = StepShapeKind::kNode;
      p.nodePosition = f.point(n.position);
      p.nodeNormal = f.vector(n.normal).normalized();
      p.hubRadiusMm = n.hubRadiusMm;
      p.spigotLengthMm = n.spigotLengthMm;
      for (size_t k = 0; k < n.capNormals.size() && k < n.capDistancesMm.size(); ++k) {
        p.hubCapNormals.push_back(f.vector(n.capNormals[k]).normalized());
        p.hubCapDistancesMm.push_back(n.capDistancesMm[k]);
      }
      for (int mi : n.members) {
        if (mi < 0 || mi >= static_cast<int>(model.members.size()))
          return Status::invalidInput("node " + part.id + ": a member index out of range");
        const auto& m = model.members[mi];
        const int end = m.nodes[0] == e ? 0 : 1;
        const int otherNode = m.nodes[1 - end];
        // The direction to the other node (a member moved aside stays parallel to it); the
        // member's end relative to this node is where its spigot sits.
        const Vec3 other = otherNode >= 0 && otherNode < static_cast<int>(model.nodes.size())
                               ? model.nodes[otherNode].position
                               : m.ends[1 - end];
        p.nodeDirections.push_back(f.vector(other - n.position).normalized());
        p.nodeSpigotOffsets.push_back(f.vector(m.ends[end] - n.position));
      }
      break;
    }
  }
  return p;
}

Result<StepParts> stepParts(const fabrication::FabricationModel& model,
                            const std::vector<std::array<double, 3>>& colours) {
  StepParts out;
  const Mat3 M = Vec3(1, 1, -1).asDiagonal();
  for (size_t ci = 0; ci < model.classes.size(); ++ci) {
    const auto& c = model.classes[ci];
    const std::array<double, 3> colour =
        ci < colours.size() ? colours[ci] : std::array<double, 3>{0.8, 0.8, 0.8};
    int proper = -1, mirrored = -1;
    for (const auto& m : c.members) {
      if (m.part < 0 || m.part >= static_cast<int>(model.parts.size()))
        return Status::invalidInput("class " + c.id + ": a member's part is missing");
      const bool mirror = m.placement.isMirror();
      int& slot = mirror ? mirrored : proper;
      if (slot < 0) {
        auto proto = classPrototype(model, static_cast<int>(ci), mirror, colour);
        if (!proto) return proto.status();
        slot = static_cast<int>(out.prototypes.size());
        out.prototypes.push_back(std::move(proto.value()));
        out.prototypeClass.push_back(static_cast<int>(ci));
        out.mirrored.push_back(mirror);
      }
      StepInstance in;
      in.prototype = slot;
      in.name = model.parts[m.part].id;
      in.placement.R = mirror ? Mat3(m.placement.R * M) : m.placement.R;
      in.placement.t = m.placement.t;
      out.instances.push_back(in);
      out.instancePart.push_back(m.part);
    }
  }
  return out;
}

}  // namespace rotpatch::exporters
