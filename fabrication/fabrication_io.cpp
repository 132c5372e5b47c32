#include "fabrication/fabrication_io.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "fabrication/parts.h"
#include "geometry/core/atomic_file.h"
#include "geometry/core/json_format.h"

namespace rotpatch::fabrication {

namespace {

using nlohmann::json;
namespace fs = std::filesystem;

json j3(const Vec3& v) { return json::array({v.x(), v.y(), v.z()}); }
json jPoints(const std::vector<Vec3>& pts) {
  json a = json::array();
  for (const auto& p : pts) a.push_back(j3(p));
  return a;
}
json jMat(const Mat3& R) {
  json a = json::array();
  for (int r = 0; r < 3; ++r) a.push_back(json::array({R(r, 0), R(r, 1), R(r, 2)}));
  return a;
}

/// Reading with errors that name the file.
struct Reader {
  std::string file;
  std::string error;
  bool ok() const { return error.empty(); }
  void fail(const std::string& what) {
    if (error.empty()) error = file + ": " + what;
  }
  double num(const json& j, const char* key) {
    if (!j.is_object() || !j.contains(key) || !j[key].is_number()) {
      fail(std::string("missing or non-numeric \"") + key + "\"");
      return 0.0;
    }
    return j[key].get<double>();
  }
  int integer(const json& j, const char* key, int fallback = -1) {
    if (!j.is_object() || !j.contains(key)) return fallback;
    if (!j[key].is_number_integer()) {
      fail(std::string("non-integer \"") + key + "\"");
      return fallback;
    }
    return j[key].get<int>();
  }
  std::string str(const json& j, const char* key) {
    if (!j.is_object() || !j.contains(key) || !j[key].is_string()) {
      fail(std::string("missing or non-string \"") + key + "\"");
      return {};
    }
    return j[key].get<std::string>();
  }
  bool boolean(const json& j, const char* key, bool fallback = false) {
    if (!j.is_object() || !j.contains(key)) return fallback;
    if (!j[key].is_boolean()) {
      fail(std::string("non-boolean \"") + key + "\"");
      return fallback;
    }
    return j[key].get<bool>();
  }
  Vec3 vec(const json& j) {
    Vec3 v = Vec3::Zero();
    if (!j.is_array() || j.size() != 3) {
      fail("a point is not a list of 3 numbers");
      return v;
    }
    for (int k = 0; k < 3; ++k) {
      if (!j[k].is_number()) {
        fail("a coordinate is not a number");
        return v;
      }
      v[k] = j[k].get<double>();
    }
    return v;
  }
  Vec3 vec(const json& j, const char* key) {
    if (!j.is_object() || !j.contains(key)) {
      fail(std::string("missing \"") + key + "\"");
      return Vec3::Zero();
    }
    return vec(j[key]);
  }
  std::vector<Vec3> points(const json& j) {
    std::vector<Vec3> out;
    if (!j.is_array()) {
      fail("points are not a list");
      return out;
    }
    for (const auto& p : j) out.push_back(vec(p));
    return out;
  }
  Mat3 mat(const json& j) {
    Mat3 R = Mat3::Identity();
    if (!j.is_array() || j.size() != 3) {
      fail("a rotation is not 3 x 3");
      return R;
    }
    for (int r = 0; r < 3; ++r) {
      const Vec3 row = vec(j[r]);
      R.row(r) = row.transpose();
    }
    return R;
  }
  std::vector<int> ints(const json& j) {
    std::vector<int> out;
    if (!j.is_array()) {
      fail("an index list is not a list");
      return out;
    }
    for (const auto& x : j) {
      if (!x.is_number_integer()) {
        fail("an index is not an integer");
        return out;
      }
      out.push_back(x.get<int>());
    }
    return out;
  }
  std::vector<double> nums(const json& j) {
    std::vector<double> out;
    if (!j.is_array()) return out;
    for (const auto& x : j)
      if (x.is_number()) out.push_back(x.get<double>());
    return out;
  }
};

bool kindOf(const std::string& s, PartKind& k) {
  for (PartKind c : {PartKind::kPanel, PartKind::kNode, PartKind::kBeam, PartKind::kWeb})
    if (s == partKindName(c)) {
      k = c;
      return true;
    }
  return false;
}

Layer layerOf(const std::string& s) {
  if (s == "bottom") return Layer::kBottom;
  if (s == "web") return Layer::kWeb;
  return Layer::kTop;
}

Status writeText(const std::string& path, const std::string& text) {
  return writeFileAtomically(path, [&](std::ostream& os) {
    os << text;
    return true;
  });
}

std::string partsJson(const FabricationModel& model) {
  json j;
  stampFormat(j, "parts");
  j["units"] = "mm";
  j["tolerance_mm"] = model.toleranceMm;
  j["allow_mirror"] = model.allowMirror;
  json totals;
  for (PartKind k : {PartKind::kPanel, PartKind::kNode, PartKind::kBeam, PartKind::kWeb})
    totals[partKindName(k)] = model.count(k);
  j["totals"] = totals;
  j["classes"] = json::array();
  for (const auto& c : model.classes) {
    json jc;
    jc["id"] = c.id;
    jc["kind"] = partKindName(c.kind);
    jc["count"] = c.count();
    jc["prototype"] = {{"points", jPoints(c.prototype)}};
    jc["members"] = json::array();
    for (const auto& m : c.members) {
      json jm;
      jm["part"] = model.parts[m.part].id;
      jm["rotation"] = jMat(m.placement.R);
      jm["translation"] = j3(m.placement.t);
      jm["residual_mm"] = m.residualMm;
      jm["correspondence"] = m.correspondence;
      jc["members"].push_back(std::move(jm));
    }
    j["classes"].push_back(std::move(jc));
  }
  j["parts"] = json::array();
  for (const auto& p : model.parts) {
    json jp;
    jp["id"] = p.id;
    jp["kind"] = partKindName(p.kind);
    jp["class"] = p.classIndex >= 0 ? model.classes[p.classIndex].id : "";
    jp["layer"] = layerName(p.layer);
    jp["points"] = jPoints(p.points);
    if (p.patch >= 0) jp["patch"] = p.patch;
    if (p.row >= 0) jp["row"] = p.row;
    if (p.position >= 0) jp["position"] = p.position;
    jp["element"] = p.element;
    if (p.rowIndex >= 0) jp["row_index"] = p.rowIndex;
    j["parts"].push_back(std::move(jp));
  }
  return j.dump(1) + "\n";
}

json surfaceJson(const PanelSurface& s) {
  json j;
  j["type"] = panelSurfaceTypeName(s.type);
  j["corners"] = jPoints(s.corners);
  if (s.type == PanelSurfaceType::kRotational) {
    j["axis_point"] = j3(s.axisPoint);
    j["axis_direction"] = j3(s.axisDir);
    json cps = json::array();
    for (int i = 0; i < s.profileControlPoints.rows(); ++i)
      cps.push_back(j3(s.profileControlPoints.row(i).transpose()));
    j["profile_control_points"] = cps;
    j["angle0"] = s.angle0;
    j["angle1"] = s.angle1;
    j["u_range"] = {s.u0, s.u1};
    j["v_range"] = {s.v0, s.v1};
    json uv = json::array();
    for (const auto& p : s.cornerUV) uv.push_back({p.x(), p.y()});
    j["corner_uv"] = uv;
  }
  if (s.type == PanelSurfaceType::kGrid) {
    j["grid_size"] = s.gridSize;
    j["grid"] = jPoints(s.grid);
  }
  return j;
}

std::string modelJson(const FabricationModel& model) {
  json j;
  stampFormat(j, "model");
  j["input_unit_mm"] = model.inputUnitMm;
  j["scale"] = model.scale;
  j["frame"] = frameTypeName(model.frame);
  j["depth_mm"] = model.depthMm;
  j["diagonals"] = model.diagonals;
  j["panels"] = panelTypeName(model.panelType);
  j["joint_width_mm"] = model.jointWidthMm;
  j["node_setback_mm"] = model.nodeSetbackMm;
  json panels = json::array();
  for (const auto& p : model.panels) {
    json jp;
    jp["face"] = p.face;
    jp["vertices"] = p.vertices;
    jp["normal"] = j3(p.normal);
    jp["centre"] = j3(p.centre);
    jp["planarity_mm"] = p.planarityDeviation;
    jp["joint_outline"] = jPoints(p.jointOutline);
    jp["transition"] = p.transition;
    jp["surface"] = surfaceJson(p.surface);
    panels.push_back(std::move(jp));
  }
  j["panel_list"] = std::move(panels);
  json nodes = json::array();
  for (const auto& n : model.nodes) {
    json jn;
    jn["layer"] = layerName(n.layer);
    jn["source"] = n.source;
    jn["position"] = j3(n.position);
    jn["normal"] = j3(n.normal);
    jn["members"] = n.members;
    jn["boundary"] = n.boundary;
    nodes.push_back(std::move(jn));
  }
  j["nodes"] = std::move(nodes);
  json members = json::array();
  for (const auto& m : model.members) {
    json jm;
    jm["kind"] = partKindName(m.kind);
    jm["layer"] = layerName(m.layer);
    jm["nodes"] = {m.nodes[0], m.nodes[1]};
    jm["ends"] = jPoints({m.ends[0], m.ends[1]});
    jm["end_normals"] = jPoints({m.endNormals[0], m.endNormals[1]});
    jm["length_mm"] = m.length;
    jm["end_cuts"] = json::array();
    for (const auto& c : m.endCuts)
      jm["end_cuts"].push_back({{"point", j3(c.point)}, {"normal", j3(c.normal)}});
    jm["end_angles"] = {m.endAngles[0], m.endAngles[1]};
    jm["section_frame"] = jMat(m.sectionFrame);
    jm["twist"] = m.twist;
    jm["edge"] = m.edge;
    members.push_back(std::move(jm));
  }
  j["members"] = std::move(members);
  json classes = json::array();
  for (const auto& c : model.classes) {
    json jc;
    jc["id"] = c.id;
    jc["prototype_part"] = model.parts[c.prototypePart].id;
    jc["local_frame"] = {{"rotation", jMat(c.localFrame.R)}, {"translation", j3(c.localFrame.t)}};
    jc["max_residual_mm"] = c.maxResidualMm;
    const auto& d = c.dimensions;
    jc["dimensions"] = {{"edge_lengths_mm", d.edgeLengths},
                        {"diagonals_mm", d.diagonals},
                        {"area_mm2", d.area},
                        {"planarity_mm", d.planarityDeviation},
                        {"length_mm", d.length},
                        {"end_angles", {d.endAngles[0], d.endAngles[1]}},
                        {"twist", d.twist},
                        {"member_angles", d.memberAngles},
                        {"member_normal_angles", d.memberNormalAngles}};
    classes.push_back(std::move(jc));
  }
  j["classes"] = std::move(classes);
  json rows = json::array();
  for (const auto& r : model.rows) {
    json jr;
    jr["kind"] = partKindName(r.kind);
    jr["layer"] = layerName(r.layer);
    jr["patch"] = r.patch;
    jr["row"] = r.row;
    json ids = json::array();
    for (int p : r.parts) ids.push_back(model.parts[p].id);
    jr["parts"] = ids;
    jr["closed"] = r.closed;
    jr["class"] = r.classIndex >= 0 ? model.classes[r.classIndex].id : "";
    jr["has_rotation"] = r.hasRotation;
    if (r.hasRotation) {
      jr["axis_point"] = j3(r.axisPoint);
      jr["axis_direction"] = j3(r.axisDir);
      jr["step_angle"] = r.stepAngle;
      jr["rotation_residual_mm"] = r.rotationResidualMm;
    }
    rows.push_back(std::move(jr));
  }
  j["rows"] = std::move(rows);
  return j.dump(1) + "\n";
}

std::string join(const std::vector<double>& v, double factor = 1.0) {
  std::ostringstream s;
  s << std::setprecision(10);
  for (size_t i = 0; i < v.size(); ++i) s << (i ? ";" : "") << v[i] * factor;
  return s.str();
}

}  // namespace

std::string frameObj(const FabricationModel& model) {
  std::ostringstream s;
  s << std::setprecision(17);
  s << "# rotpatch fabricate: every part, grouped per class (mm)\n";
  int next = 1;
  auto vertex = [&](const Vec3& p) {
    s << "v " << p.x() << " " << p.y() << " " << p.z() << "\n";
    return next++;
  };
  for (const auto& c : model.classes) {
    s << "g " << c.id << "\n";
    for (const auto& m : c.members) {
      const Part& p = model.parts[m.part];
      switch (p.kind) {
        case PartKind::kPanel: {
          const Panel& panel = model.panels[p.element];
          const auto& surf = panel.surface;
          const bool curved = surf.corners.size() == 4 &&
                              surf.type != PanelSurfaceType::kBilinear &&
                              surf.type != PanelSurfaceType::kPlanar;
          if (!curved) {
            std::vector<int> ids;
            for (const auto& q : surf.corners) ids.push_back(vertex(q));
            s << "f";
            for (int id : ids) s << " " << id;
            s << "\n";
          } else {
            constexpr int k = 4;
            std::vector<int> ids;
            for (int b = 0; b <= k; ++b)
              for (int a = 0; a <= k; ++a)
                ids.push_back(vertex(surf.point(double(a) / k, double(b) / k)));
            for (int b = 0; b < k; ++b)
              for (int a = 0; a < k; ++a)
                s << "f " << ids[b * (k + 1) + a] << " " << ids[b * (k + 1) + a + 1] << " "
                  << ids[(b + 1) * (k + 1) + a + 1] << " " << ids[(b + 1) * (k + 1) + a] << "\n";
          }
          break;
        }
        case PartKind::kNode: {
          const int id = vertex(model.nodes[p.element].position);
          s << "p " << id << "\n";
          break;
        }
        default: {
          // The member's axis between its end cuts.
          const Member& mem = model.members[p.element];
          const Vec3 d = mem.ends[1] - mem.ends[0];
          Vec3 at[2] = {mem.ends[0], mem.ends[1]};
          for (int e = 0; e < 2; ++e) {
            const Vec3& n = mem.endCuts[e].normal;
            const double c = d.dot(n);
            if (std::abs(c) > 1e-12 * d.norm() * n.norm())
              at[e] = mem.ends[e] + ((mem.endCuts[e].point - mem.ends[e]).dot(n) / c) * d;
          }
          const int a = vertex(at[0]);
          const int b = vertex(at[1]);
          s << "l " << a << " " << b << "\n";
          break;
        }
      }
    }
  }
  return s.str();
}

std::string scheduleCsv(const FabricationModel& model) {
  constexpr double kDeg = 180.0 / 3.14159265358979323846;
  std::ostringstream s;
  s << std::setprecision(10);
  s << "kind,class,count,length_mm,end_angle_0_deg,end_angle_1_deg,twist_deg,edge_lengths_mm,"
       "diagonals_mm,area_mm2,planarity_mm,member_angles_deg,max_residual_mm\n";
  for (const auto& c : model.classes) {
    const auto& d = c.dimensions;
    s << partKindName(c.kind) << "," << c.id << "," << c.count() << ",";
    const bool member = c.kind == PartKind::kBeam || c.kind == PartKind::kWeb;
    if (member)
      s << d.length << "," << d.endAngles[0] * kDeg << "," << d.endAngles[1] * kDeg << ","
        << d.twist * kDeg;
    else
      s << ",,,";
    s << "," << join(d.edgeLengths) << "," << join(d.diagonals) << ",";
    if (c.kind == PartKind::kPanel)
      s << d.area << "," << d.planarityDeviation;
    else
      s << ",";
    s << "," << join(d.memberAngles, kDeg) << "," << c.maxResidualMm << "\n";
  }
  return s.str();
}

Status writeFabrication(const std::string& dir, const FabricationModel& model) {
  ROTPATCH_RETURN_IF_ERROR(makeDirectories(dir));
  const std::string parts = partsJson(model), mj = modelJson(model), csv = scheduleCsv(model),
                    obj = frameObj(model);
  const std::vector<std::pair<std::string, const std::string*>> files = {
      {"model.json", &mj}, {"schedule.csv", &csv}, {"frame.obj", &obj}, {"parts.json", &parts}};
  std::vector<std::string> written;
  for (const auto& [file, text] : files) {
    const std::string path = (fs::path(dir) / file).string();
    Status st = writeText(path, *text);
    if (!st) {
      std::error_code ec;
      for (const auto& w : written) fs::remove(w, ec);
      return st;
    }
    written.push_back(path);
  }
  return Status::ok();
}

namespace {

/// Reads a JSON file; an error names the file (missing, unreadable, not JSON).
Status parseJsonFile(const std::string& path, json& out) {
  std::ifstream in(path);
  if (!in) return Status::invalidInput(path + ": file does not exist or cannot be read");
  try {
    in >> out;
  } catch (const std::exception&) {
    return Status::invalidInput(path + ": not valid JSON");
  }
  return Status::ok();
}

/// parts.json's parts into model.parts, with each part's index by id (partIndex).
Status readParts(const json& pj, Reader& r, FabricationModel& model,
                 std::map<std::string, int>& partIndex) {
  for (const auto& jp : pj["parts"]) {
    Part p;
    p.id = r.str(jp, "id");
    if (!kindOf(r.str(jp, "kind"), p.kind)) r.fail("unknown part kind in " + p.id);
    p.layer = jp.contains("layer") && jp["layer"].is_string() ? layerOf(jp["layer"]) : Layer::kTop;
    p.points = r.points(jp.value("points", json()));
    p.patch = r.integer(jp, "patch");
    p.row = r.integer(jp, "row");
    p.position = r.integer(jp, "position");
    p.element = r.integer(jp, "element");
    p.rowIndex = r.integer(jp, "row_index");
    if (partIndex.count(p.id)) r.fail("part id " + p.id + " appears twice");
    partIndex[p.id] = static_cast<int>(model.parts.size());
    model.parts.push_back(std::move(p));
    if (!r.ok()) return Status::invalidInput(r.error);
  }
  return Status::ok();
}

/// parts.json's classes (prototypes, members) into model.classes, with each class's index by
/// id (classIndex), and each part's class.
Status readClasses(const json& pj, Reader& r, const std::map<std::string, int>& partIndex,
                   FabricationModel& model, std::map<std::string, int>& classIndex) {
  std::vector<std::string> partClass;
  for (const auto& jp : pj["parts"]) partClass.push_back(jp.value("class", std::string()));
  for (const auto& jc : pj["classes"]) {
    CongruenceClass c;
    c.id = r.str(jc, "id");
    if (!kindOf(r.str(jc, "kind"), c.kind)) r.fail("unknown class kind in " + c.id);
    if (jc.contains("prototype") && jc["prototype"].contains("points"))
      c.prototype = r.points(jc["prototype"]["points"]);
    else
      r.fail("class " + c.id + " has no prototype points");
    if (!jc.contains("members") || !jc["members"].is_array())
      r.fail("class " + c.id + " has no members");
    for (const auto& jm : jc.value("members", json::array())) {
      ClassMember m;
      const std::string pid = r.str(jm, "part");
      auto it = partIndex.find(pid);
      if (it == partIndex.end()) {
        r.fail("class " + c.id + " names an unknown part " + pid);
        break;
      }
      m.part = it->second;
      m.placement.R = r.mat(jm.value("rotation", json()));
      m.placement.t = r.vec(jm, "translation");
      m.residualMm = r.num(jm, "residual_mm");
      if (jm.contains("correspondence")) {
        m.correspondence = r.ints(jm["correspondence"]);
      } else {
        m.correspondence.resize(c.prototype.size());
        for (size_t k = 0; k < c.prototype.size(); ++k) m.correspondence[k] = static_cast<int>(k);
      }
      c.members.push_back(std::move(m));
    }
    classIndex[c.id] = static_cast<int>(model.classes.size());
    model.classes.push_back(std::move(c));
    if (!r.ok()) return Status::invalidInput(r.error);
  }
  for (size_t i = 0; i < model.parts.size(); ++i) {
    auto it = classIndex.find(partClass[i]);
    model.parts[i].classIndex = it == classIndex.end() ? -1 : it->second;
  }
  return Status::ok();
}

/// model.json's settings: units, scale, frame, panels, joints.
void readModelSettings(const json& mj, Reader& m, FabricationModel& model) {
  model.inputUnitMm = m.num(mj, "input_unit_mm");
  model.scale = m.num(mj, "scale");
  const std::string frame = m.str(mj, "frame");
  model.frame = frame == "square"     ? FrameType::kSquare
                : frame == "diagonal" ? FrameType::kDiagonal
                                      : FrameType::kNone;
  model.depthMm = m.num(mj, "depth_mm");
  model.diagonals = m.boolean(mj, "diagonals");
  model.panelType =
      m.str(mj, "panels") == "rotational" ? PanelType::kRotational : PanelType::kBilinear;
  model.jointWidthMm = m.num(mj, "joint_width_mm");
  model.nodeSetbackMm = m.num(mj, "node_setback_mm");
}

/// A rotational panel surface's axis, profile, angles and parameter ranges (js: "surface").
void readRotationalSurface(const json& js, Reader& m, PanelSurface& s) {
  s.axisPoint = m.vec(js, "axis_point");
  s.axisDir = m.vec(js, "axis_direction");
  const auto cps = m.points(js.value("profile_control_points", json::array()));
  s.profileControlPoints.resize(static_cast<int>(cps.size()), 3);
  for (size_t i = 0; i < cps.size(); ++i) s.profileControlPoints.row(i) = cps[i].transpose();
  s.angle0 = m.num(js, "angle0");
  s.angle1 = m.num(js, "angle1");
  const auto ur = m.nums(js.value("u_range", json::array()));
  const auto vr = m.nums(js.value("v_range", json::array()));
  if (ur.size() == 2 && vr.size() == 2) {
    s.u0 = ur[0];
    s.u1 = ur[1];
    s.v0 = vr[0];
    s.v1 = vr[1];
  } else {
    m.fail("a rotational panel lacks its u/v range");
  }
  for (const auto& uv : js.value("corner_uv", json::array())) {
    const auto x = m.nums(uv);
    if (x.size() == 2) s.cornerUV.emplace_back(x[0], x[1]);
  }
  if (s.cornerUV.size() != s.corners.size() || cps.size() < 4)
    m.fail("a rotational panel lacks corner parameters or control points");
}

/// One panel of model.json's panel_list, with its surface.
Panel readPanel(const json& jp, Reader& m) {
  Panel p;
  p.face = m.integer(jp, "face");
  p.vertices = m.ints(jp.value("vertices", json::array()));
  p.normal = m.vec(jp, "normal");
  p.centre = m.vec(jp, "centre");
  p.planarityDeviation = m.num(jp, "planarity_mm");
  p.jointOutline = m.points(jp.value("joint_outline", json::array()));
  p.transition = m.boolean(jp, "transition");
  const json& js = jp.value("surface", json::object());
  const std::string type = m.str(js, "type");
  for (PanelSurfaceType t : {PanelSurfaceType::kPlanar, PanelSurfaceType::kBilinear,
                             PanelSurfaceType::kRotational, PanelSurfaceType::kGrid})
    if (type == panelSurfaceTypeName(t)) p.surface.type = t;
  p.surface.corners = m.points(js.value("corners", json::array()));
  if (p.surface.type == PanelSurfaceType::kRotational) readRotationalSurface(js, m, p.surface);
  if (p.surface.type == PanelSurfaceType::kGrid) {
    p.surface.gridSize = m.integer(js, "grid_size", 0);
    p.surface.grid = m.points(js.value("grid", json::array()));
    if (p.surface.gridSize < 2 ||
        static_cast<int>(p.surface.grid.size()) != p.surface.gridSize * p.surface.gridSize)
      m.fail("a grid panel has a wrong number of grid points");
  }
  return p;
}

/// model.json's nodes into model.nodes.
void readNodes(const json& mj, Reader& m, FabricationModel& model) {
  for (const auto& jn : mj.value("nodes", json::array())) {
    Node n;
    n.layer = layerOf(m.str(jn, "layer"));
    n.source = m.integer(jn, "source");
    n.position = m.vec(jn, "position");
    n.normal = m.vec(jn, "normal");
    n.members = m.ints(jn.value("members", json::array()));
    n.boundary = m.boolean(jn, "boundary");
    model.nodes.push_back(std::move(n));
  }
}

/// model.json's members into model.members; stops at a member without its two ends.
void readMembers(const json& mj, Reader& m, FabricationModel& model) {
  for (const auto& jm : mj.value("members", json::array())) {
    Member mem;
    if (!kindOf(m.str(jm, "kind"), mem.kind)) m.fail("unknown member kind");
    mem.layer = layerOf(m.str(jm, "layer"));
    const auto nodes = m.ints(jm.value("nodes", json::array()));
    const auto ends = m.points(jm.value("ends", json::array()));
    const auto normals = m.points(jm.value("end_normals", json::array()));
    if (nodes.size() != 2 || ends.size() != 2 || normals.size() != 2) {
      m.fail("a member lacks its two ends");
      break;
    }
    mem.nodes = {nodes[0], nodes[1]};
    mem.ends = {ends[0], ends[1]};
    mem.endNormals = {normals[0], normals[1]};
    mem.length = m.num(jm, "length_mm");
    const json& cuts = jm.value("end_cuts", json::array());
    if (cuts.size() == 2)
      for (int e = 0; e < 2; ++e) {
        mem.endCuts[e].point = m.vec(cuts[e], "point");
        mem.endCuts[e].normal = m.vec(cuts[e], "normal");
      }
    const auto ea = m.nums(jm.value("end_angles", json::array()));
    if (ea.size() == 2) mem.endAngles = {ea[0], ea[1]};
    mem.sectionFrame = m.mat(jm.value("section_frame", json()));
    mem.twist = m.num(jm, "twist");
    mem.edge = m.integer(jm, "edge");
    model.members.push_back(std::move(mem));
  }
}

/// model.json's class details (prototype part, local frame, dimensions) into the classes that
/// parts.json listed.
void readClassDetails(const json& mj, Reader& m, const std::map<std::string, int>& partIndex,
                      const std::map<std::string, int>& classIndex, FabricationModel& model) {
  for (const auto& jc : mj.value("classes", json::array())) {
    auto it = classIndex.find(m.str(jc, "id"));
    if (it == classIndex.end()) {
      m.fail("a class that parts.json does not list");
      break;
    }
    CongruenceClass& c = model.classes[it->second];
    auto pit = partIndex.find(m.str(jc, "prototype_part"));
    c.prototypePart = pit == partIndex.end() ? -1 : pit->second;
    const json& lf = jc.value("local_frame", json::object());
    c.localFrame.R = m.mat(lf.value("rotation", json()));
    c.localFrame.t = m.vec(lf, "translation");
    c.maxResidualMm = m.num(jc, "max_residual_mm");
    const json& d = jc.value("dimensions", json::object());
    c.dimensions.edgeLengths = m.nums(d.value("edge_lengths_mm", json::array()));
    c.dimensions.diagonals = m.nums(d.value("diagonals_mm", json::array()));
    c.dimensions.area = m.num(d, "area_mm2");
    c.dimensions.planarityDeviation = m.num(d, "planarity_mm");
    c.dimensions.length = m.num(d, "length_mm");
    const auto ea = m.nums(d.value("end_angles", json::array()));
    if (ea.size() == 2) c.dimensions.endAngles = {ea[0], ea[1]};
    c.dimensions.twist = m.num(d, "twist");
    c.dimensions.memberAngles = m.nums(d.value("member_angles", json::array()));
    c.dimensions.memberNormalAngles = m.nums(d.value("member_normal_angles", json::array()));
  }
}

/// model.json's rows into model.rows, their parts and class by id.
void readRows(const json& mj, Reader& m, const std::map<std::string, int>& partIndex,
              const std::map<std::string, int>& classIndex, FabricationModel& model) {
  for (const auto& jr : mj.value("rows", json::array())) {
    Row row;
    if (!kindOf(m.str(jr, "kind"), row.kind)) m.fail("unknown row kind");
    row.layer = layerOf(m.str(jr, "layer"));
    row.patch = m.integer(jr, "patch");
    row.row = m.integer(jr, "row");
    for (const auto& id : jr.value("parts", json::array())) {
      auto it = id.is_string() ? partIndex.find(id.get<std::string>()) : partIndex.end();
      if (it == partIndex.end()) {
        m.fail("a row names an unknown part");
        break;
      }
      row.parts.push_back(it->second);
    }
    row.closed = m.boolean(jr, "closed");
    auto cit = classIndex.find(jr.value("class", std::string()));
    row.classIndex = cit == classIndex.end() ? -1 : cit->second;
    row.hasRotation = m.boolean(jr, "has_rotation");
    if (row.hasRotation) {
      row.axisPoint = m.vec(jr, "axis_point");
      row.axisDir = m.vec(jr, "axis_direction");
      row.stepAngle = m.num(jr, "step_angle");
      row.rotationResidualMm = m.num(jr, "rotation_residual_mm");
    }
    model.rows.push_back(std::move(row));
  }
}

/// parts.json (pj) and model.json (mj) into a model; `reading` names the file being read.
Result<FabricationModel> readFabrication(const json& pj, const json& mj,
                                         const std::string& partsPath,
                                         const std::string& modelPath,
                                         const std::string*& reading) {
  FabricationModel model;
  Reader r{partsPath, {}};
  if (!pj.is_object() || !pj.contains("classes") || !pj.contains("parts"))
    return Status::invalidInput(partsPath + ": no \"classes\" and \"parts\"");
  model.units = r.str(pj, "units");
  model.toleranceMm = r.num(pj, "tolerance_mm");
  model.allowMirror = r.boolean(pj, "allow_mirror");
  std::map<std::string, int> partIndex, classIndex;
  ROTPATCH_RETURN_IF_ERROR(readParts(pj, r, model, partIndex));
  ROTPATCH_RETURN_IF_ERROR(readClasses(pj, r, partIndex, model, classIndex));
  reading = &modelPath;
  Reader m{modelPath, {}};
  if (!mj.is_object()) return Status::invalidInput(modelPath + ": not a JSON object");
  readModelSettings(mj, m, model);
  for (const auto& jp : mj.value("panel_list", json::array())) {
    model.panels.push_back(readPanel(jp, m));
    if (!m.ok()) return Status::invalidInput(m.error);
  }
  readNodes(mj, m, model);
  readMembers(mj, m, model);
  readClassDetails(mj, m, partIndex, classIndex, model);
  readRows(mj, m, partIndex, classIndex, model);
  if (!m.ok()) return Status::invalidInput(m.error);
  return model;
}

}  // namespace

Result<FabricationModel> loadFabrication(const std::string& dir) {
  const std::string partsPath = (fs::path(dir) / "parts.json").string();
  const std::string modelPath = (fs::path(dir) / "model.json").string();
  json pj, mj;
  ROTPATCH_RETURN_IF_ERROR(parseJsonFile(partsPath, pj));
  ROTPATCH_RETURN_IF_ERROR(parseJsonFile(modelPath, mj));
  ROTPATCH_RETURN_IF_ERROR(checkFormat(pj, "parts", partsPath));
  // model.json before format_version said "format": "rotpatch-fabrication-model", "version": 1.
  if (mj.is_object() && mj.value("format", json()) == "rotpatch-fabrication-model")
    mj.erase("format");
  ROTPATCH_RETURN_IF_ERROR(checkFormat(mj, "model", modelPath));
  // A value of another type than the one expected (a number for "class", a list for an object
  // read with value()) makes nlohmann::json throw; that is bad input in the file being read.
  // (Seen with tests/fuzz's fuzz_fabrication; uncaught, it ended `verify` and `export` with
  // "internal error", exit 1.)
  const std::string* reading = &partsPath;
  try {
    return readFabrication(pj, mj, partsPath, modelPath, reading);
  } catch (const json::exception& e) {
    std::string what = e.what();
    const size_t b = what.find("] ");
    if (what.rfind("[json.exception.", 0) == 0 && b != std::string::npos) what = what.substr(b + 2);
    return Status::invalidInput(*reading + ": a value of the wrong type (" + what + ")");
  }
}

}  // namespace rotpatch::fabrication
