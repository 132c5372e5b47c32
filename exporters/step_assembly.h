#pragma once
// The assembly STEP file (issue 6, item 1) written as text from the prototypes' own STEP files:
// their entities renumbered into one file (one product per prototype, one shared application
// context), then one product for the structure and, per part, the few entities of an AP214
// assembly instance (next_assembly_usage_occurrence named by the part id, its context-dependent
// shape representation and an item-defined transformation). Written this way, 40,000 instances
// cost about half the bytes and a small fraction of the time of OpenCASCADE's XCAF writer.

#include <string>
#include <vector>

#include "geometry/mesh.h"
#include "geometry/status.h"

namespace rotpatch {

/// One component: the prototype (index into the texts), the part id and the proper rigid motion
/// x -> R x + t from the prototype's frame to the structure (mm).
struct StepAssemblyInstance {
  int prototype = -1;
  std::string name;
  Mat3 R = Mat3::Identity();
  Vec3 t = Vec3::Zero();
};

/// The assembly file `name` from prototype files (each a single product written by
/// OpenCASCADE's STEP writer, same schema). Errors (kInternal): a text that is not such a file.
Result<std::string> assembleStepText(const std::vector<std::string>& prototypeTexts,
                                     const std::string& name,
                                     const std::vector<StepAssemblyInstance>& instances);

/// A real number as STEP writes it (a decimal point always, an upper-case exponent) with at most
/// `digits` significant digits.
std::string stepReal(double x, int digits = 12);

}  // namespace rotpatch
