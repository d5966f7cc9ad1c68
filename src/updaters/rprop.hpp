#pragma once
// Rprop (Section II-D) and iRprop-/iRprop+ (Igel & Huesken 2000): their shared settings, the
// section /updater/rprop, and their factory.
#include <memory>
#include <string>

#include "config/core_config.hpp"
#include "policy/linear_policy.hpp"
#include "updaters/updater.hpp"

namespace pgbench {

struct RpropConfig {
  double eta_minus = 0.5;
  double eta_plus = 1.2;
  double delta0 = 0.1;      // gain units
  double delta_min = 0.01;  // gain units
  double delta_max = 5.0;   // gain units
};

inline void describe(RpropConfig& c, ConfigVisitor& v) {
  v.field("eta_minus", c.eta_minus, "1", "step-size decrease factor on a sign change", Range::open_closed(0.0, 1.0));
  v.field("eta_plus", c.eta_plus, "1", "step-size increase factor when the sign is kept", Range::at_least(1.0));
  v.field("delta0", c.delta0, "gain units", "initial update value", Range::positive());
  v.field("delta_min", c.delta_min, "gain units", "lower bound of the update values", Range::non_negative());
  v.field("delta_max", c.delta_max, "gain units", "upper bound of the update values", Range::positive());
}

// variant: "rprop" (Section II-D), "irprop-" or "irprop+" (Igel & Huesken 2000)
std::unique_ptr<Updater> make_rprop_updater(const CoreConfig& core, const RpropConfig& c, const ParamLayout& layout,
                                            const std::string& variant);
// The checks of the settings (ConfigError naming the field).
void validate_rprop(const RpropConfig& c);

}  // namespace pgbench
