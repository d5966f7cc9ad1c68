#pragma once
// Adam (Kingma & Ba, "Adam: a method for stochastic optimization", ICLR 2015, Algorithm 1), as
// ascent on the estimated gradient: its settings, the section /updater/adam, and its factory.
#include <memory>

#include "config/core_config.hpp"
#include "policy/linear_policy.hpp"
#include "updaters/updater.hpp"

namespace pgbench {

struct AdamConfig {
  double alpha = 0.1;     // gain units, step size (the paper's default 0.001 is for network weights)
  double beta1 = 0.9;     // 1, decay of the first moment
  double beta2 = 0.999;   // 1, decay of the second moment
  double epsilon = 1e-8;  // gradient units
};

inline void describe(AdamConfig& c, ConfigVisitor& v) {
  v.field("alpha", c.alpha, "gain units", "step size alpha: a step moves each gain by about alpha at most",
          Range::positive());
  v.field("beta1", c.beta1, "1", "exponential decay of the first-moment estimate", Range::closed(0.0, 0.999999));
  v.field("beta2", c.beta2, "1", "exponential decay of the second-moment estimate", Range::closed(0.0, 0.999999999));
  v.field("epsilon", c.epsilon, "gradient units", "added to the root of the second moment", Range::positive());
}

std::unique_ptr<Updater> make_adam_updater(const AdamConfig& c, const ParamLayout& layout);

}  // namespace pgbench
