#include "geometry/optimisation/seam_snapping.h"

#include <cmath>
#include <deque>

#include "geometry/optimisation/global_optimization.h"

namespace rotpatch::geometry {

namespace {

// Samples per contact of the gap that decides whether a seam is snapped.
constexpr int kSnapGapSamples = 32;

bool wholeProfile(const SidePiece& p) {
  if (isArcSide(p.side)) return false;
  return std::min(p.t0, p.t1) == 0.0 && std::max(p.t0, p.t1) == 1.0;
}

// v of the profile at side parameter t of a profile side.
double profileV(int side, double t) { return side == 1 ? t : 1.0 - t; }

double contactGap(const PatchAssembly& as, const SideContact& c) {
  double g = 0.0;
  for (int j = 0; j <= kSnapGapSamples; ++j) {
    double s = static_cast<double>(j) / kSnapGapSamples;
    g = std::max(g, (sidePoint(as.patches[c.a.patch], c.a.side, c.a.at(s)) -
                     sidePoint(as.patches[c.b.patch], c.b.side, c.b.at(s)))
                        .norm());
  }
  return g;
}

// Makes patch `dst`'s side `dstPiece` the exact image of patch `src`'s side `srcPiece`.
void snapOnto(PatchAssembly& as, const SidePiece& srcPiece, const SidePiece& dstPiece) {
  const RotationalPatch& A = as.patches[srcPiece.patch];
  RotationalPatch& B = as.patches[dstPiece.patch];
  const double uA = srcPiece.side == 1 ? 1.0 : 0.0, uB = dstPiece.side == 1 ? 1.0 : 0.0;
  const Mat3 RA = rotationAbout(A.axisDir, A.angle(uA));
  const Mat3 RB = rotationAbout(B.axisDir, B.angle(uB));
  const bool reversed =
      profileV(srcPiece.side, srcPiece.at(0)) != profileV(dstPiece.side, dstPiece.at(0));
  const MatX3& P = A.profile.controlPoints();
  const int m = static_cast<int>(P.rows());
  MatX3 Q(m, 3);
  for (int i = 0; i < m; ++i) {
    Vec3 x = A.axisPoint + RA * (P.row(i).transpose() - A.axisPoint);
    Vec3 y = B.axisPoint + RB.transpose() * (x - B.axisPoint);
    Q.row(reversed ? m - 1 - i : i) = y.transpose();
  }
  B.profile = CubicBSpline(Q);
}

}  // namespace

SeamSnapReport snapProfileSeams(PatchAssembly& as, double tolerance) {
  SeamSnapReport rep;
  const int np = as.numPatches();
  auto isPrimary = [&](int p) { return !as.symmetry.enabled || as.symmetry.primary[p]; };
  std::vector<std::vector<int>> adj(np);
  for (size_t c = 0; c < as.contacts.size(); ++c) {
    const SideContact& ct = as.contacts[c];
    if (!wholeProfile(ct.a) || !wholeProfile(ct.b) || ct.a.patch == ct.b.patch) continue;
    if (!isPrimary(ct.a.patch) || !isPrimary(ct.b.patch)) continue;
    if (as.patches[ct.a.patch].profile.numControlPoints() !=
        as.patches[ct.b.patch].profile.numControlPoints())
      continue;
    ++rep.candidates;
    adj[ct.a.patch].push_back(static_cast<int>(c));
    adj[ct.b.patch].push_back(static_cast<int>(c));
  }
  std::vector<bool> fixed(np, false);
  for (int root = 0; root < np; ++root) {
    if (fixed[root] || adj[root].empty()) continue;
    fixed[root] = true;
    std::deque<int> queue{root};
    while (!queue.empty()) {
      int p = queue.front();
      queue.pop_front();
      for (int c : adj[p]) {
        const SideContact& ct = as.contacts[c];
        const bool pIsA = ct.a.patch == p;
        const SidePiece& src = pIsA ? ct.a : ct.b;
        const SidePiece& dst = pIsA ? ct.b : ct.a;
        if (fixed[dst.patch]) continue;
        const double gap = contactGap(as, ct);
        if (gap > tolerance) continue;
        snapOnto(as, src, dst);
        fixed[dst.patch] = true;
        ++rep.snapped;
        rep.largestSnappedGap = std::max(rep.largestSnappedGap, gap);
        queue.push_back(dst.patch);
      }
    }
  }
  applySymmetry(as);
  return rep;
}

}  // namespace rotpatch::geometry
