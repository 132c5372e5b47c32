#include "geometry/input/mesh_io.h"

#include <gtest/gtest.h>

#include <cstring>

#include "examples/generators/sampling.h"
#include "examples/generators/surfaces.h"
#include "geometry/input/input_surface.h"
#include "geometry/input/mesh_check.h"
#include "tests/support/test_support.h"

namespace rotpatch::geometry {
namespace {

using testing::TempDir;
using testing::writeText;

// A 2 x 1 strip of quads with coordinates that float cannot hold.
const char* kQuadStripObj =
    "mtllib missing.mtl\n"
    "v 0.1234567890123456789 0 0\nv 1 0 0\nv 2 0 0\n"
    "v 0 1 0\nv 1 1.000000000000001 0\nv 2 1 0\n"
    "g left\nusemtl steel\nf 1/1/1 2/2/2 5/5/5 4/4/4\ng right\nf 2 3 6 5\n";

TEST(MeshIo, ObjKeepsDoublePrecisionGroupsAndIgnoresMissingMtl) {
  TempDir dir;
  writeText(dir.file("strip.obj"), kQuadStripObj);
  auto soup = readPolygonSoup(dir.file("strip.obj"));
  ASSERT_TRUE(soup) << soup.status().message();
  ASSERT_EQ(soup->points.size(), 6u);
  ASSERT_EQ(soup->faces.size(), 2u);
  EXPECT_EQ(soup->points[0].x(), 0.1234567890123456789);
  EXPECT_EQ(soup->points[4].y(), 1.000000000000001);
  EXPECT_NE(soup->points[4].y(), 1.0);
  EXPECT_EQ(soup->groupOf(0), "left");
  EXPECT_EQ(soup->groupOf(1), "right");
  EXPECT_EQ(soup->faces[0].size(), 4u);
}

TEST(MeshIo, ObjWriteReadRoundTripIsExact) {
  TempDir dir;
  auto soup = examples::sampleSurface(examples::torusSurface().fn(), {12, 9, 0.3, true, false, 3});
  examples::applyMotion(soup, examples::randomRigidMotion(5));
  ASSERT_TRUE(writeObj(dir.file("t.obj"), soup));
  auto back = readPolygonSoup(dir.file("t.obj"));
  ASSERT_TRUE(back);
  ASSERT_EQ(back->points.size(), soup.points.size());
  for (size_t i = 0; i < soup.points.size(); ++i) EXPECT_EQ(back->points[i], soup.points[i]);
  EXPECT_EQ(back->faces, soup.faces);
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"t.obj"});  // no temporary left behind
}

TEST(MeshIo, OffPlyAsciiPlyBinaryAndStlAgree) {
  TempDir dir;
  writeText(dir.file("q.off"),
            "OFF\n# a comment\n4 1 0\n0 0 0\n1 0 0\n1 1 0.25\n0 1 0\n4 0 1 2 3\n");
  writeText(dir.file("q.ply"),
            "ply\nformat ascii 1.0\nelement vertex 4\nproperty double x\nproperty double y\n"
            "property double z\nproperty float nx\nelement face 1\n"
            "property list uchar int vertex_indices\nend_header\n"
            "0 0 0 9\n1 0 0 9\n1 1 0.25 9\n0 1 0 9\n4 0 1 2 3\n");
  {
    std::string bin =
        "ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty double x\n"
        "property double y\nproperty double z\nelement face 1\n"
        "property list uchar int vertex_indices\nend_header\n";
    double v[12] = {0, 0, 0, 1, 0, 0, 1, 1, 0.25, 0, 1, 0};
    bin.append(reinterpret_cast<const char*>(v), sizeof v);
    unsigned char n = 4;
    bin.append(reinterpret_cast<const char*>(&n), 1);
    int idx[4] = {0, 1, 2, 3};
    bin.append(reinterpret_cast<const char*>(idx), sizeof idx);
    writeText(dir.file("qb.ply"), bin);
  }
  writeText(dir.file("q.stl"),
            "solid q\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 1 1 0.25\n"
            "endloop\nendfacet\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 1 0.25\n"
            "vertex 0 1 0\nendloop\nendfacet\nendsolid q\n");
  {
    std::string bin(80, ' ');
    uint32_t n = 2;
    bin.append(reinterpret_cast<const char*>(&n), 4);
    float tris[2][12] = {{0, 0, 1, 0, 0, 0, 1, 0, 0, 1, 1, 0.25f},
                         {0, 0, 1, 0, 0, 0, 1, 1, 0.25f, 0, 1, 0}};
    for (auto& t : tris) {
      bin.append(reinterpret_cast<const char*>(t), 48);
      bin.append(2, '\0');
    }
    writeText(dir.file("qb.stl"), bin);
  }
  for (const char* name : {"q.off", "q.ply", "qb.ply", "q.stl", "qb.stl"}) {
    SCOPED_TRACE(name);
    auto in = loadInputSurface(dir.file(name));
    ASSERT_TRUE(in) << in.status().message();
    EXPECT_EQ(in->original.points.size(), 4u);
    EXPECT_EQ(in->mesh.n_faces(), 2u);
    EXPECT_EQ(in->report.boundaryLoops, 1);
    EXPECT_DOUBLE_EQ(in->transform.scale, 1.0);
  }
}

TEST(MeshIo, PolygonsAreTriangulatedIncludingNonConvexOnes) {
  // An L-shaped hexagon: a fan from vertex 0 would leave the polygon.
  PolygonSoup soup;
  soup.points = {{0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {1, 1, 0}, {1, 2, 0}, {0, 2, 0}};
  soup.faces = {{0, 1, 2, 3, 4, 5}};
  PolygonSoup tri = triangulate(soup);
  ASSERT_EQ(tri.faces.size(), 4u);
  double area = 0;
  for (const auto& f : tri.faces) {
    Vec3 n = (tri.points[f[1]] - tri.points[f[0]]).cross(tri.points[f[2]] - tri.points[f[0]]);
    EXPECT_GT(n.z(), 0) << "triangle flipped";
    area += 0.5 * n.z();
  }
  EXPECT_NEAR(area, 3.0, 1e-12);
}

TEST(MeshCheck, RepairsDuplicateVerticesAndZeroAreaFacesWithWarnings) {
  PolygonSoup soup;
  soup.points = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {1, 0, 0}, {0.5, 0.5, 0}};
  // Second triangle uses the duplicate of vertex 1; the third has zero area (collinear).
  soup.faces = {{0, 1, 2}, {0, 2, 3}, {4, 2, 1}, {0, 5, 2}};
  SurfaceReport rep;
  auto out = repairAndValidate(soup, "dup.obj", {}, &rep);
  ASSERT_TRUE(out) << out.status().message();
  EXPECT_EQ(rep.mergedVertices, 1);
  EXPECT_EQ(rep.removedFaces, 2);
  EXPECT_EQ(out->faces.size(), 2u);
  ASSERT_GE(rep.warnings.size(), 2u);
  for (const auto& w : rep.warnings) EXPECT_EQ(w.rfind("dup.obj: ", 0), 0u) << w;
}

TEST(MeshCheck, ReorientsInconsistentFaces) {
  PolygonSoup soup;
  soup.points = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  soup.faces = {{0, 1, 2}, {0, 3, 2}};
  SurfaceReport rep;
  auto out = repairAndValidate(soup, "flip.obj", {}, &rep);
  ASSERT_TRUE(out);
  EXPECT_EQ(rep.flippedFaces, 1);
  EXPECT_EQ(out->faces[1], (std::vector<int>{2, 3, 0}));
}

struct Rejection {
  const char* what;
  PolygonSoup soup;
  const char* expected;
};

std::vector<Rejection> rejections() {
  std::vector<Rejection> r;
  PolygonSoup fin;
  fin.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  {
    PolygonSoup s;
    s.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, 0, -1}};
    s.faces = {{0, 1, 2}, {0, 1, 3}, {0, 1, 4}};
    r.push_back({"three faces on an edge", s, "non-manifold edge"});
  }
  {
    PolygonSoup s;
    s.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {-1, 0, 0}, {0, -1, 0}};
    s.faces = {{0, 1, 2}, {0, 3, 4}};
    r.push_back({"bow tie", s, "non-manifold vertex"});
  }
  {
    PolygonSoup s;
    s.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    s.faces = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {2, 0, 3}};
    r.push_back({"tetrahedron", s, "closed surface"});
  }
  {
    PolygonSoup s;
    s.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {5, 0, 0}, {6, 0, 0}, {5, 1, 0}};
    s.faces = {{0, 1, 2}, {3, 4, 5}};
    r.push_back({"two pieces", s, "2 connected components"});
  }
  {
    PolygonSoup s = fin;
    s.points[1].x() = std::numeric_limits<double>::quiet_NaN();
    s.faces = {{0, 1, 2}};
    r.push_back({"nan", s, "non-finite"});
  }
  {
    PolygonSoup s = fin;
    r.push_back({"no faces", s, "no faces"});
  }
  return r;
}

TEST(MeshCheck, RejectsBadSurfacesNamingTheFileAndTheProblem) {
  for (const auto& r : rejections()) {
    SCOPED_TRACE(r.what);
    auto out = repairAndValidate(r.soup, "bad.obj");
    ASSERT_FALSE(out);
    EXPECT_EQ(out.status().code(), ErrorCode::kInvalidInput);
    EXPECT_EQ(out.status().message().rfind("bad.obj: ", 0), 0u) << out.status().message();
    EXPECT_NE(out.status().message().find(r.expected), std::string::npos) << out.status().message();
    EXPECT_EQ(out.status().message().find('\n'), std::string::npos);
  }
}

TEST(MeshCheck, LargestComponentOptionKeepsTheBiggerPiece) {
  PolygonSoup s;
  s.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {5, 0, 0}, {9, 0, 0}, {5, 4, 0}};
  s.faces = {{0, 1, 2}, {3, 4, 5}};
  SurfaceCheckOptions o;
  o.largestComponent = true;
  SurfaceReport rep;
  auto out = repairAndValidate(s, "two.obj", o, &rep);
  ASSERT_TRUE(out);
  EXPECT_EQ(rep.components, 2);
  ASSERT_EQ(out->faces.size(), 1u);
  EXPECT_EQ(out->points[out->faces[0][1]], Vec3(9, 0, 0));
}

TEST(InputSurface, NormalisesLongestEdgeToOneAndMapsBack) {
  auto soup = examples::sampleSurface(examples::waveRoof(), {20, 14, 0.3, true, false, 2});
  examples::applyMotion(soup, examples::randomRigidMotion(11, 100));
  auto in = makeInputSurface(soup, "roof");
  ASSERT_TRUE(in);
  Eigen::AlignedBox3d box;
  for (auto v : in->mesh.vertices()) box.extend(toEigen(in->mesh.point(v)));
  EXPECT_NEAR(box.sizes().maxCoeff(), 1.0, 1e-12);
  EXPECT_LT(box.center().norm(), 1e-12);
  for (auto v : in->mesh.vertices()) {
    Vec3 back = in->transform.toInput(toEigen(in->mesh.point(v)));
    EXPECT_LT((back - soup.points[v.idx()]).norm(), 1e-12 * 100);
  }
}

// Found by fuzz_mesh_obj: a triangle and a quad on the same three corners pass the polygon
// checks, but the quad's shorter diagonal (1-3) makes a second triangle 1 2 3, which OpenMesh
// refused with an assertion ("internal error", exit 1). Now a one-line invalid input.
TEST(InputSurface, FuzzQuadWhoseDiagonalDuplicatesATriangleIsRefused) {
  TempDir dir;
  writeText(dir.file("overlap.obj"),
            "v 2 0 0\nv 1 -2 2\nv 1 1 0\nv 5 2 0\nf 1 2 3\nf 1 2 3 4\n");
  auto soup = readPolygonSoup(dir.file("overlap.obj"));
  ASSERT_TRUE(soup) << soup.status().message();
  ASSERT_TRUE(repairAndValidate(soup.value(), "overlap.obj")) << "the polygons alone are valid";
  auto in = loadInputSurface(dir.file("overlap.obj"));
  ASSERT_FALSE(in);
  EXPECT_EQ(in.status().code(), ErrorCode::kInvalidInput);
  EXPECT_NE(in.status().message().find("overlap.obj: polygons whose triangulation overlaps"),
            std::string::npos)
      << in.status().message();
}

// Counts in a header that the file's size cannot hold are refused before anything is allocated
// for them (a 40-byte file cannot hold 10^12 vertices, nor a face of 3 * 10^9 corners).
TEST(MeshIo, CountsTheFileCannotHoldAreRefused) {
  struct Case {
    std::string name, text, expected;
  };
  const std::string plyHead = "ply\nformat ascii 1.0\nelement vertex ";
  const std::string plyProps =
      "\nproperty double x\nproperty double y\nproperty double z\nelement face 1\n"
      "property list uchar int vertex_indices\nend_header\n";
  const std::string binHead =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
      "property float y\nproperty float z\nelement face 1\n"
      "property list uint int vertex_indices\nend_header\n";
  std::string binBody(36, '\0');
  binBody += std::string("\xff\xff\xff\x7f", 4);  // a list of 2^31 - 1 indices
  const std::vector<Case> cases = {
      {"big.off", "OFF\n1000000000000 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
       "OFF header announces 1000000000000 vertices"},
      {"corners.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3000000000 0 1 2\n",
       "face 1 announces 3000000000 corners"},
      {"big.ply", plyHead + "1000000000000" + plyProps + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
       "PLY header announces 1000000000000 vertex elements"},
      {"list.ply", binHead + binBody, "face 1 announces 2147483647 list entries"},
      {"negative.ply", plyHead + "-3" + plyProps + "3 0 1 2\n", "malformed PLY element line"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    TempDir dir;
    writeText(dir.file(c.name), c.text);
    auto soup = readPolygonSoup(dir.file(c.name));
    ASSERT_FALSE(soup);
    EXPECT_EQ(soup.status().code(), ErrorCode::kInvalidInput);
    EXPECT_EQ(soup.status().message().rfind(dir.file(c.name) + ": ", 0), 0u)
        << soup.status().message();
    EXPECT_NE(soup.status().message().find(c.expected), std::string::npos)
        << soup.status().message();
  }
}

// A PLY face index no int holds (5e9 in ASCII) is out of range, not a conversion overflow.
TEST(MeshIo, PlyIndexBeyondIntIsOutOfRange) {
  TempDir dir;
  writeText(dir.file("idx.ply"),
            "ply\nformat ascii 1.0\nelement vertex 3\nproperty double x\nproperty double y\n"
            "property double z\nelement face 1\nproperty list uchar double vertex_indices\n"
            "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 5e9\n");
  auto soup = readPolygonSoup(dir.file("idx.ply"));
  ASSERT_FALSE(soup);
  EXPECT_NE(soup.status().message().find("face 1: index out of range"), std::string::npos)
      << soup.status().message();
}

// A file larger than kMaxMeshFileBytes is refused before it is read (a sparse file: no disk).
TEST(MeshIo, FileAboveTheSizeLimitIsRefusedUnread) {
  TempDir dir;
  const std::string path = dir.file("huge.stl");
  writeText(path, "solid x\n");
  std::filesystem::resize_file(path, kMaxMeshFileBytes + 1);
  auto soup = readPolygonSoup(path);
  ASSERT_FALSE(soup);
  EXPECT_EQ(soup.status().code(), ErrorCode::kInvalidInput);
  EXPECT_NE(soup.status().message().find("larger than the 1024 MiB limit"), std::string::npos)
      << soup.status().message();
}

}  // namespace
}  // namespace rotpatch::geometry
