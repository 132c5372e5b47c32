// Nesting onto stock sheets: every part placed once (or reported as too large), inside its
// sheet with the margin, no two parts closer than the spacing, full sheets of one class
// repeated, and the same result twice.

#include "exporters/nesting.h"

#include <gtest/gtest.h>

#include <map>
#include <random>
#include <set>

#include "tests/exporters/exporters_test_support.h"

namespace rotpatch::exporters {
namespace {

std::vector<NestShape> randomShapes(unsigned seed, int classes, int maxCount) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> size(250.0, 900.0), jitter(-80.0, 80.0);
  std::uniform_int_distribution<int> count(1, maxCount);
  std::vector<NestShape> shapes;
  for (int c = 0; c < classes; ++c) {
    NestShape s;
    s.classId = "P-" + std::to_string(c);
    const double w = size(rng), h = size(rng);
    if (c % 5 == 4) {  // an L: not convex
      s.outline = {{0, 0}, {w, 0}, {w, 0.4 * h}, {0.4 * w, 0.4 * h}, {0.4 * w, h}, {0, h}};
    } else {
      s.outline = {{0, 0},
                   {w + jitter(rng), jitter(rng)},
                   {w + jitter(rng), h + jitter(rng)},
                   {jitter(rng), h}};
    }
    const int n = count(rng);
    for (int k = 0; k < n; ++k) s.instanceIds.push_back(s.classId + "-" + std::to_string(k));
    shapes.push_back(s);
  }
  return shapes;
}

void checkNesting(const std::vector<NestShape>& shapes, const NestingResult& r,
                  const NestingOptions& o) {
  const double tol = 4.0 / o.unitsPerMm;  // integer coordinates of the placer
  std::map<std::pair<int, int>, int> seen;
  for (const auto& p : r.placements) seen[{p.shape, p.instance}]++;
  for (const auto& u : r.unplaced) seen[{u.first, u.second}]++;
  size_t total = 0;
  for (size_t s = 0; s < shapes.size(); ++s) {
    total += shapes[s].instanceIds.size();
    for (size_t k = 0; k < shapes[s].instanceIds.size(); ++k)
      EXPECT_EQ((seen[{static_cast<int>(s), static_cast<int>(k)}]), 1)
          << shapes[s].instanceIds[k] << " placed or reported exactly once";
  }
  EXPECT_EQ(seen.size(), total);
  std::vector<std::vector<std::vector<Vec2>>> bySheet(r.numSheets);
  for (const auto& p : r.placements) {
    ASSERT_GE(p.sheet, 0);
    ASSERT_LT(p.sheet, r.numSheets);
    std::vector<Vec2> poly;
    for (const Vec2& q : shapes[p.shape].outline) {
      Vec2 x = p.apply(q);
      poly.push_back(x);
      EXPECT_GE(x.x(), o.margin - tol) << shapes[p.shape].instanceIds[p.instance];
      EXPECT_GE(x.y(), o.margin - tol) << shapes[p.shape].instanceIds[p.instance];
      EXPECT_LE(x.x(), o.sheetWidth - o.margin + tol) << shapes[p.shape].instanceIds[p.instance];
      EXPECT_LE(x.y(), o.sheetHeight - o.margin + tol) << shapes[p.shape].instanceIds[p.instance];
    }
    bySheet[p.sheet].push_back(poly);
  }
  for (int s = 0; s < r.numSheets; ++s) {
    SCOPED_TRACE("sheet " + std::to_string(s));
    EXPECT_FALSE(bySheet[s].empty()) << "no empty sheets";
    EXPECT_EQ(testing::expectSeparated(bySheet[s], o.spacing - tol, "sheet " + std::to_string(s)),
              0);
  }
  EXPECT_GT(r.yield(), 0.0);
  EXPECT_LE(r.yield(), 1.0);
}

TEST(Nesting, PartsInsideSheetsAndApart) {
  for (unsigned seed : {11u, 12u}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    auto shapes = randomShapes(seed, 8, 5);
    NestingOptions o;
    o.sheetWidth = 2500;
    o.sheetHeight = 1250;
    o.spacing = 8;
    o.margin = 12;
    auto r = nestParts(shapes, o);
    ASSERT_TRUE(r) << r.status().message();
    EXPECT_TRUE(r->unplaced.empty());
    checkNesting(shapes, *r, o);
  }
}

TEST(Nesting, PartLargerThanTheSheetIsReported) {
  auto shapes = randomShapes(13, 3, 3);
  NestShape big;
  big.classId = "P-big";
  big.outline = {{0, 0}, {3200, 0}, {3200, 400}, {0, 400}};
  big.instanceIds = {"P-big-1", "P-big-2"};
  shapes.insert(shapes.begin() + 1, big);
  NestingOptions o;  // 3000 x 1500
  auto r = nestParts(shapes, o);
  ASSERT_TRUE(r);
  ASSERT_EQ(r->unplaced.size(), 2u);
  EXPECT_EQ(r->unplaced[0], std::make_pair(1, 0));
  EXPECT_EQ(r->unplaced[1], std::make_pair(1, 1));
  checkNesting(shapes, *r, o);
  // The same part fits once rotated by 90 degrees onto a tall sheet.
  o.sheetWidth = 1500;
  o.sheetHeight = 3400;
  auto tall = nestParts(shapes, o);
  ASSERT_TRUE(tall);
  EXPECT_TRUE(tall->unplaced.empty());
  checkNesting(shapes, *tall, o);
}

TEST(Nesting, FullSheetsOfOneClassRepeat) {
  NestShape s;
  s.classId = "P-1";
  s.outline = {{0, 0}, {600, 0}, {560, 400}, {40, 400}};
  for (int k = 0; k < 60; ++k) s.instanceIds.push_back("P-1-" + std::to_string(k));
  NestingOptions o;
  auto r = nestParts({s}, o);
  ASSERT_TRUE(r);
  checkNesting({s}, *r, o);
  ASSERT_GE(r->numSheets, 3);
  // Sheets 0 and 1 carry the same pattern.
  std::vector<NestPlacement> a, b;
  for (const auto& p : r->placements) (p.sheet == 0 ? a : p.sheet == 1 ? b : a).push_back(p);
  a.erase(std::remove_if(a.begin(), a.end(), [](const NestPlacement& p) { return p.sheet != 0; }),
          a.end());
  ASSERT_EQ(a.size(), b.size());
  for (size_t k = 0; k < a.size(); ++k) {
    EXPECT_DOUBLE_EQ(a[k].rotation, b[k].rotation);
    EXPECT_LT((a[k].translation - b[k].translation).norm(), 1e-9);
  }
  // Area bound: no sheet holds more than its area allows.
  for (double area : r->sheetPartArea) EXPECT_LE(area, r->sheetArea);
}

// Many small panels (about 180 per sheet): packed on shelves, still inside, apart and complete,
// with a yield a fabricator accepts for near-rectangular parts (its speed: bench_export).
TEST(Nesting, ManySmallPartsGoOnShelves) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> size(120.0, 200.0), jitter(-10.0, 10.0);
  std::vector<NestShape> shapes;
  for (int c = 0; c < 60; ++c) {
    NestShape s;
    s.classId = "P-" + std::to_string(c);
    const double w = size(rng), h = size(rng);
    s.outline = {{0, 0},
                 {w + jitter(rng), jitter(rng)},
                 {w + jitter(rng), h + jitter(rng)},
                 {jitter(rng), h}};
    for (int k = 0; k < 30; ++k) s.instanceIds.push_back(s.classId + "-" + std::to_string(k));
    shapes.push_back(s);
  }
  NestingOptions o;
  auto r = nestParts(shapes, o);
  ASSERT_TRUE(r) << r.status().message();
  EXPECT_TRUE(r->unplaced.empty());
  checkNesting(shapes, *r, o);
  EXPECT_GT(r->yield(), 0.6);
  // Shelves are used: every part's rotated box rests on a shelf, so parts of one sheet share
  // few distinct lowest y values (one per shelf), far fewer than parts.
  std::map<int, std::set<long>> bottoms;
  for (const auto& p : r->placements) {
    double low = 1e300;
    for (const Vec2& q : shapes[p.shape].outline) low = std::min(low, p.apply(q).y());
    bottoms[p.sheet].insert(std::lround(low * 1000));
  }
  for (const auto& [sheet, ys] : bottoms) EXPECT_LT(ys.size(), 20u) << "sheet " << sheet;
}

TEST(Nesting, SameInputSameResult) {
  auto shapes = randomShapes(21, 6, 6);
  NestingOptions o;
  auto a = nestParts(shapes, o), b = nestParts(shapes, o);
  ASSERT_TRUE(a && b);
  ASSERT_EQ(a->placements.size(), b->placements.size());
  EXPECT_EQ(a->numSheets, b->numSheets);
  for (size_t k = 0; k < a->placements.size(); ++k) {
    EXPECT_EQ(a->placements[k].sheet, b->placements[k].sheet);
    EXPECT_EQ(a->placements[k].rotation, b->placements[k].rotation);
    EXPECT_EQ(a->placements[k].translation, b->placements[k].translation);
  }
}

TEST(Nesting, BadOptionsAreInvalidInput) {
  auto shapes = randomShapes(3, 2, 2);
  NestingOptions o;
  o.sheetWidth = -1;
  EXPECT_EQ(nestParts(shapes, o).status().code(), ErrorCode::kInvalidInput);
  o = NestingOptions();
  o.spacing = std::nan("");
  EXPECT_EQ(nestParts(shapes, o).status().code(), ErrorCode::kInvalidInput);
  NestShape flat;
  flat.classId = "P-flat";
  flat.outline = {{0, 0}, {1, 0}, {2, 0}};
  flat.instanceIds = {"x"};
  EXPECT_EQ(nestParts({flat}, NestingOptions()).status().code(), ErrorCode::kInvalidInput);
}

}  // namespace
}  // namespace rotpatch::exporters
