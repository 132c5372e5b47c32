#pragma once
// Verification of congruence classes (issue 5, items 6 and 7): every member of every class is
// re-checked against the prototype under its recorded rigid motion. For users' own tests; see
// examples/api/verify_congruence_example.cpp.

#include <string>
#include <vector>

#include "fabrication/structure.h"
#include "geometry/core/status.h"

namespace rotpatch::fabrication {

/// One failed check, one line (names the class and the part).
struct Violation {
  std::string classId;
  std::string partId;
  std::string message;
};

/// The outcome of a verification.
struct VerificationReport {
  std::vector<Violation> violations;
  int classesChecked = 0;
  int membersChecked = 0;
  double maxResidualMm = 0.0;  ///< largest re-computed residual over all members
  bool ok() const { return violations.empty(); }
};

/// Re-checks every class of the model: each member's placement is a rotation (orthonormal,
/// det +1 unless model.allowMirror) and takes every prototype point within model.toleranceMm of
/// the part's corresponding point; correspondences are permutations of the part's points;
/// recorded counts and residuals agree; every part is in exactly one class, of its kind; every
/// row lies in one class.
VerificationReport verifyCongruence(const FabricationModel& model);

/// Checks one placement: |placement(prototype[k]) - part[k]| <= toleranceMm for every k, the
/// rotation orthonormal and proper unless allowMirror. Returns the largest distance, or a
/// negative value when the sizes differ or the rotation is not admissible.
double checkPlacement(const std::vector<Vec3>& prototype, const std::vector<Vec3>& part,
                      const Placement& placement, bool allowMirror);

/// Verifies a FABDIR written by `rotpatch fabricate`: the recorded counts in parts.json (each
/// class's `count` against its members, `totals` per kind against the parts and against the sum
/// of the class counts), then verifyCongruence on the model read back by loadFabrication.
/// When the directory was exported, the clashes and the parts not built recorded in checks.json
/// are violations too. An unreadable or malformed directory is an error (kInvalidInput naming the
/// file), and so is a parts.json, model.json or checks.json of a newer major format_version.
Result<VerificationReport> verifyFabrication(const std::string& dir);

}  // namespace rotpatch::fabrication
