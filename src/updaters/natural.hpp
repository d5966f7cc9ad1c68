#pragma once
// The normalised natural step size (Peters & Schaal, "Natural actor-critic", Neurocomputing
// 2008; Kakade, "A natural policy gradient", NIPS 2002): a step along any gradient estimate g
// whose length in the Fisher metric is fixed, theta <- theta + alpha g / sqrt(g^T F g), with F
// the Fisher matrix estimated from the same batch. With eNAC's natural gradient it is a step of
// fixed length alpha in the Fisher metric. Its settings, the section /updater/natural, and its
// factory.
#include <memory>

#include "config/core_config.hpp"
#include "policy/linear_policy.hpp"
#include "updaters/updater.hpp"

namespace pgbench {

struct NaturalConfig {
  double step_length = 0.3;  // 1 (Fisher-metric length of a step; tuned for VPG, docs/beyond.md)
};

inline void describe(NaturalConfig& c, ConfigVisitor& v) {
  v.field("step_length", c.step_length, "1",
          "alpha: every step has length alpha in the Fisher metric, (d theta)^T F (d theta) = alpha^2",
          Range::positive());
}

std::unique_ptr<Updater> make_natural_updater(const NaturalConfig& c, const ParamLayout& layout);

}  // namespace pgbench
