// A user's program on the installed package: a barrel vault built in code (geometry), made
// into congruent parts (fabrication) and counted by the schedule (exporters). Prints
// "rotpatch VERSION: P panels in C class(es)" and exits 0 when a cylinder's panels are one class.

#include <cmath>
#include <iostream>

#include "exporters/schedule.h"
#include "fabrication/fabricate.h"
#include "fabrication/run_input.h"
#include "geometry/core/version.h"

int main() {
  using namespace rotpatch;
  fabrication::RunPatch rp;
  rp.id = 0;
  rp.nU = 8;
  rp.nV = 4;
  MatX3 profile(4, 3);  // a straight generator along y: a cylinder of radius 6 m about y
  profile << 6, -2, 0, 6, 2, 0, 6, 6, 0, 6, 10, 0;
  rp.patch.profile = geometry::CubicBSpline(profile);
  rp.patch.axisDir = Vec3::UnitY();
  rp.patch.angle0 = 0.0;
  rp.patch.angle1 = M_PI / 2;
  auto in = fabrication::makeFabricationInput(fabrication::tessellatePatches({rp}), {rp}, "vault");
  if (!in) {
    std::cerr << in.status().message() << "\n";
    return 1;
  }
  fabrication::FabricationOptions options;
  options.units = "m";
  auto model = fabrication::fabricate(in.value(), options);
  if (!model) {
    std::cerr << model.status().message() << "\n";
    return 1;
  }
  exporters::ScheduleInput schedule;
  schedule.model = &model.value();
  const exporters::ScheduleTotals totals = exporters::scheduleTotals(schedule);
  std::cout << "rotpatch " << kVersion << ": " << totals.panels << " panels in "
            << totals.panelClasses << " class(es)\n";
  return totals.panels == 32 && totals.panelClasses == 1 ? 0 : 1;
}
