#pragma once
// The schema of result files (docs/results.md): train results as JSON and as long-format CSV.
#include <functional>
#include <string>

#include "experiment/train.hpp"
#include "io/context.hpp"
#include "io/output.hpp"
#include "registry/run_config.hpp"

namespace pgbench {

// gains (and sigma, when the layout learns it)
Json params_json(const Vec& params, const ParamLayout& layout);
// The summary of a train result and a sweep index's entry: the curve's summary, its final mean
// cost and the number of diverged repeats.
Json summary_json(const TrainOutput& out);
Json curve_json(const std::vector<CurvePoint>& curve);
// context, config, runs, curve, summary
Json train_result_json(const Config& cfg, const TrainOutput& out, const RunContext& ctx);
// dump_json(train_result_json(...))'s bytes in pieces, one run at a time, to `sink`: what is held
// does not grow with the repeats (a sweep's result files)
void write_train_result(const Config& cfg, const TrainOutput& out, const RunContext& ctx,
                        const std::function<void(const std::string&)>& sink);
// header experiment,method,updater,repeat,seed,episode,cost,status (the first three as a sweep's
// curves.csv has them, so that the CSVs of several runs concatenate; experiment is `name`)
std::string train_curves_csv(const Config& cfg, const TrainOutput& out, const std::string& name);

}  // namespace pgbench
