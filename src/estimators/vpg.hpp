#pragma once
// 'Vanilla' policy gradient with the paper's optimal baseline (Section II-B): its settings, the
// section /estimator/vpg, and its factory.
#include <memory>
#include <string>

#include "config/core_config.hpp"
#include "estimators/estimator.hpp"
#include "policy/linear_policy.hpp"

namespace pgbench {

struct VpgConfig {
  std::string baseline = "optimal";  // optimal (time-dependent, per component) | optimal_loo | none
};

inline void describe(VpgConfig& c, ConfigVisitor& v) {
  v.choice("baseline", c.baseline, {"optimal", "optimal_loo", "none"},
           "optimal: the time-dependent per-component baseline b_i^t of the paper's algorithm, fitted on the same "
           "batch; optimal_loo: the same, each episode's from the other episodes only (unbiased); none: b = 0");
}

std::unique_ptr<Estimator> make_vpg_estimator(const CoreConfig& core, const VpgConfig& c, const ParamLayout& layout);

}  // namespace pgbench
