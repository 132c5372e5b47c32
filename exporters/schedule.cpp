#include "exporters/schedule.h"

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

#include "geometry/core/json_format.h"

namespace rotpatch::exporters {

using fabrication::PartKind;
using nlohmann::json;

namespace {

constexpr double kDeg = 180.0 / 3.14159265358979323846;

std::string num(double x, int digits) {
  if (!std::isfinite(x)) return "";
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", digits, x);
  std::string s = buf;
  if (s.size() > 1 && s[0] == '-' && s.find_first_not_of("-0.") == std::string::npos)
    s = s.substr(1);
  return s;
}

std::string sectionText(const BeamSection& s) {
  return s.shape == BeamSection::Shape::kCircular
             ? "circle " + num(s.diameterMm, 1) + " mm"
             : "rect " + num(s.widthMm, 1) + " x " + num(s.heightMm, 1) + " mm";
}

/// Per class: flat pattern area and development error (panels), cut length (members).
struct ClassQuantities {
  double flatArea = std::nan("");
  double devError = std::nan("");
  double cutLength = std::nan("");
  double totalAreaM2 = std::nan("");
  double totalLengthM = std::nan("");
  std::string material;
  double quantity = 0.0;
  std::string unit;
};

std::vector<ClassQuantities> quantities(const ScheduleInput& in) {
  const auto& model = *in.model;
  std::vector<ClassQuantities> q(model.classes.size());
  for (size_t ci = 0; ci < model.classes.size(); ++ci) {
    const auto& c = model.classes[ci];
    ClassQuantities& x = q[ci];
    const double n = c.count();
    switch (c.kind) {
      case PartKind::kPanel: {
        x.totalAreaM2 = n * c.dimensions.area * 1e-6;
        x.material = in.sheets.material + " " + num(in.sheets.thicknessMm, 1) + " mm";
        if (in.plan) {
          for (const auto& p : in.plan->patterns)
            if (p.classIndex == static_cast<int>(ci) && !p.mirrored) {
              x.flatArea = p.pattern.area;
              x.devError = p.pattern.developed ? p.pattern.maxLengthErrorMm : 0.0;
            }
        }
        x.quantity = std::isfinite(x.flatArea) ? n * x.flatArea * 1e-6 : x.totalAreaM2;
        x.unit = "m2";
        break;
      }
      case PartKind::kBeam:
      case PartKind::kWeb: {
        const auto& part = model.parts[c.prototypePart];
        x.cutLength = memberCutLength(model.members[part.element]);
        x.totalLengthM = n * c.dimensions.length * 1e-3;
        x.material = sectionText(in.section);
        x.quantity = n * x.cutLength * 1e-3;
        x.unit = "m";
        break;
      }
      case PartKind::kNode:
        x.material = "hub";
        x.quantity = n;
        x.unit = "pcs";
        break;
    }
  }
  return q;
}

std::string csvField(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

}  // namespace

ScheduleTotals scheduleTotals(const ScheduleInput& in) {
  const auto& model = *in.model;
  ScheduleTotals t;
  const auto q = quantities(in);
  for (size_t ci = 0; ci < model.classes.size(); ++ci) {
    const auto& c = model.classes[ci];
    switch (c.kind) {
      case PartKind::kPanel:
        ++t.panelClasses;
        t.panels += c.count();
        t.panelAreaM2 += q[ci].totalAreaM2;
        if (std::isfinite(q[ci].flatArea)) t.flatAreaM2 += c.count() * q[ci].flatArea * 1e-6;
        break;
      case PartKind::kNode:
        ++t.nodeClasses;
        t.nodes += c.count();
        break;
      case PartKind::kBeam:
        ++t.beamClasses;
        t.beams += c.count();
        t.beamLengthM += q[ci].totalLengthM;
        t.cutLengthM += q[ci].quantity;
        break;
      case PartKind::kWeb:
        ++t.webClasses;
        t.webs += c.count();
        t.webLengthM += q[ci].totalLengthM;
        t.cutLengthM += q[ci].quantity;
        break;
    }
  }
  if (in.plan) {
    t.sheets = in.plan->nesting.numSheets;
    t.sheetYield = in.plan->nesting.yield();
    t.unplacedParts = in.plan->unplacedParts;
    t.maxDevelopmentErrorMm = in.plan->maxDevelopmentErrorMm;
  }
  return t;
}

Result<std::string> scheduleCsvWithQuantities(const ScheduleInput& in, const std::string& baseCsv) {
  std::vector<std::string> lines;
  std::istringstream s(baseCsv);
  for (std::string line; std::getline(s, line);)
    if (!line.empty()) lines.push_back(line);
  const auto& model = *in.model;
  if (lines.size() != model.classes.size() + 1)
    return Status::internal(
        "schedule.csv: " + std::to_string(lines.size() - (lines.empty() ? 0 : 1)) + " rows for " +
        std::to_string(model.classes.size()) + " classes");
  const auto q = quantities(in);
  std::ostringstream out;
  out << lines[0]
      << ",flat_area_mm2,development_error_mm,cut_length_mm,total_area_m2,total_length_m,material,"
         "quantity,quantity_unit\n";
  for (size_t ci = 0; ci < model.classes.size(); ++ci) {
    const auto& x = q[ci];
    out << lines[ci + 1] << "," << num(x.flatArea, 1) << "," << num(x.devError, 4) << ","
        << num(x.cutLength, 2) << "," << num(x.totalAreaM2, 4) << "," << num(x.totalLengthM, 4)
        << "," << csvField(x.material) << "," << num(x.quantity, x.unit == "pcs" ? 0 : 4) << ","
        << x.unit << "\n";
  }
  return out.str();
}

std::string scheduleJson(const ScheduleInput& in) {
  const auto& model = *in.model;
  const ScheduleTotals t = scheduleTotals(in);
  const auto q = quantities(in);
  json j;
  stampFormat(j, "schedule");
  j["units"] = "mm";
  j["totals"] = {
      {"panel_classes", t.panelClasses}, {"panels", t.panels},
      {"node_classes", t.nodeClasses},   {"nodes", t.nodes},
      {"beam_classes", t.beamClasses},   {"beams", t.beams},
      {"web_classes", t.webClasses},     {"webs", t.webs},
      {"panel_area_m2", t.panelAreaM2},  {"flat_area_m2", t.flatAreaM2},
      {"beam_length_m", t.beamLengthM},  {"web_length_m", t.webLengthM},
      {"cut_length_m", t.cutLengthM},    {"sheets", t.sheets},
      {"sheet_yield", t.sheetYield},     {"max_development_error_mm", t.maxDevelopmentErrorMm}};
  j["unplaced_parts"] = t.unplacedParts;
  if (in.checks) {
    json failed = json::array();
    for (const auto& f : in.checks->failures)
      failed.push_back({{"class", f.classId}, {"parts", f.parts}, {"reason", f.reason}});
    j["failed_parts"] = failed;
    if (in.checks->clashesChecked) j["clashes"] = in.checks->clashes.size();
  }
  j["sheet"] = {
      {"width_mm", in.sheets.nesting.sheetWidth}, {"height_mm", in.sheets.nesting.sheetHeight},
      {"spacing_mm", in.sheets.nesting.spacing},  {"margin_mm", in.sheets.nesting.margin},
      {"material", in.sheets.material},           {"thickness_mm", in.sheets.thicknessMm}};
  j["section"] = sectionText(in.section);
  json classes = json::array();
  for (size_t ci = 0; ci < model.classes.size(); ++ci) {
    const auto& c = model.classes[ci];
    const auto& d = c.dimensions;
    json jc = {{"id", c.id},
               {"kind", fabrication::partKindName(c.kind)},
               {"count", c.count()},
               {"material", q[ci].material},
               {"quantity", q[ci].quantity},
               {"quantity_unit", q[ci].unit},
               {"max_residual_mm", c.maxResidualMm}};
    if (c.kind == PartKind::kPanel) {
      jc["edge_lengths_mm"] = d.edgeLengths;
      jc["diagonals_mm"] = d.diagonals;
      jc["area_mm2"] = d.area;
      jc["planarity_mm"] = d.planarityDeviation;
      if (std::isfinite(q[ci].flatArea)) {
        jc["flat_area_mm2"] = q[ci].flatArea;
        jc["development_error_mm"] = q[ci].devError;
      }
    } else if (c.kind == PartKind::kNode) {
      std::vector<double> a, b;
      for (double x : d.memberAngles) a.push_back(x * kDeg);
      for (double x : d.memberNormalAngles) b.push_back(x * kDeg);
      jc["member_angles_deg"] = a;
      jc["member_normal_angles_deg"] = b;
    } else {
      jc["length_mm"] = d.length;
      jc["cut_length_mm"] = q[ci].cutLength;
      jc["end_angles_deg"] = {d.endAngles[0] * kDeg, d.endAngles[1] * kDeg};
      jc["twist_deg"] = d.twist * kDeg;
    }
    std::vector<std::string> parts;
    for (const auto& m : c.members) parts.push_back(model.parts[m.part].id);
    jc["parts"] = parts;
    classes.push_back(jc);
  }
  j["classes"] = classes;
  json sheets = json::array();
  if (in.plan) {
    std::vector<int> parts(in.plan->nesting.numSheets, 0);
    for (const auto& p : in.plan->nesting.placements) parts[p.sheet]++;
    for (int s = 0; s < in.plan->nesting.numSheets; ++s)
      sheets.push_back({{"file", "sheets/panels_" + std::to_string(s + 1) + ".dxf"},
                        {"parts", parts[s]},
                        {"yield", in.plan->nesting.sheetPartArea[s] / in.plan->nesting.sheetArea}});
  }
  j["sheets"] = sheets;
  j["files"] = in.files;
  return j.dump(2) + "\n";
}

std::string scheduleMarkdown(const ScheduleInput& in) {
  const auto& model = *in.model;
  const ScheduleTotals t = scheduleTotals(in);
  const auto q = quantities(in);
  std::ostringstream s;
  s << "# Fabrication schedule\n\n";
  s << "All dimensions in millimetres. Classes are congruent within " << num(model.toleranceMm, 3)
    << " mm" << (model.allowMirror ? " (mirror images allowed)" : " (rigid motions only)")
    << ".\n\n";
  s << "## Totals\n\n| | classes | parts |\n|---|---:|---:|\n";
  s << "| panels | " << t.panelClasses << " | " << t.panels << " |\n";
  s << "| nodes | " << t.nodeClasses << " | " << t.nodes << " |\n";
  s << "| beams | " << t.beamClasses << " | " << t.beams << " |\n";
  if (t.webClasses > 0) s << "| webs | " << t.webClasses << " | " << t.webs << " |\n";
  s << "\n| quantity | value |\n|---|---:|\n";
  s << "| total panel area | " << num(t.panelAreaM2, 2) << " m2 |\n";
  if (t.flatAreaM2 > 0) s << "| total flat pattern area | " << num(t.flatAreaM2, 2) << " m2 |\n";
  s << "| total beam length | " << num(t.beamLengthM, 2) << " m |\n";
  if (t.webClasses > 0) s << "| total web length | " << num(t.webLengthM, 2) << " m |\n";
  s << "| total cut length of members (" << sectionText(in.section) << ") | "
    << num(t.cutLengthM, 2) << " m |\n";
  if (in.plan) {
    s << "| sheets used (" << num(in.sheets.nesting.sheetWidth, 0) << " x "
      << num(in.sheets.nesting.sheetHeight, 0) << " mm, " << in.sheets.material << " "
      << num(in.sheets.thicknessMm, 1) << " mm) | " << t.sheets << " |\n";
    s << "| sheet yield | " << num(100.0 * t.sheetYield, 1) << " % |\n";
    s << "| largest development error of curved panels | " << num(t.maxDevelopmentErrorMm, 3)
      << " mm |\n";
    s << "\n";
    if (t.unplacedParts.empty()) {
      s << "Every panel is on a sheet.\n";
    } else {
      s << "**" << t.unplacedParts.size() << " panel(s) larger than a sheet, not nested:** ";
      for (size_t k = 0; k < t.unplacedParts.size(); ++k)
        s << (k ? ", " : "") << t.unplacedParts[k];
      s << ".\n";
    }
  }
  if (in.checks && !in.checks->failures.empty()) {
    s << "\n## Parts not built\n\n" << in.checks->failedParts()
      << " part(s) are missing from the STEP files (see checks.json):\n\n| class | parts | reason "
         "|\n|---|---:|---|\n";
    for (const auto& f : in.checks->failures)
      s << "| " << f.classId << " | " << f.parts.size() << " | " << f.reason << " |\n";
  }
  if (in.checks && in.checks->clashesChecked)
    s << "\n" << in.checks->clashes.size() << " pair(s) of parts overlap by more than "
      << num(in.checks->contactToleranceMm, 2) << " mm (checks.json).\n";
  s << "\n## Classes\n\n| class | kind | count | key dimensions | quantity "
       "|\n|---|---|---:|---|---:|\n";
  for (size_t ci = 0; ci < model.classes.size(); ++ci) {
    const auto& c = model.classes[ci];
    const auto& d = c.dimensions;
    std::string key;
    if (c.kind == PartKind::kPanel) {
      for (double e : d.edgeLengths) key += (key.empty() ? "edges " : " / ") + num(e, 1);
      key += ", area " + num(d.area * 1e-6, 3) + " m2";
    } else if (c.kind == PartKind::kNode) {
      for (double a : d.memberAngles) key += (key.empty() ? "angles " : " / ") + num(a * kDeg, 1);
    } else {
      key = "length " + num(d.length, 1) + ", cut " + num(q[ci].cutLength, 1) + ", ends " +
            num(d.endAngles[0] * kDeg, 1) + " / " + num(d.endAngles[1] * kDeg, 1) + " deg";
    }
    s << "| " << c.id << " | " << fabrication::partKindName(c.kind) << " | " << c.count() << " | "
      << key << " | " << num(q[ci].quantity, q[ci].unit == "pcs" ? 0 : 2) << " " << q[ci].unit
      << " |\n";
  }
  return s.str();
}

}  // namespace rotpatch::exporters
