// Congruence of point sets (congruence.h): Kabsch alignment, admissible orderings per kind,
// mirrors, consistency of the classes and monotonicity in the tolerance.

#include "fabrication/congruence.h"

#include <gtest/gtest.h>

#include <random>

#include "examples/generators/sampling.h"

namespace rotpatch::fabrication {
namespace {

std::vector<Vec3> moved(const std::vector<Vec3>& pts, const examples::RigidMotion& m) {
  std::vector<Vec3> out;
  for (const auto& p : pts) out.push_back(m.apply(p));
  return out;
}

std::vector<Vec3> mirrored(const std::vector<Vec3>& pts) {
  std::vector<Vec3> out;
  for (const auto& p : pts) out.emplace_back(-p.x(), p.y(), p.z());
  return out;
}

ShapeInput quad(std::vector<Vec3> pts) {
  ShapeInput s;
  s.points = std::move(pts);
  s.ordering = OrderingKind::kCycle;
  s.cycleLength = 4;
  return s;
}

/// A non-planar quad (a hypar) of about 1000 mm.
std::vector<Vec3> hypar() { return {{0, 0, 0}, {1200, 50, 30}, {1150, 900, -40}, {-80, 1000, 60}}; }

TEST(Congruence, KabschRecoversRigidMotions) {
  for (unsigned seed = 1; seed <= 5; ++seed) {
    SCOPED_TRACE(seed);
    const auto m = examples::randomRigidMotion(seed, 5000.0);
    auto a = hypar();
    auto b = moved(a, m);
    const Alignment al = kabsch(a, b, {0, 1, 2, 3}, false);
    ASSERT_TRUE(al.valid);
    EXPECT_LT(al.residual, 1e-9 * 5000);
    EXPECT_LT((al.placement.R - m.R).norm(), 1e-12 * 1e4);
    EXPECT_NEAR(al.placement.R.determinant(), 1.0, 1e-12);
  }
}

TEST(Congruence, CyclicShiftsAreFoundReversalsOnlyAsMirrors) {
  const auto m = examples::randomRigidMotion(3, 2000.0);
  const auto a = hypar();
  // The same panel listed from another corner.
  std::vector<Vec3> b = moved(a, m);
  std::rotate(b.begin(), b.begin() + 2, b.end());
  Alignment al = bestAlignment(quad(a), quad(b), false, 0.5);
  ASSERT_TRUE(al.valid);
  EXPECT_LT(al.residual, 1e-6);
  EXPECT_EQ(al.perm, (std::vector<int>{2, 3, 0, 1}));
  // Its mirror image (corners reversed to keep them counter-clockwise) is no rigid motion away.
  std::vector<Vec3> c = moved(mirrored(a), m);
  std::reverse(c.begin(), c.end());
  al = bestAlignment(quad(a), quad(c), false, 0.5);
  EXPECT_FALSE(al.valid && al.residual <= 0.5);
  al = bestAlignment(quad(a), quad(c), true, 0.5);
  ASSERT_TRUE(al.valid);
  EXPECT_LT(al.residual, 1e-6);
  EXPECT_LT(al.placement.R.determinant(), 0.0);
  // The panel turned over (corners in reversed order, not mirrored) shows its back: not
  // admissible either way for a panel with a front side.
  std::vector<Vec3> d = moved(a, m);
  std::reverse(d.begin(), d.end());
  EXPECT_FALSE(bestAlignment(quad(a), quad(d), false, 0.5).residual <= 0.5);
}

TEST(Congruence, MembersMayBeTurnedEndForEnd) {
  ShapeInput a;
  a.ordering = OrderingKind::kEnds;
  a.points = {{0, 0, 0}, {1500, 0, 0}, {0, 20, 100}, {1500, -30, 95}};
  ShapeInput b = a;
  const auto m = examples::randomRigidMotion(8, 1000.0);
  b.points = moved({a.points[1], a.points[0], a.points[3], a.points[2]}, m);
  const Alignment al = bestAlignment(a, b, false, 0.5);
  ASSERT_TRUE(al.valid);
  EXPECT_LT(al.residual, 1e-6);
  EXPECT_GT(al.placement.R.determinant(), 0.0);
  EXPECT_EQ(al.perm, (std::vector<int>{1, 0, 3, 2}));
}

TEST(Congruence, StarGroupsShiftTogether) {
  // Centre, a vertical member, then (chord, diagonal) groups.
  ShapeInput a;
  a.ordering = OrderingKind::kStar;
  a.fixedCount = 2;
  a.groupSize = 2;
  a.points = {{0, 0, 0}, {0, 0, -100}};
  for (int k = 0; k < 4; ++k) {
    const double t = k * 1.4 + 0.1 * k * k;
    a.points.emplace_back(100 * std::cos(t), 100 * std::sin(t), 3.0 * k);
    a.points.emplace_back(70 * std::cos(t), 70 * std::sin(t), -70.0 - k);
  }
  ShapeInput b = a;
  // List the groups from the third one on.
  b.points = {a.points[0], a.points[1]};
  for (int k = 0; k < 4; ++k) {
    b.points.push_back(a.points[2 + 2 * ((k + 2) % 4)]);
    b.points.push_back(a.points[3 + 2 * ((k + 2) % 4)]);
  }
  b.points = moved(b.points, examples::randomRigidMotion(2, 300.0));
  const Alignment al = bestAlignment(a, b, false, 0.1);
  ASSERT_TRUE(al.valid);
  EXPECT_LT(al.residual, 1e-6);
  EXPECT_EQ(admissibleOrderings(a, false).size(), 4u);
  EXPECT_EQ(admissibleOrderings(a, true).size(), 8u);
}

/// Segments of growing length: neighbours are within the tolerance of each other, the chain is
/// not; classes must be consistent (every member within tol of the prototype).
TEST(Congruence, ClassesAreConsistentNotChained) {
  const double tol = 0.5;
  std::vector<ShapeInput> shapes;
  for (int i = 0; i < 40; ++i) {
    ShapeInput s;
    s.ordering = OrderingKind::kEnds;
    const double L = 1000 + 0.3 * tol * i;
    s.points = moved({{0, 0, 0}, {L, 0, 0}, {0, 0, 100}, {L, 0, 100}},
                     examples::randomRigidMotion(100 + i, 2000.0));
    shapes.push_back(s);
  }
  CongruenceOptions o;
  o.toleranceMm = tol;
  const Classification c = classifyShapes(shapes, o);
  // The span is 0.3 * 39 * tol = 11.7 tol of length. A member within tol of the prototype differs
  // in length by at most 2 tol, so a class spans at most 4 tol: at least 3 classes (a chain of
  // neighbours would make one).
  EXPECT_GE(c.prototypes.size(), 3u);
  for (size_t i = 0; i < shapes.size(); ++i) {
    SCOPED_TRACE(i);
    const int p = c.prototypes[c.classOf[i]];
    const Alignment& a = c.alignments[i];
    ASSERT_TRUE(a.valid);
    double r = 0;
    for (size_t k = 0; k < 4; ++k)
      r = std::max(r,
                   (a.placement.apply(shapes[p].points[k]) - shapes[i].points[a.perm[k]]).norm());
    EXPECT_LE(r, tol);
    EXPECT_NEAR(r, a.residual, 1e-9);
  }
}

TEST(Congruence, LargerToleranceNeverGivesMoreClassesOnRandomShapes) {
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, 1.0);
  for (int trial = 0; trial < 4; ++trial) {
    SCOPED_TRACE(trial);
    // A few base panels, each copied many times with noise of various sizes.
    std::vector<ShapeInput> shapes;
    for (int base = 0; base < 5; ++base) {
      auto b = hypar();
      for (auto& p : b) p += Vec3(noise(rng), noise(rng), noise(rng)) * 40.0;
      for (int copy = 0; copy < 25; ++copy) {
        auto pts = b;
        const double sigma = 0.05 * (1 + copy % 7) * (1 + trial);
        for (auto& p : pts) p += Vec3(noise(rng), noise(rng), noise(rng)) * sigma;
        shapes.push_back(quad(moved(pts, examples::randomRigidMotion(rng(), 3000.0))));
      }
    }
    size_t last = shapes.size() + 1;
    for (double tol = 0.02; tol < 20; tol *= 1.37) {
      CongruenceOptions o;
      o.toleranceMm = tol;
      const auto c = classifyShapes(shapes, o);
      EXPECT_LE(c.prototypes.size(), last) << "tol " << tol;
      last = c.prototypes.size();
      for (size_t i = 0; i < shapes.size(); ++i) EXPECT_LE(c.alignments[i].residual, tol);
    }
    EXPECT_LE(last, 5u);
  }
}

TEST(Congruence, UnitsStayTogether) {
  std::vector<ShapeInput> shapes;
  for (int i = 0; i < 6; ++i) {
    auto s = quad(moved(hypar(), examples::randomRigidMotion(i + 1, 1000.0)));
    s.unit = 7;
    shapes.push_back(s);
  }
  const auto c = classifyShapes(shapes, {});
  EXPECT_EQ(c.prototypes.size(), 1u);
  EXPECT_LT(c.unitRadiusMm, 1e-6);
}

}  // namespace
}  // namespace rotpatch::fabrication
