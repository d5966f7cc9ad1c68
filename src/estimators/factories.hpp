#pragma once
// Factories of the estimators in the registry; each lives in its own file.
#include <memory>

#include "config/config.hpp"
#include "estimators/estimator.hpp"

namespace pgbench {
std::unique_ptr<Estimator> make_fd_estimator(const Config& cfg);
std::unique_ptr<Estimator> make_vpg_estimator(const Config& cfg);
std::unique_ptr<Estimator> make_enac_estimator(const Config& cfg);
}  // namespace pgbench
