// STEP and IGES through the CLI: the same loader as meshes (rotpatch info, rotpatch fit).

#include <gtest/gtest.h>

#include <BRepBuilderAPI_MakeEdge.hxx>
#include <BRepBuilderAPI_Transform.hxx>
#include <BRepPrimAPI_MakeRevol.hxx>
#include <GC_MakeArcOfCircle.hxx>
#include <Geom_TrimmedCurve.hxx>
#include <IGESControl_Controller.hxx>
#include <IGESControl_Writer.hxx>
#include <Interface_Static.hxx>
#include <STEPControl_Controller.hxx>
#include <STEPControl_Writer.hxx>
#include <gp_Ax1.hxx>
#include <nlohmann/json.hpp>

#include "tests/support/test_support.h"

namespace rotpatch {
namespace {

using testing::CommandResult;
using testing::TempDir;

std::string cli() { return "'" + testing::cliPath() + "'"; }

// A part of a torus in metres: a quarter circle of radius 2 centred 6 m from an axis through
// (1, 2, 0) along z, turned by 100 degrees about it.
TopoDS_Shape torusPiece() {
  Handle(Geom_TrimmedCurve) arc =
      GC_MakeArcOfCircle(gp_Pnt(9, 2, 0), gp_Pnt(7 + std::sqrt(2.0), 2, std::sqrt(2.0)),
                         gp_Pnt(7, 2, 2))
          .Value();
  TopoDS_Edge edge = BRepBuilderAPI_MakeEdge(arc).Edge();
  return BRepPrimAPI_MakeRevol(edge, gp_Ax1(gp_Pnt(1, 2, 0), gp_Dir(0, 0, 1)), 100.0 * M_PI / 180)
      .Shape();
}

TEST(CliCadInput, InfoAndFitReadStepAndIgesInTheFileUnit) {
  TempDir dir;
  STEPControl_Controller::Init();
  // OpenCASCADE's session unit is mm: the shape is given in mm and written as metres.
  gp_Trsf toMm;
  toMm.SetScaleFactor(1000.0);
  const TopoDS_Shape shape = BRepBuilderAPI_Transform(torusPiece(), toMm, true).Shape();
  Interface_Static::SetCVal("write.step.unit", "M");
  {
    STEPControl_Writer w;
    ASSERT_EQ(w.Transfer(shape, STEPControl_AsIs), IFSelect_RetDone);
    ASSERT_EQ(w.Write(dir.file("vault.step").c_str()), IFSelect_RetDone);
  }
  IGESControl_Controller::Init();
  {
    IGESControl_Writer w("M", 1);
    ASSERT_TRUE(w.AddShape(shape));
    w.ComputeModel();
    ASSERT_TRUE(w.Write(dir.file("vault.igs").c_str()));
  }
  for (const std::string name : {"vault.step", "vault.igs"}) {
    SCOPED_TRACE(name);
    CommandResult info = testing::runCommand(cli() + " info " + name + " --json", dir.path());
    ASSERT_EQ(info.exitCode, 0) << info.err;
    const auto j = nlohmann::json::parse(info.out);
    EXPECT_EQ(j["boundary_loops"], 1);
    EXPECT_GT(j["triangles"].get<int>(), 2000);
    // In metres: the arc reaches from radius 6 to 8 m around x = 1, y = 2, and 2 m up.
    EXPECT_NEAR(j["bbox_max"][2].get<double>(), 2.0, 1e-3);
    EXPECT_NEAR(j["bbox_min"][2].get<double>(), 0.0, 1e-3);

    CommandResult fit = testing::runCommand(cli() + " fit " + name + " --json", dir.path());
    ASSERT_EQ(fit.exitCode, 0) << fit.err;
    const auto f = nlohmann::json::parse(fit.out);
    // A surface of revolution: delta_g (a mean squared distance, normalised units) is at the
    // level of the chord error squared, and the axis is the revolution axis.
    const double chord = 1e-4;  // CadMeshOptions::linearDeflection, relative to the diagonal
    EXPECT_LT(f["delta_g"].get<double>(), 100 * chord * chord);
    const auto d = f["axis"]["direction"];
    EXPECT_NEAR(std::abs(d[2].get<double>()), 1.0, 1e-4);
    const auto p = f["axis"]["point"];
    EXPECT_NEAR(p[0].get<double>(), 1.0, 1e-2);  // metres
    EXPECT_NEAR(p[1].get<double>(), 2.0, 1e-2);
  }
}

}  // namespace
}  // namespace rotpatch
