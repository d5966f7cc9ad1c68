// Rprop and two of its improved variants, all as ascent on J and per parameter i:
//
//   rprop   (Section II-D, Riedmiller 1994 without weight-backtracking)
//           s = g_i(t-1) g_i(t); s > 0: D_i = min(eta+ D_i, D_max); s < 0: D_i = max(eta- D_i, D_min)
//           theta_i += sign(g_i(t)) D_i
//   irprop- (Igel & Huesken 2000): as rprop, but on a sign change g_i(t) is set to 0, so that
//           no step is taken now and the step size is not adapted at the next update
//   irprop+ (Igel & Huesken 2000): as irprop-, and on a sign change the previous step is also
//           undone when the estimated return got worse, J(t) < J(t-1)
#include "updaters/rprop.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.hpp"

namespace pgbench {
namespace {

inline double sign(double x) { return x > 0.0 ? 1.0 : x < 0.0 ? -1.0 : 0.0; }

class RpropUpdater final : public Updater {
 public:
  enum class Kind { kRprop, kIRpropMinus, kIRpropPlus };
  // sigma_min bounds a learned sigma (the layout's sigma entry); the step recorded for
  // backtracking is the one actually taken after that bound
  RpropUpdater(const RpropConfig& c, Kind kind, double sigma_min, const ParamLayout& layout)
      : c_(c), kind_(kind), sigma_min_(sigma_min), sigma_index_(layout.learn_sigma ? layout.sigma_index_i() : -1) {}

  void reset(const Vec& params) override {
    delta_ = Vec::Constant(params.size(), c_.delta0);
    prev_grad_ = Vec::Zero(params.size());
    prev_step_ = Vec::Zero(params.size());
    prev_value_ = -std::numeric_limits<double>::infinity();
  }

  void update(Vec& params, const Vec& gradient, double value) override {
    const bool worse = value < prev_value_;
    for (Eigen::Index i = 0; i < params.size(); ++i) {
      const double g = gradient(i);
      const double s = prev_grad_(i) * g;
      if (s > 0.0) {
        delta_(i) = std::min(delta_(i) * c_.eta_plus, c_.delta_max);
      } else if (s < 0.0) {
        delta_(i) = std::max(delta_(i) * c_.eta_minus, c_.delta_min);
        if (kind_ != Kind::kRprop) {
          // sign change: no step now, no adaptation next time; irprop+ may backtrack
          if (kind_ == Kind::kIRpropPlus && worse) params(i) -= prev_step_(i);
          prev_step_(i) = 0.0;
          prev_grad_(i) = 0.0;
          continue;
        }
      }
      const double step = sign(g) * delta_(i);
      const double before = params(i);
      params(i) += step;
      if (i == sigma_index_) params(i) = std::max(params(i), sigma_min_);
      prev_step_(i) = params(i) - before;
      prev_grad_(i) = g;
    }
    prev_value_ = value;
  }

 private:
  RpropConfig c_;
  Kind kind_;
  double sigma_min_;
  Eigen::Index sigma_index_;
  Vec delta_, prev_grad_, prev_step_;
  double prev_value_ = 0.0;
};

}  // namespace

void validate_rprop(const RpropConfig& r) {
  if (r.delta_min > r.delta_max)
    throw ConfigError("/updater/rprop/delta_min: must not exceed /updater/rprop/delta_max");
  if (r.delta0 < r.delta_min || r.delta0 > r.delta_max)
    throw ConfigError("/updater/rprop/delta0: must lie in [delta_min, delta_max]");
}

std::unique_ptr<Updater> make_rprop_updater(const CoreConfig& core, const RpropConfig& c, const ParamLayout& layout,
                                            const std::string& variant) {
  const auto kind = variant == "irprop-"   ? RpropUpdater::Kind::kIRpropMinus
                    : variant == "irprop+" ? RpropUpdater::Kind::kIRpropPlus
                                           : RpropUpdater::Kind::kRprop;
  return std::make_unique<RpropUpdater>(c, kind, core.policy.sigma_min, layout);
}

}  // namespace pgbench
