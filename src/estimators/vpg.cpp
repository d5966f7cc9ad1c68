// 'Vanilla' policy gradient with the paper's optimal baseline (Section II-B, algorithm box):
//   G_{p,t} = sum_{h<=t} grad log pi(u_h | x_h)                     (per episode p)
//   b_i^t   = sum_p G_{p,t,i}^2 r_{p,t} / sum_p G_{p,t,i}^2           (per component i, step t)
//   g_i     = scale * sum_p sum_t G_{p,t,i} (r_{p,t} - b_i^t)
// Episodes that failed before step t have no reward and no score at t: the sums over p at step
// t run over the episodes still running at t (after a failure the episode is absorbed with no
// further reward, and its terms are not padded with zeros). baseline = none sets b = 0.
// baseline = optimal_loo computes episode p's baseline from the other episodes only (leave one
// out): the paper's in-batch baseline correlates with the episode it is subtracted from, which
// shrinks the estimate by O(1/s) (about 25% at s = 10 on the test bandit); leave-one-out is
// unbiased.
#include "estimators/vpg.hpp"

#include <algorithm>
#include <array>
#include <cstddef>
#include <type_traits>
#include <vector>

namespace pgbench {
namespace {

class VpgEstimator final : public Estimator {
 public:
  VpgEstimator(const CoreConfig& core, const VpgConfig& c, const ParamLayout& layout)
      : optimal_baseline_(c.baseline != "none"),
        leave_one_out_(c.baseline == "optimal_loo"),
        layout_(layout),
        sigma_(core.policy.sigma),
        n_episodes_(core.protocol.episodes_per_update),
        steps_(core.protocol.train_steps),
        scale_(gradient_scale(core.estimator.scale, n_episodes_, steps_, true)) {}

  int episodes() const override { return n_episodes_; }
  bool stochastic() const override { return true; }

  std::vector<EpisodeSpec> design(const Vec& params, const EpisodeSource& source) const override {
    return design_on_policy(params, layout_, sigma_, n_episodes_, source);
  }

  GradientEstimate estimate(const Vec& params, std::span<const EpisodeSpec> specs,
                            std::span<const Trajectory> batch) const override {
    // the cart-pole's shape with its sizes known at compile time: the loops over components
    // unroll and the per-step copy stays inline (a memmove call per step cost 8% of a run)
    if (layout_.action_dim == 1 && layout_.state_dim == 4) return estimate_for<4>(params, specs, batch);
    return estimate_for<0>(params, specs, batch);
  }

 private:
  // S: the number of states of a one-action plant, or 0 for any shape (read from the layout)
  template <std::size_t S>
  GradientEstimate estimate_for(const Vec& params, std::span<const EpisodeSpec>,
                                std::span<const Trajectory> batch) const {
    const Vec gains = layout_.gains_of(params);
    const double sigma = layout_.sigma_of(params, sigma_);
    const Eigen::Index d = layout_.size_i();
    std::size_t horizon = 0;
    for (const auto& tr : batch) horizon = std::max(horizon, static_cast<std::size_t>(tr.length));

    // One pass over the batch, step by step: run[p] is episode p's cumulative score G_{p,t}
    // (gains + 1 components, the last, sigma's, stays 0 unless sigma is learned), updated at t
    // and used at once for the baseline's sums and the gradient, in the same order of
    // operations as a pass per quantity. Plain arrays rather than Eigen's dynamic vectors, whose
    // per-step overhead dominated this estimator.
    const std::size_t kD = S > 0 ? S + 1 : layout_.gains() + 1, ng = kD - 1;
    const auto dim = static_cast<std::size_t>(d);
    const std::size_t episodes = batch.size();
    std::vector<double> run(episodes * kD, 0.0);
    std::vector<double> g(kD, 0.0), num(kD), den(kD), b(kD);
    for (std::size_t t = 0; t < horizon; ++t) {
      for (std::size_t p = 0; p < episodes; ++p) {
        const Trajectory& tr = batch[p];
        if (t >= static_cast<std::size_t>(tr.length)) continue;
        double* gp = run.data() + p * kD;
        // G += grad log pi (the same sums as add_grad_log_gains)
        if constexpr (S > 0) {
          add_grad_log_gains_one_action<S>(gains.data(), sigma, tr.state(t), tr.action(t)[0], gp);
        } else {
          add_grad_log_gains(layout_, gains.data(), sigma, tr.state(t), tr.action(t), gp);
        }
        if (layout_.learn_sigma) gp[ng] += grad_log_sigma(layout_, gains.data(), sigma, tr.state(t), tr.action(t));
      }
      // optimal baseline over the episodes running at t
      std::fill(b.begin(), b.end(), 0.0);
      if (optimal_baseline_) {
        std::fill(num.begin(), num.end(), 0.0);
        std::fill(den.begin(), den.end(), 0.0);
        for (std::size_t p = 0; p < episodes; ++p) {
          if (t >= static_cast<std::size_t>(batch[p].length)) continue;
          const double* gp = run.data() + p * kD;
          const double r = batch[p].rewards[t];
          for (std::size_t i = 0; i < kD; ++i) {
            const double sq = gp[i] * gp[i];
            num[i] += sq * r;
            den[i] += sq;
          }
        }
        for (std::size_t i = 0; i < dim; ++i) b[i] = den[i] > 0.0 ? num[i] / den[i] : 0.0;
      }
      for (std::size_t p = 0; p < episodes; ++p) {
        if (t >= static_cast<std::size_t>(batch[p].length)) continue;
        const double* gp = run.data() + p * kD;
        const double r = batch[p].rewards[t];
        if (leave_one_out_) {
          // the same ratio over the other episodes running at t
          for (std::size_t i = 0; i < dim; ++i) {
            const double sq = gp[i] * gp[i];
            const double dn = den[i] - sq;
            const double bi = dn > 1e-12 * den[i] && dn > 0.0 ? (num[i] - sq * r) / dn : 0.0;
            g[i] += gp[i] * (r - bi);
          }
        } else {
          for (std::size_t i = 0; i < kD; ++i) g[i] += gp[i] * (r - b[i]);
        }
      }
    }
    Vec grad(d);
    for (Eigen::Index i = 0; i < d; ++i) grad[i] = g[static_cast<std::size_t>(i)] * scale_;
    double value = 0.0;
    for (const auto& tr : batch) value += tr.ret;
    value /= static_cast<double>(batch.size());
    return {grad, value};
  }

  bool optimal_baseline_;
  bool leave_one_out_;
  ParamLayout layout_;
  double sigma_;
  int n_episodes_;
  int steps_;
  double scale_;
};

}  // namespace

std::unique_ptr<Estimator> make_vpg_estimator(const CoreConfig& core, const VpgConfig& c, const ParamLayout& layout) {
  return std::make_unique<VpgEstimator>(core, c, layout);
}

}  // namespace pgbench
