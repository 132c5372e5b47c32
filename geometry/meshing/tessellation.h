#pragma once
// Tessellation of the optimised patch assembly (paper Section 3.5): subdivision numbers of the
// sides, grouped so that the tessellation is globally consistent, then a uniform (u, v) grid per
// patch, so that the faces of a row (same v interval) are exactly congruent along the arc.

#include <array>
#include <vector>

#include "geometry/core/status.h"
#include "geometry/optimisation/patch_assembly.h"

namespace rotpatch::geometry {

/// Options of the tessellation.
struct TessellationOptions {
  /// l*, the target edge length (normalised units). Must be > 0.
  double edgeLength = 0.02;
  /// Chords per side piece when measuring its length l_i.
  int lengthSamples = 32;
};

/// The subdivision numbers. The side pieces (SidePartition entries: a whole side, or one
/// segment of a long side at a T-junction) are grouped with union-find: the two pieces of a
/// contact, opposite sides of a patch made of one piece each, and mirror images. A group's count
/// is max(1, round(sum l_i / (n_e l*))) over its n_e pieces; opposite sides of a patch split
/// differently (a T-junction) add the constraint that their counts sum to the same number (the
/// long side's count is the sum of the short ones), met with integer counts as close to the
/// rounded values as possible.
struct SideCounts {
  std::vector<std::array<SidePartition, 4>> partition;  ///< per patch, per side
  /// Per patch, per side, per partition entry: its group and its count.
  std::vector<std::array<std::vector<int>, 4>> group;
  std::vector<std::array<std::vector<int>, 4>> count;
  std::vector<int> groupCount;      ///< per group
  std::vector<double> groupTarget;  ///< per group: sum l_i / (n_e l*) before rounding
  std::vector<int> nu, nv;          ///< per patch: columns (along the arc) and rows

  /// Index along side `side` of patch p (0 at corner `side`) where entry `entry` starts.
  int entryStart(int p, int side, int entry) const;
  /// Per contact, for its pieces a and b: {patch, side, entry} in the partition.
  std::vector<std::array<std::array<int, 3>, 2>> contactEntries(int numContacts) const;
};

/// Computes the subdivision numbers. Fails (kInvalidInput) on a non-positive edge length,
/// (kInternal) when the side pieces do not partition the sides, and (kInfeasible) when no
/// consistent integer counts exist for this layout (the tolerance search then tries the next
/// eps_s).
Result<SideCounts> computeSideCounts(const PatchAssembly& assembly,
                                     const TessellationOptions& options = {});

/// The uniform tessellation of one patch: (nu + 1) x (nv + 1) points P(i / nu, j / nv), row
/// j * (nu + 1) + i; face (i, j) has corners (i, j), (i + 1, j), (i + 1, j + 1), (i, j + 1)
/// (counter-clockwise seen from the front) and belongs to row j.
struct PatchGrid {
  int nu = 0;
  int nv = 0;
  /// The rows' profile parameters v_0 = 0 < v_1 < ... < v_nv = 1 (uniform unless aligned).
  std::vector<double> v;
  MatX3 points;
  int index(int i, int j) const { return j * (nu + 1) + i; }
  /// The grid index of position m (0..n) along side `side` (0 at corner `side`).
  int sideIndex(int side, int m) const;
};

/// Tessellates every patch with the counts (Section 3.5).
std::vector<PatchGrid> tessellate(const PatchAssembly& assembly, const SideCounts& counts);

/// Moves the rows of each patch along its profile (the v_j of PatchGrid; u stays uniform, so
/// the faces of a row stay congruent) so that the vertices on profile sides meet their
/// counterparts across the seams: each row goes halfway to the closest point of its counterparts
/// on the side, rows without a counterpart follow their neighbours, for `rounds` rounds. Returns
/// whether any row moved.
bool alignRows(const PatchAssembly& assembly, const SideCounts& counts,
               std::vector<PatchGrid>& grids, int rounds = 20);

/// Patches whose tessellation folds over along the profile: two faces adjacent across a row line
/// (same i, rows j and j + 1) with opposite normals, as when a profile doubles back. The patches
/// stay rotational through the optimisation (Section 3.4), but nothing there stops a profile
/// from folding.
std::vector<int> foldedPatches(const std::vector<PatchGrid>& grids);

/// Sets the parameters of contact pieces at T-junctions so that the junction is where the
/// tessellation puts its vertex (the fraction of the long side's count reached there), so that
/// the optimisation closes the gap the tessellation will see. Whole sides are unchanged.
void alignJunctionsToCounts(PatchAssembly& assembly, const SideCounts& counts);

}  // namespace rotpatch::geometry
