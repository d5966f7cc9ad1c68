#pragma once
// Gradient ascent with a constant learning rate (eq. 2): theta <- theta + updater.lr g.
#include <memory>

#include "config/core_config.hpp"
#include "policy/linear_policy.hpp"
#include "updaters/updater.hpp"

namespace pgbench {

std::unique_ptr<Updater> make_gd_updater(const CoreConfig& core, const ParamLayout& layout);

}  // namespace pgbench
