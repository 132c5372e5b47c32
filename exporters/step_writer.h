#pragma once
// STEP output with OpenCASCADE's XCAF (issue 6, item 1): one file per congruence class with the
// prototype in its local frame, and one assembly of the whole structure in which each class is
// one product placed by transforms (instances, not copies), directly or through sub-assemblies
// instanced in the structure (the patch columns of step_columns.h), named by class and part id
// and coloured per class. Panels are exact surfaces (rotational panels a trimmed surface of
// revolution of their B-spline profile, paper Section 1; bilinear panels degree-1 B-spline
// surfaces), beams solids with their end cuts, nodes hub solids with stubs along their members.
// Millimetres; AP214 by default, AP242 as an option. OpenCASCADE stays inside the .cpp.

#include <array>
#include <string>
#include <vector>

#include "fabrication/structure.h"
#include "geometry/core/progress.h"
#include "geometry/core/status.h"

namespace rotpatch::exporters {

/// Application protocol of the STEP files.
enum class StepSchema { kAP214, kAP242 };

/// Cross-section of beams and webs (--beam-section rect:WxH | circle:D, mm).
struct BeamSection {
  enum class Shape { kRectangular, kCircular };
  Shape shape = Shape::kRectangular;
  double widthMm = 60.0;      ///< rectangular: along the section frame's y
  double heightMm = 120.0;    ///< rectangular: along the section frame's z (the node normal)
  double diameterMm = 100.0;  ///< circular
  /// The largest extent of the section, mm.
  double size() const;
};

/// Parses "rect:WxH", "rect:W" (square) or "circle:D" (mm); an error names the option.
Result<BeamSection> parseBeamSection(const std::string& text);

/// Options of the STEP files.
struct StepOptions {
  StepSchema schema = StepSchema::kAP214;
  /// Panel thickness, mm: 0 writes panels as surfaces (open shells), > 0 as solids thickened
  /// toward the back (against the front normal).
  double panelThicknessMm = 0.0;
  BeamSection beamSection;
  /// Node hubs: a convex polyhedron with a facet normal to each member at this distance from
  /// the node (0: 0.75 of the section size plus 10 mm), with a round stub on each facet, its
  /// diameter half the section's smaller extent (less where members are close), this long (0:
  /// half that distance).
  double hubRadiusMm = 0.0;
  double stubLengthMm = 0.0;
  /// Check every shape with BRepCheck before writing (an invalid shape is an error).
  bool checkShapes = true;
  /// Asked before each prototype file is written (and once the shapes are built): when
  /// cancelled, writeStepFiles returns Status::interrupted (files written so far are left for
  /// the caller's staging directory to remove). Null: never cancelled.
  const Progress* progress = nullptr;
};

/// What a prototype is made of.
enum class StepShapeKind { kPanel, kBeam, kNode };

/// One class prototype, in its local frame (mm).
struct StepPrototype {
  std::string name;                             ///< the class id ("P-07"), the product name
  std::array<double, 3> colour{0.8, 0.8, 0.8};  ///< sRGB in [0, 1]
  StepShapeKind kind = StepShapeKind::kPanel;
  // kPanel
  fabrication::PanelSurface panel;
  Vec3 panelFront = Vec3::UnitZ();  ///< the front normal (the face is oriented to it)
  /// Panel edges offset inward by this much (half the joint width), mm.
  double panelInsetMm = 0.0;
  // kBeam: the member from end 0 to end 1, its section frame (columns x along the member, y, z)
  // and its end cuts.
  std::array<Vec3, 2> beamEnds;
  Mat3 beamFrame = Mat3::Identity();
  std::array<fabrication::EndCut, 2> beamCuts;
  // kNode: the node, its normal and the unit directions of its members.
  Vec3 nodePosition = Vec3::Zero();
  Vec3 nodeNormal = Vec3::UnitZ();
  std::vector<Vec3> nodeDirections;
  /// The hub's member facets at this distance, mm (0: StepOptions::hubRadiusMm); when set, the
  /// hub is capped along +-nodeNormal where the members' sections end (connection_model.h).
  double hubRadiusMm = 0.0;
  double spigotLengthMm = 0.0;  ///< 0: StepOptions::stubLengthMm
  /// Per member, where its axis meets the hub relative to the member's own line through the node
  /// (zero but for crossing diagonals moved aside by the connection model), local frame, mm: the
  /// spigot sits there.
  std::vector<Vec3> nodeSpigotOffsets;
  /// Planes cutting the hub's top to its panels' undersides (Node::capNormals), local frame.
  std::vector<Vec3> hubCapNormals;
  std::vector<double> hubCapDistancesMm;
};

/// One part in the assembly: the prototype and the proper rigid motion that takes it there.
struct StepInstance {
  int prototype = -1;                ///< index into the prototypes
  std::string name;                  ///< the part id ("P-07-03")
  fabrication::Placement placement;  ///< det R = +1
};

/// A sub-assembly of the structure: a product whose components place prototypes in its own
/// frame. The component names are shared by every instance of the sub-assembly, so they name
/// what is the same in all of them (class and row, "P-07 row 5"), never a part id.
struct StepSubAssembly {
  std::string name;                      ///< the product name ("patch 0 column")
  std::vector<StepInstance> components;  ///< placements in the sub-assembly's frame
};

/// One instance of a sub-assembly in the structure.
struct StepSubAssemblyInstance {
  int subAssembly = -1;              ///< index into the sub-assemblies
  std::string name;                  ///< "patch 0 position 3"
  fabrication::Placement placement;  ///< det R = +1, from the sub-assembly's frame (mm)
  /// Per component of the sub-assembly: the id of the part it is here ("P-07-03"), written as a
  /// specified_higher_usage_occurrence (the STEP name of one occurrence in a nested assembly).
  std::vector<std::string> partIds;
};

/// The structure's assembly tree: parts placed directly in the structure, and sub-assemblies
/// instanced in it. Expanded, every part appears once.
struct StepAssemblyTree {
  std::vector<StepInstance> instances;
  std::vector<StepSubAssembly> subAssemblies;
  std::vector<StepSubAssemblyInstance> subAssemblyInstances;
  /// The number of parts of the expanded tree.
  size_t partCount() const;
};

/// The rotation nearest to R (the orthogonal polar factor, from its SVD): what the assembly
/// writes for an instance placed by R (det R > 0).
Mat3 nearestRotation(const Mat3& R);

/// Writes one prototype as a STEP file (one product named after it, coloured). Errors: kIo for
/// a file that cannot be written, kInternal for a shape OpenCASCADE cannot build or that fails
/// BRepCheck (the message names the prototype).
Status writePrototypeStep(const std::string& path, const StepPrototype& prototype,
                          const StepOptions& options = {});

/// Writes the assembly `name`: one product per prototype, one component per instance (named
/// after it) placed by its transform. Errors as writePrototypeStep, and kInvalidInput for an
/// instance with a bad prototype index or an improper placement.
Status writeAssemblyStep(const std::string& path, const std::string& name,
                         const std::vector<StepPrototype>& prototypes,
                         const std::vector<StepInstance>& instances,
                         const StepOptions& options = {});
/// Writes the assembly `name` of a tree: the sub-assemblies as products of their own, instanced
/// in the structure, every nested part named by its id. Errors as above, and kInvalidInput for a
/// sub-assembly instance with a bad index or a part id count unlike its components.
Status writeAssemblyStep(const std::string& path, const std::string& name,
                         const std::vector<StepPrototype>& prototypes, const StepAssemblyTree& tree,
                         const StepOptions& options = {});

/// Builds every prototype's shape once (on all cores) and writes prototype i to
/// prototypePaths[i] (skipped when empty) and, unless assemblyPath is empty, the assembly of the
/// instances. Errors as above; files written before a failure stay (callers that need all or
/// nothing write into a staging directory).
Status writeStepFiles(const std::vector<StepPrototype>& prototypes,
                      const std::vector<std::string>& prototypePaths,
                      const std::string& assemblyPath, const std::string& assemblyName,
                      const std::vector<StepInstance>& instances, const StepOptions& options = {});
/// A prototype whose shape could not be built.
struct StepFailure {
  int prototype = -1;  ///< index into the prototypes
  std::string name;    ///< the prototype's name (class id)
  std::string reason;  ///< one line, without the name
};

/// As above, with the assembly of a tree. With `failures`, a prototype whose shape cannot be
/// built is not an error: it is appended to *failures, and its file and its instances (directly
/// and in sub-assemblies) are left out of what is written.
Status writeStepFiles(const std::vector<StepPrototype>& prototypes,
                      const std::vector<std::string>& prototypePaths,
                      const std::string& assemblyPath, const std::string& assemblyName,
                      const StepAssemblyTree& tree, const StepOptions& options = {},
                      std::vector<StepFailure>* failures = nullptr);

}  // namespace rotpatch::exporters
