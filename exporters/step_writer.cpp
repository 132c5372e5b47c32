#include "exporters/step_writer.h"

#include <unistd.h>

#include <APIHeaderSection_MakeHeader.hxx>
#include <BRepAdaptor_Surface.hxx>
#include <BRepAlgoAPI_Cut.hxx>
#include <BRepBuilderAPI_MakeEdge.hxx>
#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRepBuilderAPI_MakePolygon.hxx>
#include <BRepBuilderAPI_MakeSolid.hxx>
#include <BRepBuilderAPI_MakeWire.hxx>
#include <BRepBuilderAPI_Sewing.hxx>
#include <BRepCheck_Analyzer.hxx>
#include <BRepClass3d_SolidClassifier.hxx>
#include <BRepOffsetAPI_MakeThickSolid.hxx>
#include <BRepPrimAPI_MakeBox.hxx>
#include <BRepPrimAPI_MakeCylinder.hxx>
#include <BRepPrimAPI_MakePrism.hxx>
#include <BRepPrimAPI_MakeSphere.hxx>
#include <BRep_Builder.hxx>
#include <BRep_Tool.hxx>
#include <Eigen/Dense>
#include <GeomAPI_PointsToBSplineSurface.hxx>
#include <Geom_BSplineCurve.hxx>
#include <Geom_BSplineSurface.hxx>
#include <Geom_OffsetSurface.hxx>
#include <Geom_SurfaceOfRevolution.hxx>
#include <Interface_Static.hxx>
#include <Message.hxx>
#include <Message_Messenger.hxx>
#include <Message_PrinterOStream.hxx>
#include <Quantity_Color.hxx>
#include <STEPCAFControl_Controller.hxx>
#include <STEPCAFControl_Writer.hxx>
#include <STEPControl_Writer.hxx>
#include <Standard_Failure.hxx>
#include <StepData_StepModel.hxx>
#include <TColStd_Array1OfInteger.hxx>
#include <TColStd_Array1OfReal.hxx>
#include <TColgp_Array1OfPnt.hxx>
#include <TColgp_Array2OfPnt.hxx>
#include <TDF_Label.hxx>
#include <TDataStd_Name.hxx>
#include <TDocStd_Document.hxx>
#include <TopExp_Explorer.hxx>
#include <TopTools_ListOfShape.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Face.hxx>
#include <TopoDS_Shape.hxx>
#include <TopoDS_Shell.hxx>
#include <XCAFApp_Application.hxx>
#include <XCAFDoc_ColorTool.hxx>
#include <XCAFDoc_DocumentTool.hxx>
#include <XCAFDoc_ShapeTool.hxx>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <gp_Ax2.hxx>
#include <gp_Circ.hxx>
#include <gp_Pln.hxx>
#include <mutex>
#include <sstream>
#include <thread>

#include "exporters/part_solids.h"
#include "exporters/step_assembly.h"
#include "geometry/core/atomic_file.h"
#include "geometry/model/rotational_patch.h"

namespace rotpatch::exporters {

namespace {

using fabrication::PanelSurfaceType;

/// A failure while building a shape (turned into a Status at the module edge).
struct ShapeError {
  std::string message;
  bool badOption = false;  ///< the options do not suit the part (a section too large, ...)
};

gp_Pnt pnt(const Vec3& p) { return gp_Pnt(p.x(), p.y(), p.z()); }
gp_Dir dir(const Vec3& d) { return gp_Dir(d.x(), d.y(), d.z()); }
gp_Vec vec(const Vec3& d) { return gp_Vec(d.x(), d.y(), d.z()); }

constexpr double kTol = 1e-6;  ///< modelling tolerance, mm

/// Once per process: the STEP controller, and OpenCASCADE's printers off stdout.
void initOcct() {
  static std::once_flag once;
  std::call_once(once, [] {
    STEPCAFControl_Controller::Init();
    const Handle(Message_Messenger)& m = Message::DefaultMessenger();
    m->RemovePrinters(STANDARD_TYPE(Message_PrinterOStream));
  });
}

/// The uniform cubic B-spline of geometry/model/bspline.h (unclamped knots, parameter in [0, 1]) as
/// an OpenCASCADE curve, cut to [v0, v1] (which clamps it).
Handle(Geom_BSplineCurve) profileCurve(const MatX3& ctrl, double v0, double v1) {
  const int m = static_cast<int>(ctrl.rows());
  if (m < 4) throw ShapeError{"a rotational panel's profile has fewer than 4 control points"};
  TColgp_Array1OfPnt poles(1, m);
  for (int i = 0; i < m; ++i) poles.SetValue(i + 1, gp_Pnt(ctrl(i, 0), ctrl(i, 1), ctrl(i, 2)));
  TColStd_Array1OfReal knots(1, m + 4);
  TColStd_Array1OfInteger mults(1, m + 4);
  for (int i = 0; i < m + 4; ++i) {
    knots.SetValue(i + 1, static_cast<double>(i - 3) / (m - 3));
    mults.SetValue(i + 1, 1);
  }
  Handle(Geom_BSplineCurve) c = new Geom_BSplineCurve(poles, knots, mults, 3);
  c->Segment(v0, v1);
  return c;
}

/// Orients a face so that its normal at the middle of its parameter range points to `front`.
TopoDS_Face orientTo(TopoDS_Face face, const Handle(Geom_Surface) & s, double u0, double u1,
                     double v0, double v1, const Vec3& front) {
  gp_Pnt p;
  gp_Vec du, dv;
  s->D1(0.5 * (u0 + u1), 0.5 * (v0 + v1), p, du, dv);
  const gp_Vec n = du.Crossed(dv);
  if (n.Dot(vec(front)) < 0) face.Reverse();
  return face;
}

TopoDS_Face makeFace(const Handle(Geom_Surface) & s, double u0, double u1, double v0, double v1,
                     const Vec3& front) {
  BRepBuilderAPI_MakeFace mk(s, u0, u1, v0, v1, kTol);
  if (!mk.IsDone()) throw ShapeError{"cannot build the panel face"};
  return orientTo(mk.Face(), s, u0, u1, v0, v1, front);
}

/// The surface offset by d toward `front` (the surface itself for d = 0).
Handle(Geom_Surface) offsetToFront(const Handle(Geom_Surface) & s, double u0, double u1, double v0,
                                   double v1, double d, const Vec3& front) {
  if (d == 0.0) return s;
  gp_Pnt p;
  gp_Vec du, dv;
  s->D1(0.5 * (u0 + u1), 0.5 * (v0 + v1), p, du, dv);
  const double sign = du.Crossed(dv).Dot(vec(front)) < 0 ? -1.0 : 1.0;
  return new Geom_OffsetSurface(s, sign * d);
}

/// Shrinks [a0, a1] at both ends by the parameter lengths that correspond to `d` mm at the
/// given speeds (mm per parameter unit).
void shrink(double& a0, double& a1, double d, double speed0, double speed1) {
  if (d <= 0) return;
  const double s0 = speed0 > 0 ? d / speed0 : 0.0, s1 = speed1 > 0 ? d / speed1 : 0.0;
  if (s0 + s1 >= a1 - a0)
    throw ShapeError{"the joint width is larger than the panel; choose a smaller --joint-width",
                     true};
  a0 += s0;
  a1 -= s1;
}

TopoDS_Shape panelShape(const StepPrototype& p, const StepOptions& o) {
  const fabrication::PanelSurface& s = p.panel;
  TopoDS_Face face;
  switch (s.type) {
    case PanelSurfaceType::kRotational: {
      if (s.cornerUV.size() != 4) throw ShapeError{"a rotational panel needs 4 corner parameters"};
      double umin = 1e300, umax = -1e300, vmin = 1e300, vmax = -1e300;
      for (const Vec2& uv : s.cornerUV) {
        umin = std::min(umin, uv.x());
        umax = std::max(umax, uv.x());
        vmin = std::min(vmin, uv.y());
        vmax = std::max(vmax, uv.y());
      }
      geometry::RotationalPatch patch;
      patch.axisPoint = s.axisPoint;
      patch.axisDir = s.axisDir.normalized();
      patch.profile = geometry::CubicBSpline(s.profileControlPoints);
      patch.angle0 = s.angle0;
      patch.angle1 = s.angle1;
      if (p.panelInsetMm > 0) {
        const double um = 0.5 * (umin + umax), vm = 0.5 * (vmin + vmax);
        const double su = patch.du(um, vm).norm();
        shrink(umin, umax, p.panelInsetMm, su, su);
        shrink(vmin, vmax, p.panelInsetMm, patch.dv(um, vmin).norm(), patch.dv(um, vmax).norm());
      }
      Handle(Geom_BSplineCurve) c = profileCurve(s.profileControlPoints, vmin, vmax);
      Handle(Geom_SurfaceOfRevolution) rev =
          new Geom_SurfaceOfRevolution(c, gp_Ax1(pnt(s.axisPoint), dir(patch.axisDir)));
      double t0 = patch.angle(umin), t1 = patch.angle(umax);
      if (t0 > t1) std::swap(t0, t1);
      face = makeFace(offsetToFront(rev, t0, t1, vmin, vmax, s.offsetMm, p.panelFront), t0, t1,
                      vmin, vmax, p.panelFront);
      break;
    }
    case PanelSurfaceType::kBilinear: {
      if (s.corners.size() != 4) throw ShapeError{"a bilinear panel needs 4 corners"};
      TColgp_Array2OfPnt poles(1, 2, 1, 2);
      poles.SetValue(1, 1, pnt(s.corners[0]));
      poles.SetValue(2, 1, pnt(s.corners[1]));
      poles.SetValue(2, 2, pnt(s.corners[2]));
      poles.SetValue(1, 2, pnt(s.corners[3]));
      TColStd_Array1OfReal knots(1, 2);
      knots.SetValue(1, 0.0);
      knots.SetValue(2, 1.0);
      TColStd_Array1OfInteger mults(1, 2);
      mults.SetValue(1, 2);
      mults.SetValue(2, 2);
      Handle(Geom_BSplineSurface) b =
          new Geom_BSplineSurface(poles, knots, knots, mults, mults, 1, 1);
      face = makeFace(b, 0, 1, 0, 1, p.panelFront);
      break;
    }
    case PanelSurfaceType::kGrid: {
      const int n = s.gridSize;
      if (n < 2 || static_cast<int>(s.grid.size()) != n * n)
        throw ShapeError{"a grid panel needs gridSize^2 points"};
      TColgp_Array2OfPnt pts(1, n, 1, n);
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) pts.SetValue(i + 1, j + 1, pnt(s.grid[j * n + i]));
      GeomAPI_PointsToBSplineSurface fit;
      fit.Interpolate(pts);
      if (!fit.IsDone()) throw ShapeError{"cannot interpolate the grid panel"};
      Handle(Geom_BSplineSurface) b = fit.Surface();
      double u0, u1, v0, v1;
      b->Bounds(u0, u1, v0, v1);
      if (p.panelInsetMm > 0) {
        auto speed = [&](double u, double v, bool alongU) {
          gp_Pnt q;
          gp_Vec du, dv;
          b->D1(u, v, q, du, dv);
          return alongU ? du.Magnitude() : dv.Magnitude();
        };
        const double um = 0.5 * (u0 + u1), vm = 0.5 * (v0 + v1);
        const double a0 = speed(u0, vm, true), a1 = speed(u1, vm, true);
        const double b0 = speed(um, v0, false), b1 = speed(um, v1, false);
        shrink(u0, u1, p.panelInsetMm, a0, a1);
        shrink(v0, v1, p.panelInsetMm, b0, b1);
      }
      face = makeFace(offsetToFront(b, u0, u1, v0, v1, s.offsetMm, p.panelFront), u0, u1, v0, v1,
                      p.panelFront);
      break;
    }
    case PanelSurfaceType::kPlanar: {
      const size_t n = s.corners.size();
      if (n < 3) throw ShapeError{"a planar panel needs 3 or more corners"};
      Vec3 c = Vec3::Zero();
      for (const Vec3& q : s.corners) c += q;
      c /= static_cast<double>(n);
      Mat3 C = Mat3::Zero();
      for (const Vec3& q : s.corners) C += (q - c) * (q - c).transpose();
      Eigen::SelfAdjointEigenSolver<Mat3> es(C);
      Vec3 normal = es.eigenvectors().col(0);
      if (normal.dot(p.panelFront) < 0) normal = -normal;
      BRepBuilderAPI_MakePolygon poly;
      for (const Vec3& q : s.corners) poly.Add(pnt(q - (q - c).dot(normal) * normal));
      poly.Close();
      if (!poly.IsDone()) throw ShapeError{"cannot build the planar panel's outline"};
      BRepBuilderAPI_MakeFace mk(gp_Pln(pnt(c), dir(normal)), poly.Wire(), true);
      if (!mk.IsDone()) throw ShapeError{"cannot build the planar panel face"};
      face = mk.Face();
      break;
    }
  }
  if (o.panelThicknessMm <= 0) return face;
  BRepOffsetAPI_MakeThickSolid thick;
  thick.MakeThickSolidBySimple(face, -o.panelThicknessMm);
  if (!thick.IsDone()) throw ShapeError{"cannot thicken the panel"};
  return thick.Shape();
}

/// A big box on the far side of the plane through `point` with normal `n`.
TopoDS_Shape halfSpaceBox(const Vec3& point, const Vec3& n, double size) {
  const Vec3 u = n.unitOrthogonal(), v = n.cross(u);
  const Vec3 corner = point - size * u - size * v;
  gp_Ax2 ax(pnt(corner), dir(n), dir(u));
  return BRepPrimAPI_MakeBox(ax, 2 * size, 2 * size, size).Shape();
}

/// A planar face bounded by a polygon (counter-clockwise seen from the side it faces), with
/// optional holes (each given counter-clockwise too; they are reversed here).
TopoDS_Face polygonFace(const std::vector<Vec3>& outer,
                        const std::vector<std::vector<Vec3>>& holes = {}) {
  BRepBuilderAPI_MakePolygon poly;
  for (const Vec3& q : outer) poly.Add(pnt(q));
  poly.Close();
  if (!poly.IsDone()) throw ShapeError{"a degenerate polygon"};
  BRepBuilderAPI_MakeFace mf(poly.Wire(), true);
  if (!mf.IsDone()) throw ShapeError{"a polygon that is not planar"};
  TopoDS_Face face = mf.Face();
  for (const auto& h : holes) {
    BRepBuilderAPI_MakePolygon hp;
    for (auto it = h.rbegin(); it != h.rend(); ++it) hp.Add(pnt(*it));
    hp.Close();
    BRepBuilderAPI_MakeFace add(face, hp.Wire());
    if (!add.IsDone()) throw ShapeError{"cannot cut a hole into a face"};
    face = add.Face();
  }
  return face;
}

/// Sews faces into a closed shell and makes it a solid, outward oriented.
TopoDS_Shape sewSolid(const std::vector<TopoDS_Shape>& faces, double scale) {
  BRepBuilderAPI_Sewing sew(1e-7 * scale);
  for (const auto& f : faces) sew.Add(f);
  sew.Perform();
  TopExp_Explorer ex(sew.SewedShape(), TopAbs_SHELL);
  if (!ex.More()) throw ShapeError{"the faces do not close"};
  const TopoDS_Shell shell = TopoDS::Shell(ex.Current());
  ex.Next();
  if (ex.More() || !BRep_Tool::IsClosed(shell)) throw ShapeError{"the faces do not close"};
  BRepBuilderAPI_MakeSolid ms(shell);
  if (!ms.IsDone()) throw ShapeError{"the faces do not close"};
  TopoDS_Shape solid = ms.Solid();
  BRepClass3d_SolidClassifier cls(solid);
  cls.PerformInfinitePoint(1e-7 * scale);
  if (cls.State() == TopAbs_IN) solid.Reverse();
  return solid;
}

/// Throws the status's message as a ShapeError (bad options: the part does not suit them).
void throwIfError(const Status& st) {
  if (!st) throw ShapeError{st.message(), st.code() == ErrorCode::kInvalidInput};
}

TopoDS_Shape beamShape(const StepPrototype& p, const StepOptions& o) {
  Vec3 x, y, z;
  double L;
  throwIfError(memberAxes(p, x, y, z, L));
  const Vec3 a = p.beamEnds[0];
  const BeamSection& sec = o.beamSection;
  Vec3 n[2];
  for (int e = 0; e < 2; ++e) n[e] = p.beamCuts[e].normal.normalized();
  if (sec.shape == BeamSection::Shape::kRectangular) {
    // The four edges of the prism cut by the two end planes: eight vertices, six planar faces.
    auto prism = memberPrism(p, sectionOutline(sec), sec);
    throwIfError(prism.status());
    const auto& P = prism.value();
    std::vector<TopoDS_Shape> faces;
    faces.push_back(polygonFace({P[0][3], P[0][2], P[0][1], P[0][0]}));
    faces.push_back(polygonFace({P[1][0], P[1][1], P[1][2], P[1][3]}));
    for (int k = 0; k < 4; ++k) {
      const int l = (k + 1) % 4;
      faces.push_back(polygonFace({P[0][k], P[0][l], P[1][l], P[1][k]}));
    }
    return sewSolid(faces, L + sec.size());
  }
  // Circular: a cylinder cut by the two planes (one boolean with both half-space boxes).
  throwIfError(memberPrism(p, sectionOutline(sec), sec).status());
  const double E = std::max(L, 4.0 * sec.size());
  const Vec3 start = a - E * x;
  const double length = L + 2 * E;
  TopoDS_Shape body =
      BRepPrimAPI_MakeCylinder(gp_Ax2(pnt(start), dir(x), dir(y)), 0.5 * sec.diameterMm, length)
          .Shape();
  const double big = 2.0 * (length + sec.size());
  TopTools_ListOfShape args, tools;
  args.Append(body);
  for (int e = 0; e < 2; ++e) tools.Append(halfSpaceBox(p.beamCuts[e].point, n[e], big));
  BRepAlgoAPI_Cut cut;
  cut.SetArguments(args);
  cut.SetTools(tools);
  cut.Build();
  if (!cut.IsDone() || cut.HasErrors()) throw ShapeError{"cannot cut the member's ends"};
  TopExp_Explorer ex(cut.Shape(), TopAbs_SOLID);
  if (!ex.More()) throw ShapeError{"the end cuts leave nothing of the member"};
  TopoDS_Shape solid = ex.Current();
  ex.Next();
  if (ex.More()) throw ShapeError{"the end cuts split the member"};
  return solid;
}

TopoDS_Shape nodeShape(const StepPrototype& p, const StepOptions& o) {
  auto built = nodeHub(p, o);
  throwIfError(built.status());
  const NodeHub& nh = built.value();
  const Vec3 c = nh.centre, n = nh.normal;
  const double h = nh.facetDistanceMm, stub = nh.spigotLengthMm, r = nh.spigotRadiusMm;
  const auto& dirs = nh.directions;
  const auto& hub = nh.facets;
  // Faces: the hub's, those under a stub with the stub's footprint cut out, and the stubs'.
  std::vector<TopoDS_Shape> faces;
  for (size_t q = dirs.size(); q < hub.size(); ++q)
    if (!hub[q].empty()) faces.push_back(polygonFace(hub[q]));
  for (size_t k = 0; k < dirs.size(); ++k) {
    const Vec3 d = dirs[k];
    const Vec3 base = c + h * d + nh.spigotOffsets[k];
    Vec3 z = n - n.dot(d) * d;
    if (z.norm() < 1e-6) z = d.unitOrthogonal();
    z.normalize();
    const Vec3 y = z.cross(d);
    BRepBuilderAPI_MakePolygon outer;
    for (const Vec3& q : hub[k]) outer.Add(pnt(q));
    outer.Close();
    BRepBuilderAPI_MakeFace f(outer.Wire(), true);
    const gp_Ax2 ax(pnt(base), dir(d), dir(y));
    TopoDS_Edge circle = BRepBuilderAPI_MakeEdge(gp_Circ(ax, r)).Edge();
    TopoDS_Wire hole = BRepBuilderAPI_MakeWire(circle).Wire();
    hole.Reverse();
    BRepBuilderAPI_MakeFace withHole(f.Face(), hole);
    if (!withHole.IsDone()) throw ShapeError{"cannot cut a stub's footprint into the hub"};
    faces.push_back(withHole.Face());
    TopoDS_Shape cyl = BRepPrimAPI_MakeCylinder(ax, r, stub).Shape();
    for (TopExp_Explorer ex(cyl, TopAbs_FACE); ex.More(); ex.Next()) {
      // Keep the side and the far cap; the near cap is the footprint.
      BRepAdaptor_Surface sa(TopoDS::Face(ex.Current()));
      if (sa.GetType() == GeomAbs_Plane && sa.Plane().Location().Distance(pnt(base)) < 1e-6 * h)
        continue;
      faces.push_back(ex.Current());
    }
  }
  return sewSolid(faces, h + stub);
}

TopoDS_Shape buildShape(const StepPrototype& p, const StepOptions& o) {
  TopoDS_Shape s;
  switch (p.kind) {
    case StepShapeKind::kPanel:
      s = panelShape(p, o);
      break;
    case StepShapeKind::kBeam:
      s = beamShape(p, o);
      break;
    case StepShapeKind::kNode:
      s = nodeShape(p, o);
      break;
  }
  if (s.IsNull()) throw ShapeError{"empty shape"};
  if (o.checkShapes && !BRepCheck_Analyzer(s).IsValid())
    throw ShapeError{"the shape fails BRepCheck"};
  return s;
}

Quantity_Color colour(const std::array<double, 3>& c) {
  auto cl = [](double x) { return std::clamp(x, 0.0, 1.0); };
  return Quantity_Color(cl(c[0]), cl(c[1]), cl(c[2]), Quantity_TOC_sRGB);
}

Handle(TDocStd_Document) newDocument() {
  Handle(XCAFApp_Application) app = XCAFApp_Application::GetApplication();
  Handle(TDocStd_Document) doc;
  app->NewDocument(TCollection_ExtendedString("MDTV-XCAF"), doc);
  return doc;
}

/// Builds every prototype's shape, on several threads (shapes are independent; the result does
/// not depend on the threads). Throws ShapeError for the first failing prototype in order, or,
/// with `failed`, leaves failing shapes null and sets (*failed)[i] to prototype i's reason.
std::vector<TopoDS_Shape> buildAll(const std::vector<StepPrototype>& prototypes,
                                   const StepOptions& o,
                                   std::vector<std::string>* failed = nullptr) {
  const size_t n = prototypes.size();
  std::vector<TopoDS_Shape> shapes(n);
  std::vector<std::string> errors(n);
  std::vector<char> badOption(n, 0);
  std::atomic<size_t> next{0};
  auto work = [&] {
    for (size_t i = next++; i < n; i = next++) {
      try {
        shapes[i] = buildShape(prototypes[i], o);
      } catch (const ShapeError& e) {
        errors[i] = e.message;
        badOption[i] = e.badOption;
      } catch (const Standard_Failure& e) {
        errors[i] = std::string("OpenCASCADE: ") + e.GetMessageString();
      } catch (const std::exception& e) {
        errors[i] = e.what();
      }
    }
  };
  const size_t threads =
      std::min<size_t>(std::max(1u, std::thread::hardware_concurrency()), std::max<size_t>(n, 1));
  std::vector<std::thread> pool;
  for (size_t t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
  if (failed) {
    *failed = errors;
    return shapes;
  }
  for (size_t i = 0; i < n; ++i)
    if (!errors[i].empty())
      throw ShapeError{prototypes[i].name + ": " + errors[i], badOption[i] != 0};
  return shapes;
}

TDF_Label addPrototype(const Handle(TDocStd_Document) & doc, const StepPrototype& p,
                       const TopoDS_Shape& s) {
  Handle(XCAFDoc_ShapeTool) shapes = XCAFDoc_DocumentTool::ShapeTool(doc->Main());
  Handle(XCAFDoc_ColorTool) colours = XCAFDoc_DocumentTool::ColorTool(doc->Main());
  TDF_Label label = shapes->AddShape(s, false);
  TDataStd_Name::Set(label, TCollection_ExtendedString(p.name.c_str()));
  colours->SetColor(label, colour(p.colour), XCAFDoc_ColorGen);
  return label;
}

/// Writes the document with the schema and unit set in the order OpenCASCADE honours, a fixed
/// header (no timestamps), to a temporary file renamed into place.
Status writeDocument(const Handle(TDocStd_Document) & doc, const std::string& path,
                     const std::string& productName, const StepOptions& o) {
  Interface_Static::SetCVal("write.step.schema",
                            o.schema == StepSchema::kAP242 ? "AP242DIS" : "AP214IS");
  Interface_Static::SetCVal("write.step.unit", "MM");
  Interface_Static::SetIVal("write.step.assembly", 1);
  // No 2D curves on the surfaces (pcurves): readers recompute them, and they are most of the
  // bytes of curved prototypes.
  Interface_Static::SetIVal("write.surfacecurve.mode", 0);
  STEPCAFControl_Writer writer;
  writer.SetNameMode(true);
  writer.SetColorMode(true);
  writer.SetLayerMode(false);
  writer.SetPropsMode(false);
  writer.SetSHUOMode(false);
  if (!writer.Transfer(doc, STEPControl_AsIs))
    return Status::internal(path + ": OpenCASCADE could not transfer the shapes to STEP");
  Handle(StepData_StepModel) model = writer.ChangeWriter().Model();
  APIHeaderSection_MakeHeader header(model);
  header.SetName(new TCollection_HAsciiString(productName.c_str()));
  header.SetTimeStamp(new TCollection_HAsciiString("2000-01-01T00:00:00"));
  header.SetAuthorValue(1, new TCollection_HAsciiString("rotpatch"));
  header.SetOrganizationValue(1, new TCollection_HAsciiString("rotpatch"));
  header.SetPreprocessorVersion(new TCollection_HAsciiString("rotpatch with Open CASCADE STEP"));
  header.SetOriginatingSystem(new TCollection_HAsciiString("rotpatch"));
  header.SetAuthorisation(new TCollection_HAsciiString(""));
  header.SetDescriptionValue(1, new TCollection_HAsciiString("rotpatch fabrication output, mm"));
  header.Apply(model);
  static int counter = 0;
  const std::string tmp =
      path + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter++);
  if (writer.Write(tmp.c_str()) != IFSelect_RetDone) {
    std::remove(tmp.c_str());
    return Status::io(path + ": cannot be written");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    return Status::io(path + ": cannot be written");
  }
  return Status::ok();
}

}  // namespace

double BeamSection::size() const {
  return shape == Shape::kCircular ? diameterMm : std::max(widthMm, heightMm);
}

Result<BeamSection> parseBeamSection(const std::string& text) {
  BeamSection s;
  auto positive = [](const std::string& t, double& v) {
    char* end = nullptr;
    v = std::strtod(t.c_str(), &end);
    return !t.empty() && end && *end == '\0' && std::isfinite(v) && v > 0;
  };
  const std::string bad =
      "--beam-section: expected rect:WxH, rect:W or circle:D in mm, got '" + text + "'";
  if (text.rfind("circle:", 0) == 0) {
    s.shape = BeamSection::Shape::kCircular;
    if (!positive(text.substr(7), s.diameterMm)) return Status::invalidInput(bad);
    return s;
  }
  if (text.rfind("rect:", 0) == 0) {
    s.shape = BeamSection::Shape::kRectangular;
    const std::string dims = text.substr(5);
    const size_t x = dims.find('x');
    if (x == std::string::npos) {
      if (!positive(dims, s.widthMm)) return Status::invalidInput(bad);
      s.heightMm = s.widthMm;
      return s;
    }
    if (!positive(dims.substr(0, x), s.widthMm) || !positive(dims.substr(x + 1), s.heightMm))
      return Status::invalidInput(bad);
    return s;
  }
  return Status::invalidInput(bad);
}

Status writePrototypeStep(const std::string& path, const StepPrototype& prototype,
                          const StepOptions& options) {
  return writeStepFiles({prototype}, {path}, "", "", StepAssemblyTree{}, options);
}

Mat3 nearestRotation(const Mat3& R) {
  Eigen::JacobiSVD<Mat3> svd(R, Eigen::ComputeFullU | Eigen::ComputeFullV);
  return svd.matrixU() * svd.matrixV().transpose();
}

size_t StepAssemblyTree::partCount() const {
  size_t n = instances.size();
  for (const auto& in : subAssemblyInstances)
    if (in.subAssembly >= 0 && in.subAssembly < static_cast<int>(subAssemblies.size()))
      n += subAssemblies[in.subAssembly].components.size();
  return n;
}

Status writeAssemblyStep(const std::string& path, const std::string& name,
                         const std::vector<StepPrototype>& prototypes,
                         const std::vector<StepInstance>& instances, const StepOptions& options) {
  return writeStepFiles(prototypes, std::vector<std::string>(prototypes.size()), path, name,
                        instances, options);
}

Status writeAssemblyStep(const std::string& path, const std::string& name,
                         const std::vector<StepPrototype>& prototypes, const StepAssemblyTree& tree,
                         const StepOptions& options) {
  return writeStepFiles(prototypes, std::vector<std::string>(prototypes.size()), path, name, tree,
                        options);
}

Status writeStepFiles(const std::vector<StepPrototype>& prototypes,
                      const std::vector<std::string>& prototypePaths,
                      const std::string& assemblyPath, const std::string& assemblyName,
                      const std::vector<StepInstance>& instances, const StepOptions& options) {
  StepAssemblyTree tree;
  tree.instances = instances;
  return writeStepFiles(prototypes, prototypePaths, assemblyPath, assemblyName, tree, options);
}

namespace {

/// Writes the prototype files and the assembly of shapes already built; `where` follows the file
/// being written (for the caller's error messages).
Status writeBuilt(const std::vector<StepPrototype>& prototypes,
                  const std::vector<TopoDS_Shape>& built,
                  const std::vector<std::string>& prototypePaths, const std::string& assemblyPath,
                  const std::string& assemblyName, const StepAssemblyTree& tree,
                  const StepOptions& options, std::string& where) {
    const bool assemble = !assemblyPath.empty() && !prototypes.empty();
    std::vector<std::string> texts(assemble ? prototypes.size() : 0);
    for (size_t i = 0; i < prototypes.size(); ++i) {
      ROTPATCH_RETURN_IF_ERROR(checkCancelled(options.progress, "export"));
      if (prototypePaths[i].empty() && !assemble) continue;
      const std::string path = prototypePaths[i].empty()
                                   ? assemblyPath + ".prototype." + std::to_string(i)
                                   : prototypePaths[i];
      where = prototypePaths[i].empty() ? assemblyPath : path;
      Handle(TDocStd_Document) doc = newDocument();
      addPrototype(doc, prototypes[i], built[i]);
      Status st = writeDocument(doc, path, prototypes[i].name, options);
      doc->Close();
      ROTPATCH_RETURN_IF_ERROR(st);
      if (assemble) {
        std::ifstream in(path, std::ios::binary);
        std::ostringstream text;
        text << in.rdbuf();
        texts[i] = text.str();
        if (prototypePaths[i].empty()) std::remove(path.c_str());
        if (texts[i].empty()) return Status::io(path + ": cannot be read back");
      }
    }
    if (assemblyPath.empty()) return Status::ok();
    where = assemblyPath;
    if (assemble) {
      auto toText = [](const StepInstance& in) {
        StepAssemblyInstance a;
        a.prototype = in.prototype;
        a.name = in.name;
        a.R = nearestRotation(in.placement.R);
        a.t = in.placement.t;
        return a;
      };
      std::vector<StepAssemblyInstance> parts;
      parts.reserve(tree.instances.size());
      for (const StepInstance& in : tree.instances) parts.push_back(toText(in));
      std::vector<StepAssemblySub> subs;
      for (const StepSubAssembly& sub : tree.subAssemblies) {
        StepAssemblySub s;
        s.name = sub.name;
        for (const StepInstance& in : sub.components) s.components.push_back(toText(in));
        subs.push_back(std::move(s));
      }
      std::vector<StepAssemblySubInstance> subInstances;
      subInstances.reserve(tree.subAssemblyInstances.size());
      for (const StepSubAssemblyInstance& in : tree.subAssemblyInstances) {
        StepAssemblySubInstance a;
        a.sub = in.subAssembly;
        a.name = in.name;
        a.R = nearestRotation(in.placement.R);
        a.t = in.placement.t;
        a.partNames = in.partIds;
        subInstances.push_back(std::move(a));
      }
      auto text = assembleStepText(texts, assemblyName, parts, subs, subInstances);
      if (!text) return Status::internal(assemblyPath + ": " + text.status().message());
      return writeFileAtomically(
          assemblyPath,
          [&](std::ostream& o) {
            return static_cast<bool>(
                o.write(text->data(), static_cast<std::streamsize>(text->size())));
          },
          true);
    }
    // No prototype: an empty assembly through XCAF.
    Handle(TDocStd_Document) doc = newDocument();
    Handle(XCAFDoc_ShapeTool) shapes = XCAFDoc_DocumentTool::ShapeTool(doc->Main());
    TDF_Label assembly = shapes->NewShape();
    TDataStd_Name::Set(assembly, TCollection_ExtendedString(assemblyName.c_str()));
    Status st = writeDocument(doc, assemblyPath, assemblyName, options);
    doc->Close();
    return st;
}

}  // namespace

Status writeStepFiles(const std::vector<StepPrototype>& prototypes,
                      const std::vector<std::string>& prototypePaths,
                      const std::string& assemblyPath, const std::string& assemblyName,
                      const StepAssemblyTree& tree, const StepOptions& options,
                      std::vector<StepFailure>* failures) {
  initOcct();
  if (prototypePaths.size() != prototypes.size())
    return Status::internal("writeStepFiles: one path per prototype expected");
  auto properMotion = [](const fabrication::Placement& p) {
    return p.R.allFinite() && p.t.allFinite() && p.R.determinant() > 0.5;
  };
  auto checkInstance = [&](const StepInstance& in) {
    if (in.prototype < 0 || in.prototype >= static_cast<int>(prototypes.size()))
      return Status::invalidInput(assemblyPath + ": instance " + in.name + " has no prototype");
    if (!properMotion(in.placement))
      return Status::invalidInput(assemblyPath + ": instance " + in.name +
                                  " is not a proper rigid motion");
    return Status::ok();
  };
  for (const StepInstance& in : tree.instances) ROTPATCH_RETURN_IF_ERROR(checkInstance(in));
  for (const StepSubAssembly& sub : tree.subAssemblies)
    for (const StepInstance& in : sub.components) ROTPATCH_RETURN_IF_ERROR(checkInstance(in));
  for (const StepSubAssemblyInstance& in : tree.subAssemblyInstances) {
    if (in.subAssembly < 0 || in.subAssembly >= static_cast<int>(tree.subAssemblies.size()))
      return Status::invalidInput(assemblyPath + ": instance " + in.name + " has no sub-assembly");
    if (in.partIds.size() != tree.subAssemblies[in.subAssembly].components.size())
      return Status::invalidInput(
          assemblyPath + ": instance " + in.name + " names " + std::to_string(in.partIds.size()) +
          " parts for " + std::to_string(tree.subAssemblies[in.subAssembly].components.size()) +
          " components");
    if (!properMotion(in.placement))
      return Status::invalidInput(assemblyPath + ": instance " + in.name +
                                  " is not a proper rigid motion");
  }
  std::string where = assemblyPath;
  try {
    std::vector<std::string> errors;
    const std::vector<TopoDS_Shape> built =
        buildAll(prototypes, options, failures ? &errors : nullptr);
    ROTPATCH_RETURN_IF_ERROR(checkCancelled(options.progress, "export"));
    bool anyFailed = false;
    for (const std::string& e : errors) anyFailed = anyFailed || !e.empty();
    if (!anyFailed)
      return writeBuilt(prototypes, built, prototypePaths, assemblyPath, assemblyName, tree,
                        options, where);
    // Leave the failed prototypes out: their files, and their instances in the assembly.
    std::vector<int> keep(prototypes.size(), -1);
    std::vector<StepPrototype> keptPrototypes;
    std::vector<TopoDS_Shape> keptBuilt;
    std::vector<std::string> keptPaths;
    for (size_t i = 0; i < prototypes.size(); ++i) {
      if (!errors[i].empty()) {
        failures->push_back({static_cast<int>(i), prototypes[i].name, errors[i]});
        continue;
      }
      keep[i] = static_cast<int>(keptPrototypes.size());
      keptPrototypes.push_back(prototypes[i]);
      keptBuilt.push_back(built[i]);
      keptPaths.push_back(prototypePaths[i]);
    }
    StepAssemblyTree kept;
    for (StepInstance in : tree.instances)
      if (keep[in.prototype] >= 0) {
        in.prototype = keep[in.prototype];
        kept.instances.push_back(in);
      }
    std::vector<std::vector<int>> keptComponents(tree.subAssemblies.size());
    std::vector<int> keepSub(tree.subAssemblies.size(), -1);
    for (size_t k = 0; k < tree.subAssemblies.size(); ++k) {
      StepSubAssembly sub;
      sub.name = tree.subAssemblies[k].name;
      for (size_t c = 0; c < tree.subAssemblies[k].components.size(); ++c) {
        StepInstance in = tree.subAssemblies[k].components[c];
        if (keep[in.prototype] < 0) continue;
        in.prototype = keep[in.prototype];
        sub.components.push_back(in);
        keptComponents[k].push_back(static_cast<int>(c));
      }
      if (sub.components.empty()) continue;
      keepSub[k] = static_cast<int>(kept.subAssemblies.size());
      kept.subAssemblies.push_back(std::move(sub));
    }
    for (const StepSubAssemblyInstance& in : tree.subAssemblyInstances) {
      if (keepSub[in.subAssembly] < 0) continue;
      StepSubAssemblyInstance out = in;
      out.subAssembly = keepSub[in.subAssembly];
      out.partIds.clear();
      for (int c : keptComponents[in.subAssembly]) out.partIds.push_back(in.partIds[c]);
      kept.subAssemblyInstances.push_back(std::move(out));
    }
    return writeBuilt(keptPrototypes, keptBuilt, keptPaths, assemblyPath, assemblyName, kept,
                      options, where);
  } catch (const ShapeError& e) {
    if (e.badOption) return Status::invalidInput(where + ": " + e.message);
    return Status::internal(where + ": " + e.message);
  } catch (const Standard_Failure& e) {
    return Status::internal(where + ": OpenCASCADE: " + e.GetMessageString());
  }
}

}  // namespace rotpatch::exporters
