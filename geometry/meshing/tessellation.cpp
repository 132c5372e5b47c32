#include "geometry/meshing/tessellation.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numeric>

#include "geometry/core/minimize_1d.h"
#include "geometry/core/union_find.h"

namespace rotpatch::geometry {

namespace {

// Greedy +-1 steps of the integer side counts at most (each step improves the infeasibility or
// the cost, so the search stops long before on real layouts).
constexpr int kMaxCountRepairSteps = 200;
// Golden-section steps and bracket width of closestRowParameter: to rounding.
constexpr int kRowGoldenSteps = 80;
constexpr double kRowGoldenWidth = 1e-15;
// alignRows moves each row this share of the way to its counterparts (halfway: both sides of a
// seam move).
constexpr double kRowPullShare = 0.5;
// alignRows keeps every row spacing within this factor of the uniform one.
constexpr double kMaxRowSpacingFactor = 2.0;
// The smallest share of a patch's wanted row displacement that alignRows tries (halving from
// 1) before it leaves the patch's rows as they are in that round.
constexpr double kMinRowShiftScale = 1e-3;

double pieceLength(const RotationalPatch& patch, int side, double t0, double t1, int samples) {
  double len = 0.0;
  Vec3 prev = sidePoint(patch, side, t0);
  for (int i = 1; i <= samples; ++i) {
    Vec3 x = sidePoint(patch, side, t0 + (t1 - t0) * i / samples);
    len += (x - prev).norm();
    prev = x;
  }
  return len;
}

// Integer counts x >= 1 with C x = 0 (rows of C over the groups) as close to the targets as
// possible (weighted by w): the continuous optimum on the null space, rounded, then repaired.
Result<std::vector<int>> solveCounts(const Eigen::MatrixXd& C, const Eigen::VectorXd& target,
                                     const Eigen::VectorXd& w) {
  const int G = static_cast<int>(target.size());
  std::vector<int> x(G);
  for (int g = 0; g < G; ++g) x[g] = std::max(1, static_cast<int>(std::lround(target[g])));
  if (C.rows() == 0) return x;
  // Reduced row echelon form with partial pivoting.
  Eigen::MatrixXd R = C;
  std::vector<int> pivotCol;
  int row = 0;
  for (int col = 0; col < G && row < R.rows(); ++col) {
    int best = row;
    for (int r = row + 1; r < R.rows(); ++r)
      if (std::abs(R(r, col)) > std::abs(R(best, col))) best = r;
    if (std::abs(R(best, col)) < 1e-9) continue;
    R.row(row).swap(R.row(best));
    R.row(row) /= R(row, col);
    for (int r = 0; r < R.rows(); ++r)
      if (r != row && std::abs(R(r, col)) > 0) R.row(r) -= R(r, col) * R.row(row);
    pivotCol.push_back(col);
    ++row;
  }
  std::vector<bool> isPivot(G, false);
  for (int c : pivotCol) isPivot[c] = true;
  std::vector<int> freeCol;
  for (int g = 0; g < G; ++g)
    if (!isPivot[g]) freeCol.push_back(g);
  const int nf = static_cast<int>(freeCol.size());
  // x = N y, N: G x nf.
  Eigen::MatrixXd N = Eigen::MatrixXd::Zero(G, nf);
  for (int f = 0; f < nf; ++f) N(freeCol[f], f) = 1.0;
  for (size_t i = 0; i < pivotCol.size(); ++i)
    for (int f = 0; f < nf; ++f) N(pivotCol[i], f) = -R(static_cast<Eigen::Index>(i), freeCol[f]);
  auto evaluate = [&](const std::vector<int>& y, std::vector<double>& xs) {
    xs.assign(G, 0.0);
    for (int g = 0; g < G; ++g)
      for (int f = 0; f < nf; ++f) xs[g] += N(g, f) * y[f];
  };
  auto infeasibility = [&](const std::vector<double>& xs) {
    double bad = 0.0;
    for (double v : xs) bad += std::max(0.0, 1.0 - v) + std::abs(v - std::round(v));
    return bad;
  };
  auto cost = [&](const std::vector<double>& xs) {
    double c = 0.0;
    for (int g = 0; g < G; ++g) c += w[g] * (xs[g] - target[g]) * (xs[g] - target[g]);
    return c;
  };
  std::vector<int> y(nf);
  if (nf > 0) {
    Eigen::MatrixXd A = N.transpose() * w.asDiagonal() * N;
    Eigen::VectorXd b = N.transpose() * w.asDiagonal() * target;
    Eigen::VectorXd ys = A.ldlt().solve(b);
    for (int f = 0; f < nf; ++f) y[f] = std::max(1, static_cast<int>(std::lround(ys[f])));
  }
  std::vector<double> xs;
  evaluate(y, xs);
  double bad = infeasibility(xs);
  double c = cost(xs);
  // Greedy repair and improvement: single +-1 steps of free counts.
  for (int it = 0; it < kMaxCountRepairSteps; ++it) {
    int bestF = -1, bestD = 0;
    double bestBad = bad, bestCost = c;
    for (int f = 0; f < nf; ++f)
      for (int d : {-1, 1}) {
        if (y[f] + d < 1) continue;
        y[f] += d;
        std::vector<double> xt;
        evaluate(y, xt);
        double bt = infeasibility(xt), ct = cost(xt);
        y[f] -= d;
        if (bt < bestBad - 1e-9 || (std::abs(bt - bestBad) <= 1e-9 && ct < bestCost - 1e-12)) {
          bestF = f;
          bestD = d;
          bestBad = bt;
          bestCost = ct;
        }
      }
    if (bestF < 0) break;
    y[bestF] += bestD;
    bad = bestBad;
    c = bestCost;
  }
  evaluate(y, xs);
  if (infeasibility(xs) > 1e-9)
    return Status::infeasible("tessellation: no consistent integer subdivision numbers exist");
  for (int g = 0; g < G; ++g) x[g] = static_cast<int>(std::lround(xs[g]));
  return x;
}

}  // namespace

int SideCounts::entryStart(int p, int side, int entry) const {
  int s = 0;
  for (int e = 0; e < entry; ++e) s += count[p][side][e];
  return s;
}

std::vector<std::array<std::array<int, 3>, 2>> SideCounts::contactEntries(int numContacts) const {
  std::vector<std::array<std::array<int, 3>, 2>> where(numContacts);
  for (size_t p = 0; p < partition.size(); ++p)
    for (int k = 0; k < 4; ++k) {
      const auto& entries = partition[p][k].entries;
      for (size_t e = 0; e < entries.size(); ++e)
        if (entries[e].contact >= 0)
          where[entries[e].contact][entries[e].end] = {static_cast<int>(p), k, static_cast<int>(e)};
    }
  return where;
}

int PatchGrid::sideIndex(int side, int m) const {
  switch (side) {
    case 0:
      return index(m, 0);
    case 1:
      return index(nu, m);
    case 2:
      return index(nu - m, nv);
    default:
      return index(0, nv - m);
  }
}

Result<SideCounts> computeSideCounts(const PatchAssembly& as, const TessellationOptions& options) {
  if (!(options.edgeLength > 0) || !std::isfinite(options.edgeLength))
    return Status::invalidInput("tessellation: the target edge length must be positive");
  auto parts = partitionSides(as);
  if (!parts) return parts.status();
  SideCounts sc;
  sc.partition = std::move(parts.value());
  const int np = as.numPatches();
  const int nc = static_cast<int>(as.contacts.size());
  const int nb = static_cast<int>(as.boundary.size());
  // Variables: one per contact, one per boundary piece.
  auto varOf = [&](const SidePartition::Entry& e) {
    return e.contact >= 0 ? e.contact : nc + e.boundary;
  };
  UnionFind uf(nc + nb);
  for (int p = 0; p < np; ++p)
    for (int k = 0; k < 2; ++k) {
      const auto& A = sc.partition[p][k].entries;
      const auto& B = sc.partition[p][k + 2].entries;
      if (A.size() == 1 && B.size() == 1) uf.unite(varOf(A[0]), varOf(B[0]));
    }
  if (as.symmetry.enabled) {
    for (int p = 0; p < np; ++p) {
      int q = as.symmetry.mirrorOf[p];
      for (int k = 0; k < 4; ++k) {
        const auto& A = sc.partition[p][k].entries;
        const auto& B = sc.partition[q][mirroredSide(k)].entries;
        if (A.size() != B.size())
          return Status::internal("tessellation: mirror images have differently split sides");
        for (size_t e = 0; e < A.size(); ++e) uf.unite(varOf(A[e]), varOf(B[B.size() - 1 - e]));
      }
    }
  }
  std::vector<int> groupOfVar(nc + nb, -1);
  int G = 0;
  for (int v = 0; v < nc + nb; ++v) {
    int r = uf.find(v);
    if (groupOfVar[r] < 0) groupOfVar[r] = G++;
    groupOfVar[v] = groupOfVar[r];
  }
  // Targets: sum of lengths over n_e l*.
  Eigen::VectorXd sumLen = Eigen::VectorXd::Zero(G), ne = Eigen::VectorXd::Zero(G);
  sc.group.resize(np);
  sc.count.resize(np);
  for (int p = 0; p < np; ++p)
    for (int k = 0; k < 4; ++k) {
      for (const auto& e : sc.partition[p][k].entries) {
        int g = groupOfVar[varOf(e)];
        sc.group[p][k].push_back(g);
        sumLen[g] += pieceLength(as.patches[p], k, e.t0, e.t1, options.lengthSamples);
        ne[g] += 1;
      }
    }
  Eigen::VectorXd target(G);
  for (int g = 0; g < G; ++g) target[g] = sumLen[g] / (ne[g] * options.edgeLength);
  // Constraints from opposite sides split differently.
  std::vector<Eigen::VectorXd> rows;
  for (int p = 0; p < np; ++p)
    for (int k = 0; k < 2; ++k) {
      const auto& A = sc.group[p][k];
      const auto& B = sc.group[p][k + 2];
      if (A.size() == 1 && B.size() == 1) continue;
      Eigen::VectorXd r = Eigen::VectorXd::Zero(G);
      for (int g : A) r[g] += 1;
      for (int g : B) r[g] -= 1;
      if (r.cwiseAbs().maxCoeff() > 0) rows.push_back(r);
    }
  Eigen::MatrixXd C(static_cast<Eigen::Index>(rows.size()), G);
  for (size_t i = 0; i < rows.size(); ++i)
    C.row(static_cast<Eigen::Index>(i)) = rows[i].transpose();
  auto x = solveCounts(C, target, ne);
  if (!x) return x.status();
  sc.groupCount = x.value();
  sc.groupTarget.assign(target.data(), target.data() + G);
  sc.nu.resize(np);
  sc.nv.resize(np);
  for (int p = 0; p < np; ++p) {
    std::array<int, 4> total{};
    for (int k = 0; k < 4; ++k) {
      for (int g : sc.group[p][k]) {
        sc.count[p][k].push_back(sc.groupCount[g]);
        total[k] += sc.groupCount[g];
      }
    }
    ROTPATCH_ASSERT(total[0] == total[2] && total[1] == total[3],
                    "opposite sides of a patch must have the same count");
    sc.nu[p] = total[0];
    sc.nv[p] = total[1];
  }
  return sc;
}

std::vector<PatchGrid> tessellate(const PatchAssembly& as, const SideCounts& counts) {
  std::vector<PatchGrid> grids(as.numPatches());
  for (int p = 0; p < as.numPatches(); ++p) {
    PatchGrid& g = grids[p];
    g.nu = counts.nu[p];
    g.nv = counts.nv[p];
    g.v.resize(g.nv + 1);
    for (int j = 0; j <= g.nv; ++j) g.v[j] = static_cast<double>(j) / g.nv;
    g.points = as.patches[p].grid(g.nu, g.v);
  }
  return grids;
}

namespace {

// The v in [lo, hi] of the point of the profile side (u fixed) closest to x (golden section).
double closestRowParameter(const RotationalPatch& patch, double u, const Vec3& x, double lo,
                           double hi) {
  return goldenSectionMinimum([&](double v) { return (patch.point(u, v) - x).squaredNorm(); }, lo,
                              hi, kRowGoldenSteps, kRowGoldenWidth);
}

}  // namespace

bool alignRows(const PatchAssembly& as, const SideCounts& counts, std::vector<PatchGrid>& grids,
               int rounds) {
  bool moved = false;
  // Counterparts this close (normalised units) already coincide: their row does not move.
  const double kClosedSeam = 1e-11;
  const int np = as.numPatches();
  const int nc = static_cast<int>(as.contacts.size());
  const auto where = counts.contactEntries(nc);
  for (int round = 0; round < rounds; ++round) {
    // Per patch and row: the summed wanted displacement of v and the number of wishes.
    std::vector<std::vector<double>> want(np), wishes(np);
    std::vector<std::vector<char>> pinned(np);
    for (int p = 0; p < np; ++p) {
      want[p].assign(grids[p].nv + 1, 0.0);
      wishes[p].assign(grids[p].nv + 1, 0.0);
      pinned[p].assign(grids[p].nv + 1, 0);
    }
    double largest = 0.0;
    for (int c = 0; c < nc; ++c) {
      const SideContact& ct = as.contacts[c];
      const int n = counts.count[where[c][0][0]][where[c][0][1]][where[c][0][2]];
      for (int end = 0; end < 2; ++end) {
        const auto [p, k, e] = where[c][end];
        if (isArcSide(k)) continue;
        const auto [q, kq, eq] = where[c][1 - end];
        const SidePiece& mine = end == 0 ? ct.a : ct.b;
        const SidePiece& other = end == 0 ? ct.b : ct.a;
        const int sp = counts.entryStart(p, k, e), sq = counts.entryStart(q, kq, eq);
        const PatchGrid& g = grids[p];
        const double u = k == 1 ? 1.0 : 0.0;
        for (int m = 0; m <= n; ++m) {
          const int ip = mine.t0 <= mine.t1 ? sp + m : sp + n - m;
          const int iq = other.t0 <= other.t1 ? sq + m : sq + n - m;
          const int j = k == 1 ? ip : g.nv - ip;
          if (j == 0 || j == g.nv) continue;
          const Vec3 x = grids[q].points.row(grids[q].sideIndex(kq, iq)).transpose();
          const Vec3 here = g.points.row(g.sideIndex(k, ip)).transpose();
          if ((x - here).norm() < kClosedSeam) {
            pinned[p][j] = 1;  // a closed seam stays closed
            continue;
          }
          const double v = closestRowParameter(as.patches[p], u, x, g.v[j - 1], g.v[j + 1]);
          want[p][j] += v - g.v[j];
          wishes[p][j] += 1;
          largest = std::max(largest, std::abs(v - g.v[j]));
        }
      }
    }
    if (largest < 1e-12) break;
    for (int p = 0; p < np; ++p) {
      PatchGrid& g = grids[p];
      // Wanted displacement per row; rows without wishes interpolate linearly (0 at the ends).
      std::vector<double> d(g.nv + 1, 0.0);
      std::vector<int> known{0};
      for (int j = 1; j < g.nv; ++j)
        if (pinned[p][j] || wishes[p][j] > 0) {
          d[j] = pinned[p][j] ? 0.0 : kRowPullShare * want[p][j] / wishes[p][j];
          known.push_back(j);
        }
      known.push_back(g.nv);
      for (size_t a = 0; a + 1 < known.size(); ++a)
        for (int j = known[a] + 1; j < known[a + 1]; ++j) {
          const double f = static_cast<double>(j - known[a]) / (known[a + 1] - known[a]);
          d[j] = (1 - f) * d[known[a]] + f * d[known[a + 1]];
        }
      const double minGap = 1 / kMaxRowSpacingFactor / g.nv, maxGap = kMaxRowSpacingFactor / g.nv;
      for (double scale = 1.0; scale > kMinRowShiftScale; scale *= 0.5) {
        std::vector<double> v(g.v);
        for (int j = 1; j < g.nv; ++j) v[j] += scale * d[j];
        bool ok = true;
        for (int j = 0; j < g.nv && ok; ++j)
          ok = v[j + 1] - v[j] >= minGap && v[j + 1] - v[j] <= maxGap;
        if (ok) {
          moved |= v != g.v;
          g.v = v;
          break;
        }
      }
    }
    if (as.symmetry.enabled)
      for (int p = 0; p < np; ++p) {
        const int q = as.symmetry.mirrorOf[p];
        if (q > p && grids[q].nv == grids[p].nv)
          for (int j = 0; j <= grids[p].nv; ++j)
            grids[p].v[j] = grids[q].v[j] = 0.5 * (grids[p].v[j] + grids[q].v[j]);
      }
    for (int p = 0; p < np; ++p) grids[p].points = as.patches[p].grid(grids[p].nu, grids[p].v);
  }
  return moved;
}

void alignJunctionsToCounts(PatchAssembly& as, const SideCounts& counts) {
  for (int p = 0; p < as.numPatches(); ++p)
    for (int k = 0; k < 4; ++k) {
      const auto& entries = counts.partition[p][k].entries;
      if (entries.size() < 2) continue;
      const int n = isArcSide(k) ? counts.nu[p] : counts.nv[p];
      int start = 0;
      for (size_t e = 0; e < entries.size(); ++e) {
        const int c = counts.count[p][k][e];
        const double t0 = static_cast<double>(start) / n, t1 = static_cast<double>(start + c) / n;
        SidePiece* piece = entries[e].contact >= 0
                               ? (entries[e].end == 0 ? &as.contacts[entries[e].contact].a
                                                      : &as.contacts[entries[e].contact].b)
                               : &as.boundary[entries[e].boundary];
        if (piece->t0 <= piece->t1) {
          piece->t0 = t0;
          piece->t1 = t1;
        } else {
          piece->t0 = t1;
          piece->t1 = t0;
        }
        start += c;
      }
    }
}

std::vector<int> foldedPatches(const std::vector<PatchGrid>& grids) {
  std::vector<int> out;
  for (size_t p = 0; p < grids.size(); ++p) {
    const PatchGrid& g = grids[p];
    auto at = [&](int i, int j) -> Vec3 { return g.points.row(g.index(i, j)).transpose(); };
    auto normal = [&](int i, int j) -> Vec3 {
      return (at(i + 1, j + 1) - at(i, j)).cross(at(i, j + 1) - at(i + 1, j));
    };
    bool folded = false;
    for (int i = 0; i < g.nu && !folded; ++i)
      for (int j = 0; j + 1 < g.nv && !folded; ++j) folded = normal(i, j).dot(normal(i, j + 1)) < 0;
    if (folded) out.push_back(static_cast<int>(p));
  }
  return out;
}

}  // namespace rotpatch::geometry
