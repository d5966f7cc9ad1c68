// The checks of the fields alone (ranges, sizes, core cross-field rules) and of the protocol.
#include <algorithm>
#include <cmath>

#include "config/load.hpp"
#include "config/visitors.hpp"
#include "core/error.hpp"

namespace pgbench {
namespace {
using namespace config_detail;

// --- validation ----------------------------------------------------------------------------
class Validate final : public PathVisitor {
 public:
  void field(const char* k, double& x, const char*, const char*, const Range& r) override { check(k, x, r); }
  void field(const char* k, int& x, const char*, const char*, const Range& r) override {
    check(k, static_cast<double>(x), r);
  }
  void field(const char* k, std::uint64_t& x, const char*, const char*, const Range& r) override {
    check(k, static_cast<double>(x), r);
  }
  void field(const char* k, std::optional<double>& x, const char*, const char*, const Range& r) override {
    if (x) check(k, *x, r);
  }
  void flag(const char*, bool&, const char*) override {}
  void choice(const char* k, std::string& x, const std::vector<std::string>& choices, const char*) override {
    if (std::find(choices.begin(), choices.end(), x) == choices.end())
      throw ConfigError(pointer(k) + ": unknown value \"" + x + "\"" + did_you_mean_suffix(x, choices) +
                        "; choose one of: " + join(choices));
  }
  void component(const char*, std::string&, const char*, const char*) override {}
  void text(const char*, std::string&, const char*) override {}
  void object(const char*, std::string&, const char*) override {}
  void vec(const char* k, std::vector<double>& x, const char*, const char*, const Range& r, std::size_t size) override {
    const bool optional = size == kOptionalList || size == kGainList;
    if (size > 0 && !optional && x.size() != size)
      throw ConfigError(pointer(k) + ": expected " + std::to_string(size) + " numbers, got " +
                        std::to_string(x.size()));
    if (x.empty() && !optional) throw ConfigError(pointer(k) + ": expected at least one number");
    for (std::size_t i = 0; i < x.size(); ++i) check((std::string(k) + "/" + std::to_string(i)).c_str(), x[i], r);
  }

 private:
  void check(const char* k, double x, const Range& r) const {
    if (!std::isfinite(x)) throw ConfigError(pointer(k) + ": expected a finite number");
    if (!in_range(x, r))
      throw ConfigError(pointer(k) + ": " + format_number(x) + " is out of range (must be " + range_text(r) + ")");
  }
};

}  // namespace

void validate_fields(ConfigBase& cfg) {
  Validate v;
  cfg.describe(v);
  if (cfg.init.low.size() != cfg.init.high.size())
    throw ConfigError("/init/high: expected as many numbers as /init/low (" + std::to_string(cfg.init.low.size()) +
                      "), got " + std::to_string(cfg.init.high.size()));
  if (cfg.init.stab_low.size() != cfg.init.stab_high.size())
    throw ConfigError("/init/stab_high: expected as many numbers as /init/stab_low (" +
                      std::to_string(cfg.init.stab_low.size()) + "), got " + std::to_string(cfg.init.stab_high.size()));
  for (std::size_t i = 0; i < cfg.init.low.size(); ++i)
    if (cfg.init.low[i] > cfg.init.high[i])
      throw ConfigError("/init/low/" + std::to_string(i) + ": must not exceed /init/high/" + std::to_string(i));
  for (std::size_t i = 0; i < cfg.init.stab_low.size(); ++i)
    if (cfg.init.stab_low[i] > cfg.init.stab_high[i])
      throw ConfigError("/init/stab_low/" + std::to_string(i) + ": must not exceed /init/stab_high/" +
                        std::to_string(i));
  const auto& lv = cfg.protocol.levels;
  for (std::size_t i = 0; i < lv.size(); ++i)
    for (std::size_t k = 0; k < i; ++k)
      if (lv[i] == lv[k])
        throw ConfigError("/protocol/levels/" + std::to_string(i) + ": " + format_number(lv[i]) +
                          " is listed twice (as /protocol/levels/" + std::to_string(k) + ")");
  if (cfg.policy.sigma < cfg.policy.sigma_min && cfg.policy.learn_sigma)
    throw ConfigError("/policy/sigma: must not be below /policy/sigma_min when learn_sigma is true");
}

void validate_protocol(const ConfigBase& cfg, int per_update, const std::string& per_key,
                       double recorded_doubles_per_step, Use use) {
  const auto& pr = cfg.protocol;
  const double bytes = static_cast<double>(per_update) * (pr.train_steps + 1.0) * recorded_doubles_per_step *
                       static_cast<double>(sizeof(double));
  if (bytes > kMaxRecordedBytes)
    throw ConfigError("/protocol/episodes_per_update: too large: a recorded batch of " + format_number(per_update) +
                      " episodes x " + format_number(pr.train_steps) + " steps needs " +
                      format_number(bytes / (1u << 30)) + " GiB (at most " +
                      format_number(kMaxRecordedBytes / (1u << 30)) + " GiB); lower it or /protocol/train_steps");
  if (use == Use::kFixedController || use == Use::kEstimate) return;

  // the protocol must be able to honour its evaluation points: each one falls on an update
  // boundary, so the curve at episode e is the controller after exactly e training episodes
  if (pr.eval_every % per_update != 0)
    throw ConfigError("/protocol/eval_every: " + std::to_string(pr.eval_every) + " is not a multiple of " + per_key +
                      ", so evaluations would fall inside an update");
  if (pr.episodes % per_update != 0)
    throw ConfigError("/protocol/episodes: " + std::to_string(pr.episodes) + " is not a multiple of " + per_key +
                      ", so the last update would not fit");
  // sizes: refuse what cannot be held in memory rather than allocate blindly
  const double points = std::floor(static_cast<double>(pr.episodes) / pr.eval_every) + 2.0;
  const double values = points * pr.repeats;
  if (values > kMaxCurveValues)
    throw ConfigError("/protocol: too large: " + format_number(pr.repeats) + " repeats x " + format_number(points) +
                      " evaluation points = " + format_number(values) + " curve values (at most " +
                      format_number(kMaxCurveValues) + "); raise /protocol/eval_every or lower /protocol/repeats");
}

}  // namespace pgbench
