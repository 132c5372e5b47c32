// rotpatch fit MESH [--corners a,b,c,d] [--json]: the similarity metrics of paper Section 3.1
// for a whole surface: delta_g with its axis and the axis uniqueness u, and, for a disk with four
// corners, delta_b with its best-fit untrimmed rotational patch.

#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli/cli_common.h"
#include "cli/commands.h"
#include "geometry/fitting/patch_fit.h"
#include "geometry/fitting/profile_fit.h"
#include "geometry/input/cad/load_surface.h"
#include "geometry/model/quad_region.h"

namespace rotpatch::cli {

namespace {

nlohmann::json vec(const Vec3& v) { return {v.x(), v.y(), v.z()}; }

// "a,b,c,d" as four integers; false if malformed.
bool parseCorners(const std::string& s, std::array<long, 4>& out) {
  std::stringstream in(s);
  std::string item;
  int k = 0;
  while (std::getline(in, item, ',')) {
    if (k >= 4 || item.empty()) return false;
    size_t used = 0;
    try {
      out[k] = std::stol(item, &used);
    } catch (const std::exception&) {
      return false;
    }
    if (used != item.size()) return false;
    ++k;
  }
  return k == 4;
}

struct FitOpts {
  std::string mesh;
  std::string corners;
  bool largest = false;
  bool json = false;
};

/// The corners given on the command line (input vertex indices) as vertices of the repaired
/// mesh, through the repair's vertex map; an error names the file and the corner.
Status mapGivenCorners(const std::string& file, const std::array<long, 4>& given,
                       const std::vector<int>& vmap, std::array<int, 4>& corners) {
  for (int k = 0; k < 4; ++k) {
    const long c = given[k];
    if (c < 0 || c >= static_cast<long>(vmap.size()))
      return Status::invalidInput(file + ": corner " + std::to_string(c) +
                                  " is not a vertex index (0 to " +
                                  std::to_string(vmap.size() - 1) + ")");
    if (vmap[c] < 0)
      return Status::invalidInput(file + ": corner " + std::to_string(c) +
                                  " was removed by the repair (unused vertex)");
    corners[k] = vmap[c];
  }
  return Status::ok();
}

/// The patch region to fit: its corners given or detected, the region and its ordered corners;
/// without one, haveQuad is false and note says why.
struct FitRegion {
  bool haveQuad = false;
  geometry::QuadRegion region;
  std::array<int, 4> ordered{};
  std::string note;
};

/// The quad region of the surface from the given corners (haveCorners) or the detected ones; an
/// error only for given corners that do not make one.
Status findFitRegion(const std::string& file, bool haveCorners, const std::array<long, 4>& given,
                     const TriMesh& mesh, const std::vector<int>& vmap, FitRegion& out) {
  std::array<int, 4> corners{};
  if (haveCorners) {
    ROTPATCH_RETURN_IF_ERROR(mapGivenCorners(file, given, vmap, corners));
    out.haveQuad = true;
  } else {
    auto detected = geometry::detectCorners(mesh);
    if (detected) {
      corners = *detected;
      out.haveQuad = true;
    } else {
      out.note = detected.status().message();
    }
  }
  if (out.haveQuad) {
    auto q = geometry::makeQuadRegion(mesh, corners, &out.ordered);
    if (!q) {
      if (haveCorners) return Status::invalidInput(file + ": --corners: " + q.status().message());
      out.haveQuad = false;
      out.note = q.status().message();
    } else {
      out.region = std::move(q.value());
    }
  }
  return Status::ok();
}

/// The patch fit of the region into j (corners as input indices, delta_b, the patch in input
/// units); returns the fit's failure message, or "".
std::string addPatchFit(const FitRegion& fr, const std::vector<int>& vmap,
                        const geometry::Normalization& tf, nlohmann::json& j) {
  auto p = fitPatch(fr.region);
  if (!p) return p.status().message();
  const geometry::RotationalPatch& rp = p->patch;
  // Input index of each corner: the first input vertex the repair mapped to it.
  nlohmann::json cj = nlohmann::json::array();
  for (int k = 0; k < 4; ++k) {
    long id = -1;
    for (size_t i = 0; i < vmap.size() && id < 0; ++i)
      if (vmap[i] == fr.ordered[k]) id = static_cast<long>(i);
    cj.push_back(id);
  }
  j["corners"] = cj;
  // delta_b is the mean over the samples; the Eq. 7 sum is that times their number, and the
  // default eps_s (0.0025 / 36) is the paper's 0.0025 on that sum.
  const geometry::PatchFitOptions fitOptions;
  const int samples = (fitOptions.nu + 1) * (fitOptions.nv + 1);
  j["delta_b"] = p->deltaB;
  j["delta_b_normalisation"] = "mean";
  j["delta_b_samples"] = samples;
  j["delta_b_sum"] = p->deltaB * samples;
  j["delta_b_other_orientation"] = p->deltaBOther;
  nlohmann::json ctrl = nlohmann::json::array();
  const MatX3& c = rp.profile.controlPoints();
  for (int i = 0; i < c.rows(); ++i) ctrl.push_back(vec(tf.toInput(c.row(i).transpose())));
  j["patch"] = {{"axis_point",
                 vec(tf.toInput(geometry::Line3{rp.axisPoint, rp.axisDir}.project(Vec3::Zero())))},
                {"axis_direction", vec(rp.axisDir)},
                {"angle0", rp.angle0},
                {"angle1", rp.angle1},
                {"profile_control_points", ctrl},
                {"orientation", p->orientation}};
  return "";
}

/// The fit as text on stdout: delta_g with the axis and u, then delta_b with the patch or why
/// it was not computed (cornerNote).
void printFit(const std::string& file, const geometry::GeneralFit& g,
              const geometry::Normalization& tf, nlohmann::json& j, const std::string& cornerNote) {
  std::cout << file << ":\n";
  if (!g.axis.valid) {
    std::cout << "  delta_g: not defined (the face normals do not determine an axis)\n";
  } else {
    const Vec3 pt = tf.toInput(g.axis.axis.project(Vec3::Zero()));
    std::cout << "  delta_g = " << g.deltaG << " (normalised units)\n"
              << "  axis: point " << pt.transpose() << ", direction "
              << g.axis.axis.direction.transpose() << " (input units)\n"
              << "  uniqueness u = " << g.uniqueness << "\n";
  }
  if (j.contains("delta_b")) {
    std::cout << "  corners (input vertex indices): " << j["corners"].dump() << "\n"
              << "  delta_b = " << j["delta_b"].get<double>()
              << " (mean squared distance over the " << j["delta_b_samples"].get<int>()
              << " samples, normalised units; compared with eps_s as it is; the Eq. 7 sum is "
              << j["delta_b_sum"].get<double>() << "; other orientation "
              << j["delta_b_other_orientation"].get<double>() << ")\n"
              << "  patch: axis point " << j["patch"]["axis_point"].dump() << ", direction "
              << j["patch"]["axis_direction"].dump() << ", angles "
              << j["patch"]["angle0"].get<double>() << " to " << j["patch"]["angle1"].get<double>()
              << " rad, profile control points " << j["patch"]["profile_control_points"].dump()
              << "\n";
  } else {
    std::cout << "  delta_b: not computed (" << cornerNote << ")\n";
  }
}

/// `rotpatch fit`: loads the surface, fits it, prints the result (text or JSON).
void runFit(const FitOpts& opts) {
  const std::string& file = opts.mesh;
  std::array<long, 4> given{};
  const bool haveCorners = !opts.corners.empty();
  if (haveCorners && !parseCorners(opts.corners, given)) {
    exitCode() = reportFailure(Status::invalidInput(
        file + ": --corners must be four comma-separated vertex indices, got '" + opts.corners +
        "'"));
    return;
  }
  geometry::SurfaceCheckOptions check;
  check.largestComponent = opts.largest;
  auto in = loadSurface(file, check);
  if (!in) {
    exitCode() = reportFailure(in.status());
    return;
  }
  const geometry::Normalization& tf = in->transform;
  const TriMesh& mesh = in->mesh;

  // Corners: input indices through the repair's vertex map, or detected.
  const auto& vmap = in->report.vertexMap;
  FitRegion fr;
  const Status found = findFitRegion(file, haveCorners, given, mesh, vmap, fr);
  if (!found.isOk()) {
    exitCode() = reportFailure(found);
    return;
  }
  std::string cornerNote = fr.note;

  // The input is accepted: now the repair's warnings (a rejection prints its one line only).
  for (const auto& w : in->report.warnings) warn(w);

  // delta_g, the axis and u on the whole surface (normalised units).
  geometry::GeneralFitOptions go;
  go.uniqueness = true;
  const geometry::GeneralFit g = fitGeneral(geometry::makeGeneralFitInput(mesh), go);
  nlohmann::json j;
  j["file"] = file;
  j["delta_g"] = g.axis.valid ? nlohmann::json(g.deltaG) : nlohmann::json(nullptr);
  if (g.axis.valid) {
    // The point of the axis nearest the centre of the bounding box, in input units.
    j["axis"] = {{"point", vec(tf.toInput(g.axis.axis.project(Vec3::Zero())))},
                 {"direction", vec(g.axis.axis.direction)}};
    j["uniqueness"] = g.uniqueness;
  }

  std::string patchNote;
  if (fr.haveQuad) patchNote = addPatchFit(fr, vmap, tf, j);
  if (!patchNote.empty()) cornerNote = patchNote;
  if (!fr.haveQuad || !patchNote.empty()) j["patch_note"] = cornerNote;

  if (opts.json) {
    std::cout << j.dump(2) << std::endl;
    return;
  }
  printFit(file, g, tf, j, cornerNote);
}

}  // namespace

void registerFit(CLI::App& app) {
  auto opts = std::make_shared<FitOpts>();
  auto* cmd = app.add_subcommand(
      "fit",
      "Fit the surface by a rotational surface and, if it is a disk with four corners, by an "
      "untrimmed rotational patch (paper Section 3.1). Prints delta_g (mean squared distance of "
      "the vertices to the fitted surface of revolution), its axis and the axis uniqueness u, "
      "and delta_b (mean squared distance of a 6 x 6 grid of patch samples to the surface) with "
      "the patch. delta values are in normalised units (longest bounding-box edge 1); the axis "
      "and the patch are in the input's units. Writes no files.");
  cmd->add_option("mesh", opts->mesh, "Input surface: a mesh (OBJ, PLY, OFF, STL) or a CAD surface (STEP, IGES)")->required();
  cmd->add_option("--corners", opts->corners,
                  "The patch corners as four 0-based vertex indices of the input file, "
                  "comma-separated (a,b,c,d), in order along the boundary (either direction). "
                  "Default: the four sharpest turns of the boundary (each at least 20 degrees); "
                  "without four such corners only delta_g is reported");
  cmd->add_flag("--largest-component", opts->largest,
                "Keep the largest connected component instead of rejecting several");
  cmd->add_flag("--json", opts->json,
                "Print one JSON object on stdout (see docs/formats.md) instead of text");
  cmd->callback([opts] { runFit(*opts); });
}

}  // namespace rotpatch::cli
