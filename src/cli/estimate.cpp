// pgbench estimate: repeated gradient estimates at a fixed controller, with every rollout
// available for checking an estimator against another implementation.
#include <spdlog/spdlog.h>

#include <memory>

#include "cli/common.hpp"
#include "cli/usage_error.hpp"
#include "config/load.hpp"
#include "core/file_kind.hpp"
#include "estimators/estimator.hpp"
#include "io/results.hpp"
#include "registry/registry.hpp"
#include "rollout/episode_source.hpp"
#include "rollout/rollout.hpp"

namespace pgbench::cli {
namespace {

struct EstimateOptions {
  ConfigOptions config;
  std::string method, gains, output = "-", dump;
  int repeats = 100, episodes = 10;
  std::uint64_t seed = 1;
  double noise = 0.0;
};

Json trajectory_json(const EpisodeSpec& spec, const Trajectory& tr, const Vec& theta) {
  Json j;
  j["gains"] = std::vector<double>(spec.gains.begin(), spec.gains.end());
  const Vec d = spec.gains - theta;
  j["perturbation"] = std::vector<double>(d.begin(), d.end());
  j["sigma"] = spec.sigma;
  j["start"] = spec.start;
  j["return"] = tr.ret;
  j["length"] = tr.length;
  j["failed"] = tr.failed;
  Json states = Json::array();
  for (std::size_t t = 0; t <= static_cast<std::size_t>(tr.length); ++t)
    states.push_back(std::vector<double>(tr.state(t), tr.state(t) + tr.state_dim));
  j["states"] = states;
  j["actions"] = tr.actions;
  j["forces"] = tr.forces;
  j["rewards"] = tr.rewards;
  return j;
}

void run_estimate(const EstimateOptions& o, const CLI::App& sub) {
  const Config cfg = build_config(
      o.config,
      [&](Config& c) {
        if (sub.count("--method")) c.estimator.method = o.method;
        if (sub.count("--episodes-per-estimate")) c.protocol.episodes_per_update = o.episodes;
        if (sub.count("--seed")) c.protocol.seed = o.seed;
        if (sub.count("--noise")) set_key(c, "/plant/noise_level", o.noise, "--noise");
      },
      Use::kEstimate);
  const auto plant = make_plant(cfg);
  const ParamLayout layout = param_layout(cfg, *plant);
  const Vec theta = parse_gains(o.gains, layout, cfg.plant.name);
  check_writable(o.output);
  if (!o.dump.empty()) check_writable(o.dump);
  const auto estimator = make_estimator(cfg, layout);
  const Vec params = layout.params(theta, cfg.policy.sigma);

  const auto r = static_cast<std::size_t>(o.repeats);
  Eigen::MatrixXd g(params.size(), static_cast<Eigen::Index>(r));
  Json estimates = Json::array(), dump = Json::array();
  std::vector<Trajectory> batch;
  for (std::size_t k = 0; k < r; ++k) {
    // estimate k uses the streams of update k of repeat 0
    const EpisodeSource source(*plant, cfg.protocol.seed, 0, k);
    const auto specs = estimator->design(params, source);
    rollout(*plant, specs, cfg.protocol.train_steps, true, batch);
    const GradientEstimate est = estimator->estimate(params, specs, batch);
    g.col(static_cast<Eigen::Index>(k)) = est.gradient;
    Json e = Json::array();
    for (Eigen::Index i = 0; i < est.gradient.size(); ++i) e.push_back(finite_or_null(est.gradient(i)));
    estimates.push_back(e);
    if (!o.dump.empty()) {
      Json d;
      d["estimate"] = e;
      d["value"] = est.value;
      Json eps = Json::array();
      for (std::size_t j = 0; j < specs.size(); ++j) eps.push_back(trajectory_json(specs[j], batch[j], theta));
      d["episodes"] = eps;
      dump.push_back(d);
    }
  }
  const Eigen::VectorXd mean = g.rowwise().mean();
  const Eigen::MatrixXd centred = g.colwise() - mean;
  const Eigen::MatrixXd cov = r > 1 ? Eigen::MatrixXd(centred * centred.transpose() / static_cast<double>(r - 1))
                                    : Eigen::MatrixXd::Zero(params.size(), params.size());
  Json j = envelope(FileKind::kEstimate);
  j["context"] = context_json(make_context(1));
  j["config"] = echo_json(cfg);
  j["params"] = params_json(params, layout);
  j["repeats"] = o.repeats;
  Json m = Json::array(), c = Json::array(), se = Json::array();
  for (Eigen::Index i = 0; i < mean.size(); ++i) {
    m.push_back(finite_or_null(mean(i)));
    se.push_back(finite_or_null(std::sqrt(cov(i, i) / static_cast<double>(r))));
    Json row = Json::array();
    for (Eigen::Index k = 0; k < mean.size(); ++k) row.push_back(finite_or_null(cov(i, k)));
    c.push_back(row);
  }
  j["mean"] = m;
  j["standard_error"] = se;
  j["covariance"] = c;
  j["trace_covariance"] = finite_or_null(cov.trace());
  j["estimates"] = estimates;
  std::vector<std::pair<std::string, std::string>> outputs{{o.output, dump_json(j)}};
  if (!o.dump.empty()) {
    Json d = envelope(FileKind::kRollouts);
    d["config"] = echo_json(cfg);
    d["params"] = params_json(params, layout);
    d["estimates"] = dump;
    outputs.emplace_back(o.dump, dump_json(d));
  }
  write_outputs(outputs);
  spdlog::info("estimate: {} x {} at ({}), mean ({}), trace of covariance {:.4g}", o.repeats, cfg.estimator.method,
               o.gains, fmt::join(std::vector<double>(mean.data(), mean.data() + mean.size()), ", "), cov.trace());
}

}  // namespace

void setup_estimate(CLI::App& sub) {
  auto o = std::make_shared<EstimateOptions>();
  sub.add_option("--method", o->method, "gradient estimator: " + names_or(estimator_names()) + " (estimator.method)");
  sub.add_option("--gains", o->gains, "the controller at which to estimate")->required();
  in_range(sub.add_option("--repeats", o->repeats, "number of independent estimates (default 100)"), 1, 100000000);
  sub.add_option("--episodes-per-estimate", o->episodes, "episodes per estimate (protocol.episodes_per_update)")
      ->default_str(kPresetDefault);
  sub.add_option("--seed", o->seed, "root seed (protocol.seed)")->default_str(kPresetDefault);
  sub.add_option("--noise", o->noise, "plant noise level (plant.noise_level)")->default_str(kPresetDefault);
  sub.add_option("-o,--output", o->output, "output JSON, - for stdout");
  sub.add_option("--dump", o->dump, "write every rollout of every estimate to this JSON file");
  add_config_options(sub, o->config);
  sub.callback([o, &sub] { run_estimate(*o, sub); });
}

}  // namespace pgbench::cli
