#include "geometry/laplacian_smoothing.h"

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseLU>

namespace rotpatch {

Vec3 umbrella(const std::vector<std::vector<int>>& neighbours, const MatX3& X, int v) {
  const auto& nb = neighbours[v];
  if (nb.empty()) return Vec3::Zero();
  Vec3 m = Vec3::Zero();
  for (int w : nb) m += X.row(w).transpose();
  return m / static_cast<double>(nb.size()) - X.row(v).transpose();
}

Status smoothThirdOrder(const std::vector<std::vector<int>>& neighbours,
                        const std::vector<bool>& free, MatX3& X) {
  using SpMat = Eigen::SparseMatrix<double>;
  const int n = static_cast<int>(X.rows());
  ROTPATCH_ASSERT(static_cast<int>(neighbours.size()) == n && static_cast<int>(free.size()) == n,
                  "one neighbour list and one flag per vertex");
  std::vector<int> freeIndex(n, -1);
  int nf = 0;
  for (int v = 0; v < n; ++v)
    if (free[v]) freeIndex[v] = nf++;
  if (nf == 0) return Status::ok();
  std::vector<Eigen::Triplet<double>> trip;
  for (int v = 0; v < n; ++v) {
    const auto& nb = neighbours[v];
    if (nb.empty()) continue;
    trip.emplace_back(v, v, -1.0);
    for (int w : nb) trip.emplace_back(v, w, 1.0 / static_cast<double>(nb.size()));
  }
  SpMat L(n, n);
  L.setFromTriplets(trip.begin(), trip.end());
  SpMat L3 = L * L * L;
  // Split L3's free rows into free and fixed columns.
  SpMat L3r = L3.transpose();  // column v holds row v of L3
  std::vector<Eigen::Triplet<double>> ta;
  Eigen::MatrixXd b = Eigen::MatrixXd::Zero(nf, 3);
  for (int v = 0; v < n; ++v) {
    if (!free[v]) continue;
    const int r = freeIndex[v];
    for (SpMat::InnerIterator it(L3r, v); it; ++it) {
      const int c = static_cast<int>(it.row());
      if (free[c]) ta.emplace_back(r, freeIndex[c], it.value());
      else b.row(r) -= it.value() * X.row(c);
    }
  }
  SpMat A(nf, nf);
  A.setFromTriplets(ta.begin(), ta.end());
  A.makeCompressed();
  Eigen::MatrixXd sol;
  bool ok = false;
  {
    Eigen::SparseLU<SpMat> lu;
    lu.compute(A);
    if (lu.info() == Eigen::Success) {
      sol = lu.solve(b);
      if (lu.info() == Eigen::Success && sol.allFinite()) {
        double res = (A * sol - b).norm();
        ok = res <= 1e-9 * (1.0 + b.norm());
      }
    }
  }
  if (!ok) {
    // Singular (a free region reaching too far along an open boundary): the least-squares
    // solution closest to the current positions.
    Eigen::MatrixXd x0(nf, 3);
    for (int v = 0; v < n; ++v)
      if (free[v]) x0.row(freeIndex[v]) = X.row(v);
    SpMat AtA = A.transpose() * A;
    double scale = 0.0;
    for (int k = 0; k < AtA.outerSize(); ++k)
      for (SpMat::InnerIterator it(AtA, k); it; ++it)
        if (it.row() == it.col()) scale = std::max(scale, it.value());
    const double mu = 1e-10 * std::max(scale, 1e-300);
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
  for (int v = 0; v < n; ++v)
    if (free[v]) X.row(v) = sol.row(freeIndex[v]);
  return Status::ok();
}

}  // namespace rotpatch
