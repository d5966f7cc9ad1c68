#include "io/optimum_file.hpp"

#include <limits>

#include "config/load.hpp"
#include "core/error.hpp"
#include "core/input.hpp"
#include "io/context.hpp"
#include "io/envelope.hpp"
#include "io/sweep_index.hpp"
#include "registry/registry.hpp"

namespace pgbench {

OptimumFile parse_optimum(const Json& doc, const std::string& source) {
  const JsonIn root(doc, source);
  if (doc.is_object() && file_kind(doc) == FileKind::kResult)
    root.fail("not a result of pgbench optimum (it has runs and a curve: a train result)");
  if (!doc.is_object() || !doc.contains("exact") || !doc.contains("config"))
    root.fail("not a result of pgbench optimum (it has no exact and config)");
  // version 1 (no envelope) listed the repeats as repeats[], each with its restarts as runs[]
  const int version = read_envelope(root, FileKind::kOptimum);
  const char* per_repeat = version >= 2 ? "runs" : "repeats";
  const char* per_restart = version >= 2 ? "restarts" : "runs";
  OptimumFile o;
  o.source = source;
  o.exact = root.at("exact").boolean();
  if (o.exact)
    root.object({"kind", "schema_version", "context", "config", "exact", "horizon", "optimum", "dare"});
  else
    root.object({"kind", "schema_version", "context", "config", "exact", "budget", per_repeat, "mean_cost"});
  check_context(root.at("context"));
  // the echo holds the learning sections too (a file of an earlier version every section it had)
  o.config = config_from_echo(root.at("config"), Use::kFixedController, Echo::kWithForeign);
  o.config_doc = doc.at("config");
  const auto plant = make_plant(o.config);
  const std::size_t gains = param_layout(o.config, *plant).gains();
  const auto repeats = static_cast<std::size_t>(o.config.protocol.repeats);
  constexpr int kMax = std::numeric_limits<int>::max();
  if (o.exact) {
    if (root.at("horizon").int_in(1, kMax) != o.config.protocol.test_steps)
      root.at("horizon").fail("is not the config's protocol.test_steps (" +
                              std::to_string(o.config.protocol.test_steps) + ")");
    for (const char* part : {"optimum", "dare"}) {
      const JsonIn p = root.at(part);
      if (std::string(part) == "optimum")
        p.object({"gains", "cost", "gradient_norm", "iterations", "converged"});
      else
        p.object({"gains", "cost", "residual", "iterations", "trace_p"});
      p.at("gains").numbers_or_null(gains);
      p.at("cost").number_or_null();
      p.at("iterations").int_in(0, kMax);
    }
    root.at("optimum").at("converged").boolean();
    o.costs.assign(repeats, root.at("optimum").at("cost").number());
  } else {
    const JsonIn b = root.at("budget");
    b.object({"restarts", "evaluations_per_restart", "sigma0", "lqr_start"});
    o.restarts = b.at("restarts").int_in(1, kMax);
    o.evaluations = b.at("evaluations_per_restart").int_in(1, kMax);
    b.at("sigma0").number();
    b.at("lqr_start").boolean();
    const JsonIn per = root.at(per_repeat);
    per.array(repeats);
    for (std::size_t r = 0; r < repeats; ++r) {
      const JsonIn x = per[r];
      x.object({"repeat", "gains", "cost", "restart_cost_std", per_restart});
      if (x.at("repeat").int_in(0, kMax) != static_cast<int>(r)) x.at("repeat").fail("expected " + std::to_string(r));
      x.at("gains").numbers_or_null(gains);
      o.costs.push_back(x.at("cost").number());
      x.at("restart_cost_std").number_or_null();
      const std::size_t n = x.at(per_restart).array();
      for (std::size_t k = 0; k < n; ++k) {
        const JsonIn run = x.at(per_restart)[k];
        run.object({"from", "start", "gains", "cost", "evaluations"});
        run.at("from").string();
        run.at("start").numbers_or_null(gains);
        run.at("gains").numbers_or_null(gains);
        run.at("cost").number_or_null();
        run.at("evaluations").int_in(0, kMax);
      }
    }
    root.at("mean_cost").number_or_null();
  }
  return o;
}

OptimumFile read_optimum_file(const std::string& path) {
  return parse_optimum(parse_json_text(read_input_file(path), path), path);
}

}  // namespace pgbench
