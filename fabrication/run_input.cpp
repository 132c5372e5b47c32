#include "fabrication/run_input.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "geometry/core/atomic_file.h"
#include "geometry/core/json_format.h"
#include "geometry/input/mesh_check.h"
#include "geometry/input/mesh_io.h"

namespace rotpatch::fabrication {

namespace {

/// "row_<p>_<r>" -> (p, r); false otherwise.
bool parseRowGroup(const std::string& g, int& patch, int& row) {
  if (g.rfind("row_", 0) != 0) return false;
  const size_t us = g.find('_', 4);
  if (us == std::string::npos) return false;
  try {
    size_t n1 = 0, n2 = 0;
    patch = std::stoi(g.substr(4, us - 4), &n1);
    row = std::stoi(g.substr(us + 1), &n2);
    return n1 == us - 4 && n2 == g.size() - us - 1 && patch >= 0 && row >= 0;
  } catch (const std::exception&) {
    return false;
  }
}

Result<Vec3> vec3Of(const nlohmann::json& j, const std::string& what, const std::string& name) {
  if (!j.is_array() || j.size() != 3)
    return Status::invalidInput(name + ": " + what + " is not a list of 3 numbers");
  Vec3 v;
  for (int k = 0; k < 3; ++k) {
    if (!j[k].is_number()) return Status::invalidInput(name + ": " + what + " is not numeric");
    v[k] = j[k].get<double>();
  }
  if (!v.allFinite()) return Status::invalidInput(name + ": " + what + " is not finite");
  return v;
}

Result<std::vector<RunPatch>> readPatches(const std::string& path) {
  std::ifstream in(path);
  if (!in) return Status::io(path + ": cannot be read");
  nlohmann::json j;
  try {
    in >> j;
  } catch (const std::exception& e) {
    return Status::invalidInput(path + ": not valid JSON");
  }
  ROTPATCH_RETURN_IF_ERROR(checkFormat(j, "patches", path));
  if (!j.is_object() || !j.contains("patches") || !j["patches"].is_array())
    return Status::invalidInput(path + ": no \"patches\" list");
  std::vector<RunPatch> out;
  for (const auto& p : j["patches"]) {
    RunPatch rp;
    try {
      rp.id = p.at("id").get<int>();
      auto c = vec3Of(p.at("axis_point"), "axis_point", path);
      if (!c) return c.status();
      auto a = vec3Of(p.at("axis_direction"), "axis_direction", path);
      if (!a) return a.status();
      if (a->norm() < 1e-300) return Status::invalidInput(path + ": zero axis_direction");
      rp.patch.axisPoint = *c;
      rp.patch.axisDir = a->normalized();
      rp.patch.angle0 = p.at("angle0").get<double>();
      rp.patch.angle1 = p.at("angle1").get<double>();
      const auto& cps = p.at("profile_control_points");
      if (!cps.is_array() || cps.size() < 4)
        return Status::invalidInput(path + ": patch " + std::to_string(rp.id) +
                                    " has fewer than 4 profile control points");
      MatX3 ctrl(cps.size(), 3);
      for (size_t i = 0; i < cps.size(); ++i) {
        auto q = vec3Of(cps[i], "a profile control point", path);
        if (!q) return q.status();
        ctrl.row(i) = q->transpose();
      }
      rp.patch.profile = geometry::CubicBSpline(ctrl);
      rp.nU = p.at("n_u").get<int>();
      rp.nV = p.at("n_v").get<int>();
    } catch (const std::exception& e) {
      return Status::invalidInput(path + ": a patch lacks a field or has a wrong type (" +
                                  std::string(e.what()) + ")");
    }
    if (rp.nU <= 0 || rp.nV <= 0)
      return Status::invalidInput(path + ": patch " + std::to_string(rp.id) +
                                  " has non-positive n_u or n_v");
    if (p.contains("v_rows")) {
      const auto& vr = p.at("v_rows");
      bool ok = vr.is_array() && static_cast<int>(vr.size()) == rp.nV + 1;
      for (size_t j = 0; ok && j < vr.size(); ++j) {
        ok = vr[j].is_number() && std::isfinite(vr[j].get<double>());
        if (ok) rp.vRows.push_back(vr[j].get<double>());
        if (ok && j > 0) ok = rp.vRows[j] > rp.vRows[j - 1];
      }
      if (ok) ok = rp.vRows.front() == 0.0 && rp.vRows.back() == 1.0;
      if (!ok)
        return Status::invalidInput(path + ": patch " + std::to_string(rp.id) +
                                    " has v_rows that are not n_v + 1 increasing numbers from 0 to 1");
    }
    out.push_back(std::move(rp));
  }
  return out;
}

}  // namespace

const RunPatch* FabricationInput::findPatch(int id) const {
  for (const auto& p : patches)
    if (p.id == id) return &p;
  return nullptr;
}

Result<FabricationInput> makeFabricationInput(geometry::PolygonSoup soup,
                                              std::vector<RunPatch> patches,
                                              const std::string& name) {
  geometry::SurfaceCheckOptions check;
  check.requireBoundary = false;
  auto repaired = repairAndValidate(std::move(soup), name, check);
  if (!repaired) return repaired.status();
  FabricationInput in;
  in.name = name;
  in.mesh = std::move(repaired.value());
  in.patches = std::move(patches);
  const size_t nF = in.mesh.faces.size();
  bool anyRow = false;
  in.facePatch.assign(nF, -1);
  in.faceRow.assign(nF, -1);
  in.faceTransition.assign(nF, false);
  for (size_t f = 0; f < nF; ++f) {
    const std::string& g = in.mesh.groupOf(f);
    int p, r;
    if (parseRowGroup(g, p, r)) {
      in.facePatch[f] = p;
      in.faceRow[f] = r;
      anyRow = true;
    } else if (g == "transition") {
      in.faceTransition[f] = true;
    }
  }
  if (!anyRow) {
    in.facePatch.clear();
    in.faceRow.clear();
  }
  for (size_t f = 0; f < nF && anyRow; ++f)
    if (in.facePatch[f] >= 0 && !in.patches.empty()) {
      const RunPatch* rp = in.findPatch(in.facePatch[f]);
      if (!rp)
        return Status::invalidInput(name + ": group row_" + std::to_string(in.facePatch[f]) + "_" +
                                    std::to_string(in.faceRow[f]) +
                                    " names a patch that patches.json does not list");
      if (in.faceRow[f] >= rp->nV)
        return Status::invalidInput(name + ": group row_" + std::to_string(in.facePatch[f]) + "_" +
                                    std::to_string(in.faceRow[f]) +
                                    " is beyond n_v = " + std::to_string(rp->nV));
    }
  return in;
}

Result<FabricationInput> readFabricationInput(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    const std::string mesh = (fs::path(path) / "quadmesh.obj").string();
    const std::string pj = (fs::path(path) / "patches.json").string();
    if (!fs::exists(mesh, ec)) return Status::invalidInput(mesh + ": file does not exist");
    auto soup = geometry::readPolygonSoup(mesh);
    if (!soup) return soup.status();
    std::vector<RunPatch> patches;
    if (fs::exists(pj, ec)) {
      auto p = readPatches(pj);
      if (!p) return p.status();
      patches = std::move(p.value());
    }
    return makeFabricationInput(std::move(soup.value()), std::move(patches), mesh);
  }
  auto soup = geometry::readPolygonSoup(path);
  if (!soup) return soup.status();
  return makeFabricationInput(std::move(soup.value()), {}, path);
}

geometry::PolygonSoup tessellatePatches(const std::vector<RunPatch>& patches, double mergeTolerance,
                                        bool periodicU) {
  geometry::PolygonSoup soup;
  // Merge vertices of different patches on a grid of cells of the merge tolerance.
  std::map<std::array<long long, 3>, std::vector<int>> cells;
  const double h = std::max(mergeTolerance, 1e-300);
  auto cellOf = [&](const Vec3& p) {
    return std::array<long long, 3>{static_cast<long long>(std::floor(p.x() / h)),
                                    static_cast<long long>(std::floor(p.y() / h)),
                                    static_cast<long long>(std::floor(p.z() / h))};
  };
  auto vertexOf = [&](const Vec3& p) {
    const auto c = cellOf(p);
    for (long long dx = -1; dx <= 1; ++dx)
      for (long long dy = -1; dy <= 1; ++dy)
        for (long long dz = -1; dz <= 1; ++dz) {
          auto it = cells.find({c[0] + dx, c[1] + dy, c[2] + dz});
          if (it == cells.end()) continue;
          for (int v : it->second)
            if ((soup.points[v] - p).norm() <= mergeTolerance) return v;
        }
    const int v = static_cast<int>(soup.points.size());
    soup.points.push_back(p);
    cells[c].push_back(v);
    return v;
  };
  for (const auto& rp : patches) {
    std::vector<double> v(rp.nV + 1);
    for (int j = 0; j <= rp.nV; ++j) v[j] = rp.rowV(j);
    const MatX3 G = rp.patch.grid(rp.nU, v);
    const int cols = periodicU ? rp.nU : rp.nU + 1;
    std::vector<int> id((rp.nV + 1) * cols);
    for (int j = 0; j <= rp.nV; ++j)
      for (int i = 0; i < cols; ++i)
        id[j * cols + i] = vertexOf(G.row(j * (rp.nU + 1) + i).transpose());
    for (int j = 0; j < rp.nV; ++j)
      for (int i = 0; i < rp.nU; ++i) {
        const int i1 = periodicU ? (i + 1) % rp.nU : i + 1;
        soup.addFace(
            {id[j * cols + i], id[j * cols + i1], id[(j + 1) * cols + i1], id[(j + 1) * cols + i]},
            "row_" + std::to_string(rp.id) + "_" + std::to_string(j));
      }
  }
  return soup;
}

Status writeRunDirectory(const std::string& dir, const geometry::PolygonSoup& quadMesh,
                         const std::vector<RunPatch>& patches) {
  ROTPATCH_RETURN_IF_ERROR(makeDirectories(dir));
  namespace fs = std::filesystem;
  ROTPATCH_RETURN_IF_ERROR(writeObj((fs::path(dir) / "quadmesh.obj").string(), quadMesh));
  nlohmann::json j;
  stampFormat(j, "patches");
  j["patches"] = nlohmann::json::array();
  for (const auto& rp : patches) {
    nlohmann::json p;
    p["id"] = rp.id;
    const Vec3& c = rp.patch.axisPoint;
    const Vec3& a = rp.patch.axisDir;
    p["axis_point"] = {c.x(), c.y(), c.z()};
    p["axis_direction"] = {a.x(), a.y(), a.z()};
    p["angle0"] = rp.patch.angle0;
    p["angle1"] = rp.patch.angle1;
    p["profile_control_points"] = nlohmann::json::array();
    const MatX3& cp = rp.patch.profile.controlPoints();
    for (int i = 0; i < cp.rows(); ++i)
      p["profile_control_points"].push_back({cp(i, 0), cp(i, 1), cp(i, 2)});
    p["n_u"] = rp.nU;
    p["n_v"] = rp.nV;
    if (!rp.vRows.empty()) p["v_rows"] = rp.vRows;
    j["patches"].push_back(p);
  }
  const std::string text = j.dump(2);
  return writeFileAtomically((fs::path(dir) / "patches.json").string(), [&](std::ostream& os) {
    os << text << "\n";
    return true;
  });
}

}  // namespace rotpatch::fabrication
