#include "plant/lqr.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "core/error.hpp"

namespace pgbench {
namespace {

// S = V D V^T symmetric PSD -> V sqrt(max(D, 0)): a square root L with L L^T = S
Eigen::MatrixXd psd_sqrt(const Eigen::MatrixXd& s) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(s);
  return es.eigenvectors() * es.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal();
}

void check_size(const char* key, const std::vector<double>& v, int rows, int cols) {
  const auto want = static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols);
  if (v.size() != want)
    throw ConfigError(std::string("/plant/") + key + ": expected " + std::to_string(want) + " numbers (" +
                      std::to_string(rows) + " x " + std::to_string(cols) + ", row-major), got " +
                      std::to_string(v.size()));
  for (const double x : v)
    if (!std::isfinite(x)) throw ConfigError(std::string("/plant/") + key + ": every entry must be finite");
}

}  // namespace

Eigen::MatrixXd lqr_matrix(const std::vector<double>& v, int rows, int cols) {
  Eigen::MatrixXd m(rows, cols);
  for (Eigen::Index i = 0; i < rows; ++i)
    for (Eigen::Index j = 0; j < cols; ++j) m(i, j) = v[static_cast<std::size_t>(i * cols + j)];
  return m;
}

InitConfig lqr_init() {
  InitConfig i;
  i.kind = "zero";
  return i;
}

void validate_lqr(const LqrConfig& c) {
  const int n = c.states, m = c.inputs;
  check_size("A", c.A, n, n);
  check_size("B", c.B, n, m);
  check_size("Q", c.Q, n, n);
  check_size("R", c.R, m, m);
  check_size("W", c.W, n, n);
  check_size("mu0", c.mu0, n, 1);
  check_size("S0", c.S0, n, n);
  // symmetry and (semi)definiteness: lqr_math's check, its message prefixed with the field's place
  if (const std::string why = check_lqr_problem(Lqr(c).problem(1)); !why.empty()) throw ConfigError("/plant/" + why);
}

Lqr::Lqr(const LqrConfig& c) : c_(c) {
  const int n = c.states, m = c.inputs;
  for (int i = 0; i < n; ++i) {
    spec_.state_names.push_back("x" + std::to_string(i + 1));
    spec_.state_units.push_back("1");
  }
  for (int i = 0; i < m; ++i) {
    spec_.action_names.push_back("u" + std::to_string(i + 1));
    spec_.action_units.push_back("1");
  }
  // an invalid config reaches here only before validation (e.g. listing the plant): keep the
  // matrices empty rather than read out of bounds
  const auto fits = [&](const std::vector<double>& v, int rows, int cols) {
    return v.size() == static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols);
  };
  if (!(fits(c.A, n, n) && fits(c.B, n, m) && fits(c.Q, n, n) && fits(c.R, m, m) && fits(c.W, n, n) &&
        fits(c.mu0, n, 1) && fits(c.S0, n, n)))
    return;
  a_ = lqr_matrix(c.A, n, n);
  b_ = lqr_matrix(c.B, n, m);
  q_ = lqr_matrix(c.Q, n, n);
  r_ = lqr_matrix(c.R, m, m);
  const Eigen::MatrixXd w = lqr_matrix(c.W, n, n);
  w_sqrt_ = psd_sqrt(w);
  s0_sqrt_ = psd_sqrt(lqr_matrix(c.S0, n, n));
  mu0_ = lqr_matrix(c.mu0, n, 1);
  noisy_ = w.cwiseAbs().maxCoeff() > 0.0;
}

void Lqr::draw_start(Rng& rng, double* x) const {
  const Eigen::Index n = mu0_.size();
  Eigen::VectorXd z(n);
  for (Eigen::Index i = 0; i < n; ++i) z[i] = rng.normal();
  const Eigen::VectorXd x0 = mu0_ + s0_sqrt_ * z;
  for (Eigen::Index i = 0; i < n; ++i) x[i] = x0[i];
}

std::size_t Lqr::step_lanes(BatchState& s, std::size_t n, const double* u, RngLanes* noise, int t, int steps,
                            const StepOutput& out) const {
  const Eigen::Index nx = a_.rows(), nu = b_.cols();
  const std::size_t stride = s.size();  // actions are action_dim x capacity
  // every vector made once per call: a product inside an expression would allocate its
  // temporary at each step of each lane (half the LQR's time went to calloc and free)
  Eigen::VectorXd x(nx), v(nu), next(nx), z(nx), qx(nx), rv(nu);
  // the process noise: each lane's engine draws its components' normals in component order
  const bool draw = noisy_ && noise != nullptr;
  thread_local std::vector<double> xi;
  if (draw) {
    xi.resize(static_cast<std::size_t>(nx) * n);
    normal_lanes(*noise, n, static_cast<std::size_t>(nx), n, xi.data());
  }
  std::size_t ends = 0;
  for (std::size_t i = 0; i < n; ++i) {
    for (Eigen::Index k = 0; k < nx; ++k) x[k] = s.comp(static_cast<std::size_t>(k))[i];
    for (Eigen::Index a = 0; a < nu; ++a) {
      double ua = u[static_cast<std::size_t>(a) * stride + i];
      if (c_.action_limit > 0.0) ua = std::clamp(ua, -c_.action_limit, c_.action_limit);
      v[a] = ua;
      out.applied[static_cast<std::size_t>(a) * stride + i] = ua;
    }
    qx.noalias() = q_ * x;  // the same product kernel as the temporary it replaces: the same bits
    rv.noalias() = r_ * v;
    double cost = x.dot(qx) + v.dot(rv);
    next.noalias() = a_ * x + b_ * v;
    if (draw) {
      for (Eigen::Index k = 0; k < nx; ++k) z[k] = xi[static_cast<std::size_t>(k) * n + i];
      next.noalias() += w_sqrt_ * z;
    }
    const bool diverged = !next.allFinite() || !std::isfinite(cost) || next.cwiseAbs().maxCoeff() > c_.divergence_bound;
    if (diverged) cost = (std::isfinite(cost) ? cost : 0.0) + c_.divergence_penalty;
    out.reward[i] = -cost;
    out.ended[i] = diverged ? 1 : 0;
    ends += diverged ? 1 : 0;
    for (Eigen::Index k = 0; k < nx; ++k) s.comp(static_cast<std::size_t>(k))[i] = next[k];
  }
  (void)t;
  (void)steps;
  return ends;
}

void Lqr::interval(const double* x, const double* f, double* next) const {
  const Eigen::Index nx = a_.rows(), nu = b_.cols();
  const Eigen::Map<const Eigen::VectorXd> xv(x, nx), fv(f, nu);
  Eigen::Map<Eigen::VectorXd>(next, nx) = a_ * xv + b_ * fv;
}

double Lqr::worst_return(int) const { return -c_.divergence_penalty; }

bool Lqr::return_diverged(double test_return, double initial_return) const {
  if (!std::isfinite(test_return)) return true;
  // an initial controller of zero cost (a zero start, no noise) bounds nothing
  return std::isfinite(initial_return) && initial_return != 0.0 &&
         std::abs(test_return) > kDivergedCostRatio * std::abs(initial_return);
}

std::vector<Level> Lqr::levels(int test_steps) const {
  const LqrProblem p = problem(test_steps);
  const double j_star = minimise_lqr_cost(p, solve_dare(p.A, p.B, p.Q, p.R).K).cost;
  return {{"gap_0.1", -1.1 * j_star}, {"gap_0.01", -1.01 * j_star}};
}

LqrProblem Lqr::problem(int steps) const {
  const int n = c_.states;
  return {a_, b_, q_, r_, lqr_matrix(c_.W, n, n), lqr_matrix(c_.S0, n, n), mu0_, steps};
}

std::optional<double> Lqr::exact_return(const double* gains, int steps) const {
  return -lqr_cost(problem(steps),
                   lqr_matrix(std::vector<double>(gains, gains + c_.states * c_.inputs), c_.inputs, c_.states));
}

}  // namespace pgbench
