#include "geometry/pipeline/layout_io.h"

#include <filesystem>
#include <nlohmann/json.hpp>

#include "geometry/core/atomic_file.h"
#include "geometry/core/json_format.h"

namespace rotpatch::geometry {

namespace {

nlohmann::json point(const Vec3& p) { return {p.x(), p.y(), p.z()}; }

}  // namespace

std::string layoutJson(const PatchLayout& layout, const Normalization& transform) {
  nlohmann::json j;
  stampFormat(j, "layout");
  j["eps_s"] = layout.epsS;
  j["n_p"] = layout.patches.size();
  j["converged"] = layout.converged;
  j["message"] = layout.message;
  j["singularities"] = nlohmann::json::array();
  for (const auto& s : layout.singularities)
    j["singularities"].push_back(
        {{"face", s.face}, {"index", s.index}, {"position", point(transform.toInput(s.position))}});
  j["patches"] = nlohmann::json::array();
  int offset = 0;
  for (const auto& p : layout.patches) {
    nlohmann::json jp;
    jp["id"] = p.id;
    std::vector<int> faces(p.faces.size());
    for (size_t i = 0; i < faces.size(); ++i) faces[i] = offset + static_cast<int>(i);
    offset += static_cast<int>(faces.size());
    jp["faces"] = faces;
    jp["corners"] = nlohmann::json::array();
    for (int c : p.corners)
      jp["corners"].push_back(
          point(transform.toInput(toEigen(layout.mesh.point(OpenMesh::VertexHandle(c))))));
    jp["delta_b"] = p.deltaB;
    jp["orientation"] = p.fit.orientation;
    j["patches"].push_back(jp);
  }
  return j.dump(1);
}

Status writeLayoutFiles(const std::string& dir, const PatchLayout& layout,
                        const Normalization& transform) {
  ROTPATCH_RETURN_IF_ERROR(makeDirectories(dir));
  const std::filesystem::path d(dir);
  ROTPATCH_RETURN_IF_ERROR(
      writeFileAtomically((d / "layout.json").string(), [&](std::ostream& out) {
        out << layoutJson(layout, transform) << "\n";
        return true;
      }));
  ROTPATCH_RETURN_IF_ERROR(writeFileAtomically((d / "layout.obj").string(), [&](std::ostream& out) {
    out << "# rotpatch segment: " << layout.patches.size() << " patches, input units\n";
    for (auto v : layout.mesh.vertices()) {
      Vec3 p = transform.toInput(toEigen(layout.mesh.point(v)));
      out << "v " << p.x() << " " << p.y() << " " << p.z() << "\n";
    }
    for (const auto& p : layout.patches) {
      out << "g patch_" << p.id << "\n";
      for (int f : p.faces) {
        out << "f";
        for (auto v : layout.mesh.fv_range(OpenMesh::FaceHandle(f))) out << " " << v.idx() + 1;
        out << "\n";
      }
    }
    return true;
  }));
  ROTPATCH_RETURN_IF_ERROR(writeFileAtomically((d / "field.obj").string(), [&](std::ostream& out) {
    out << "# rotpatch segment: cross-field, two segments per face, input units\n";
    const auto& L = layout.fieldLines;
    for (int i = 0; i < L.rows(); ++i) {
      Vec3 a = transform.toInput(L.row(i).head<3>().transpose()),
           b = transform.toInput(L.row(i).tail<3>().transpose());
      out << "v " << a.x() << " " << a.y() << " " << a.z() << "\n";
      out << "v " << b.x() << " " << b.y() << " " << b.z() << "\n";
    }
    for (int i = 0; i < L.rows(); ++i) out << "l " << 2 * i + 1 << " " << 2 * i + 2 << "\n";
    return true;
  }));
  return Status::ok();
}

}  // namespace rotpatch::geometry
