#pragma once
// Factories of the estimators in the registry; each lives in its own file.
#include <memory>

#include "config/config.hpp"
#include "estimators/estimator.hpp"
#include "policy/linear_policy.hpp"

namespace pgbench {
std::unique_ptr<Estimator> make_fd_estimator(const Config& cfg, const ParamLayout& layout);
std::unique_ptr<Estimator> make_vpg_estimator(const Config& cfg, const ParamLayout& layout);
std::unique_ptr<Estimator> make_enac_estimator(const Config& cfg, const ParamLayout& layout);
// FD's training episodes per estimate: episodes_per_update, or 1 + gains K for the sequential variant.
int fd_episodes_per_estimate(const FdConfig& c, int episodes_per_update, std::size_t gains);
}  // namespace pgbench
