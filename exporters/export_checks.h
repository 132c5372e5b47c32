#pragma once
// What `rotpatch export` found wrong with the parts (issue 20): the parts whose solids could not
// be built (left out of the STEP files, the rest written), the pairs of parts that overlap in the
// assembly (clash_check.h), and the gap between curved panel edges and their straight members.
// Written to FABDIR/checks.json and listed in the schedules.

#include <string>
#include <vector>

namespace rotpatch::exporters {

/// A class whose prototype could not be built: every part of it is missing from the STEP files.
struct PartFailure {
  std::string classId;             ///< "N-223"
  std::vector<std::string> parts;  ///< its part ids
  std::string reason;              ///< one line
};

/// Two parts of the assembly that overlap by more than the contact tolerance.
struct ClashPair {
  std::string a, b;        ///< part ids, a < b
  double depthMm = 0.0;    ///< penetration depth (the least translation that separates them), mm
};

/// The largest distance between a curved panel edge and the straight chord of its member.
struct EdgeGap {
  std::string panel;      ///< part id
  int edge = 0;           ///< corner k to corner k + 1
  std::string member;     ///< part id of the member along it ("" if none)
  double sagittaMm = 0.0;
};

struct ExportChecks {
  std::vector<PartFailure> failures;
  bool clashesChecked = false;
  double contactToleranceMm = 0.0;
  int clashPairsTested = 0;  ///< pairs whose bounding boxes overlap (narrow phase run)
  std::vector<ClashPair> clashes;
  double clashSeconds = 0.0;
  std::vector<EdgeGap> edgeGaps;  ///< curved panels only, largest first
  /// Parts that could not be built.
  int failedParts() const;
};

/// FABDIR/checks.json: {"failed_parts": N, "failures": [...], "clashes": N, "pairs": [...],
/// "contact_tolerance_mm": t, "edge_gaps": {...}}.
std::string checksJson(const ExportChecks& checks);

}  // namespace rotpatch::exporters
