#pragma once
// The schema of result files (docs/results.md): train results as JSON and as long-format CSV.
#include <string>

#include "experiment/train.hpp"
#include "io/context.hpp"
#include "io/output.hpp"
#include "registry/config.hpp"

namespace pgbench {

// gains (and sigma, when the layout learns it)
Json params_json(const Vec& params, const ParamLayout& layout);
Json summary_json(const CurveSummary& s);
Json curve_json(const std::vector<CurvePoint>& curve);
// context, config, runs, curve, summary
Json train_result_json(const Config& cfg, const TrainOutput& out, const RunContext& ctx);
// header repeat,seed,episode,cost,status
std::string train_curves_csv(const TrainOutput& out);

}  // namespace pgbench
