#include "geometry/segmentation/cross_field.h"

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <complex>

namespace rotpatch::geometry {

namespace {

using Complex = std::complex<double>;

// Normalised constraint weights are divided by this percentile of the weights and clipped at 1
// (CrossFieldOptions::normalizeWeights): the top tenth all count fully.
constexpr double kWeightScalePercentile = 0.9;
// The Tikhonov term that keeps faces of unconstrained components solvable, relative to the
// alignment weight per unit of mean face area: far below any constraint.
constexpr double kTikhonovWeight = 1e-10;

double angleIn(const FaceFrames& fr, int f, const Vec3& t) {
  return std::atan2(t.dot(fr.e2.row(f)), t.dot(fr.e1.row(f)));
}

// Reduces an angle to (-pi/4, pi/4] (the 4-RoSy matching).
double reduceQuarter(double a) {
  const double q = M_PI / 2;
  a = std::fmod(a, q);
  if (a > q / 2) a -= q;
  if (a <= -q / 2) a += q;
  return a;
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  size_t k = static_cast<size_t>(std::clamp(p, 0.0, 1.0) * (v.size() - 1));
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[k];
}

}  // namespace

FaceFrames faceFrames(const TriMesh& mesh) {
  const int F = static_cast<int>(mesh.n_faces());
  FaceFrames fr;
  fr.e1.resize(F, 3);
  fr.e2.resize(F, 3);
  fr.n.resize(F, 3);
  for (auto f : mesh.faces()) {
    auto h = mesh.halfedge_handle(f);
    Vec3 a = toEigen(mesh.point(mesh.from_vertex_handle(h)));
    Vec3 b = toEigen(mesh.point(mesh.to_vertex_handle(h)));
    Vec3 c = toEigen(mesh.point(mesh.to_vertex_handle(mesh.next_halfedge_handle(h))));
    Vec3 n = (b - a).cross(c - a);
    Vec3 e1 = b - a;
    double ln = n.norm(), le = e1.norm();
    n = ln > 0 ? Vec3(n / ln) : Vec3::UnitZ();
    e1 = le > 0 ? Vec3(e1 / le) : Vec3::UnitX();
    fr.n.row(f.idx()) = n.transpose();
    fr.e1.row(f.idx()) = e1.transpose();
    fr.e2.row(f.idx()) = n.cross(e1).transpose();
  }
  return fr;
}

namespace {

// Per face: the centroid and the area of the triangle; their sum in totalArea.
void centroidsAndAreas(const TriMesh& mesh, std::vector<Vec3>& centroid, std::vector<double>& area,
                       double& totalArea) {
  for (auto f : mesh.faces()) {
    Vec3 c = Vec3::Zero();
    std::array<Vec3, 3> p;
    int k = 0;
    for (auto v : mesh.fv_range(f)) p[k++] = toEigen(mesh.point(v));
    c = (p[0] + p[1] + p[2]) / 3.0;
    centroid[f.idx()] = c;
    area[f.idx()] = 0.5 * (p[1] - p[0]).cross(p[2] - p[0]).norm();
    totalArea += area[f.idx()];
  }
}

// What the field is aligned to, per face, as crosses u = exp(4 i theta) in the face frame.
struct FaceTargets {
  std::vector<Complex> boundaryTarget;  // unit; the face's boundary edges' directions
  std::vector<char> isBoundaryFace;     // the face has a boundary target
  std::vector<Complex> softTarget;      // weighted sum of the soft constraints' crosses
  std::vector<double> softWeight;       // sum of their weights
};

// Boundary targets (Section 3.2: the field aligns with the boundary edges): per face the sum of
// (edge direction)^4 over its boundary edges, normalised; faces where it vanishes get none.
void boundaryTargets(const TriMesh& mesh, const FaceFrames& fr, FaceTargets& tg) {
  const int F = static_cast<int>(mesh.n_faces());
  std::vector<Complex>& boundaryTarget = tg.boundaryTarget;
  std::vector<char>& isBoundaryFace = tg.isBoundaryFace;
  boundaryTarget.assign(F, Complex(0, 0));
  isBoundaryFace.assign(F, 0);
  for (auto h : mesh.halfedges()) {
    if (!mesh.is_boundary(h)) continue;
    auto f = mesh.face_handle(mesh.opposite_halfedge_handle(h));
    Vec3 t = toEigen(mesh.point(mesh.to_vertex_handle(h)) - mesh.point(mesh.from_vertex_handle(h)));
    double th = angleIn(fr, f.idx(), t);
    boundaryTarget[f.idx()] += std::polar(t.norm(), 4 * th);
    isBoundaryFace[f.idx()] = 1;
  }
  for (int f = 0; f < F; ++f) {
    if (!isBoundaryFace[f]) continue;
    double m = std::abs(boundaryTarget[f]);
    if (m < 1e-12) {
      isBoundaryFace[f] = 0;  // two boundary edges at 45 degrees: no preferred cross
      continue;
    }
    boundaryTarget[f] /= m;
  }
}

// Soft constraints (Section 3.2: the weighted directions): per face the sum of the weighted
// crosses of its constraints, weights scaled by area and normalised to their 90th percentile
// when asked; boundary faces join them unless options.hardBoundary. Fails if a constraint names
// a face out of range.
Status softTargets(const FaceFrames& fr, const std::vector<FieldConstraint>& constraints,
                   const std::vector<double>& area, const CrossFieldOptions& options,
                   FaceTargets& tg) {
  const int F = static_cast<int>(area.size());
  std::vector<double> cw;
  for (const auto& c : constraints) {
    if (c.face < 0 || c.face >= F)
      return Status::invalidInput("cross-field: constraint on face " + std::to_string(c.face) +
                                  " of " + std::to_string(F));
    if (c.weight > 0 && std::isfinite(c.weight)) cw.push_back(c.weight);
  }
  double wScale = 1.0;
  if (options.normalizeWeights && !cw.empty()) {
    wScale = percentile(cw, kWeightScalePercentile);
    if (!(wScale > 0)) wScale = *std::max_element(cw.begin(), cw.end());
  }
  const int C = std::max<int>(1, static_cast<int>(cw.size()));
  std::vector<Complex>& softTarget = tg.softTarget;
  std::vector<double>& softWeight = tg.softWeight;
  softTarget.assign(F, Complex(0, 0));
  softWeight.assign(F, 0.0);
  for (const auto& c : constraints) {
    if (!(c.weight > 0) || !std::isfinite(c.weight)) continue;
    Vec3 n = fr.n.row(c.face);
    Vec3 t = c.direction - c.direction.dot(n) * n;
    if (t.norm() < 1e-9) continue;
    double w = c.weight / wScale;
    if (options.normalizeWeights) w = std::min(w, 1.0);
    w *= options.alignmentWeight * area[c.face] * (static_cast<double>(F) / C);
    double th = angleIn(fr, c.face, t);
    softTarget[c.face] += w * std::polar(1.0, 4 * th);
    softWeight[c.face] += w;
  }
  if (!options.hardBoundary) {
    // Boundary faces as strong soft constraints (relative to a normalised weight of 1).
    for (int f = 0; f < F; ++f) {
      if (!tg.isBoundaryFace[f]) continue;
      double w =
          options.boundaryWeight * options.alignmentWeight * area[f] * (static_cast<double>(F) / C);
      softTarget[f] += w * tg.boundaryTarget[f];
      softWeight[f] += w;
    }
  }
  return Status::ok();
}

// Cross-field smoothing (Section 3.2, after Diamanti et al. 2014): minimises, over the free
// faces' u (var[f] >= 0, two reals each), the sum over interior edges of w |u_g - r u_f|^2
// (w = edge length / centroid distance, r the frame change) plus the soft terms and a tiny
// Tikhonov term; writes the solution into u.
Status solveSmoothing(const TriMesh& mesh, const FaceFrames& fr, const std::vector<Vec3>& centroid,
                      double totalArea, const FaceTargets& tg, const std::vector<int>& var,
                      int nFree, const CrossFieldOptions& options, std::vector<Complex>& u) {
  const int F = static_cast<int>(mesh.n_faces());
  std::vector<Eigen::Triplet<double>> T;
  T.reserve(static_cast<size_t>(nFree) * 16);
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(2 * nFree);
  auto addBlock = [&](int i, int j, const Eigen::Matrix2d& B) {
    for (int a = 0; a < 2; ++a)
      for (int b = 0; b < 2; ++b)
        if (B(a, b) != 0) T.emplace_back(2 * i + a, 2 * j + b, B(a, b));
  };
  for (auto e : mesh.edges()) {
    if (mesh.is_boundary(e)) continue;
    auto h = mesh.halfedge_handle(e, 0);
    int f = mesh.face_handle(h).idx(), g = mesh.opposite_face_handle(h).idx();
    Vec3 E = toEigen(mesh.point(mesh.to_vertex_handle(h)) - mesh.point(mesh.from_vertex_handle(h)));
    double d = (centroid[f] - centroid[g]).norm();
    double w = d > 0 ? E.norm() / d : 1.0;
    // u_g ~ r u_f with r = exp(4 i (theta_g - theta_f)).
    Complex r = std::polar(1.0, 4 * (angleIn(fr, g, E) - angleIn(fr, f, E)));
    Eigen::Matrix2d R;
    R << r.real(), -r.imag(), r.imag(), r.real();
    const Eigen::Matrix2d I = Eigen::Matrix2d::Identity();
    // w |x_g - R x_f|^2
    int vf = var[f], vg = var[g];
    if (vf >= 0) addBlock(vf, vf, w * I);
    if (vg >= 0) addBlock(vg, vg, w * I);
    if (vf >= 0 && vg >= 0) {
      addBlock(vf, vg, -w * R.transpose());
      addBlock(vg, vf, -w * R);
    } else if (vf >= 0) {
      Eigen::Vector2d xg(u[g].real(), u[g].imag());
      rhs.segment<2>(2 * vf) += w * R.transpose() * xg;
    } else if (vg >= 0) {
      Eigen::Vector2d xf(u[f].real(), u[f].imag());
      rhs.segment<2>(2 * vg) += w * R * xf;
    }
  }
  for (int f = 0; f < F; ++f) {
    if (var[f] < 0 || tg.softWeight[f] <= 0) continue;
    addBlock(var[f], var[f], tg.softWeight[f] * Eigen::Matrix2d::Identity());
    rhs(2 * var[f]) += tg.softTarget[f].real();
    rhs(2 * var[f] + 1) += tg.softTarget[f].imag();
  }
  // A tiny Tikhonov term keeps faces in components without any constraint solvable.
  const double reg = kTikhonovWeight * options.alignmentWeight * totalArea / F;
  for (int i = 0; i < 2 * nFree; ++i) T.emplace_back(i, i, reg);
  Eigen::SparseMatrix<double> A(2 * nFree, 2 * nFree);
  A.setFromTriplets(T.begin(), T.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(A);
  if (solver.info() != Eigen::Success)
    return Status::notConverged("cross-field: the smoothing system could not be factorised");
  Eigen::VectorXd x = solver.solve(rhs);
  if (solver.info() != Eigen::Success || !x.allFinite())
    return Status::notConverged("cross-field: the smoothing system could not be solved");
  for (int f = 0; f < F; ++f)
    if (var[f] >= 0) u[f] = Complex(x(2 * var[f]), x(2 * var[f] + 1));
  return Status::ok();
}

// The field of the crosses u: per face the representative direction at arg(u) / 4 in the face
// frame, |u| as magnitude, and the singularities.
CrossField fieldFromCrosses(const TriMesh& mesh, const FaceFrames& fr,
                            const std::vector<Complex>& u) {
  const int F = static_cast<int>(mesh.n_faces());
  CrossField field;
  field.direction.resize(F, 3);
  field.normal = fr.n;
  field.magnitude.resize(F);
  for (int f = 0; f < F; ++f) {
    double phi = std::arg(u[f]) / 4;
    field.direction.row(f) = std::cos(phi) * fr.e1.row(f) + std::sin(phi) * fr.e2.row(f);
    field.magnitude(f) = std::abs(u[f]);
  }
  field.singularities = findSingularities(mesh, field);
  return field;
}

}  // namespace

Result<CrossField> computeCrossField(const TriMesh& mesh,
                                     const std::vector<FieldConstraint>& constraints,
                                     const CrossFieldOptions& options) {
  const int F = static_cast<int>(mesh.n_faces());
  if (F == 0) return Status::invalidInput("cross-field: the mesh has no faces");
  const FaceFrames fr = faceFrames(mesh);
  std::vector<Vec3> centroid(F);
  std::vector<double> area(F);
  double totalArea = 0;
  centroidsAndAreas(mesh, centroid, area, totalArea);

  // Boundary targets, then the soft constraints.
  FaceTargets tg;
  boundaryTargets(mesh, fr, tg);
  ROTPATCH_RETURN_IF_ERROR(softTargets(fr, constraints, area, options, tg));
  bool anyHard = false;
  if (options.hardBoundary)
    for (int f = 0; f < F; ++f) anyHard = anyHard || tg.isBoundaryFace[f];
  bool anySoft =
      std::any_of(tg.softWeight.begin(), tg.softWeight.end(), [](double w) { return w > 0; });
  if (!anyHard && !anySoft)
    return Status::invalidInput(
        "cross-field: nothing to align the field to (no boundary and no weighted direction)");

  // Unknowns: the free faces, two reals each.
  std::vector<int> var(F, -1);
  int nFree = 0;
  for (int f = 0; f < F; ++f)
    if (!(options.hardBoundary && tg.isBoundaryFace[f])) var[f] = nFree++;
  std::vector<Complex> u(F, Complex(0, 0));
  for (int f = 0; f < F; ++f)
    if (var[f] < 0) u[f] = tg.boundaryTarget[f];

  if (nFree > 0)
    ROTPATCH_RETURN_IF_ERROR(
        solveSmoothing(mesh, fr, centroid, totalArea, tg, var, nFree, options, u));
  return fieldFromCrosses(mesh, fr, u);
}

std::vector<int> vertexIndices(const TriMesh& mesh, const CrossField& field) {
  std::vector<int> index(mesh.n_vertices(), 0);
  auto fieldAngleTo = [&](int f, const Vec3& t) {
    // Angle of the field's representative relative to the tangent t, in face f.
    Vec3 n = field.normal.row(f), d = field.direction.row(f);
    Vec3 tt = t - t.dot(n) * n;
    return std::atan2(tt.cross(d).dot(n), tt.dot(d));
  };
  for (auto v : mesh.vertices()) {
    if (mesh.is_boundary(v)) continue;
    const Vec3 pv = toEigen(mesh.point(v));
    std::vector<OpenMesh::SmartHalfedgeHandle> out;
    auto h0 = mesh.halfedge_handle(v);
    auto h = h0;
    do {  // counter-clockwise: the next outgoing halfedge is opposite(prev(h))
      out.push_back(make_smart(h, mesh));
      h = mesh.opposite_halfedge_handle(mesh.prev_halfedge_handle(h));
    } while (h != h0 && out.size() <= mesh.valence(v) + 1);
    const int k = static_cast<int>(out.size());
    double sumDelta = 0, sumBeta = 0;
    for (int i = 0; i < k; ++i) {
      auto hi = out[i], hj = out[(i + 1) % k];
      int fi = mesh.face_handle(hi).idx(), fj = mesh.face_handle(hj).idx();
      Vec3 ei = toEigen(mesh.point(mesh.to_vertex_handle(hi))) - pv;
      Vec3 ej = toEigen(mesh.point(mesh.to_vertex_handle(hj))) - pv;
      double beta = std::acos(std::clamp(ei.normalized().dot(ej.normalized()), -1.0, 1.0));
      sumBeta += beta;
      // Field relative to e_j seen in f_i, then in f_j.
      double ai = fieldAngleTo(fi, ej);
      double aj = fieldAngleTo(fj, ej);
      sumDelta += reduceQuarter(aj - ai);
    }
    double K = 2 * M_PI - sumBeta;
    index[v.idx()] = static_cast<int>(std::lround((sumDelta + K) / (M_PI / 2)));
  }
  return index;
}

std::vector<Singularity> findSingularities(const TriMesh& mesh, const CrossField& field) {
  std::vector<int> idx = vertexIndices(mesh, field);
  std::vector<Singularity> out;
  for (auto v : mesh.vertices()) {
    if (idx[v.idx()] == 0) continue;
    Singularity s;
    s.vertex = v.idx();
    s.index = idx[v.idx()];
    s.position = toEigen(mesh.point(v));
    s.face = mesh.face_handle(mesh.halfedge_handle(v)).idx();
    out.push_back(s);
  }
  return out;
}

Eigen::Matrix<double, Eigen::Dynamic, 6> fieldSegments(const TriMesh& mesh, const CrossField& field,
                                                       double halfLength) {
  const int F = static_cast<int>(mesh.n_faces());
  Eigen::Matrix<double, Eigen::Dynamic, 6> S(2 * F, 6);
  for (auto f : mesh.faces()) {
    Vec3 c = Vec3::Zero();
    for (auto v : mesh.fv_range(f)) c += toEigen(mesh.point(v)) / 3.0;
    Vec3 d = field.direction.row(f.idx());
    Vec3 d2 = Vec3(field.normal.row(f.idx())).cross(d);
    S.row(2 * f.idx()) << (c - halfLength * d).transpose(), (c + halfLength * d).transpose();
    S.row(2 * f.idx() + 1) << (c - halfLength * d2).transpose(), (c + halfLength * d2).transpose();
  }
  return S;
}

}  // namespace rotpatch::geometry
