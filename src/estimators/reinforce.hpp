#pragma once
// REINFORCE (Williams, Machine Learning 8, 1992): the episodic likelihood-ratio gradient with
// the optimal constant baseline per component, the classic form beside the paper's
// time-dependent VPG. It reads /estimator/vpg/baseline (the section it shares with vpg).
#include <memory>

#include "config/core_config.hpp"
#include "estimators/estimator.hpp"
#include "estimators/vpg.hpp"
#include "policy/linear_policy.hpp"

namespace pgbench {

std::unique_ptr<Estimator> make_reinforce_estimator(const CoreConfig& core, const VpgConfig& c,
                                                    const ParamLayout& layout);

}  // namespace pgbench
