#include "plant/settle.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

namespace pgbench {

namespace {

using Mat = Eigen::MatrixXd;

// P with M' P M - P = -Q, from the Kronecker form (M' (x) M' - I) vec P = -vec Q (column-major
// vec: vec(A X B) = (B' (x) A) vec X); symmetrised
Mat lyapunov(const Mat& m, const Mat& q) {
  const Eigen::Index d = m.rows(), n = d * d;
  Mat k(n, n);
  for (Eigen::Index j = 0; j < d; ++j)
    for (Eigen::Index i = 0; i < d; ++i)
      for (Eigen::Index l = 0; l < d; ++l)
        for (Eigen::Index c = 0; c < d; ++c) k(i + j * d, c + l * d) = m(l, j) * m(c, i);
  k -= Mat::Identity(n, n);
  Eigen::VectorXd rhs = -Eigen::Map<const Eigen::VectorXd>(q.data(), n);
  const Eigen::VectorXd p = k.partialPivLu().solve(rhs);
  Mat out = Eigen::Map<const Mat>(p.data(), d, d);
  return 0.5 * (out + out.transpose());
}

}  // namespace

bool SettledSet::contains(const double* x) const {
  double v = 0.0;
  for (std::size_t r = 0; r < dim; ++r) {
    double acc = u[r * dim + r] * x[r];
    for (std::size_t j = r + 1; j < dim; ++j) acc = acc + u[r * dim + j] * x[j];
    v = v + acc * acc;
  }
  return v <= level;
}

std::optional<SettledSet> certify_settled(const SettleProblem& pr) {
  const std::size_t dim = pr.dim;
  const auto d = static_cast<Eigen::Index>(dim);
  if (dim == 0 || !pr.enclose) return std::nullopt;
  std::vector<Enclosure> jac(dim * dim);
  if (!pr.enclose(std::vector<double>(dim, 0.0), jac)) return std::nullopt;
  Mat m(d, d);
  for (Eigen::Index i = 0; i < d; ++i)
    for (Eigen::Index j = 0; j < d; ++j) m(i, j) = jac[static_cast<std::size_t>(i * d + j)].mid();
  if (!m.allFinite()) return std::nullopt;
  // P for M / r, r = (1 + rho(M)) / 2: |M|_P < r, so the linear part contracts by about half
  // of what M's spectral radius rho allows (P for M itself contracts by 1 - 1 / lambda_max(P),
  // for the cart-pole some 1e-4 per step, which left a set a hundred times smaller). A positive
  // definite P exists exactly when M / r is stable (Lyapunov's theorem).
  const double rho = Eigen::EigenSolver<Mat>(m, false).eigenvalues().cwiseAbs().maxCoeff();
  if (!(rho < 1.0)) return std::nullopt;
  Mat q = Mat::Identity(d, d);
  for (std::size_t i = 0; i < std::min(dim, pr.weights.size()); ++i) {
    if (!(pr.weights[i] > 0.0)) return std::nullopt;
    q(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(i)) = pr.weights[i];
  }
  const Mat p = lyapunov(m / (0.5 * (1.0 + rho)), q);
  if (!p.allFinite()) return std::nullopt;
  const Eigen::LLT<Mat> llt(p);
  if (llt.info() != Eigen::Success) return std::nullopt;
  const Mat u = llt.matrixU();
  const Mat u_inv = u.triangularView<Eigen::Upper>().solve(Mat::Identity(d, d));
  if (!u_inv.allFinite()) return std::nullopt;
  // The rounding of the kernel's map, some 1e-13 |x| (docs/performance.md#early-exit), weighs
  // cond(U) times as much in |.|_P; |U|_F |U^-1|_F bounds cond(U), and 1e6 keeps that product
  // below 1e-7, a tenth of the margin.
  if (!(u.norm() * u_inv.norm() <= 1e6)) return std::nullopt;
  // U^-1 as computed: U u_inv = I + E, so |U J U^-1| <= |U J u_inv| / (1 - |E|)
  const double residual = (u * u_inv - Mat::Identity(d, d)).norm();
  if (!(residual < 1e-6)) return std::nullopt;
  const Mat u_abs = u.cwiseAbs(), u_inv_abs = u_inv.cwiseAbs();
  // the box around S per unit radius: sqrt((P^-1)_ii), P^-1 = U^-1 U^-T
  std::vector<double> width(dim);
  for (std::size_t i = 0; i < dim; ++i) width[i] = u_inv.row(static_cast<Eigen::Index>(i)).norm();
  double c_max = std::numeric_limits<double>::infinity();
  for (const auto& [i, bound] : pr.bounds) c_max = std::min(c_max, bound / width[i]);
  if (!std::isfinite(c_max) || !(c_max > 0.0)) return std::nullopt;
  c_max *= 1.0 - 1e-9;
  // kappa of an enclosure of the Jacobian: the contraction bound in |.|_P, infinity without one
  const auto bound = [&](const std::vector<Enclosure>& j) {
    Mat mid(d, d), rad(d, d);
    for (Eigen::Index r = 0; r < d; ++r)
      for (Eigen::Index c = 0; c < d; ++c) {
        const Enclosure& e = j[static_cast<std::size_t>(r * d + c)];
        if (!e.finite()) return std::numeric_limits<double>::infinity();
        mid(r, c) = e.mid();
        rad(r, c) = e.rad();
      }
    const double sigma = Eigen::JacobiSVD<Mat>(u * mid * u_inv).singularValues()(0);
    const double spread = (u_abs * rad * u_inv_abs).norm();  // Frobenius: bounds the spectral norm
    // the slack covers the rounding of these few products of small matrices and of the SVD
    // (relative, some 1e-15), the division that of the computed inverse
    const double k = (sigma + spread) * (1.0 + 1e-12) / (1.0 - residual);
    return std::isfinite(k) ? k : std::numeric_limits<double>::infinity();
  };
  // kappa over the box around S of radius c
  std::vector<double> half(dim);
  const auto kappa = [&](double c) {
    for (std::size_t i = 0; i < dim; ++i) half[i] = c * width[i] * (1.0 + 1e-9);
    if (!pr.enclose(half, jac)) return std::numeric_limits<double>::infinity();
    return bound(jac);
  };
  // kappa grows from its value at rest about linearly in c (the enclosures' widths do): from the
  // largest radius, each try aims at half the radius where the line through the last one would
  // reach kGood (at most half the last radius), until one is proven
  constexpr double kGood = 1.0 - kSettleMargin;
  const double k0 = bound(jac);  // jac is still the enclosure at rest
  if (!(k0 < kGood)) return std::nullopt;
  double c = c_max, k = kappa(c);
  for (int tries = 0; !(k <= kGood) && tries < 30; ++tries) {
    const double aim = std::isfinite(k) && k > k0 ? 0.5 * (kGood - k0) / (k - k0) : 0.5;
    c *= std::clamp(aim, 1e-6, 0.5);
    k = kappa(c);
  }
  if (!(k <= kGood)) return std::nullopt;
  SettledSet s;
  s.dim = dim;
  s.u.assign(dim * dim, 0.0);
  for (std::size_t i = 0; i < dim; ++i)
    for (std::size_t j = i; j < dim; ++j)
      s.u[i * dim + j] = u(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j));
  // below c^2 by more than the relative rounding of the lane test's |U x|^2
  s.level = c * c * (1.0 - 1e-9);
  s.kappa = k;
  return s;
}

}  // namespace pgbench
