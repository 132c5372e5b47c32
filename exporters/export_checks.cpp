#include "exporters/export_checks.h"

#include <algorithm>
#include <nlohmann/json.hpp>

#include "geometry/core/json_format.h"

namespace rotpatch::exporters {

int ExportChecks::failedParts() const {
  size_t n = 0;
  for (const auto& f : failures) n += f.parts.size();
  return static_cast<int>(n);
}

std::string checksJson(const ExportChecks& c) {
  using nlohmann::json;
  json j;
  stampFormat(j, "checks");
  j["units"] = "mm";
  j["failed_parts"] = c.failedParts();
  json failures = json::array();
  for (const auto& f : c.failures)
    failures.push_back({{"class", f.classId}, {"parts", f.parts}, {"reason", f.reason}});
  j["failures"] = failures;
  if (c.clashesChecked) {
    j["clashes"] = c.clashes.size();
    j["contact_tolerance_mm"] = c.contactToleranceMm;
    j["pairs_tested"] = c.clashPairsTested;
    json pairs = json::array();
    for (const auto& p : c.clashes) pairs.push_back({{"a", p.a}, {"b", p.b}, {"depth_mm", p.depthMm}});
    j["pairs"] = pairs;
  }
  if (!c.edgeGaps.empty()) {
    double worst = 0;
    for (const auto& g : c.edgeGaps) worst = std::max(worst, g.sagittaMm);
    json gaps = json::array();
    for (const auto& g : c.edgeGaps)
      gaps.push_back(
          {{"panel", g.panel}, {"edge", g.edge}, {"member", g.member}, {"sagitta_mm", g.sagittaMm}});
    j["edge_gaps"] = {{"max_sagitta_mm", worst}, {"edges", gaps}};
  }
  return j.dump(2) + "\n";
}

}  // namespace rotpatch::exporters
