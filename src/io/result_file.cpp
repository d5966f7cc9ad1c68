#include "io/result_file.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "config/load.hpp"
#include "core/error.hpp"
#include "core/input.hpp"
#include "experiment/train.hpp"
#include "io/context.hpp"
#include "io/envelope.hpp"
#include "methods/method.hpp"
#include "registry/registry.hpp"

namespace pgbench {
namespace {

Vec to_vec(const std::vector<double>& v) {
  Vec out(static_cast<Eigen::Index>(v.size()));
  for (std::size_t i = 0; i < v.size(); ++i) out[static_cast<Eigen::Index>(i)] = v[i];
  return out;
}

// {gains: [...], sigma?} as the layout's parameter vector; null entries are NaN (non-finite)
Vec read_params(const JsonIn& p, const ParamLayout& layout) {
  if (layout.learn_sigma)
    p.object({"gains", "sigma"});
  else
    p.object({"gains"});
  const auto gains = p.at("gains").numbers_or_null(layout.gains());
  Vec v(layout.size_i());
  v.head(layout.gains_i()) = to_vec(gains);
  if (layout.learn_sigma) v[layout.sigma_index_i()] = p.at("sigma").number_or_null();
  return v;
}

std::optional<int> opt_int(const JsonIn& v, int lo, int hi) {
  if (v.json().is_null()) return std::nullopt;
  return v.int_in(lo, hi);
}
std::optional<double> opt_number(const std::optional<JsonIn>& v) {
  if (!v || v->json().is_null()) return std::nullopt;
  return v->number();
}

}  // namespace

namespace {
// An echo of an earlier version held the default plant's initial-controller vectors whatever
// the plant (they were InitConfig's own defaults then). On another plant that has no default of
// its own for a vector, one that the run's init.kind does not read and that equals the default
// plant's decided nothing: it is read as absent, and its leaf (returned) is not part of what ran.
std::set<std::string> forgive_legacy_init(Config& cfg) {
  std::set<std::string> out;
  const std::string default_plant = PlantChoice{}.name;
  if (cfg.plant.name == default_plant) return out;
  const InitConfig old = find_plant(default_plant).init(), own = find_plant(cfg.plant.name).init();
  for (const InitVector& iv : init_vectors()) {
    std::vector<double>& v = cfg.init.*iv.field;
    if (!init_kind_reads(cfg.init.kind, iv.key) && !v.empty() && v == old.*iv.field && (own.*iv.field).empty()) {
      v.clear();
      out.insert(std::string("/init/") + iv.key);
    }
  }
  return out;
}

// The echo of an earlier version as this version echoes what it ran, by the registry's rows: a
// renamed updater (its former name and section) and every method's own upgrade.
Json upgrade_echo(const Json& echo) {
  Json out = echo;
  if (out.contains("updater") && out["updater"].is_object()) {
    Json& u = out["updater"];
    for (const UpdaterEntry& e : updater_table()) {
      if (!e.former_name) continue;
      if (u.contains("name") && u["name"] == e.former_name) u["name"] = e.name;
      std::string former_section = e.former_name;
      std::replace(former_section.begin(), former_section.end(), '-', '_');
      if (e.section && u.contains(former_section) && !u.contains(e.section)) {
        u[e.section] = u[former_section];
        u.erase(former_section);
      }
    }
  }
  for (const MethodEntry& m : method_table())
    if (m.upgrade_echo) m.upgrade_echo(out);
  return out;
}
}  // namespace

Config config_from_echo(const JsonIn& at, Use use, Echo kind) {
  at.object({"plant", "policy", "estimator", "updater", "init", "protocol"});
  const Json echo = upgrade_echo(at.json());
  Config cfg;
  std::vector<std::string> warnings;
  apply_json(echo, cfg, at.where(), &warnings);
  if (!warnings.empty())
    at.fail("the echo uses a key's old place (" + warnings.front() + "); not an echo of this version");
  resolve(cfg);
  const std::set<std::string> legacy = forgive_legacy_init(cfg);
  try {
    validate(cfg, use);
  } catch (const ConfigError& e) {
    at.fail(e.what());
  }
  // the whole resolved config of what ran (echo_json): what the file leaves out would be filled
  // with today's defaults
  std::map<std::string, const Json*> echoed;
  for (const auto& [path, v] : json_leaves(echo, "/")) echoed[path] = v;
  const Json ran = echo_json(cfg);
  for (const auto& [path, v] : json_leaves(ran, "/")) {
    const auto it = echoed.find(path);
    if (it == echoed.end())
      throw ConfigError(at.where() + path +
                        ": missing (a result echoes its whole resolved config; a gap would be filled with "
                        "defaults it was not run with)");
    if (*it->second != *v)
      throw ConfigError(at.where() + path + ": " + compact_json(*it->second) + ", while the config resolves it to " +
                        compact_json(*v) + " (an edited echo)");
  }
  // beside it, settings of components that did not run: an earlier version echoed every
  // section it had (apply_json checked their keys and types; they decide nothing); this
  // version's echo has none
  if (kind == Echo::kExact)
    for (const auto& [path, v] : echoed)
      if (!ran.contains(Json::json_pointer(path)) && !legacy.contains(path))
        throw ConfigError(at.where() + path + ": a setting of a component that did not run (" + method_label(cfg) +
                          " on " + cfg.plant.name + "); an echo of this version holds what ran and nothing else");
  return cfg;
}

bool method_has_offset(const Config& cfg, const ParamLayout& layout) {
  // an external method (protocol version 1) has none, and reading a file never starts its program
  if (find_method(cfg.estimator.method).kind == MethodKind::kExternal) return false;
  auto method = make_method(cfg, layout);
  method->reset(Vec::Zero(layout.size_i()), 0);
  return method->offset().size() > 0;
}

void check_run(const RunResult& r, const Config& cfg, const ParamLayout& layout, bool affine, const JsonIn& at) {
  const auto& p = cfg.protocol;
  const auto fail_at = [&](const std::string& field, const std::string& what) {
    throw ConfigError(at.where() + "/" + field + ": " + what);
  };
  if (r.repeat < 0 || r.repeat >= p.repeats)
    fail_at("repeat", std::to_string(r.repeat) + " outside the protocol's 0 .. " + std::to_string(p.repeats - 1));
  if (r.seed != repeat_seed(p.seed, static_cast<std::uint64_t>(r.repeat)))
    fail_at("seed", std::to_string(r.seed) + " is not repeat " + std::to_string(r.repeat) + "'s (" +
                        std::to_string(repeat_seed(p.seed, static_cast<std::uint64_t>(r.repeat))) + ")");
  const auto sized = [&](const Vec& v, std::size_t n, const std::string& what) {
    if (static_cast<std::size_t>(v.size()) != n)
      fail_at(what, std::to_string(v.size()) + " values, while the layout has " + std::to_string(n) + " (" +
                        std::to_string(layout.action_dim) + " action x " + std::to_string(layout.state_dim) +
                        " states" + (layout.learn_sigma ? " + sigma)" : ")"));
  };
  sized(r.initial_params, layout.size(), "initial");
  sized(r.final_params, layout.size(), "final");
  // the offset: exactly when the method's controller is affine
  if (affine && static_cast<std::size_t>(r.final_offset.size()) != layout.action_dim)
    fail_at("final_offset", std::to_string(r.final_offset.size()) + " values, while " + method_label(cfg) + " on " +
                                cfg.plant.name + " has " + std::to_string(layout.action_dim) + " (one per action)");
  if (!affine && r.final_offset.size() > 0)
    fail_at("final_offset", method_label(cfg) + " has no offset (its controller is linear)");
  const std::vector<int> points = evaluation_points(p);
  if (r.eval_episodes != points)
    fail_at("curve", "its episodes are not the protocol's " + std::to_string(points.size()) +
                         " evaluation points (0, " + std::to_string(p.eval_every) + ", ... " +
                         std::to_string(p.episodes) + ")");
  if (r.eval_costs.size() != points.size())
    fail_at("curve",
            std::to_string(r.eval_costs.size()) + " costs for " + std::to_string(points.size()) + " evaluation points");
  if (r.diverged != (r.diverged_at_episode >= 0))
    fail_at("diverged_at_episode", "must be given exactly for a diverged run");
  if (r.diverged_at_episode > p.episodes) fail_at("diverged_at_episode", "past the protocol's episodes");
  if (r.episodes_used < 0 || r.episodes_used > p.episodes) fail_at("episodes_used", "outside 0 .. episodes");
  if (r.updates < 0 || r.updates > r.episodes_used) fail_at("updates", "outside 0 .. episodes_used");
}

ResultFile parse_result(Json doc, const std::string& source) {
  ResultFile f;
  f.source = source;
  f.doc = std::move(doc);
  const JsonIn root(f.doc, f.source);
  if (!f.doc.is_object()) root.fail("not a train result (expected an object, got " + json_kind(f.doc) + ")");
  if (f.doc.contains("experiments"))
    root.fail("a sweep's index, not a train result: give one of its experiment files (" + source +
              "'s folder holds them)");
  if (file_kind(f.doc) == FileKind::kOptimum ||
      (f.doc.contains("exact") && f.doc.contains("config") && !f.doc.contains("runs")))
    root.fail("a result of pgbench optimum, not a train result");
  if (!f.doc.contains("runs") && !f.doc.contains("config"))
    root.fail("not a train result (a pgbench result file has config, runs, curve and summary)");
  f.schema_version = read_envelope(root, FileKind::kResult, {{kResultFormatV1, 1}, {kResultFormatV2, 2}});
  root.object({"kind", "schema_version", "format", "context", "config", "runs", "curve", "summary"});
  check_context(root.at("context"), false);

  // version 1 (or no format: older still) echoed every section of its time
  f.config =
      config_from_echo(root.at("config"), Use::kRecord, f.schema_version >= 2 ? Echo::kExact : Echo::kWithForeign);
  const auto plant = make_plant(f.config);
  f.layout = param_layout(f.config, *plant);
  const auto& p = f.config.protocol;
  const std::vector<int> points = evaluation_points(p);
  const bool affine = method_has_offset(f.config, f.layout);

  const JsonIn runs = root.at("runs");
  runs.array(static_cast<std::size_t>(p.repeats));
  for (std::size_t k = 0; k < static_cast<std::size_t>(p.repeats); ++k) {
    const JsonIn x = runs[k];
    x.object({"repeat", "seed", "seed_text", "initial", "final", "final_offset", "status", "error",
              "diverged_at_episode", "updates", "episodes_used", "curve", "final_exact_cost", "optimality_gap"});
    // a repeat whose external method failed is no result, and neither is the file: it says so
    if (x.at("status").string_in({"ok", "diverged", "error"}) == "error") {
      const auto e = x.find("error");
      x.at("status").fail("repeat " + std::to_string(k) + " failed (" + (e ? e->string() : std::string("no message")) +
                          "): this result is incomplete; run it again");
    }
    if (const auto e = x.find("error")) e->fail("is given only for a repeat whose status is error");
    ResultRun rr;
    RunResult& r = rr.run;
    r.repeat = x.at("repeat").int_in(0, p.repeats - 1);
    if (static_cast<std::size_t>(r.repeat) != k)
      x.at("repeat").fail("expected " + std::to_string(k) + " (runs in repeat order)");
    r.seed = x.at("seed").uint64();
    if (const auto t = x.find("seed_text"); t && t->string() != std::to_string(r.seed))
      t->fail("is not the seed " + std::to_string(r.seed));
    r.initial_params = read_params(x.at("initial"), f.layout);
    r.final_params = read_params(x.at("final"), f.layout);
    if (const auto o = x.find("final_offset")) r.final_offset = to_vec(o->numbers_or_null());
    r.diverged = x.at("status").string_in({"ok", "diverged"}) == "diverged";
    r.diverged_at_episode = opt_int(x.at("diverged_at_episode"), 0, p.episodes).value_or(-1);
    r.updates = x.at("updates").int_in(0, p.episodes);
    r.episodes_used = x.at("episodes_used").int_in(0, p.episodes);
    const JsonIn c = x.at("curve");
    c.object({"episode", "cost"});
    const std::size_t n = c.at("episode").array(points.size());
    for (std::size_t i = 0; i < n; ++i) r.eval_episodes.push_back(c.at("episode")[i].int_in(0, p.episodes));
    r.eval_costs = c.at("cost").numbers_or_null(points.size());
    if (const auto v = x.find("final_exact_cost")) rr.final_exact_cost = v->number_or_null();
    if (const auto v = x.find("optimality_gap")) rr.optimality_gap = v->number_or_null();
    check_run(r, f.config, f.layout, affine, x);
    f.runs.push_back(std::move(rr));
  }

  const JsonIn curve = root.at("curve");
  curve.array(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const JsonIn e = curve[i];
    e.object({"episode", "mean", "std", "ci95", "n"});
    CurvePoint pt;
    pt.episode = e.at("episode").int_in(0, p.episodes);
    if (pt.episode != points[i]) e.at("episode").fail("expected evaluation point " + std::to_string(points[i]));
    pt.mean = e.at("mean").number_or_null();
    pt.std = e.at("std").number_or_null();
    const auto ci = e.at("ci95").numbers_or_null(2);
    pt.ci95 = {ci[0], ci[1]};
    pt.n = e.at("n").int_in(0, p.repeats);
    f.curve.push_back(pt);
  }

  const JsonIn s = root.at("summary");
  s.object({"initial", "best", "best_episode", "episodes_to", "final", "diverged", "optimum_cost", "optimality_gap"});
  f.summary.curve.initial = s.at("initial").number_or_null();
  f.summary.curve.best = s.at("best").number();
  f.summary.curve.best_episode = s.at("best_episode").int_in(0, p.episodes);
  // the levels are the plant's (or protocol.levels) when the file was written: a name of this
  // plant's levels, or an absolute level's own text (an LQR file of an earlier version has "-120")
  const JsonIn to = s.at("episodes_to");
  if (!to.json().is_object()) to.fail("expected an object of levels, got " + json_kind(to.json()));
  f.levels = summary_levels(f.config, *plant);
  const std::vector<Level>& levels = f.levels;
  for (auto it = to.json().begin(); it != to.json().end(); ++it) {
    const JsonIn e = to.at(it.key());
    if (const std::string why = level_name_problem(it.key()); !why.empty()) e.fail(why);
    LevelReach r{it.key(), 0.0, opt_int(e, 0, p.episodes)};
    const auto own = std::find_if(levels.begin(), levels.end(), [&](const Level& l) { return l.name == r.name; });
    if (own != levels.end()) {
      r.value = own->value;
    } else if (const auto v = level_value(r.name)) {
      r.value = *v;
    } else {
      e.fail("not a level of this run (its plant's are " + level_names(levels) + ") nor a test return");
    }
    f.summary.curve.reached.push_back(r);
  }
  f.summary.optimum_cost = opt_number(s.find("optimum_cost"));
  if (const auto g = s.find("optimality_gap")) {
    g->object({"mean", "iqm", "runs", "infinite"});
    f.summary.gap_mean = opt_number(g->find("mean"));
    f.summary.gap_iqm = opt_number(g->find("iqm"));
    f.summary.gap_runs = g->at("runs").int_in(0, p.repeats);
    if (const auto v = g->find("infinite")) f.summary.gap_infinite = v->int_in(0, f.summary.gap_runs);
  }
  // final and diverged (version 3) restate the curve and the runs: they must agree with them
  const double last = f.curve.empty() ? std::nan("") : f.curve.back().mean;
  const auto diverged =
      static_cast<int>(std::count_if(f.runs.begin(), f.runs.end(), [](const ResultRun& r) { return r.run.diverged; }));
  f.summary.final = last;
  f.summary.diverged = diverged;
  if (f.schema_version >= 3) {
    const double final = s.at("final").number_or_null();
    if (!(final == last || (std::isnan(final) && std::isnan(last))))
      s.at("final").fail("is not the mean cost at the last evaluation point (" + compact_json(Json(last)) + ")");
    if (s.at("diverged").int_in(0, p.repeats) != diverged)
      s.at("diverged").fail("is not the number of diverged runs (" + std::to_string(diverged) + ")");
  } else {
    for (const char* key : {"final", "diverged"})
      if (const auto v = s.find(key))
        v->fail("is not a key of a version " + std::to_string(f.schema_version) + " file");
  }
  return f;
}

ResultFile read_result_file(const std::string& path) {
  return parse_result(parse_json_text(read_input_file(path), path), path);
}

}  // namespace pgbench
