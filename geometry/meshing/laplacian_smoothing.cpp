#include "geometry/meshing/laplacian_smoothing.h"

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseLU>
#include <algorithm>
#include <memory>

namespace rotpatch::geometry {

Vec3 umbrella(const std::vector<std::vector<int>>& neighbours, const MatX3& X, int v) {
  const auto& nb = neighbours[v];
  if (nb.empty()) return Vec3::Zero();
  Vec3 m = Vec3::Zero();
  for (int w : nb) m += X.row(w).transpose();
  return m / static_cast<double>(nb.size()) - X.row(v).transpose();
}

namespace {

using SpMat = Eigen::SparseMatrix<double>;

// Relative residual up to which the direct L^3 solve is accepted before the least-squares
// fallback.
constexpr double kSolveResidualTolerance = 1e-9;
// Regularisation of the least-squares fallback, relative to the largest diagonal of A^T A:
// enough to make it solvable, too little to move a well-posed solution.
constexpr double kFallbackRegularisation = 1e-10;

// The rows of L^3 X = 0 of the free vertices, split into free columns (A, over the free vertices
// in order) and the fixed columns' contribution (b).
struct FreeSystem {
  std::vector<int> freeIndex;
  int nf = 0;
  SpMat A;
  Eigen::MatrixXd b;
};

// Row v of L^3, expanded from v's umbrella three times: only the free vertices' rows are built,
// so a round costs in proportion to the transition region, not to the whole mesh.
class ThirdOrderRows {
 public:
  explicit ThirdOrderRows(const std::vector<std::vector<int>>& neighbours)
      : nb_(neighbours), acc_(neighbours.size(), 0.0), seen_(neighbours.size(), 0) {}

  // (column, value) pairs of row v of L^3, in no particular order.
  const std::vector<std::pair<int, double>>& row(int v) {
    cur_.assign(1, {v, 1.0});
    for (int k = 0; k < 3; ++k) {
      for (auto [w, a] : cur_) {  // (e^T L)_c = sum_w e_w L_wc
        const auto& nw = nb_[w];
        if (nw.empty()) continue;
        add(w, -a);
        const double s = a / static_cast<double>(nw.size());
        for (int c : nw) add(c, s);
      }
      cur_.clear();
      for (int c : touched_) {
        cur_.emplace_back(c, acc_[c]);
        acc_[c] = 0.0;
        seen_[c] = 0;
      }
      touched_.clear();
    }
    return cur_;
  }

 private:
  void add(int c, double a) {
    if (!seen_[c]) {
      seen_[c] = 1;
      touched_.push_back(c);
    }
    acc_[c] += a;
  }
  const std::vector<std::vector<int>>& nb_;
  std::vector<double> acc_;
  std::vector<char> seen_;
  std::vector<int> touched_;
  std::vector<std::pair<int, double>> cur_;
};

// Builds the system of the vertices `unknowns` (ascending) with `index` (size #V, -1 outside)
// as scratch: set here, reset to -1 before returning; rows as scratch for the rows of L^3.
FreeSystem freeSystem(ThirdOrderRows& rows, const std::vector<int>& unknowns,
                      std::vector<int>& index, const MatX3& X) {
  FreeSystem s;
  s.nf = static_cast<int>(unknowns.size());
  for (int r = 0; r < s.nf; ++r) index[unknowns[r]] = r;
  std::vector<Eigen::Triplet<double>> ta;
  s.b = Eigen::MatrixXd::Zero(s.nf, 3);
  for (int r = 0; r < s.nf; ++r) {
    for (auto [c, value] : rows.row(unknowns[r])) {
      if (index[c] >= 0)
        ta.emplace_back(r, index[c], value);
      else
        s.b.row(r) -= value * X.row(c);
    }
  }
  for (int v : unknowns) index[v] = -1;
  s.A = SpMat(s.nf, s.nf);
  s.A.setFromTriplets(ta.begin(), ta.end());
  s.A.makeCompressed();
  return s;
}

double largestDiagonal(const SpMat& M) {
  double scale = 0.0;
  for (int k = 0; k < M.outerSize(); ++k)
    for (SpMat::InnerIterator it(M, k); it; ++it)
      if (it.row() == it.col()) scale = std::max(scale, it.value());
  return scale;
}

// Solves the rows of L^3 X = 0 of the vertices `unknowns` (system s) into X.
Status solvePlain(const FreeSystem& s, const std::vector<int>& unknowns, MatX3& X) {
  const int nf = s.nf;
  if (nf == 0) return Status::ok();
  const SpMat& A = s.A;
  const Eigen::MatrixXd& b = s.b;
  Eigen::MatrixXd sol;
  bool ok = false;
  {
    Eigen::SparseLU<SpMat> lu;
    lu.compute(A);
    if (lu.info() == Eigen::Success) {
      sol = lu.solve(b);
      if (lu.info() == Eigen::Success && sol.allFinite()) {
        double res = (A * sol - b).norm();
        ok = res <= kSolveResidualTolerance * (1.0 + b.norm());
      }
    }
  }
  if (!ok) {
    // Singular (a free region reaching too far along an open boundary): the least-squares
    // solution closest to the current positions.
    Eigen::MatrixXd x0(nf, 3);
    for (int r = 0; r < nf; ++r) x0.row(r) = X.row(unknowns[r]);
    SpMat AtA = A.transpose() * A;
    const double mu = kFallbackRegularisation * std::max(largestDiagonal(AtA), 1e-300);
    SpMat I(nf, nf);
    I.setIdentity();
    SpMat M = AtA + mu * I;
    Eigen::SimplicialLDLT<SpMat> ldlt(M);
    if (ldlt.info() != Eigen::Success)
      return Status::notConverged("third-order smoothing: the linear system could not be solved");
    sol = ldlt.solve(A.transpose() * b + mu * x0);
    if (!sol.allFinite())
      return Status::notConverged("third-order smoothing: the linear system could not be solved");
  }
  for (int r = 0; r < nf; ++r) X.row(unknowns[r]) = sol.row(r);
  return Status::ok();
}

std::vector<int> freeList(const std::vector<bool>& free) {
  std::vector<int> list;
  for (int v = 0; v < static_cast<int>(free.size()); ++v)
    if (free[v]) list.push_back(v);
  return list;
}

}  // namespace

struct ThirdOrderSmoother::Scratch {
  explicit Scratch(const std::vector<std::vector<int>>& neighbours)
      : rows(neighbours), index(neighbours.size(), -1) {}
  ThirdOrderRows rows;
  std::vector<int> index;
};

ThirdOrderSmoother::ThirdOrderSmoother(const std::vector<std::vector<int>>& neighbours,
                                       SmoothingCloseness closeness)
    : neighbours_(neighbours),
      closeness_(std::move(closeness)),
      scratch_(std::make_unique<Scratch>(neighbours)) {}

ThirdOrderSmoother::~ThirdOrderSmoother() = default;

Status ThirdOrderSmoother::solve(const std::vector<int>& unknowns, MatX3& X) {
  const int n = static_cast<int>(X.rows());
  ROTPATCH_ASSERT(static_cast<int>(neighbours_.size()) == n, "one neighbour list per vertex");
  ROTPATCH_ASSERT(std::is_sorted(unknowns.begin(), unknowns.end()) &&
                      std::adjacent_find(unknowns.begin(), unknowns.end()) == unknowns.end() &&
                      (unknowns.empty() || (unknowns.front() >= 0 && unknowns.back() < n)),
                  "the unknowns are distinct vertices in ascending order");
  const FreeSystem s = freeSystem(scratch_->rows, unknowns, scratch_->index, X);
  if (s.nf == 0) return Status::ok();
  const SmoothingCloseness& closeness = closeness_;
  if (!(closeness.lambda > 0) || !closeness.closest || closeness.rounds < 1)
    return solvePlain(s, unknowns, X);
  // The plain solution x0 first (accurate: LU on L^3 itself), then the displacement d from it:
  // min |A d|^2 + lambda |x0 + d - c|^2, i.e. (A^T A + lambda I) d = lambda (c - x0), whose
  // right-hand side is as small as the pull, so the squared condition of the normal equations
  // costs no accuracy where the design and the plain fill agree.
  // b depends on the fixed vertices only, so the plain solve leaves the system as it is.
  ROTPATCH_RETURN_IF_ERROR(solvePlain(s, unknowns, X));
  const bool pullBoundary =
      !closeness.onBoundary.empty() && closeness.closestOnBoundary && closeness.boundaryLambda > 0;
  auto onBoundary = [&](int v) { return pullBoundary && closeness.onBoundary[v] != 0; };
  Eigen::VectorXd lambda(s.nf);
  for (int r = 0; r < s.nf; ++r)
    lambda[r] = onBoundary(unknowns[r]) ? closeness.boundaryLambda : closeness.lambda;
  SpMat W(s.nf, s.nf);
  {
    std::vector<Eigen::Triplet<double>> diag;
    for (int i = 0; i < s.nf; ++i) diag.emplace_back(i, i, lambda[i]);
    W.setFromTriplets(diag.begin(), diag.end());
  }
  SpMat M = SpMat(s.A.transpose() * s.A) + W;
  Eigen::SimplicialLDLT<SpMat> ldlt(M);
  if (ldlt.info() != Eigen::Success)
    return Status::notConverged("third-order smoothing: the linear system could not be solved");
  Eigen::MatrixXd x0(s.nf, 3), c(s.nf, 3);
  for (int r = 0; r < s.nf; ++r) x0.row(r) = X.row(unknowns[r]);
  for (int round = 0; round < closeness.rounds; ++round) {
    for (int r = 0; r < s.nf; ++r) {
      const int v = unknowns[r];
      c.row(r) =
          (onBoundary(v) ? closeness.closestOnBoundary : closeness.closest)(X.row(v).transpose())
              .transpose();
    }
    const Eigen::MatrixXd d = ldlt.solve(lambda.asDiagonal() * (c - x0));
    if (ldlt.info() != Eigen::Success || !d.allFinite())
      return Status::notConverged("third-order smoothing: the linear system could not be solved");
    for (int r = 0; r < s.nf; ++r) X.row(unknowns[r]) = x0.row(r) + d.row(r);
  }
  return Status::ok();
}

Status smoothThirdOrder(const std::vector<std::vector<int>>& neighbours,
                        const std::vector<bool>& free, MatX3& X) {
  return smoothThirdOrder(neighbours, free, X, SmoothingCloseness{});
}

Status smoothThirdOrder(const std::vector<std::vector<int>>& neighbours,
                        const std::vector<bool>& free, MatX3& X,
                        const SmoothingCloseness& closeness) {
  const int n = static_cast<int>(X.rows());
  ROTPATCH_ASSERT(static_cast<int>(neighbours.size()) == n && static_cast<int>(free.size()) == n,
                  "one neighbour list and one flag per vertex");
  ThirdOrderSmoother smoother(neighbours, closeness);
  return smoother.solve(freeList(free), X);
}

}  // namespace rotpatch::geometry
