#include "geometry/pipeline/run_output.h"

#include <nlohmann/json.hpp>

#include "geometry/core/atomic_file.h"
#include "geometry/core/json_format.h"
#include "geometry/input/mesh_io.h"

namespace rotpatch::geometry {

namespace {

nlohmann::ordered_json vec(const Vec3& x) {
  return nlohmann::ordered_json::array({x.x(), x.y(), x.z()});
}

Status writeJson(const std::string& path, const nlohmann::ordered_json& j) {
  return writeFileAtomically(path, [&](std::ostream& out) {
    out << j.dump(2) << "\n";
    return true;
  });
}

}  // namespace

PolygonSoup quadMeshSoup(const QuadMesh& mesh, const Normalization& n) {
  PolygonSoup s;
  for (Eigen::Index v = 0; v < mesh.vertices.rows(); ++v)
    s.points.push_back(n.toInput(mesh.vertices.row(v).transpose()));
  // Fixed faces by (patch, row) in mesh order (patch, row, column), then transition faces.
  std::vector<size_t> order(mesh.faces.size());
  for (size_t f = 0; f < order.size(); ++f) order[f] = f;
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return mesh.faceFixed[a] > mesh.faceFixed[b]; });
  s.faceGroup.reserve(order.size());
  int lastPatch = -1, lastRow = -1, lastGroup = -1;
  for (size_t f : order) {
    const auto& q = mesh.faces[f];
    s.faces.push_back({q[0], q[1], q[2], q[3]});
    if (mesh.faceFixed[f]) {
      if (mesh.facePatch[f] != lastPatch || mesh.faceRow[f] != lastRow) {
        s.groups.push_back("row_" + std::to_string(mesh.facePatch[f]) + "_" +
                           std::to_string(mesh.faceRow[f]));
        lastGroup = static_cast<int>(s.groups.size()) - 1;
        lastPatch = mesh.facePatch[f];
        lastRow = mesh.faceRow[f];
      }
    } else if (lastPatch != -2) {
      s.groups.push_back("transition");
      lastGroup = static_cast<int>(s.groups.size()) - 1;
      lastPatch = -2;
    }
    s.faceGroup.push_back(lastGroup);
  }
  return s;
}

PolygonSoup tessellationSoup(const std::vector<PatchGrid>& grids, const Normalization& n) {
  PolygonSoup s;
  for (size_t p = 0; p < grids.size(); ++p) {
    const PatchGrid& g = grids[p];
    const int base = static_cast<int>(s.points.size());
    for (Eigen::Index i = 0; i < g.points.rows(); ++i)
      s.points.push_back(n.toInput(g.points.row(i).transpose()));
    s.groups.push_back("patch_" + std::to_string(p));
    for (int j = 0; j < g.nv; ++j)
      for (int i = 0; i < g.nu; ++i) {
        s.faces.push_back({base + g.index(i, j), base + g.index(i + 1, j),
                           base + g.index(i + 1, j + 1), base + g.index(i, j + 1)});
        s.faceGroup.push_back(static_cast<int>(p));
      }
  }
  return s;
}

Status writeQuadMesh(const std::string& path, const QuadMesh& mesh, const Normalization& n) {
  return writeObj(path, quadMeshSoup(mesh, n),
                  "rotpatch run: seamless quad mesh (groups row_<patch>_<row>: congruent fixed "
                  "faces; transition: transition faces)");
}

Status writeTessellations(const std::string& path, const std::vector<PatchGrid>& grids,
                          const Normalization& n) {
  return writeObj(path, tessellationSoup(grids, n),
                  "rotpatch run: the patch tessellations before merging");
}

Status writePatchesJson(const std::string& path, const PatchAssembly& as,
                        const std::vector<PatchGrid>& grids, const Normalization& n) {
  nlohmann::ordered_json patches = nlohmann::ordered_json::array();
  for (int p = 0; p < as.numPatches(); ++p) {
    const RotationalPatch& rp = as.patches[p];
    nlohmann::ordered_json ctrl = nlohmann::ordered_json::array();
    const MatX3& P = rp.profile.controlPoints();
    for (Eigen::Index i = 0; i < P.rows(); ++i)
      ctrl.push_back(vec(n.toInput(P.row(i).transpose())));
    nlohmann::ordered_json j;
    j["id"] = p;
    j["axis_point"] = vec(n.toInput(rp.axisPoint));
    j["axis_direction"] = vec(rp.axisDir.normalized());
    j["angle0"] = rp.angle0;
    j["angle1"] = rp.angle1;
    j["profile_control_points"] = ctrl;
    j["n_u"] = grids[p].nu;
    j["n_v"] = grids[p].nv;
    j["v_rows"] = grids[p].v;
    patches.push_back(j);
  }
  nlohmann::ordered_json root;
  stampFormat(root, "patches");
  root["patches"] = patches;
  return writeJson(path, root);
}

Status writeReportJson(const std::string& path, const RunStatistics& s, double inputDiagonal) {
  nlohmann::ordered_json j;
  stampFormat(j, "report");
  j["n_p"] = s.np;
  j["n_f"] = s.nf;
  j["k_f"] = s.kf;
  j["n_t"] = s.nt;
  j["r"] = s.r;
  j["E_c"] = s.Ec;
  j["E_g"] = s.Eg;
  j["E_n"] = s.En;
  j["t_seconds"] = s.tSeconds;
  j["rms_deviation"] = s.rmsDeviation;
  j["max_deviation"] = s.maxDeviation;
  j["max_kink_deg"] = s.maxKinkDeg;
  j["largest_gap"] = s.largestGap;
  j["fold_term_used"] = s.foldTermUsed;
  j["rows_aligned"] = s.rowsAligned;
  j["folded_patches"] = s.foldedPatches;
  j["folded_edges"] = s.foldedEdges;
  j["transition_rounds"] = s.transitionRounds;
  j["transition_converged"] = s.transitionConverged;
  j["transition_test"] = s.transitionTest;
  j["eps_s"] = s.epsS;
  j["max_dihedral_deg"] = s.maxDihedralDeg;
  auto summary = [](const DistanceSummary& d, double scale) {
    return nlohmann::ordered_json{{"rms", d.rms * scale}, {"max", d.max * scale}};
  };
  const TwoSidedDeviation& d = s.deviation;
  nlohmann::ordered_json dev;
  dev["mesh_to_input"] = summary(d.meshToInput, 1.0);
  dev["input_to_mesh"] = summary(d.inputToMesh, 1.0);
  dev["hausdorff"] = d.hausdorff();
  dev["tolerance"] = s.tolerance > 0 ? nlohmann::ordered_json(s.tolerance) : nlohmann::ordered_json();
  dev["met"] = s.toleranceMet;
  const double diag = inputDiagonal;
  dev["in_input_units"] = {{"diagonal", diag},
                           {"mesh_to_input", summary(d.meshToInput, diag)},
                           {"input_to_mesh", summary(d.inputToMesh, diag)},
                           {"hausdorff", d.hausdorff() * diag},
                           {"tolerance", s.tolerance > 0 ? nlohmann::ordered_json(s.tolerance * diag)
                                                         : nlohmann::ordered_json()}};
  j["deviation"] = dev;
  if (!s.toleranceSearch.empty()) {
    nlohmann::ordered_json attempts = nlohmann::ordered_json::array();
    for (const ToleranceAttempt& a : s.toleranceSearch) {
      nlohmann::ordered_json t{{"eps_s", a.epsS}, {"coarse", a.coarse}};
      if (a.failure.empty()) {
        t["n_p"] = a.np;
        t["n_f"] = a.nf;
        t["r"] = a.r;
        t["hausdorff"] = a.hausdorff;
      } else {
        t["failure"] = a.failure;
      }
      t["t_seconds"] = a.seconds;
      attempts.push_back(t);
    }
    j["tolerance_search"] = attempts;
  }
  nlohmann::ordered_json stages = nlohmann::ordered_json::object();
  for (const auto& [name, sec] : s.stages) stages[name] = sec;
  j["stages"] = stages;
  return writeJson(path, j);
}

}  // namespace rotpatch::geometry
