#pragma once
// The row structure of the pipeline's quad mesh (docs/formats.md): each `row_<patch>_<row>`
// group is a strip of faces along the arc (u); the shift by one column maps faces, vertices and
// edges of a patch to their images under the patch's rotation (paper Section 1, Fig. 2).

#include <string>
#include <vector>

#include "fabrication/quad_topology.h"
#include "fabrication/run_input.h"

namespace rotpatch::fabrication {

/// One row of faces in order along the arc.
struct FaceStrip {
  int patch = -1;
  int row = -1;
  std::vector<int> faces;  ///< in order; the travel direction has row + 1 on its left (top)
  bool closed = false;
};

/// The shift maps of the rows (-1 where undefined).
struct RowStructure {
  std::vector<FaceStrip> strips;
  std::vector<int> faceStrip;     ///< per face: its strip, or -1
  std::vector<int> facePosition;  ///< per face: its position in its strip
  std::vector<int> nextFace;      ///< per face: the next face of its strip
  std::vector<int> sigma;         ///< per vertex: its image under the shift by one column
  std::vector<int> vertexPatch;   ///< per vertex: the patch of its row faces (-1: none or several)
  std::vector<int> vertexRow;     ///< per vertex: its profile index (vertex row) in that patch
  /// Per face: the shift maps its corners, in order (up to a cyclic shift), to those of
  /// nextFace.
  std::vector<bool> faceShifts;
  /// Per vertex: the shift maps its incident faces onto those of sigma (all of them row faces of
  /// one patch whose corners shift), with the same boundary status.
  std::vector<bool> vertexShifts;
};

/// Orders the faces of every row group into a strip and builds the shift maps. Errors
/// (kInvalidInput, naming `name`): a row that is not a strip of quads, rows of a patch that do
/// not stack consistently.
Result<RowStructure> buildRowStructure(const QuadTopology& topology, const FabricationInput& input);

}  // namespace rotpatch::fabrication
