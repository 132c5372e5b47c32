#include "exporters/export_fabrication.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>

#include "exporters/class_colours.h"
#include "exporters/step_parts.h"
#include "fabrication/fabrication_io.h"
#include "geometry/core/atomic_file.h"

namespace rotpatch::exporters {

namespace fs = std::filesystem;

namespace {

double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

Status writeText(const std::string& path, const std::string& text) {
  return writeFileAtomically(path, [&](std::ostream& o) { return static_cast<bool>(o << text); });
}

/// File names of class ids: letters, digits, '-' and '_' kept.
std::string fileName(const std::string& id) {
  std::string s;
  for (char c : id)
    s += (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_') ? c : '_';
  return s;
}

/// A staging directory inside fabDir, removed unless committed.
class Staging {
 public:
  explicit Staging(const std::string& fabDir) : fabDir_(fabDir) {
    dir_ = (fs::path(fabDir) / (".export-" + std::to_string(::getpid()))).string();
  }
  ~Staging() {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  Status create() {
    std::error_code ec;
    fs::remove_all(dir_, ec);
    return makeDirectories(dir_);
  }
  std::string path(const std::string& rel) const { return (fs::path(dir_) / rel).string(); }
  /// The status with every mention of the staging directory replaced by fabDir: messages name
  /// the files where they were to go, never the staging path.
  Status scrub(const Status& st) const {
    if (st.isOk()) return st;
    std::string m = st.message();
    for (size_t at = m.find(dir_); at != std::string::npos; at = m.find(dir_, at))
      m.replace(at, dir_.size(), fabDir_);
    return Status(st.code(), m);
  }
  /// Moves the staged files into fabDir: step/ and sheets/ replace the old directories when
  /// new ones were written.
  Status commit(const std::vector<std::string>& files) {
    std::error_code ec;
    for (const char* sub : {"step", "sheets"}) {
      if (!fs::exists(fs::path(dir_) / sub)) continue;
      const fs::path target = fs::path(fabDir_) / sub;
      fs::remove_all(target, ec);
      fs::rename(fs::path(dir_) / sub, target, ec);
      if (ec) return Status::io(target.string() + ": cannot be written (" + ec.message() + ")");
    }
    for (const auto& f : files) {
      if (f.rfind("step/", 0) == 0 || f.rfind("sheets/", 0) == 0) continue;
      fs::rename(fs::path(dir_) / f, fs::path(fabDir_) / f, ec);
      if (ec)
        return Status::io((fs::path(fabDir_) / f).string() + ": cannot be written (" +
                          ec.message() + ")");
    }
    return Status::ok();
  }

 private:
  std::string fabDir_, dir_;
};

}  // namespace

Status validateExportOptions(const ExportOptions& o) {
  const auto& n = o.sheets.nesting;
  auto finitePositive = [](double x) { return std::isfinite(x) && x > 0; };
  if (!finitePositive(n.sheetWidth) || !finitePositive(n.sheetHeight))
    return Status::invalidInput("--sheet: width and height must be positive millimetres");
  if (!std::isfinite(n.spacing) || n.spacing < 0)
    return Status::invalidInput("--spacing: must be a non-negative number of millimetres");
  if (!std::isfinite(n.margin) || n.margin < 0 ||
      2 * n.margin >= std::min(n.sheetWidth, n.sheetHeight))
    return Status::invalidInput("--margin: leaves no usable area on the sheet");
  if (!std::isfinite(o.sheets.thicknessMm) || o.sheets.thicknessMm < 0)
    return Status::invalidInput("--thickness: must be a non-negative number of millimetres");
  if (!std::isfinite(o.stepOptions.panelThicknessMm) || o.stepOptions.panelThicknessMm < 0)
    return Status::invalidInput("--panel-thickness: must be a non-negative number of millimetres");
  const auto& s = o.stepOptions.beamSection;
  if (!finitePositive(s.widthMm) || !finitePositive(s.heightMm) || !finitePositive(s.diameterMm))
    return Status::invalidInput("--beam-section: dimensions must be positive millimetres");
  return Status::ok();
}

Status checkSectionFits(const fabrication::FabricationModel& model, const BeamSection& section) {
  using fabrication::PartKind;
  // A point of the section at offset o (orthogonal to the axis x) meets the end cuts at
  // s_e = ((c_e - a) . n_e - o . n_e) / (x . n_e): the length between the cuts there is
  // D - o . m with m = n_1 / (x . n_1) - n_0 / (x . n_0) (the prism of step_writer.cpp). Within
  // the section's circumscribed radius R the shortest is D - R |m_perp|: the member cannot be
  // built when that is not positive (the end cuts cross inside it). R scales with the section,
  // so D / |m_perp| is the largest radius that fits.
  const double radius = section.shape == BeamSection::Shape::kCircular
                            ? 0.5 * section.diameterMm
                            : 0.5 * std::hypot(section.widthMm, section.heightMm);
  for (PartKind kind : {PartKind::kBeam, PartKind::kWeb}) {
    double worstShare = 0.0;  // R |m_perp| / D of the tightest member (>= 1: cannot be built)
    double worstD = 0.0;
    int which = -1;
    for (size_t i = 0; i < model.parts.size(); ++i) {
      const auto& part = model.parts[i];
      if (part.kind != kind || part.element < 0 ||
          part.element >= static_cast<int>(model.members.size()))
        continue;
      const auto& mem = model.members[part.element];
      const Vec3 x = (mem.ends[1] - mem.ends[0]).normalized();
      const Vec3 n0 = mem.endCuts[0].normal, n1 = mem.endCuts[1].normal;
      const double c0 = x.dot(n0), c1 = x.dot(n1);
      if (!(std::abs(c0) > 1e-9 && std::abs(c1) > 1e-9)) continue;  // the writer reports it
      const double D = (mem.endCuts[1].point - mem.ends[0]).dot(n1) / c1 -
                       (mem.endCuts[0].point - mem.ends[0]).dot(n0) / c0;
      Vec3 m = n1 / c1 - n0 / c0;
      m -= m.dot(x) * x;
      const double share = D > 0 ? radius * m.norm() / D : std::numeric_limits<double>::infinity();
      if (share > worstShare) {
        worstShare = share;
        worstD = D;
        which = static_cast<int>(i);
      }
    }
    if (which < 0 || worstShare < 1.0) continue;
    const double f = std::isfinite(worstShare) ? 0.999 / worstShare : 0.0;
    char buf[400];
    if (section.shape == BeamSection::Shape::kCircular)
      std::snprintf(buf, sizeof buf,
                    "--beam-section: circle:%g does not fit the %s %s (%.0f mm on its axis between "
                    "its end cuts, which cross inside the section); at most circle:%.0f fits",
                    section.diameterMm, fabrication::partKindName(kind),
                    model.parts[which].id.c_str(), worstD, std::floor(f * section.diameterMm));
    else
      std::snprintf(buf, sizeof buf,
                    "--beam-section: rect:%gx%g does not fit the %s %s (%.0f mm on its axis between "
                    "its end cuts, which cross inside the section); at most rect:%.0fx%.0f fits",
                    section.widthMm, section.heightMm, fabrication::partKindName(kind),
                    model.parts[which].id.c_str(), worstD, std::floor(f * section.widthMm),
                    std::floor(f * section.heightMm));
    return Status::invalidInput(buf);
  }
  return Status::ok();
}

namespace {

/// Writes every output into the staging directory and commits it.
Result<ExportReport> exportStaged(const fabrication::FabricationModel& model,
                                  const ExportOptions& options, Staging& staging) {
  ExportReport report;
  ROTPATCH_RETURN_IF_ERROR(staging.create());
  const auto colours = classColours(model);

  auto parts = stepParts(model, colours);
  if (!parts) return parts.status();
  std::vector<int> failedPrototypes;
  if (options.step) {
    const auto t0 = std::chrono::steady_clock::now();
    ROTPATCH_RETURN_IF_ERROR(makeDirectories(staging.path("step")));
    std::vector<std::string> paths;
    for (const auto& p : parts->prototypes) {
      const std::string rel = "step/" + fileName(p.name) + ".step";
      paths.push_back(staging.path(rel));
      report.files.push_back(rel);
    }
    auto tree = columnAssemblyTree(model, parts.value(), options.stepColumns, &report.stepColumns);
    if (!tree) return tree.status();
    std::vector<StepFailure> failed;
    ROTPATCH_RETURN_IF_ERROR(writeStepFiles(parts->prototypes, paths, staging.path("assembly.step"),
                                            "rotpatch structure", tree.value(),
                                            options.stepOptions, &failed));
    for (const StepFailure& f : failed) {
      failedPrototypes.push_back(f.prototype);
      const std::string rel = "step/" + fileName(parts->prototypes[f.prototype].name) + ".step";
      report.files.erase(std::remove(report.files.begin(), report.files.end(), rel),
                         report.files.end());
      PartFailure pf;
      pf.classId = f.name;
      pf.reason = f.reason;
      for (size_t i = 0; i < parts->instances.size(); ++i)
        if (parts->instances[i].prototype == f.prototype)
          pf.parts.push_back(model.parts[parts->instancePart[i]].id);
      report.checks.failures.push_back(std::move(pf));
    }
    report.files.push_back("assembly.step");
    report.stepPrototypes = static_cast<int>(parts->prototypes.size());
    report.stepInstances = static_cast<int>(parts->instances.size());
    std::error_code ec;
    report.assemblyStepBytes =
        static_cast<long long>(fs::file_size(staging.path("assembly.step"), ec));
    report.stepSeconds = since(t0);
  }

  if (options.clashes)
    checkClashes(model, parts.value(), options.stepOptions, failedPrototypes, options.clash,
                 report.checks);

  CuttingPlan plan;
  bool havePlan = false;
  if (options.dxf) {
    const auto t0 = std::chrono::steady_clock::now();
    auto planned = planCuttingSheets(model, options.sheets);
    if (!planned) return planned.status();
    plan = std::move(planned.value());
    havePlan = true;
    ROTPATCH_RETURN_IF_ERROR(makeDirectories(staging.path("sheets")));
    for (int s = 0; s < plan.nesting.numSheets; ++s) {
      const std::string rel = "sheets/panels_" + std::to_string(s + 1) + ".dxf";
      ROTPATCH_RETURN_IF_ERROR(
          panelSheetDxf(model, plan, s, options.sheets).write(staging.path(rel)));
      report.files.push_back(rel);
    }
    ROTPATCH_RETURN_IF_ERROR(
        beamsDxf(model, options.stepOptions.beamSection).write(staging.path("sheets/beams.dxf")));
    report.files.push_back("sheets/beams.dxf");
    ROTPATCH_RETURN_IF_ERROR(nodesDxf(model).write(staging.path("sheets/nodes.dxf")));
    report.files.push_back("sheets/nodes.dxf");
    report.dxfSeconds = since(t0);
  }

  if (options.view) {
    const auto t0 = std::chrono::steady_clock::now();
    GltfViewOptions v;
    v.section = options.stepOptions.beamSection;
    v.hubRadiusMm = options.stepOptions.hubRadiusMm;
    ROTPATCH_RETURN_IF_ERROR(writeAssemblyGlb(staging.path("assembly.glb"), model, colours, v));
    report.files.push_back("assembly.glb");
    report.viewSeconds = since(t0);
  }

  ScheduleInput in;
  in.model = &model;
  in.plan = havePlan ? &plan : nullptr;
  in.sheets = options.sheets;
  in.section = options.stepOptions.beamSection;
  in.checks = &report.checks;
  report.totals = scheduleTotals(in);
  if (options.schedules) {
    const auto t0 = std::chrono::steady_clock::now();
    in.files = report.files;
    for (const char* f : {"schedule.csv", "schedule.json", "schedule.md", "checks.json"})
      in.files.push_back(f);
    auto csv = scheduleCsvWithQuantities(in, fabrication::scheduleCsv(model));
    if (!csv) return csv.status();
    ROTPATCH_RETURN_IF_ERROR(writeText(staging.path("schedule.csv"), csv.value()));
    ROTPATCH_RETURN_IF_ERROR(writeText(staging.path("schedule.json"), scheduleJson(in)));
    ROTPATCH_RETURN_IF_ERROR(writeText(staging.path("schedule.md"), scheduleMarkdown(in)));
    for (const char* f : {"schedule.csv", "schedule.json", "schedule.md"})
      report.files.push_back(f);
    report.scheduleSeconds = since(t0);
  }
  ROTPATCH_RETURN_IF_ERROR(writeText(staging.path("checks.json"), checksJson(report.checks)));
  report.files.push_back("checks.json");
  ROTPATCH_RETURN_IF_ERROR(staging.commit(report.files));
  return report;
}

}  // namespace

Result<ExportReport> exportFabrication(const fabrication::FabricationModel& model,
                                       const std::string& fabDir, const ExportOptions& options) {
  ROTPATCH_RETURN_IF_ERROR(validateExportOptions(options));
  if (!fs::is_directory(fabDir)) return Status::invalidInput(fabDir + ": not a directory");
  ROTPATCH_RETURN_IF_ERROR(checkSectionFits(model, options.stepOptions.beamSection));
  Staging staging(fabDir);
  auto report = exportStaged(model, options, staging);
  if (!report) return staging.scrub(report.status());
  return report;
}

Result<ExportReport> exportFabricationDirectory(const std::string& fabDir,
                                                const ExportOptions& options) {
  ROTPATCH_RETURN_IF_ERROR(validateExportOptions(options));
  auto model = fabrication::loadFabrication(fabDir);
  if (!model) return model.status();
  return exportFabrication(model.value(), fabDir, options);
}

Result<ExportReport> fabricateAndExport(const std::string& input, const std::string& outDir,
                                        const fabrication::FabricationOptions& fabricationOptions,
                                        const ExportOptions& exportOptions) {
  ROTPATCH_RETURN_IF_ERROR(validateExportOptions(exportOptions));
  auto in = fabrication::readFabricationInput(input);
  if (!in) return in.status();
  auto model = fabrication::fabricate(in.value(), fabricationOptions);
  if (!model) return model.status();
  ROTPATCH_RETURN_IF_ERROR(checkSectionFits(model.value(), exportOptions.stepOptions.beamSection));
  ROTPATCH_RETURN_IF_ERROR(fabrication::writeFabrication(outDir, model.value()));
  return exportFabrication(model.value(), outDir, exportOptions);
}

}  // namespace rotpatch::exporters
