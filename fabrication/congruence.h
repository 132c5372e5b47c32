#pragma once
// Congruence classes of point sets (issue 5, item 2): a rotation-invariant signature buckets the
// candidates, a rigid alignment (Kabsch) over the admissible orderings of the points proves each
// pair, and minimax-linkage agglomeration builds classes whose every member is within the
// tolerance of the class prototype.

#include <vector>

#include "fabrication/structure.h"

namespace rotpatch::fabrication {

/// How the points of a part may be reordered by a motion that takes the part to itself.
enum class OrderingKind {
  /// Points [0, n) are a cycle (panel corners), followed by `extra` points permuted with them
  /// (the 3 x 3 grid of a curved quad panel). Proper motions: cyclic shifts; mirrors: reversed
  /// cycles (the front side stays the front).
  kCycle = 0,
  /// The first `fixedCount` points fixed (node centre, a vertical member), the rest a cycle of
  /// groups of `groupSize` points (members in order about the node normal). Proper: cyclic
  /// shifts of the groups; mirrors: the groups in reversed order.
  kStar = 1,
  /// Points (end0, end1, normal0, normal1): the identity or the two ends swapped, both proper
  /// (a member turned end for end) and, with mirrors, both improper.
  kEnds = 2,
};

/// A point set to classify.
struct ShapeInput {
  std::vector<Vec3> points;
  OrderingKind ordering = OrderingKind::kCycle;
  int cycleLength = 0;  ///< kCycle: corners in the cycle (the rest are grid points)
  int fixedCount = 1;   ///< kStar: leading points that stay in place
  int groupSize = 1;    ///< kStar: points per group of the cycle
  /// Parts with the same non-negative `unit` are known congruent (a row already checked) and are
  /// classified together; -1 for none.
  int unit = -1;
  /// Optional: the rigid motion known to take the unit's first shape (lowest index) to this one,
  /// with its correspondence (for example a row's rotation about its patch axis). It is checked
  /// (the residual is computed) and saves an alignment; a motion that misses by more than 1 um
  /// is ignored (an alignment is computed instead).
  bool hasUnitPlacement = false;
  Placement unitPlacement;
  std::vector<int> unitPerm;
};

/// An ordering: the permutation perm[k] (prototype point k goes to part point perm[k]) and
/// whether it may only be realised by a mirror.
struct Ordering {
  std::vector<int> perm;
  bool mirror = false;
};

/// The admissible orderings of a shape (the identity first).
std::vector<Ordering> admissibleOrderings(const ShapeInput& shape, bool allowMirror);

/// The rigid alignment of `from` to `to` under an ordering: the least-squares motion (Kabsch),
/// proper or improper as the ordering requires, and its largest point distance.
struct Alignment {
  Placement placement;
  std::vector<int> perm;
  double residual = 0.0;  ///< max_k |placement(from[k]) - to[perm[k]]|
  bool valid = false;
};

/// Kabsch alignment with a fixed correspondence; `mirror` asks for det R = -1.
Alignment kabsch(const std::vector<Vec3>& from, const std::vector<Vec3>& to,
                 const std::vector<int>& perm, bool mirror);

/// The best alignment of `from` to `to` over the admissible orderings (smallest residual); only
/// orderings whose pairwise distances agree within 2 * bound are tried (none valid if no ordering
/// can reach `bound`).
Alignment bestAlignment(const ShapeInput& from, const ShapeInput& to, bool allowMirror,
                        double bound);

/// Classes of shapes: per shape its class, per class its prototype shape and, per shape, the
/// alignment of the prototype to it.
struct Classification {
  std::vector<int> classOf;           ///< per shape
  std::vector<int> prototypes;        ///< per class: the prototype shape
  std::vector<Alignment> alignments;  ///< per shape: prototype -> shape
  /// Largest distance of a shape of a caller unit from the unit's first shape (mm); infinite if
  /// some shape of a unit could not be aligned to it within the tolerance.
  double unitRadiusMm = 0.0;
};

/// Options of the classification.
struct CongruenceOptions {
  double toleranceMm = 0.5;  ///< largest point distance of a member from the placed prototype
  bool allowMirror = false;
};

/// Classifies shapes of one kind. Shapes with different point counts are never congruent.
/// A larger tolerance never gives more classes: classes are a prefix of one minimax-linkage merge
/// sequence that does not depend on the tolerance. Every member is within the tolerance of its
/// class prototype (checked by a Kabsch alignment of the prototype to it).
Classification classifyShapes(const std::vector<ShapeInput>& shapes,
                              const CongruenceOptions& options);

}  // namespace rotpatch::fabrication
