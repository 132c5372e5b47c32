#include "exporters/export_fabrication.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>

#include "exporters/class_colours.h"
#include "exporters/step_parts.h"
#include "fabrication/fabrication_io.h"
#include "geometry/core/abort_cleanup.h"
#include "geometry/core/atomic_file.h"

namespace rotpatch::exporters {

namespace fs = std::filesystem;

namespace {

bool sameSection(const BeamSection& a, const BeamSection& b) {
  return a.shape == b.shape && (a.shape == BeamSection::Shape::kCircular
                                    ? a.diameterMm == b.diameterMm
                                    : a.widthMm == b.widthMm && a.heightMm == b.heightMm);
}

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

/// A staging directory inside fabDir, removed unless committed (also on an abort by a second
/// signal: registered with AbortCleanup).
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
    cleanup_.reset(dir_);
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
  AbortCleanup cleanup_;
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
  if (!std::isfinite(o.connection.bearingMm) || o.connection.bearingMm < 0)
    return Status::invalidInput("--bearing: must be a non-negative number of millimetres");
  if (!std::isfinite(o.clash.contactToleranceMm) || o.clash.contactToleranceMm < 0)
    return Status::invalidInput("--clash-tolerance: must be a non-negative number of millimetres");
  const auto& s = o.stepOptions.beamSection;
  if (!finitePositive(s.widthMm) || !finitePositive(s.heightMm) || !finitePositive(s.diameterMm))
    return Status::invalidInput("--beam-section: dimensions must be positive millimetres");
  return Status::ok();
}

Status checkSectionFits(const fabrication::FabricationModel& model, const ExportOptions& options) {
  const BeamSection& section = options.stepOptions.beamSection;
  auto shortest = [&](double f, std::string* id) {
    BeamSection s = section;
    s.widthMm *= f;
    s.heightMm *= f;
    s.diameterMm *= f;
    return shortestCut(model, s, options.connection, id);
  };
  std::string id;
  const double clear = shortest(1.0, &id);
  if (id.empty() || clear >= kMinClearMm) return Status::ok();
  char buf[400];
  const bool fixedHubs = options.connection.hubRadiusMm > 0 || model.nodeSetbackMm > 0;
  if (fixedHubs && shortest(1e-9, nullptr) < kMinClearMm) {
    std::snprintf(buf, sizeof buf,
                  "--node-setback: the hubs leave no length of member %s (%.0f mm between its end "
                  "cuts); choose a smaller --node-setback",
                  id.c_str(), clear);
    return Status::invalidInput(buf);
  }
  // The largest factor of the section that fits: halved until it fits (hubs are at least
  // 10 mm, so members shorter than about 20 mm take none), then bisected.
  double lo = 0.5, hi = 1.0;
  int halvings = 0;
  while (shortest(lo, nullptr) < kMinClearMm && halvings < 60) {
    hi = lo;
    lo *= 0.5;
    ++halvings;
  }
  const bool none = halvings == 60;
  for (int it = 0; it < 40 && !none; ++it) {
    const double mid = 0.5 * (lo + hi);
    (shortest(mid, nullptr) >= kMinClearMm ? lo : hi) = mid;
  }
  // Rounded down (to 0.1 mm, or 3 digits below 1 mm): a section that fits.
  auto down = [&](double mm) {
    return mm >= 1.0 ? std::floor(mm * 10.0) / 10.0 : std::floor(mm * 1e3) / 1e3;
  };
  char most[96];
  if (none)
    std::snprintf(most, sizeof most, "no section fits (the smallest hubs overlap)");
  else if (section.shape == BeamSection::Shape::kCircular)
    std::snprintf(most, sizeof most, "at most circle:%g fits", down(lo * section.diameterMm));
  else
    std::snprintf(most, sizeof most, "at most rect:%gx%g fits", down(lo * section.widthMm),
                  down(lo * section.heightMm));
  if (section.shape == BeamSection::Shape::kCircular)
    std::snprintf(buf, sizeof buf,
                  "--beam-section: circle:%g does not fit the shortest member (%s: its hubs "
                  "overlap, %.0f mm between the end cuts); %s",
                  section.diameterMm, id.c_str(), clear, most);
  else
    std::snprintf(buf, sizeof buf,
                  "--beam-section: rect:%gx%g does not fit the shortest member (%s: its hubs "
                  "overlap, %.0f mm between the end cuts); %s",
                  section.widthMm, section.heightMm, id.c_str(), clear, most);
  return Status::invalidInput(buf);
}

Status chooseSection(const fabrication::FabricationModel& model, ExportOptions& options) {
  if (options.connection.hubRadiusMm <= 0) options.connection.hubRadiusMm = options.stepOptions.hubRadiusMm;
  Status fits = checkSectionFits(model, options);
  if (fits || !options.fitSection) return fits;
  auto s = fittingSection(model, options.stepOptions.beamSection, options.connection);
  if (!s) {
    // Name the largest section that would fit, from the smallest of the table.
    ExportOptions smallest = options;
    smallest.stepOptions.beamSection = standardSections(options.stepOptions.beamSection.shape)[0];
    const Status st = checkSectionFits(model, smallest);
    const std::string why = st ? std::string() : st.message();
    const size_t at = why.find("; ");
    return Status::invalidInput(
        "no standard section fits the shortest member (" + why.substr(0, at) + ")" +
        (at == std::string::npos ? std::string() : why.substr(at)) +
        "; check --units and --scale, or give --beam-section");
  }
  options.stepOptions.beamSection = s.value();
  return Status::ok();
}

namespace {

/// Per curved panel edge, the largest distance of the edge from the straight chord of its ends
/// (the member under it runs along that chord), largest first.
std::vector<EdgeGap> edgeGaps(const fabrication::FabricationModel& model) {
  using fabrication::PanelSurfaceType;
  std::map<std::pair<int, int>, std::string> memberOf;
  for (const auto& part : model.parts)
    if (part.kind == fabrication::PartKind::kBeam && part.layer == fabrication::Layer::kTop) {
      const auto& m = model.members[part.element];
      memberOf[{std::min(m.nodes[0], m.nodes[1]), std::max(m.nodes[0], m.nodes[1])}] = part.id;
    }
  std::vector<int> partOfPanel(model.panels.size(), -1);
  for (size_t i = 0; i < model.parts.size(); ++i)
    if (model.parts[i].kind == fabrication::PartKind::kPanel)
      partOfPanel[model.parts[i].element] = static_cast<int>(i);
  std::vector<EdgeGap> gaps;
  constexpr int kSamples = 16;
  static const double st[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  for (size_t f = 0; f < model.panels.size(); ++f) {
    const auto& p = model.panels[f];
    const auto& s = p.surface;
    if (s.corners.size() != 4 || p.vertices.size() != 4 || partOfPanel[f] < 0) continue;
    if (s.type != PanelSurfaceType::kRotational && s.type != PanelSurfaceType::kGrid) continue;
    if (s.type == PanelSurfaceType::kGrid &&
        (s.gridSize < 2 || s.grid.size() != static_cast<size_t>(s.gridSize) * s.gridSize))
      continue;  // cannot be built (listed as such)
    for (int k = 0; k < 4; ++k) {
      const int l = (k + 1) % 4;
      const Vec3 a = s.point(st[k][0], st[k][1]), b = s.point(st[l][0], st[l][1]);
      const Vec3 x = (b - a).normalized();
      double worst = 0;
      for (int i = 1; i < kSamples; ++i) {
        const double t = static_cast<double>(i) / kSamples;
        const Vec3 q = s.point((1 - t) * st[k][0] + t * st[l][0], (1 - t) * st[k][1] + t * st[l][1]);
        const Vec3 d = q - a;
        worst = std::max(worst, (d - d.dot(x) * x).norm());
      }
      EdgeGap g;
      g.panel = model.parts[partOfPanel[f]].id;
      g.edge = k;
      const int u = p.vertices[k], v = p.vertices[l];
      auto it = memberOf.find({std::min(u, v), std::max(u, v)});
      if (it != memberOf.end()) g.member = it->second;
      g.sagittaMm = worst;
      gaps.push_back(g);
    }
  }
  std::stable_sort(gaps.begin(), gaps.end(),
                   [](const EdgeGap& x, const EdgeGap& y) { return x.sagittaMm > y.sagittaMm; });
  return gaps;
}

/// Writes every output into the staging directory and commits it.
Result<ExportReport> exportStaged(const fabrication::FabricationModel& model,
                                  const ExportOptions& options, Staging& staging) {
  ExportReport report;
  const Progress* progress = options.progress;
  ROTPATCH_RETURN_IF_ERROR(checkCancelled(progress, "export"));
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
    StepOptions stepOptions = options.stepOptions;
    stepOptions.progress = progress;
    ROTPATCH_RETURN_IF_ERROR(writeStepFiles(parts->prototypes, paths, staging.path("assembly.step"),
                                            "rotpatch structure", tree.value(), stepOptions,
                                            &failed));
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

  ROTPATCH_RETURN_IF_ERROR(checkCancelled(progress, "export"));
  report.checks.edgeGaps = edgeGaps(model);
  if (options.clashes)
    checkClashes(model, parts.value(), options.stepOptions, failedPrototypes, options.clash,
                 report.checks);

  ROTPATCH_RETURN_IF_ERROR(checkCancelled(progress, "export"));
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
      ROTPATCH_RETURN_IF_ERROR(checkCancelled(progress, "export"));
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

  ROTPATCH_RETURN_IF_ERROR(checkCancelled(progress, "export"));
  if (options.view) {
    const auto t0 = std::chrono::steady_clock::now();
    GltfViewOptions v;
    v.section = options.stepOptions.beamSection;
    v.hubRadiusMm = options.stepOptions.hubRadiusMm;
    ROTPATCH_RETURN_IF_ERROR(writeAssemblyGlb(staging.path("assembly.glb"), model, colours, v));
    report.files.push_back("assembly.glb");
    report.viewSeconds = since(t0);
  }

  ROTPATCH_RETURN_IF_ERROR(checkCancelled(progress, "export"));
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
    for (const char* f : {"frame.obj", "schedule.csv", "schedule.json", "schedule.md", "checks.json"})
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
  // frame.obj of the parts as built (members between their hub facets, panels offset).
  ROTPATCH_RETURN_IF_ERROR(writeText(staging.path("frame.obj"), fabrication::frameObj(model)));
  report.files.push_back("frame.obj");
  ROTPATCH_RETURN_IF_ERROR(writeText(staging.path("checks.json"), checksJson(report.checks)));
  report.files.push_back("checks.json");
  // Last chance to stop: nothing has been moved into fabDir yet.
  ROTPATCH_RETURN_IF_ERROR(checkCancelled(progress, "export"));
  ROTPATCH_RETURN_IF_ERROR(staging.commit(report.files));
  return report;
}

}  // namespace

Result<ExportReport> exportFabrication(const fabrication::FabricationModel& model,
                                       const std::string& fabDir, const ExportOptions& options) {
  ROTPATCH_RETURN_IF_ERROR(validateExportOptions(options));
  if (!fs::is_directory(fabDir)) return Status::invalidInput(fabDir + ": not a directory");
  ExportOptions o = options;
  ROTPATCH_RETURN_IF_ERROR(chooseSection(model, o));
  ConnectionSummary summary;
  const fabrication::FabricationModel connected =
      connectedModel(model, o.stepOptions.beamSection, o.connection, &summary);
  summary.section = o.stepOptions.beamSection;
  summary.sectionFitted = !sameSection(o.stepOptions.beamSection, options.stepOptions.beamSection);
  Staging staging(fabDir);
  auto report = exportStaged(connected, o, staging);
  if (report) report->connection = summary;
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
  ROTPATCH_RETURN_IF_ERROR(checkCancelled(exportOptions.progress, "export"));
  ExportOptions o = exportOptions;
  ROTPATCH_RETURN_IF_ERROR(chooseSection(model.value(), o));
  ROTPATCH_RETURN_IF_ERROR(fabrication::writeFabrication(outDir, model.value()));
  return exportFabrication(model.value(), outDir, exportOptions);
}

}  // namespace rotpatch::exporters
