#pragma once
// Double-layer space frames (issue 5, item 3): square-on-square (bottom nodes offset from the
// nodes along the node normals, bottom chords under the top chords, verticals and optional
// diagonal webs) and square-on-diagonal (bottom nodes under the face centres along the face
// normals, webs to the face corners, bottom chords along the dual edges).

#include "fabrication/parts.h"

namespace rotpatch::fabrication {

/// Adds the bottom layer and the webs of model.frame (model.depthMm > 0, model.diagonals) to a
/// structure whose top layer is built (top nodes = mesh vertices, top chords = mesh edges), and
/// sets every node's member list in counter-clockwise order about its normal, with the star
/// ordering (parts.nodeFixed, parts.nodeGroup) that congruence.h uses.
void addSpaceFrame(const QuadTopology& topology, FabricationModel& model, StructureParts& parts);

}  // namespace rotpatch::fabrication
