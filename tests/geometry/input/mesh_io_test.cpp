#include "geometry/input/mesh_io.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <random>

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

// A file named `name` holding `text` that the reader must refuse with a message naming the file
// and containing `expected`.
struct RefusedCase {
  std::string name, text, expected;
};

void expectRefused(const std::vector<RefusedCase>& cases) {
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

// Counts in a header that the file's size cannot hold are refused before anything is allocated
// for them (a 40-byte file cannot hold 10^12 vertices, nor a face of 3 * 10^9 corners).
TEST(MeshIo, CountsTheFileCannotHoldAreRefused) {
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
  const std::vector<RefusedCase> cases = {
      {"big.off", "OFF\n1000000000000 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
       "OFF header announces 1000000000000 vertices"},
      {"corners.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3000000000 0 1 2\n",
       "face 1 announces 3000000000 corners"},
      {"big.ply", plyHead + "1000000000000" + plyProps + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
       "PLY header announces 1000000000000 vertex elements"},
      {"list.ply", binHead + binBody, "face 1 announces 2147483647 list entries"},
      {"negative.ply", plyHead + "-3" + plyProps + "3 0 1 2\n", "malformed PLY element line"},
  };
  expectRefused(cases);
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

// ------------------------------------------------ the in-place readers (OBJ, PLY, STL), exactly

// A random mesh in the form each format holds: points with 17 significant digits (or floats for
// binary STL), polygons of 3 to 6 corners, a group per face.
struct RandomMesh {
  std::vector<Vec3> points;
  std::vector<std::vector<int>> faces;
  std::vector<std::string> faceGroupName;
};

RandomMesh randomMesh(unsigned seed, int nPoints, int nFaces, bool floats) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> ex(-30, 30);
  RandomMesh m;
  for (int i = 0; i < nPoints; ++i) {
    Vec3 p;
    for (int k = 0; k < 3; ++k) {
      const double v = std::ldexp(u(rng), ex(rng));
      p[k] = floats ? static_cast<double>(static_cast<float>(v)) : v;
    }
    if (i == 1) p = Vec3(0.0, -0.0, floats ? 1.4012984643248171e-45 : 5e-324);  // +-0, denormal
    if (i == 2) p = Vec3(1.7976931348623157e308, -2.2250738585072014e-308, 0.1);
    if (floats && i == 2) p = Vec3(3.4028234663852886e38, -1.1754943508222875e-38, 0.5);
    m.points.push_back(p);
  }
  const char* groups[] = {"", "roof", "wall east", "roof"};
  for (int f = 0; f < nFaces; ++f) {
    std::vector<int> face;
    const int n = 3 + static_cast<int>(rng() % 4);
    for (int c = 0; c < n; ++c) face.push_back(static_cast<int>(rng() % nPoints));
    m.faces.push_back(face);
    m.faceGroupName.push_back(groups[(f / 7) % 4]);
  }
  return m;
}

std::string g17(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

template <class T>
void putBinary(std::string& out, T v, bool big) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  if (big) std::reverse(b, b + sizeof(T));
  out.append(b, sizeof(T));
}

void expectSamePoints(const std::vector<Vec3>& got, const std::vector<Vec3>& want) {
  ASSERT_EQ(got.size(), want.size());
  for (size_t i = 0; i < got.size(); ++i)
    for (int k = 0; k < 3; ++k) {
      // Bit for bit: -0 is not 0.
      uint64_t a, b;
      std::memcpy(&a, &got[i][k], 8);
      std::memcpy(&b, &want[i][k], 8);
      ASSERT_EQ(a, b) << "point " << i << " coordinate " << k << ": " << got[i][k] << " vs "
                      << want[i][k];
    }
}

// OBJ with comments, blank and CRLF lines, tabs, `vt`/`vn` lines, every face form (v, v/vt,
// v/vt/vn, v//vn), negative (relative) indices and groups reads back as written.
TEST(MeshIo, RandomObjReadsBackExactlyInEveryFaceForm) {
  for (unsigned seed : {1u, 2u, 3u}) {
    SCOPED_TRACE(seed);
    const RandomMesh m = randomMesh(seed, 300, 500, false);
    std::mt19937 rng(seed + 100);
    std::string text = "# random mesh\r\nmtllib none.mtl\n\n";
    for (const auto& p : m.points) {
      text += (rng() % 2 ? "v " : "\tv\t") + g17(p.x()) + " " + g17(p.y()) + "\t" + g17(p.z());
      text += rng() % 3 == 0 ? "\r\n" : rng() % 2 ? " # note\n" : "\n";
      if (rng() % 10 == 0) text += "vt 0.5 0.5\nvn 0 0 1\n";
    }
    std::string current = "";
    for (size_t f = 0; f < m.faces.size(); ++f) {
      if (m.faceGroupName[f] != current) {
        current = m.faceGroupName[f];
        text += "g " + current + "  \n";
      }
      text += "f";
      for (int v : m.faces[f]) {
        const int n = static_cast<int>(m.points.size());
        const std::string idx = std::to_string(rng() % 4 == 0 ? v - n : v + 1);
        switch (rng() % 4) {
          case 0:
            text += " " + idx;
            break;
          case 1:
            text += " " + idx + "/1";
            break;
          case 2:
            text += " " + idx + "/1/1";
            break;
          default:
            text += " " + idx + "//1";
            break;
        }
      }
      text += f % 5 == 0 ? " # comment\r\n" : "\n";
    }
    TempDir dir;
    writeText(dir.file("r.obj"), text);
    auto soup = readPolygonSoup(dir.file("r.obj"));
    ASSERT_TRUE(soup) << soup.status().message();
    expectSamePoints(soup->points, m.points);
    EXPECT_EQ(soup->faces, m.faces);
    ASSERT_EQ(soup->faceGroup.size(), m.faces.size());
    for (size_t f = 0; f < m.faces.size(); ++f) ASSERT_EQ(soup->groupOf(f), m.faceGroupName[f]);
    EXPECT_EQ(soup->groups, (std::vector<std::string>{"roof", "wall east"}));
  }
}

// PLY ASCII, binary little endian and big endian, with properties and an element the reader
// skips, lists of several count and index types, read back as written.
TEST(MeshIo, RandomPlyReadsBackExactlyInAsciiAndBothByteOrders) {
  const RandomMesh m = randomMesh(7, 400, 600, false);
  for (const std::string format : {"ascii", "binary_little_endian", "binary_big_endian"}) {
    for (int variant = 0; variant < 2; ++variant) {
      SCOPED_TRACE(format + " variant " + std::to_string(variant));
      const bool ascii = format == "ascii", big = format == "binary_big_endian";
      // Variant 0: double x y z, uchar/int lists; 1: y before x, ushort/uint lists, a float
      // normal and a uchar colour between them.
      std::string text = "ply\nformat " + format + " 1.0\ncomment random\nelement vertex " +
                         std::to_string(m.points.size()) + "\n";
      text += variant == 0 ? "property double x\nproperty double y\nproperty double z\n"
                           : "property double y\nproperty float nx\nproperty float64 x\n"
                             "property uchar red\nproperty double z\n";
      text += "element face " + std::to_string(m.faces.size()) + "\n";
      text += variant == 0 ? "property list uchar int vertex_indices\n"
                           : "property int flags\nproperty list ushort uint vertex_index\n";
      text += "element edge 2\nproperty list uint8 int16 vertex_indices\nend_header\n";
      for (const auto& p : m.points) {
        if (ascii) {
          text += variant == 0 ? g17(p.x()) + " " + g17(p.y()) + " " + g17(p.z()) + "\n"
                               : g17(p.y()) + " nan " + g17(p.x()) + " 255 " + g17(p.z()) + "\n";
        } else if (variant == 0) {
          for (int k = 0; k < 3; ++k) putBinary(text, p[k], big);
        } else {
          putBinary(text, p.y(), big);
          putBinary(text, 0.5f, big);
          putBinary(text, p.x(), big);
          text += '\xff';
          putBinary(text, p.z(), big);
        }
      }
      for (const auto& f : m.faces) {
        if (ascii) {
          text += variant == 0 ? std::to_string(f.size()) : "-7 " + std::to_string(f.size());
          for (int v : f) text += " " + std::to_string(v);
          text += "\n";
        } else if (variant == 0) {
          text += static_cast<char>(f.size());
          for (int v : f) putBinary(text, static_cast<int32_t>(v), big);
        } else {
          putBinary(text, int32_t{-7}, big);
          putBinary(text, static_cast<uint16_t>(f.size()), big);
          for (int v : f) putBinary(text, static_cast<uint32_t>(v), big);
        }
      }
      for (int e = 0; e < 2; ++e) {
        if (ascii) {
          text += "2 0 1\n";
        } else {
          text += '\2';
          putBinary(text, int16_t{0}, big);
          putBinary(text, int16_t{1}, big);
        }
      }
      TempDir dir;
      writeText(dir.file("r.ply"), text);
      auto soup = readPolygonSoup(dir.file("r.ply"));
      ASSERT_TRUE(soup) << soup.status().message();
      expectSamePoints(soup->points, m.points);
      EXPECT_EQ(soup->faces, m.faces);
      EXPECT_TRUE(soup->faceGroup.empty());
    }
  }
}

// STL, ASCII (17 digits) and binary (floats): the corners of each triangle, merged where their
// coordinates are equal, in the order of first occurrence.
TEST(MeshIo, RandomStlReadsBackExactlyInAsciiAndBinary) {
  for (const int variant : {0, 1, 2, 3}) {
    // Points shared by about six corners each, or nearly every corner its own point (the merge's
    // table grows several times).
    const bool binary = variant % 2 == 1, shared = variant < 2;
    SCOPED_TRACE(std::string(binary ? "binary" : "ascii") + (shared ? ", shared" : ", unshared"));
    RandomMesh m = randomMesh(11 + variant, shared ? 200 : 20000, shared ? 400 : 1500, binary);
    std::vector<std::array<int, 3>> tris;
    for (const auto& f : m.faces) tris.push_back({f[0], f[1], f[2]});
    // The expected soup: points in the order the triangles first use them.
    std::vector<int> order(m.points.size(), -1);
    std::vector<Vec3> points;
    std::vector<std::vector<int>> faces;
    for (const auto& t : tris) {
      std::vector<int> face;
      for (int v : t) {
        if (order[v] < 0) {
          order[v] = static_cast<int>(points.size());
          points.push_back(m.points[v]);
        }
        face.push_back(order[v]);
      }
      faces.push_back(face);
    }
    std::string text;
    if (binary) {
      text.assign(80, 's');
      putBinary(text, static_cast<uint32_t>(tris.size()), false);
      for (const auto& t : tris) {
        for (int k = 0; k < 3; ++k) putBinary(text, 0.0f, false);
        for (int v : t)
          for (int k = 0; k < 3; ++k) putBinary(text, static_cast<float>(m.points[v][k]), false);
        text.append(2, '\0');
      }
    } else {
      text = "solid random\n";
      for (const auto& t : tris) {
        text += "facet normal 0 0 1\n outer loop\n";
        for (int v : t)
          text += "  vertex\t" + g17(m.points[v].x()) + " " + g17(m.points[v].y()) + " " +
                  g17(m.points[v].z()) + "\r\n";
        text += " endloop\nendfacet\n";
      }
      text += "endsolid random\n";
    }
    TempDir dir;
    writeText(dir.file("r.stl"), text);
    auto soup = readPolygonSoup(dir.file("r.stl"));
    ASSERT_TRUE(soup) << soup.status().message();
    // Point 1 is (0, -0, the least denormal) and no other point has a zero: it stays as written.
    expectSamePoints(soup->points, points);
    EXPECT_EQ(soup->faces, faces);
  }
}

// STL's merge compares coordinates with ==: 0 and -0 are one point (the first one written).
TEST(MeshIo, StlMergesZeroAndMinusZero) {
  TempDir dir;
  writeText(dir.file("z.stl"),
            "solid z\nfacet normal 0 0 1\nouter loop\nvertex -0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
            "endloop\nendfacet\nfacet normal 0 0 1\nouter loop\nvertex 0 0 -0\nvertex 0 1 0\n"
            "vertex -1 0 0\nendloop\nendfacet\nendsolid z\n");
  auto soup = readPolygonSoup(dir.file("z.stl"));
  ASSERT_TRUE(soup) << soup.status().message();
  ASSERT_EQ(soup->points.size(), 4u);
  EXPECT_TRUE(std::signbit(soup->points[0].x()));
  EXPECT_EQ(soup->faces, (std::vector<std::vector<int>>{{0, 1, 2}, {0, 2, 3}}));
}

// Coordinates are read as strtod reads them, whatever their spelling: long and short mantissas,
// exponents at the ends of the range (denormals, underflow to 0), a leading '+', '.5' and '5.',
// hexadecimal.
TEST(MeshIo, ObjPlyAndStlNumbersAreStrtodsBitForBit) {
  std::mt19937_64 rng(23);
  std::vector<std::string> tokens = {"+1.5",
                                     ".5",
                                     "5.",
                                     "-.25",
                                     "0x1.8p3",
                                     "-0x10",
                                     "1e-400",
                                     "-1e-330",
                                     "4.9e-324",
                                     "2.4703282292062327e-324",
                                     "2.4703282292062328e-324",
                                     "1.7976931348623157e308",
                                     "0.1e1",
                                     "1E+2",
                                     "-0",
                                     "00012",
                                     "9007199254740993",
                                     "0.30000000000000004441"};
  const char digits[] = "0123456789";
  for (int i = 0; i < 3000; ++i) {
    std::string t = rng() % 4 == 0 ? "-" : "";
    const int n = 1 + static_cast<int>(rng() % 25);
    const int dot = static_cast<int>(rng() % (n + 1));
    for (int k = 0; k < n; ++k) {
      if (k == dot) t += '.';
      t += digits[rng() % 10];
    }
    if (rng() % 2) t += "e" + std::to_string(static_cast<int>(rng() % 640) - 340);
    tokens.push_back(t);
  }
  std::vector<double> want;
  for (const auto& t : tokens) {
    const double v = std::strtod(t.c_str(), nullptr);
    want.push_back(std::isfinite(v) ? v : 1.0);
  }
  std::string obj, ply, stl = "solid n\n";
  std::vector<Vec3> points;
  std::vector<std::string> tokenLine;
  for (size_t i = 0; i + 2 < tokens.size(); i += 3) {
    std::string line;
    for (size_t k = 0; k < 3; ++k)
      line += " " + (std::isfinite(std::strtod(tokens[i + k].c_str(), nullptr)) ? tokens[i + k]
                                                                                : std::string("1"));
    points.emplace_back(want[i], want[i + 1], want[i + 2]);
    tokenLine.push_back(line.substr(1));
    obj += "v" + line + "\n";
    ply += line.substr(1) + "\n";
  }
  // STL: the same coordinates three corners a facet, merged where equal (== per coordinate).
  std::vector<Vec3> merged;
  std::vector<std::vector<int>> facets;
  for (size_t i = 0; i + 2 < points.size(); i += 3) {
    stl += "facet normal 0 0 1\nouter loop\n";
    std::vector<int> face;
    for (size_t c = 0; c < 3; ++c) {
      const Vec3& p = points[i + c];
      stl += "vertex " + tokenLine[i + c] + "\n";
      size_t j = 0;
      while (j < merged.size() &&
             !(merged[j].x() == p.x() && merged[j].y() == p.y() && merged[j].z() == p.z()))
        ++j;
      if (j == merged.size()) merged.push_back(p);
      face.push_back(static_cast<int>(j));
    }
    facets.push_back(face);
    stl += "endloop\nendfacet\n";
  }
  obj += "f 1 2 3\n";
  ply = "ply\nformat ascii 1.0\nelement vertex " + std::to_string(points.size()) +
        "\nproperty double x\nproperty double y\nproperty double z\nelement face 1\n"
        "property list uchar int vertex_indices\nend_header\n" +
        ply + "3 0 1 2\n";
  TempDir dir;
  writeText(dir.file("n.obj"), obj);
  writeText(dir.file("n.ply"), ply);
  writeText(dir.file("n.stl"), stl);
  for (const char* name : {"n.obj", "n.ply"}) {
    SCOPED_TRACE(name);
    auto soup = readPolygonSoup(dir.file(name));
    ASSERT_TRUE(soup) << soup.status().message();
    expectSamePoints(soup->points, points);
  }
  auto soup = readPolygonSoup(dir.file("n.stl"));
  ASSERT_TRUE(soup) << soup.status().message();
  expectSamePoints(soup->points, merged);
  EXPECT_EQ(soup->faces, facets);
}

// Bad numbers, indices and data in the in-place readers get the messages they always got.
TEST(MeshIo, MalformedObjPlyAndStlAreRefusedNamingTheFileAndTheProblem) {
  const std::string tri = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  const std::string plyHead =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty double x\nproperty double y\n"
      "property double z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  const std::string binHead =
      "ply\nformat binary_big_endian 1.0\nelement vertex 3\nproperty float x\n"
      "property float y\nproperty float z\nelement face 1\n"
      "property list uchar int vertex_indices\nend_header\n";
  std::string binBody;
  for (float c : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f}) putBinary(binBody, c, true);
  std::string binFace = "\3";
  for (int32_t i : {0, 1, 2}) putBinary(binFace, i, true);
  std::string nanBody;
  for (float c : {0.f, 0.f, 0.f, 1.f, std::numeric_limits<float>::quiet_NaN(), 0.f, 0.f, 1.f, 0.f})
    putBinary(nanBody, c, true);
  const std::string stlHead = "solid s\nfacet normal 0 0 1\nouter loop\n";
  const std::string stlTail = "endloop\nendfacet\nendsolid s\n";
  std::string stlNan(80, ' ');
  putBinary(stlNan, uint32_t{1}, false);
  for (float c : {0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f, 0.f}) putBinary(stlNan, c, false);
  putBinary(stlNan, 0.f, false);
  putBinary(stlNan, std::numeric_limits<float>::infinity(), false);
  putBinary(stlNan, 0.f, false);
  stlNan.append(2, '\0');
  const std::vector<RefusedCase> cases = {
      {"short.obj", "v 0 0\n", "line 1: malformed vertex"},
      {"minus.obj", "v 0 0 -\n", "line 1: malformed vertex"},
      {"dot.obj", "v 0 .\t0\n", "line 1: malformed vertex"},
      {"exponent.obj", "v 0 0 e5\n", "line 1: malformed vertex"},
      {"dangling.obj", "v 1e 0 0\n", "line 1: malformed vertex"},  // strtod stops before 'e'
      {"hex.obj", "v 0x 0 0\n", "line 1: malformed vertex"},
      {"nul.obj", std::string("v 0 0\0 1\n", 9), "line 1: malformed vertex"},
      {"overflow.obj", "v 0 0 0\nv 1e400 0 0\n", "line 2: non-finite coordinate"},
      {"negoverflow.obj", "v 0 -1.8e308 0\n", "line 1: non-finite coordinate"},
      {"nan.obj", "v nan 0 0\n", "line 1: non-finite coordinate"},
      {"inf.obj", "v 0 -inf 0\n", "line 1: non-finite coordinate"},
      {"infinity.obj", "v 0 0 +Infinity\n", "line 1: non-finite coordinate"},
      {"zero.obj", tri + "f 1 2 0\n", "line 4: malformed face"},
      {"letter.obj", tri + "f 1 2 x\n", "line 4: malformed face"},
      {"sign.obj", tri + "f 1 2 -\n", "line 4: malformed face"},
      {"range.obj", tri + "f 1 2 4\n", "line 4: face index 4 out of range"},
      {"negative.obj", tri + "f 1 2 -4\n", "line 4: face index -4 out of range"},
      {"huge.obj", tri + "f 1 2 99999999999999999999\n",
       "line 4: face index 9223372036854775807 out of range"},
      {"two.obj", tri + "f 1 2 # 3\n", "line 4: face with fewer than 3 corners"},
      {"cut.ply", plyHead + "0 0 0\n1 0 0\n0 1          \n", "PLY data ends early in vertex"},
      {"minus.ply", plyHead + "0 0 0\n1 0 -\n0 1 0\n3 0 1 2\n", "PLY data ends early in vertex"},
      {"overflow.ply", plyHead + "0 0 0\n1e999 0 0\n0 1 0\n3 0 1 2\n",
       "non-finite coordinate at vertex 2"},
      {"nan.ply", plyHead + "0 0 0\n1 0 0\n0 NaN 0\n3 0 1 2\n",
       "non-finite coordinate at vertex 3"},
      {"count.ply", plyHead + "0 0 0\n1 0 0\n0 1 0\n-3 0 1 2\n", "PLY data ends early in face"},
      {"range.ply", plyHead + "0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n", "face 1: index out of range"},
      {"truncated.ply", binHead + binBody + binFace.substr(0, 11), "PLY data ends early in face"},
      {"nanbe.ply", binHead + nanBody + binFace, "non-finite coordinate at vertex 2"},
      {"short.stl", stlHead + "vertex 0 0 0\nvertex 1 0\n" + stlTail,
       "malformed vertex in facet 1"},
      {"minus.stl", stlHead + "vertex 0 0 0\nvertex 1 0 -\nvertex 0 1 0\n" + stlTail,
       "malformed vertex in facet 1"},
      {"overflow.stl", stlHead + "vertex 0 0 0\nvertex 1 0 1e400\nvertex 0 1 0\n" + stlTail,
       "non-finite coordinate at vertex 2"},
      {"nan.stl", stlHead + "vertex 0 0 0\nvertex 1 0 0\nvertex nan 1 0\n" + stlTail,
       "non-finite coordinate at vertex 3"},
      {"two.stl", stlHead + "vertex 0 0 0\nvertex 1 0 0\n" + stlTail,
       "facet without three vertices"},
      {"nosolid.stl", "sold x\n", "not an STL file"},
      {"infbin.stl", stlNan, "non-finite coordinate at vertex 3"},
  };
  expectRefused(cases);
}

}  // namespace
}  // namespace rotpatch::geometry
