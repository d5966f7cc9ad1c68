#include "plant/lqr_math.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <vector>

namespace pgbench {

namespace {

using Eigen::Index;
using Eigen::MatrixXd;
using Eigen::VectorXd;

double max_abs(const MatrixXd& M) { return M.size() == 0 ? 0.0 : M.cwiseAbs().maxCoeff(); }
MatrixXd sym(const MatrixXd& M) { return 0.5 * (M + M.transpose()); }

std::string shape_of(const MatrixXd& M) {
  std::ostringstream s;
  s << M.rows() << " x " << M.cols();
  return s.str();
}

// "" if M is rows x cols with finite entries, else the message.
std::string check_shape(const char* name, const MatrixXd& M, Index rows, Index cols, const char* why) {
  std::ostringstream s;
  if (M.rows() != rows || M.cols() != cols)
    s << name << ": expected " << rows << " x " << cols << " (" << why << "), got " << shape_of(M);
  else if (!M.allFinite())
    s << name << ": contains a non-finite entry";
  return s.str();
}

// "" if the square M is symmetric and positive semidefinite (definite if `definite`).
std::string check_definite(const char* name, const MatrixXd& M, bool definite) {
  const double scale = max_abs(M), tol = 1e-12 * scale;
  const double asym = max_abs(M - M.transpose());
  std::ostringstream s;
  if (asym > tol) {
    s << name << ": not symmetric (max |M - M^T| = " << asym << ")";
    return s.str();
  }
  const double lmin = Eigen::SelfAdjointEigenSolver<MatrixXd>(sym(M), Eigen::EigenvaluesOnly).eigenvalues()(0);
  if (!std::isfinite(lmin) || !std::isfinite(scale)) {
    s << name << ": its eigenvalues overflow double precision (largest |entry| " << scale
      << "); scale the problem down";
    return s.str();
  }
  if (definite && !(lmin > tol))
    s << name << ": not positive definite (smallest eigenvalue " << lmin << ")";
  else if (!definite && !(lmin >= -tol))
    s << name << ": not positive semidefinite (smallest eigenvalue " << lmin << ")";
  return s.str();
}

// Sigma_0..Sigma_{N-1} of the closed loop L = A + BK.
std::vector<MatrixXd> second_moments(const LqrProblem& p, const MatrixXd& L) {
  std::vector<MatrixXd> sigma(static_cast<std::size_t>(p.horizon));
  sigma[0] = p.S0 + p.mu0 * p.mu0.transpose();
  for (std::size_t t = 1; t < sigma.size(); ++t) sigma[t] = sym(L * sigma[t - 1] * L.transpose() + p.W);
  return sigma;
}

// tr(X Y) for symmetric Y
double trace_prod(const MatrixXd& X, const MatrixXd& Y) { return X.cwiseProduct(Y).sum(); }

}  // namespace

std::string check_lqr_problem(const LqrProblem& p) {
  const Index n = p.A.rows(), m = p.B.cols();
  if (n < 1 || p.A.cols() != n) return "A: expected a non-empty square matrix, got " + shape_of(p.A);
  std::string e;
  if (!(e = check_shape("A", p.A, n, n, "square")).empty()) return e;
  if (m < 1) return "B: expected at least one column (input), got " + shape_of(p.B);
  if (!(e = check_shape("B", p.B, n, m, "states x inputs, states from A")).empty()) return e;
  if (!(e = check_shape("Q", p.Q, n, n, "states x states")).empty()) return e;
  if (!(e = check_definite("Q", p.Q, false)).empty()) return e;
  if (!(e = check_shape("R", p.R, m, m, "inputs x inputs, inputs from B")).empty()) return e;
  if (!(e = check_definite("R", p.R, true)).empty()) return e;
  if (!(e = check_shape("W", p.W, n, n, "states x states")).empty()) return e;
  if (!(e = check_definite("W", p.W, false)).empty()) return e;
  if (!(e = check_shape("S0", p.S0, n, n, "states x states")).empty()) return e;
  if (!(e = check_definite("S0", p.S0, false)).empty()) return e;
  std::ostringstream s;
  if (p.mu0.size() != n)
    s << "mu0: expected length " << n << " (the number of states), got " << p.mu0.size();
  else if (!p.mu0.allFinite())
    s << "mu0: contains a non-finite entry";
  else if (p.horizon < 1)
    s << "horizon: must be >= 1, got " << p.horizon;
  return s.str();
}

double lqr_cost(const LqrProblem& p, const MatrixXd& K) {
  const MatrixXd L = p.A + p.B * K, QK = p.Q + K.transpose() * p.R * K;
  MatrixXd sigma = p.S0 + p.mu0 * p.mu0.transpose();
  double J = 0;
  for (int t = 0; t < p.horizon; ++t) {
    J += trace_prod(QK, sigma);
    if (t + 1 < p.horizon) sigma = sym(L * sigma * L.transpose() + p.W);
  }
  return J;
}

MatrixXd lqr_cost_gradient(const LqrProblem& p, const MatrixXd& K) {
  const MatrixXd L = p.A + p.B * K, QK = p.Q + K.transpose() * p.R * K, RK = p.R * K;
  const std::vector<MatrixXd> sigma = second_moments(p, L);
  MatrixXd P = MatrixXd::Zero(p.A.rows(), p.A.rows());  // P_{t+1}, from P_N = 0
  MatrixXd G = MatrixXd::Zero(K.rows(), K.cols());
  for (std::size_t t = sigma.size(); t-- > 0;) {
    G += (RK + p.B.transpose() * P * L) * sigma[t];
    P = sym(QK + L.transpose() * P * L);
  }
  return 2.0 * G;
}

DareSolution solve_dare(const MatrixXd& A, const MatrixXd& B, const MatrixXd& Q, const MatrixXd& R, int max_iter) {
  // The gain and the Riccati map at P; the map in the Joseph-like form Q + K^T R K + L^T P L
  // (equal to the DARE's right-hand side at the minimising K, and a sum of PSD terms).
  const auto gain = [&](const MatrixXd& P) -> MatrixXd {
    return -(R + B.transpose() * P * B).ldlt().solve(B.transpose() * P * A);
  };
  DareSolution s;
  s.P = sym(Q);
  for (s.iterations = 0; s.iterations < max_iter;) {
    const MatrixXd K = gain(s.P), L = A + B * K;
    MatrixXd next = sym(Q + K.transpose() * R * K + L.transpose() * s.P * L);
    ++s.iterations;
    if (!next.allFinite()) break;
    const double change = max_abs(next - s.P), scale = max_abs(next);
    s.P = std::move(next);
    if (change < 1e-13 * scale || change == 0) {
      s.converged = true;
      break;
    }
  }
  s.K = gain(s.P);
  const MatrixXd BtPA = B.transpose() * s.P * A;
  const MatrixXd rhs =
      Q + A.transpose() * s.P * A - BtPA.transpose() * (R + B.transpose() * s.P * B).ldlt().solve(BtPA);
  s.residual = max_abs(rhs - s.P) / std::max(1.0, max_abs(s.P));
  if (!std::isfinite(s.residual)) s.converged = false;
  return s;
}

StaticOptimum minimise_lqr_cost(const LqrProblem& p, const MatrixXd& K0, double tol, int max_iter) {
  const Index m = K0.rows(), n = K0.cols(), d = m * n;
  const auto cost = [&](const VectorXd& x) { return lqr_cost(p, x.reshaped(m, n)); };
  const auto grad = [&](const VectorXd& x) -> VectorXd { return lqr_cost_gradient(p, x.reshaped(m, n)).reshaped(); };

  VectorXd x = K0.reshaped(), g = grad(x);
  double f = cost(x);
  MatrixXd H = MatrixXd::Identity(d, d);  // inverse-Hessian approximation
  bool fresh = true;                      // H is the unscaled identity
  StaticOptimum out;
  for (out.iterations = 0;; ++out.iterations) {
    const double gn = g.norm();
    if (gn <= tol * std::max(1.0, std::abs(f))) {
      out.converged = true;
      break;
    }
    if (out.iterations >= max_iter || !std::isfinite(f)) break;
    VectorXd dir = -H * g;
    double slope = g.dot(dir);
    if (!(slope < 0)) {  // not a descent direction: restart from steepest descent
      H.setIdentity();
      fresh = true;
      dir = -g;
      slope = -gn * gn;
    }
    // Backtracking Armijo line search (c1 = 1e-4, halving); a first steepest step has length <= 1.
    double alpha = fresh ? std::min(1.0, 1.0 / gn) : 1.0;
    const double noise = 1e-12 * std::max(1.0, std::abs(f));
    bool accepted = false;
    VectorXd xt, gt;
    double ft = 0;
    for (int k = 0; k < 60 && !accepted; ++k, alpha *= 0.5) {
      xt = x + alpha * dir;
      ft = cost(xt);
      if (!std::isfinite(ft)) continue;
      if (ft <= f + 1e-4 * alpha * slope) {
        accepted = true;
        gt = grad(xt);
      } else if (ft <= f + noise) {  // within J's rounding: accept if the gradient shrinks
        gt = grad(xt);
        accepted = gt.norm() < gn;
      }
      if (accepted) break;
    }
    if (!accepted) {
      if (fresh) break;  // stalled even along the steepest descent
      H.setIdentity();
      fresh = true;
      continue;
    }
    // BFGS update of H, skipped without positive curvature; the first is scaled by s'y / y'y.
    const VectorXd s = xt - x, y = gt - g;
    const double sy = s.dot(y);
    if (sy > 1e-300 && sy > std::numeric_limits<double>::epsilon() * s.norm() * y.norm()) {
      if (fresh) H *= sy / y.squaredNorm();
      const double rho = 1.0 / sy;
      const VectorXd Hy = H * y;
      // H <- (I - rho s y^T) H (I - rho y s^T) + rho s s^T, expanded
      H += (rho * rho * y.dot(Hy) + rho) * s * s.transpose() - rho * (Hy * s.transpose() + s * Hy.transpose());
      fresh = false;
    }
    x = std::move(xt);
    g = std::move(gt);
    f = ft;
  }
  out.K = x.reshaped(m, n);
  out.cost = f;
  out.gradient_norm = g.norm();
  return out;
}

}  // namespace pgbench
