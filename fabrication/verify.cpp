#include "fabrication/verify.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "fabrication/congruence.h"
#include "fabrication/fabrication_io.h"
#include "geometry/core/json_format.h"

namespace rotpatch::fabrication {

namespace {

/// Rounding allowance of the files' 17 significant digits and of the arithmetic, mm.
double slackFor(double size) { return 1e-9 * std::max(1.0, size); }

std::string fmt(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
}

bool isRotation(const Mat3& R, bool allowMirror) {
  if (!R.allFinite()) return false;
  if ((R.transpose() * R - Mat3::Identity()).norm() > 1e-9) return false;
  const double d = R.determinant();
  return d > 0 || allowMirror;
}

}  // namespace

double checkPlacement(const std::vector<Vec3>& prototype, const std::vector<Vec3>& part,
                      const Placement& placement, bool allowMirror) {
  if (prototype.size() != part.size() || !isRotation(placement.R, allowMirror) ||
      !placement.t.allFinite())
    return -1.0;
  double r = 0.0;
  for (size_t k = 0; k < part.size(); ++k)
    r = std::max(r, (placement.apply(prototype[k]) - part[k]).norm());
  return r;
}

VerificationReport verifyCongruence(const FabricationModel& model) {
  VerificationReport rep;
  const double tol = model.toleranceMm;
  auto add = [&](const std::string& c, const std::string& p, const std::string& msg) {
    rep.violations.push_back({c, p, msg});
  };
  std::vector<int> seen(model.parts.size(), 0);
  for (size_t ci = 0; ci < model.classes.size(); ++ci) {
    const CongruenceClass& c = model.classes[ci];
    ++rep.classesChecked;
    if (c.members.empty()) add(c.id, "", "class " + c.id + " has no members");
    for (const auto& m : c.members) {
      ++rep.membersChecked;
      if (m.part < 0 || m.part >= static_cast<int>(model.parts.size())) {
        add(c.id, "", "class " + c.id + " names a part that does not exist");
        continue;
      }
      const Part& p = model.parts[m.part];
      seen[m.part]++;
      const std::string where = "class " + c.id + ", part " + p.id + ": ";
      if (p.kind != c.kind)
        add(c.id, p.id,
            where + "a " + partKindName(p.kind) + " in a class of " + partKindName(c.kind) + "s");
      if (p.classIndex != static_cast<int>(ci))
        add(c.id, p.id, where + "the part names another class");
      if (c.prototype.size() != p.points.size() || m.correspondence.size() != p.points.size()) {
        add(c.id, p.id, where + "point counts differ from the prototype's");
        continue;
      }
      std::vector<int> used(p.points.size(), 0);
      bool perm = true;
      for (int k : m.correspondence) {
        if (k < 0 || k >= static_cast<int>(p.points.size()) || used[k]++) perm = false;
      }
      if (!perm) {
        add(c.id, p.id, where + "the correspondence is not a permutation of the points");
        continue;
      }
      const Mat3& R = m.placement.R;
      if (!R.allFinite() || (R.transpose() * R - Mat3::Identity()).norm() > 1e-9) {
        add(c.id, p.id, where + "the placement is not a rigid motion (R^T R != I)");
        continue;
      }
      if (R.determinant() < 0 && !model.allowMirror) {
        add(c.id, p.id,
            where +
                "the placement is a mirror image (det R = -1) but mirrors are "
                "not allowed");
        continue;
      }
      double size = 0.0;
      for (const auto& q : p.points) size = std::max(size, q.norm());
      double r = 0.0;
      for (size_t k = 0; k < c.prototype.size(); ++k)
        r = std::max(r, (m.placement.apply(c.prototype[k]) - p.points[m.correspondence[k]]).norm());
      rep.maxResidualMm = std::max(rep.maxResidualMm, r);
      if (!(r <= tol + slackFor(size)))
        add(c.id, p.id,
            where + "the placed prototype is " + fmt(r) + " mm from the part (tolerance " +
                fmt(tol) + " mm)");
      else if (r > m.residualMm + 1e-6 + slackFor(size))
        add(c.id, p.id,
            where + "the recorded residual " + fmt(m.residualMm) + " mm understates the actual " +
                fmt(r) + " mm");
    }
  }
  for (size_t i = 0; i < model.parts.size(); ++i)
    if (seen[i] != 1)
      add("", model.parts[i].id,
          "part " + model.parts[i].id + " is in " + std::to_string(seen[i]) + " classes");
  for (const auto& row : model.rows) {
    if (row.parts.empty()) continue;
    const std::string name = "row_" + std::to_string(row.patch) + "_" + std::to_string(row.row) +
                             " (" + partKindName(row.kind) + "s, " + layerName(row.layer) + ")";
    bool bad = false;
    for (int p : row.parts)
      if (p < 0 || p >= static_cast<int>(model.parts.size()) ||
          model.parts[p].classIndex != model.parts[row.parts.front()].classIndex)
        bad = true;
    if (bad) {
      add("", "", name + " falls into more than one class");
      continue;
    }
    if (!row.hasRotation) continue;
    // Element 0 rotated by k steps about the axis must be element k (any cyclic ordering).
    const Part& p0 = model.parts[row.parts.front()];
    ShapeInput s0;
    s0.points = p0.points;
    s0.ordering = p0.kind == PartKind::kPanel  ? OrderingKind::kCycle
                  : p0.kind == PartKind::kNode ? OrderingKind::kStar
                                               : OrderingKind::kEnds;
    s0.cycleLength = p0.points.size() == 13 ? 4 : static_cast<int>(p0.points.size());
    const auto orderings = admissibleOrderings(s0, false);
    for (size_t k = 1; k < row.parts.size(); ++k) {
      const Part& pk = model.parts[row.parts[k]];
      if (pk.points.size() != p0.points.size()) {
        add("", pk.id, name + ": element " + std::to_string(k) + " has another point count");
        continue;
      }
      const Placement rot = row.rotation(static_cast<int>(k));
      double best = std::numeric_limits<double>::infinity();
      for (const auto& o : orderings) {
        double r = 0.0;
        for (size_t q = 0; q < p0.points.size(); ++q)
          r = std::max(r, (rot.apply(p0.points[q]) - pk.points[o.perm[q]]).norm());
        best = std::min(best, r);
      }
      if (!(best <= model.toleranceMm))
        add("", pk.id,
            name + ": the rotation by " + std::to_string(k) +
                " steps about the patch axis misses element " + std::to_string(k) + " by " +
                fmt(best) + " mm");
    }
  }
  return rep;
}

namespace {

/// The clashes and the parts not built that `rotpatch export` recorded in FABDIR/checks.json (if
/// it was exported), as violations: the first few one by one, then their number. An error if
/// checks.json is of a newer major format_version or another format.
Status addExportChecks(const std::string& dir, VerificationReport& rep) {
  const std::string path = (std::filesystem::path(dir) / "checks.json").string();
  std::ifstream in(path);
  if (!in) return Status::ok();
  nlohmann::json j;
  try {
    in >> j;
  } catch (const std::exception&) {
    rep.violations.push_back({"", "", path + ": not valid JSON"});
    return Status::ok();
  }
  ROTPATCH_RETURN_IF_ERROR(checkFormat(j, "checks", path));
  constexpr size_t kListed = 20;
  const auto pairs = j.value("pairs", nlohmann::json::array());
  for (size_t k = 0; k < pairs.size() && k < kListed; ++k) {
    const auto& p = pairs[k];
    char depth[32];
    std::snprintf(depth, sizeof depth, "%.1f", p.value("depth_mm", 0.0));
    rep.violations.push_back({"", p.value("a", std::string()),
                              "clash: " + p.value("a", std::string()) + " and " +
                                  p.value("b", std::string()) + " overlap by " + depth +
                                  " mm (checks.json)"});
  }
  if (pairs.size() > kListed)
    rep.violations.push_back({"", "",
                              "clash: " + std::to_string(pairs.size() - kListed) +
                                  " more pairs of parts overlap (checks.json)"});
  for (const auto& f : j.value("failures", nlohmann::json::array()))
    rep.violations.push_back({f.value("class", std::string()), "",
                              "class " + f.value("class", std::string()) +
                                  ": not built by the export (" + f.value("reason", std::string()) +
                                  ")"});
  return Status::ok();
}

}  // namespace

Result<VerificationReport> verifyFabrication(const std::string& dir) {
  const std::string partsPath = (std::filesystem::path(dir) / "parts.json").string();
  nlohmann::json j;
  {
    std::ifstream in(partsPath);
    if (!in) return Status::invalidInput(partsPath + ": file does not exist or cannot be read");
    try {
      in >> j;
    } catch (const std::exception&) {
      return Status::invalidInput(partsPath + ": not valid JSON");
    }
  }
  auto model = loadFabrication(dir);
  if (!model) return model.status();
  VerificationReport rep = verifyCongruence(*model);
  std::map<std::string, int> classSum, partCount;
  for (const auto& jc : j["classes"]) {
    const std::string id = jc.value("id", std::string());
    const int count =
        jc.contains("count") && jc["count"].is_number_integer() ? jc["count"].get<int>() : -1;
    const int members = jc.contains("members") ? static_cast<int>(jc["members"].size()) : 0;
    if (count != members)
      rep.violations.push_back({id, "",
                                "class " + id + ": count " + std::to_string(count) + " but " +
                                    std::to_string(members) + " members"});
    classSum[jc.value("kind", std::string())] += std::max(count, 0);
  }
  for (const auto& jp : j["parts"]) partCount[jp.value("kind", std::string())]++;
  if (j.contains("totals") && j["totals"].is_object()) {
    for (const char* kind : {"panel", "node", "beam", "web"}) {
      const int total = j["totals"].value(kind, -1);
      if (total != partCount[kind])
        rep.violations.push_back({"", "",
                                  std::string("totals: ") + std::to_string(total) + " " + kind +
                                      "s recorded but " + std::to_string(partCount[kind]) +
                                      " listed"});
      if (total != classSum[kind])
        rep.violations.push_back({"", "",
                                  std::string("totals: ") + std::to_string(total) + " " + kind +
                                      "s but the class counts add up to " +
                                      std::to_string(classSum[kind])});
    }
  } else {
    rep.violations.push_back({"", "", partsPath + ": no \"totals\""});
  }
  ROTPATCH_RETURN_IF_ERROR(addExportChecks(dir, rep));
  return rep;
}

}  // namespace rotpatch::fabrication
