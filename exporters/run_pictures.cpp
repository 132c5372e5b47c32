#include "exporters/run_pictures.h"

#include <algorithm>
#include <cstdio>
#include <map>

#include "geometry/core/atomic_file.h"
#include "geometry/model/closest_point.h"

namespace rotpatch::exporters {

namespace {

std::string fmt(const char* f, double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, x);
  return buf;
}

geometry::PolygonSoup quadSoup(const geometry::QuadMesh& mesh, const geometry::Normalization& tf) {
  geometry::PolygonSoup s;
  s.points.reserve(mesh.vertices.rows());
  for (int i = 0; i < mesh.vertices.rows(); ++i)
    s.points.push_back(tf.toInput(mesh.vertices.row(i).transpose()));
  for (const auto& f : mesh.faces) s.faces.push_back({f[0], f[1], f[2], f[3]});
  return s;
}

}  // namespace

std::vector<Rgb> rowColours(const geometry::QuadMesh& mesh) {
  std::map<std::pair<int, int>, int> rowIndex;
  for (int f = 0; f < mesh.numFaces(); ++f)
    if (mesh.faceFixed[f]) rowIndex.emplace(std::make_pair(mesh.facePatch[f], mesh.faceRow[f]), 0);
  int k = 0;
  for (auto& r : rowIndex) r.second = k++;
  const std::vector<Rgb> palette = categoryColours(std::max(1, k));
  std::vector<Rgb> colours(mesh.faces.size(), Rgb{1.0, 1.0, 1.0});
  for (int f = 0; f < mesh.numFaces(); ++f)
    if (mesh.faceFixed[f])
      colours[f] = palette[rowIndex.at({mesh.facePatch[f], mesh.faceRow[f]})];
  return colours;
}

RunPictures runPictures(const geometry::InputSurface& input, const geometry::PipelineResult& res) {
  RunPictures out;
  const geometry::Normalization& tf = input.transform;
  out.camera = fitCamera(input.original);
  const int np = std::max<int>(1, res.assembly.numPatches());
  const std::vector<Rgb> patchColours = categoryColours(std::max<int>(np, res.layout.patches.size()));
  const geometry::RunStatistics& st = res.stats;

  // 1. The input with the patch layout.
  {
    Picture p;
    if (res.layout.mesh.n_faces() > 0) {
      p.mesh = geometry::toSoup(res.layout.mesh);
      for (auto& q : p.mesh.points) q = tf.toInput(q);
      for (size_t f = 0; f < p.mesh.faces.size(); ++f) {
        const int id = f < res.layout.facePatch.size() ? res.layout.facePatch[f] : -1;
        p.faceColours.push_back(id >= 0 ? patchColours[id % patchColours.size()] : Rgb{0.8, 0.8, 0.8});
      }
    } else {
      p.mesh = input.original;
      p.faceColours.assign(p.mesh.faces.size(), Rgb{0.8, 0.8, 0.8});
    }
    p.title = "Input surface with the patch layout";
    p.notes = {std::to_string(res.layout.patches.size()) + " patches, eps_s " + fmt("%g", res.layout.epsS) +
               (res.layout.converged ? " (every delta_b below it)" : "")};
    out.names.push_back("layout");
    out.pictures.push_back(std::move(p));
  }
  // 2. The optimised patches (their tessellations before merging).
  {
    Picture p;
    for (size_t g = 0; g < res.grids.size(); ++g) {
      const geometry::PatchGrid& grid = res.grids[g];
      const int base = static_cast<int>(p.mesh.points.size());
      for (int i = 0; i < grid.points.rows(); ++i)
        p.mesh.points.push_back(tf.toInput(grid.points.row(i).transpose()));
      for (int j = 0; j < grid.nv; ++j)
        for (int i = 0; i < grid.nu; ++i) {
          p.mesh.faces.push_back({base + grid.index(i, j), base + grid.index(i + 1, j),
                                  base + grid.index(i + 1, j + 1), base + grid.index(i, j + 1)});
          p.faceColours.push_back(patchColours[g % patchColours.size()]);
        }
    }
    p.title = "Optimised rotational patches";
    p.notes = {std::to_string(res.assembly.numPatches()) + " patches; E_c " + fmt("%.3g", st.Ec) +
               ", E_g " + fmt("%.3g", st.Eg) + ", E_n " + fmt("%.3g", st.En)};
    out.names.push_back("patches");
    out.pictures.push_back(std::move(p));
  }
  // 3. The final mesh coloured by row, transition faces white (paper Figure 1).
  {
    Picture p;
    p.mesh = quadSoup(res.mesh, tf);
    p.faceColours = rowColours(res.mesh);
    p.title = "Final mesh: one colour per row of congruent faces, transition faces white";
    p.notes = {"n_f " + std::to_string(st.nf) + ", k_f " + std::to_string(st.kf) + ", n_t " +
               std::to_string(st.nt) + ", r = 1 - (k_f + n_t) / n_f = " + fmt("%.3f", st.r)};
    p.legend = {{Rgb{1, 1, 1}, "transition face"}};
    out.names.push_back("quadmesh");
    out.pictures.push_back(std::move(p));
  }
  // 4. The deviation from the input (distances of the final mesh's vertices to the input).
  {
    Picture p;
    p.mesh = quadSoup(res.mesh, tf);
    Eigen::AlignedBox3d box;
    for (auto v : input.mesh.vertices()) box.extend(toEigen(input.mesh.point(v)));
    const double diag = box.diagonal().norm();
    const geometry::TriangleSet target(input.mesh);
    std::vector<double> d(res.mesh.vertices.rows());
    for (int i = 0; i < res.mesh.vertices.rows(); ++i) {
      const Vec3 x = res.mesh.vertices.row(i).transpose();
      d[i] = (target.closest(x).point - x).norm() / diag;
    }
    double dmax = 0;
    std::vector<double> fd;
    for (const auto& f : res.mesh.faces) {
      fd.push_back(0.25 * (d[f[0]] + d[f[1]] + d[f[2]] + d[f[3]]));
      dmax = std::max(dmax, fd.back());
    }
    const double top = dmax > 0 ? dmax : 1.0;
    const auto scale = deviationScale();
    for (double x : fd) p.faceColours.push_back(scaleColour(scale, x / top));
    p.hasColourBar = true;
    p.colourBar = {"distance / diagonal", 0.0, top, scale};
    p.title = "Deviation of the final mesh from the input";
    const double unit = tf.lengthToInput(diag);
    const auto& dev = st.deviation;
    p.notes = {"mesh to input: RMS " + fmt("%.3g", dev.meshToInput.rms) + ", largest " +
                   fmt("%.3g", dev.meshToInput.max) + "; input to mesh: largest " +
                   fmt("%.3g", dev.inputToMesh.max) + " (of the bounding-box diagonal)",
               "Hausdorff " + fmt("%.3g", dev.hausdorff()) + " = " + fmt("%.3g", dev.hausdorff() * unit) +
                   " input units" +
                   (st.tolerance > 0 ? std::string(", tolerance ") + fmt("%.3g", st.tolerance * unit) +
                                           (st.toleranceMet ? " met" : " NOT met")
                                     : std::string()) +
                   "; colours: per face the mean of its corners"};
    out.names.push_back("deviation");
    out.pictures.push_back(std::move(p));
  }
  return out;
}

Result<std::vector<std::string>> writeRunPictures(const std::string& dir,
                                                  const geometry::InputSurface& input,
                                                  const geometry::PipelineResult& result,
                                                  const RunPictureOptions& options) {
  ROTPATCH_RETURN_IF_ERROR(makeDirectories(dir));
  const RunPictures pics = runPictures(input, result);
  PictureOptions po;
  po.width = options.width;
  po.height = options.height;
  po.camera = pics.camera;
  po.fitCameraToMesh = false;
  std::vector<std::string> files;
  for (size_t i = 0; i < pics.pictures.size(); ++i) {
    PictureOptions o = po;
    // Outlines where faces are few enough to tell apart (the patches and the final mesh).
    if (pics.names[i] == "patches" || pics.names[i] == "quadmesh")
      o.edgeWidth = pics.pictures[i].mesh.faces.size() < 20000 ? 0.5 : 0.0;
    for (const char* ext : {"png", "svg"}) {
      if (std::string(ext) == "svg" && !options.svg) continue;
      const std::string name = pics.names[i] + "." + ext;
      ROTPATCH_RETURN_IF_ERROR(writePicture(dir + "/" + name, pics.pictures[i], o));
      files.push_back(name);
    }
  }
  return files;
}

}  // namespace rotpatch::exporters
