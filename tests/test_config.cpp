// Tests of config/load: strict JSON loading, --set overrides, validation, resolution and the
// generated reference of the Config tree.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include "config/load.hpp"
#include "core/error.hpp"
#include "core/file_kind.hpp"
#include "estimators/enac.hpp"
#include "estimators/fd.hpp"
#include "estimators/vpg.hpp"
#include "methods/ars.hpp"
#include "methods/cma_es_method.hpp"
#include "methods/pgpe.hpp"
#include "plant/cart_pole_config.hpp"
#include "registry/registry.hpp"
#include "registry/run_config.hpp"
#include "updaters/adam.hpp"
#include "updaters/fisher_step.hpp"
#include "updaters/rprop.hpp"

using pgbench::Config;
using pgbench::ConfigError;
using pgbench::Json;

namespace {

// Runs f and returns the message of the ConfigError it throws; fails the test otherwise.
std::string config_error(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  FAIL("expected a ConfigError");
  return {};
}

Config from_json_text(const std::string& text) {
  Config c;
  pgbench::apply_json(pgbench::parse_json_text(text, "test"), c, "test");
  return c;
}

std::string apply_json_error(const std::string& text) {
  return config_error([&] { from_json_text(text); });
}

std::string set_error(const std::string& assignment) {
  return config_error([&] {
    Config c;
    pgbench::apply_set(assignment, c);
  });
}

// The ConfigError of the registry's validate() on a config that loaded without error: component
// names (plant, estimator, updater) are read as any string and checked by validate().
std::string json_then_validate_error(const std::string& text) {
  Config c = from_json_text(text);
  return config_error([&] { pgbench::validate(c); });
}
std::string set_then_validate_error(const std::string& assignment) {
  Config c;
  pgbench::apply_set(assignment, c);
  return config_error([&] { pgbench::validate(c); });
}

std::string validate_error(const std::function<void(Config&)>& change) {
  Config c;
  change(c);
  return config_error([&] { pgbench::validate(c); });
}

// JSON pointers of all leaves (non-object values) of a JSON tree.
void leaves(const Json& j, const std::string& path, std::vector<std::string>& out) {
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string p = path + "/" + it.key();
    if (it->is_object())
      leaves(*it, p, out);
    else
      out.push_back(p);
  }
}

// A config in which every field differs from its default.
Config changed_config() {
  Config c;
  c.plant_params<pgbench::CartPoleConfig>().mass_cart = 1.5;
  c.plant_params<pgbench::CartPoleConfig>().mass_pole = 0.2;
  c.plant_params<pgbench::CartPoleConfig>().half_length = 0.6;
  c.plant_params<pgbench::CartPoleConfig>().gravity = 9.0;
  c.plant_params<pgbench::CartPoleConfig>().dt = 0.01;
  c.plant_params<pgbench::CartPoleConfig>().rk4_substeps = 4;
  c.plant_params<pgbench::CartPoleConfig>().kernel = "scalar";
  c.plant_params<pgbench::CartPoleConfig>().clip_force = false;
  c.plant_params<pgbench::CartPoleConfig>().early_exit = false;
  c.plant_params<pgbench::CartPoleConfig>().force_limit = 12.0;
  c.plant_params<pgbench::CartPoleConfig>().fail_angle = 0.8;
  c.plant_params<pgbench::CartPoleConfig>().fail_position = 2.0;
  c.plant_params<pgbench::CartPoleConfig>().target_angle = 0.04;
  c.plant_params<pgbench::CartPoleConfig>().target_position = 0.06;
  c.plant_params<pgbench::CartPoleConfig>().noise_level = 0.1;
  c.plant_params<pgbench::CartPoleConfig>().noise_std_factors = {1.0, 1.5, 2.5, 3.0};
  c.policy.sigma = 0.5;
  c.policy.learn_sigma = true;
  c.policy.sigma_min = 0.1;
  c.estimator.method = "enac";
  c.estimator.scale = "sum";
  c.section<pgbench::FdConfig>("fd").variant = "sequential";
  c.section<pgbench::FdConfig>("fd").delta_max = 1.0;
  c.section<pgbench::FdConfig>("fd").perturbations_per_parameter = 3;
  c.section<pgbench::FdConfig>("fd").common_random_numbers = false;
  c.section<pgbench::VpgConfig>("vpg").baseline = "none";
  c.section<pgbench::EnacConfig>("enac").ridge = 1e-6;
  c.updater.name = "irprop+";
  c.updater.lr = 0.05;
  c.section<pgbench::RpropConfig>("rprop") = {0.4, 1.3, 0.2, 0.001, 4.0};
  c.section<pgbench::AdamConfig>("adam") = {0.01, 0.8, 0.99, 1e-6};
  c.section<pgbench::FisherStepConfig>("fisher_step").step_length = 0.05;
  c.section<pgbench::PgpeConfig>("pgpe") = {0.3, 0.2, 1.5, 0.01, false, 0.8, false, true};
  c.section<pgbench::ArsConfig>("ars") = {0.05, 0.1, 2, true, true};
  c.section<pgbench::CmaEsMethodConfig>("cmaes") = {0.5, 12, 2, true, true};
  c.init.kind = "uniform";
  c.init.low = {-1.0, -2.0, -3.0, -4.0};
  c.init.high = {1.0, 2.0, 3.0, 4.0};
  c.init.gains = {10.0, 2.0, 0.1, 0.5};
  c.init.stab_low = {1.0, 1.0, 1.0, 1.0};
  c.init.stab_high = {2.0, 2.0, 2.0, 2.0};
  c.protocol.episodes = 1000;
  c.protocol.episodes_per_update = 20;  // eNAC learning sigma: 6 unknowns, so at least 7
  c.protocol.train_steps = 100;
  c.protocol.eval_every = 40;
  c.protocol.test_episodes = 10;
  c.protocol.test_steps = 250;
  c.protocol.repeats = 3;
  c.protocol.seed = 18446744073709551557ULL;  // above INT64_MAX
  c.plant_params<pgbench::CartPoleConfig>().start.angle = 0.1;
  c.plant_params<pgbench::CartPoleConfig>().start.position = 0.25;
  return c;
}

}  // namespace

TEST_CASE("config: to_json of the defaults holds the paper's values", "[config]") {
  const Json j = pgbench::to_json(Config{});
  CHECK(j.at("plant").at("name") == "cartpole");
  CHECK(j.at("plant").at("mass_cart") == 1.0);
  CHECK(j.at("plant").at("mass_pole") == 0.1);
  CHECK(j.at("plant").at("half_length") == 0.5);
  CHECK(j.at("plant").at("gravity") == 9.81);
  CHECK(j.at("plant").at("dt") == 0.02);
  CHECK(j.at("plant").at("force_limit") == 10.0);
  CHECK(j.at("plant").at("noise_std_factors") == Json::array({0.5, 2.0, 2.0, 2.0}));
  CHECK(j.at("updater").at("lr").is_null());
  CHECK(j.at("protocol").at("seed") == 1);
  // sections in describe() order
  std::vector<std::string> keys;
  for (auto it = j.begin(); it != j.end(); ++it) keys.push_back(it.key());
  CHECK(keys == std::vector<std::string>{"plant", "policy", "estimator", "updater", "init", "protocol"});
}

TEST_CASE("config: to_json and apply_json round-trip", "[config]") {
  // the defaults
  {
    const Json j = pgbench::to_json(Config{});
    Config c;
    pgbench::apply_json(j, c, "roundtrip");
    CHECK(pgbench::to_json(c) == j);
  }
  // a config with every field changed, read onto the defaults, through text
  {
    const Config changed = changed_config();
    const Json j = pgbench::to_json(changed);
    CHECK(j != pgbench::to_json(Config{}));
    // every leaf differs from its default, so the round trip below checks every field; a
    // component's section that changed_config() leaves whole at its defaults (one added after
    // it was written) is skipped, a section it changes in part is not
    std::vector<std::string> ptrs;
    leaves(j, "", ptrs);
    const Json defaults = pgbench::to_json(Config{});
    const auto section_of = [](const std::string& p) {  // "/estimator/fd/h" -> "/estimator/fd"
      const auto second = p.find('/', 1);
      const auto third = second == std::string::npos ? second : p.find('/', second + 1);
      return third == std::string::npos ? std::string() : p.substr(0, third);
    };
    std::set<std::string> touched;
    for (const auto& p : ptrs)
      if (j.at(Json::json_pointer(p)) != defaults.at(Json::json_pointer(p))) touched.insert(section_of(p));
    for (const auto& p : ptrs) {
      if (p == "/plant/name") continue;  // the registry holds one plant only
      const std::string sec = section_of(p);
      if (sec.rfind("/plant", 0) != 0 && !sec.empty() && !touched.count(sec)) continue;
      INFO(p);
      CHECK(j.at(Json::json_pointer(p)) != defaults.at(Json::json_pointer(p)));
    }
    const Config c = from_json_text(j.dump(2));
    CHECK(pgbench::to_json(c) == j);
    CHECK(c.protocol.seed == 18446744073709551557ULL);
    CHECK(c.updater.lr == 0.05);
    CHECK(c.init.high == std::vector<double>{1.0, 2.0, 3.0, 4.0});
  }
  // a partial document only touches its keys
  {
    const Config c = from_json_text(R"({"plant": {"noise_level": 0.25}, "protocol": {"start": {"angle": 0.3}}})");
    Config expected;
    expected.plant_params<pgbench::CartPoleConfig>().noise_level = 0.25;
    expected.plant_params<pgbench::CartPoleConfig>().start.angle = 0.3;
    CHECK(pgbench::to_json(c) == pgbench::to_json(expected));
  }
  // an integer-valued number is accepted for an int field; null clears an optional
  {
    const Config c = from_json_text(R"({"plant": {"rk4_substeps": 3.0}, "updater": {"lr": null}})");
    CHECK(c.plant_params<pgbench::CartPoleConfig>().rk4_substeps == 3);
    CHECK_FALSE(c.updater.lr.has_value());
  }
  // the top level may carry "$schema" and "description"
  CHECK_NOTHROW(from_json_text(R"({"$schema": "x", "description": "y"})"));
}

TEST_CASE("config: apply_json rejects unknown keys with a suggestion", "[config]") {
  const std::string e = apply_json_error(R"({"plant": {"mas_cart": 1}})");
  CHECK_THAT(e, Catch::Contains("/plant/mas_cart") && Catch::Contains("mass_cart") && Catch::Contains("unknown key"));
  CHECK_THAT(e, Catch::StartsWith("test: "));
  CHECK_THAT(apply_json_error(R"({"plnt": {}})"), Catch::Contains("/plnt") && Catch::Contains("\"plant\""));
  CHECK_THAT(apply_json_error(R"({"plant": {"start": {"angel": 0.1}}})"),
             Catch::Contains("/plant/start/angel") && Catch::Contains("angle"));
  // at the deprecated place (/protocol/start), the key is named at its new one
  CHECK_THAT(apply_json_error(R"({"protocol": {"start": {"angel": 0.1}}})"),
             Catch::Contains("/plant/start/angel") && Catch::Contains("angle"));
  // no suggestion for a key unlike every candidate
  const std::string far = apply_json_error(R"({"plant": {"completely_different_thing": 1}})");
  CHECK_THAT(far, Catch::Contains("/plant/completely_different_thing"));
  CHECK_THAT(far, !Catch::Contains("did you mean"));
  // "$schema" is only allowed at the top
  CHECK_THAT(apply_json_error(R"({"plant": {"$schema": 1}})"), Catch::Contains("/plant/$schema"));
}

TEST_CASE("config: apply_json rejects wrong types", "[config]") {
  CHECK_THAT(apply_json_error(R"({"plant": {"dt": "0.02"}})"),
             Catch::Contains("/plant/dt") && Catch::Contains("expected a number"));
  CHECK_THAT(apply_json_error(R"({"plant": {"rk4_substeps": 1.5}})"),
             Catch::Contains("/plant/rk4_substeps") && Catch::Contains("integer"));
  CHECK_THAT(apply_json_error(R"({"protocol": {"train_steps": 1e12}})"),
             Catch::Contains("/protocol/train_steps") && Catch::Contains("integer"));
  CHECK_THAT(apply_json_error(R"({"protocol": {"seed": -1}})"), Catch::Contains("/protocol/seed"));
  CHECK_THAT(apply_json_error(R"({"protocol": {"seed": 1.5}})"), Catch::Contains("/protocol/seed"));
  CHECK_THAT(apply_json_error(R"({"plant": {"clip_force": 1}})"),
             Catch::Contains("/plant/clip_force") && Catch::Contains("true or false"));
  CHECK_THAT(apply_json_error(R"({"plant": {"name": 3}})"),
             Catch::Contains("/plant/name") && Catch::Contains("expected a string"));
  CHECK_THAT(apply_json_error(R"({"plant": {"noise_std_factors": [1, 2, 3]}})"),
             Catch::Contains("/plant/noise_std_factors") && Catch::Contains("4 numbers"));
  CHECK_THAT(apply_json_error(R"({"init": {"gains": [1, 2, "x", 4]}})"), Catch::Contains("/init/gains/2"));
  CHECK_THAT(apply_json_error(R"({"plant": 5})"), Catch::Contains("/plant") && Catch::Contains("object"));
  CHECK_THAT(apply_json_error(R"({"updater": {"lr": "fast"}})"), Catch::Contains("/updater/lr"));
  CHECK_THAT(apply_json_error("[1, 2]"), Catch::Contains("object"));
}

TEST_CASE("config: a bad choice or component name is rejected with a suggestion", "[config]") {
  // component names are any string to apply_json; the registry's validate() rejects an unknown one
  CHECK(from_json_text(R"({"estimator": {"method": "enak"}})").estimator.method == "enak");
  const std::string e = json_then_validate_error(R"({"estimator": {"method": "enak"}})");
  CHECK_THAT(e, Catch::Contains("/estimator/method") && Catch::Contains("\"enak\"") &&
                    Catch::Contains("did you mean \"enac\"") && Catch::Contains("fd, vpg, reinforce, enac, pgpe"));
  CHECK_THAT(json_then_validate_error(R"({"updater": {"name": "rprp"}})"), Catch::Contains("did you mean \"rprop\""));
  // the updater that was `natural` is `fisher-step`: the old name says so, its old section still reads
  CHECK_THAT(json_then_validate_error(R"({"updater": {"name": "natural"}})"),
             Catch::Contains("/updater/name") && Catch::Contains("\"natural\" is now \"fisher-step\""));
  Config moved;
  std::vector<std::string> warnings;
  pgbench::apply_json(
      pgbench::parse_json_text(R"({"updater": {"name": "fisher-step", "natural": {"step_length": 0.05}}})", "old"),
      moved, "old.json", &warnings);
  CHECK(moved.section<pgbench::FisherStepConfig>("fisher_step").step_length == 0.05);
  REQUIRE(warnings.size() == 1);
  CHECK_THAT(warnings[0], Catch::Contains("/updater/natural") && Catch::Contains("/updater/fisher_step"));
  // the plant's name is checked on loading: it says which keys /plant has
  CHECK_THAT(apply_json_error(R"({"plant": {"name": "acrobot"}})"),
             Catch::Contains("/plant/name") && Catch::Contains("\"acrobot\"") && Catch::Contains("cartpole"));
  // a fixed choice is rejected by apply_json itself
  CHECK_THAT(apply_json_error(R"({"estimator": {"fd": {"variant": "regresion"}}})"),
             Catch::Contains("/estimator/fd/variant") && Catch::Contains("did you mean \"regression\""));
  // a choice is case-sensitive
  CHECK_THAT(json_then_validate_error(R"({"estimator": {"method": "VPG"}})"), Catch::Contains("/estimator/method"));
}

TEST_CASE("config: parse_json_text reports line and column of a syntax error", "[config]") {
  const std::string text = "{\n  \"plant\": {\n    \"dt\": ,\n  }\n}\n";
  const std::string e = config_error([&] { pgbench::parse_json_text(text, "preset.json"); });
  CHECK_THAT(e, Catch::StartsWith("preset.json:3:11: malformed JSON"));
  // an error on the first line
  const std::string e1 = config_error([] { pgbench::parse_json_text("{\"a\" 1}", "x.json"); });
  CHECK_THAT(e1, Catch::StartsWith("x.json:1:6:"));
  // well-formed text parses
  const Json j = pgbench::parse_json_text("{\"a\": [1, 2]}", "ok.json");
  CHECK(j.at("a").size() == 2);
}

TEST_CASE("config: apply_set with dotted and pointer paths", "[config]") {
  Config c;
  pgbench::apply_set("plant.noise_level=0.1", c);
  CHECK(c.plant_params<pgbench::CartPoleConfig>().noise_level == 0.1);
  pgbench::apply_set("/plant/dt=0.01", c);
  CHECK(c.plant_params<pgbench::CartPoleConfig>().dt == 0.01);
  pgbench::apply_set("protocol.start.angle=0.15", c);
  CHECK(c.plant_params<pgbench::CartPoleConfig>().start.angle == 0.15);
  pgbench::apply_set("plant.rk4_substeps=5", c);
  CHECK(c.plant_params<pgbench::CartPoleConfig>().rk4_substeps == 5);
  pgbench::apply_set("protocol.seed=12345678901234567890", c);
  CHECK(c.protocol.seed == 12345678901234567890ULL);
  // booleans
  pgbench::apply_set("plant.clip_force=false", c);
  CHECK_FALSE(c.plant_params<pgbench::CartPoleConfig>().clip_force);
  // a bare word is a string; a quoted JSON string too
  pgbench::apply_set("estimator.method=enac", c);
  CHECK(c.estimator.method == "enac");
  pgbench::apply_set("updater.name=\"irprop-\"", c);
  CHECK(c.updater.name == "irprop-");
  pgbench::apply_set("updater.name=irprop+", c);
  CHECK(c.updater.name == "irprop+");
  // arrays
  pgbench::apply_set("init.gains=[1, 2.5, 3, 4]", c);
  CHECK(c.init.gains == std::vector<double>{1.0, 2.5, 3.0, 4.0});
  // null clears the optional learning rate
  pgbench::apply_set("updater.lr=0.5", c);
  CHECK(c.updater.lr == 0.5);
  pgbench::apply_set("updater.lr=null", c);
  CHECK_FALSE(c.updater.lr.has_value());
  // nothing else changed
  Config expected;
  expected.plant_params<pgbench::CartPoleConfig>().noise_level = 0.1;
  expected.plant_params<pgbench::CartPoleConfig>().dt = 0.01;
  expected.plant_params<pgbench::CartPoleConfig>().start.angle = 0.15;
  expected.plant_params<pgbench::CartPoleConfig>().rk4_substeps = 5;
  expected.protocol.seed = 12345678901234567890ULL;
  expected.plant_params<pgbench::CartPoleConfig>().clip_force = false;
  expected.estimator.method = "enac";
  expected.updater.name = "irprop+";
  expected.init.gains = {1.0, 2.5, 3.0, 4.0};
  CHECK(pgbench::to_json(c) == pgbench::to_json(expected));
}

TEST_CASE("config: apply_set rejects unknown keys and bad values", "[config]") {
  CHECK_THAT(set_error("plant.noise_levl=0.1"), Catch::Contains("/plant/noise_levl") &&
                                                    Catch::Contains("unknown key") &&
                                                    Catch::Contains("/plant/noise_level"));
  CHECK_THAT(set_error("/plant/noise_levl=0.1"), Catch::Contains("/plant/noise_level"));
  CHECK_THAT(set_error("plant=1"), Catch::Contains("unknown key"));  // a section is not a leaf
  CHECK_THAT(set_error("plant.dt"), Catch::Contains("key=value"));
  CHECK_THAT(set_error("=3"), Catch::Contains("key=value"));
  CHECK_THAT(set_error("plant.dt=fast"), Catch::Contains("/plant/dt") && Catch::Contains("expected a number"));
  CHECK_THAT(set_error("plant.rk4_substeps=2.5"), Catch::Contains("integer"));
  CHECK_THAT(set_then_validate_error("estimator.method=enak"), Catch::Contains("did you mean \"enac\""));
  CHECK_THAT(set_error("plant.clip_force=yes"), Catch::Contains("true or false"));
  // the message names the override
  CHECK_THAT(set_error("plant.dt=fast"), Catch::StartsWith("--set plant.dt=fast"));
}

TEST_CASE("config: validate accepts the defaults and rejects out-of-range values", "[config]") {
  {
    Config c;
    CHECK_NOTHROW(pgbench::validate(c));
    Config changed = changed_config();
    CHECK_NOTHROW(pgbench::validate(changed));
  }
  CHECK_THAT(validate_error([](Config& c) { c.plant_params<pgbench::CartPoleConfig>().dt = 0.0; }),
             Catch::Contains("/plant/dt") && Catch::Contains("out of range"));
  CHECK_THAT(validate_error([](Config& c) { c.plant_params<pgbench::CartPoleConfig>().dt = -0.02; }),
             Catch::Contains("/plant/dt"));
  CHECK_THAT(validate_error([](Config& c) {
               c.plant_params<pgbench::CartPoleConfig>().dt = std::numeric_limits<double>::quiet_NaN();
             }),
             Catch::Contains("/plant/dt"));
  CHECK_THAT(validate_error([](Config& c) { c.plant_params<pgbench::CartPoleConfig>().mass_cart = 0.0; }),
             Catch::Contains("/plant/mass_cart"));
  CHECK_THAT(validate_error([](Config& c) { c.plant_params<pgbench::CartPoleConfig>().mass_pole = -0.1; }),
             Catch::Contains("/plant/mass_pole"));
  CHECK_THAT(validate_error([](Config& c) { c.plant_params<pgbench::CartPoleConfig>().noise_level = -0.01; }),
             Catch::Contains("/plant/noise_level"));
  CHECK_THAT(validate_error([](Config& c) { c.plant_params<pgbench::CartPoleConfig>().noise_std_factors[2] = -1.0; }),
             Catch::Contains("/plant/noise_std_factors/2"));
  CHECK_THAT(validate_error([](Config& c) { c.protocol.train_steps = 0; }), Catch::Contains("/protocol/train_steps"));
  CHECK_THAT(validate_error([](Config& c) { c.plant_params<pgbench::CartPoleConfig>().rk4_substeps = 0; }),
             Catch::Contains("/plant/rk4_substeps"));
  CHECK_THAT(validate_error([](Config& c) { c.updater.lr = 0.0; }), Catch::Contains("/updater/lr"));
  CHECK_THAT(validate_error([](Config& c) { c.section<pgbench::RpropConfig>("rprop").eta_minus = 1.5; }),
             Catch::Contains("/updater/rprop/eta_minus"));
  CHECK_THAT(validate_error([](Config& c) { c.estimator.method = "bogus"; }), Catch::Contains("/estimator/method"));
  // cross-field checks
  CHECK_THAT(validate_error([](Config& c) { c.plant_params<pgbench::CartPoleConfig>().target_angle = 0.7; }),
             Catch::Contains("/plant/target_angle"));
  CHECK_THAT(validate_error([](Config& c) { c.init.low[1] = 100.0; }), Catch::Contains("/init/low/1"));
  CHECK_THAT(validate_error([](Config& c) { c.section<pgbench::RpropConfig>("rprop").delta0 = 10.0; }),
             Catch::Contains("/updater/rprop/delta0"));
  // the bounds of closed ranges are allowed
  {
    Config c;
    c.plant_params<pgbench::CartPoleConfig>().rk4_substeps = 1;
    c.protocol.train_steps = 1;
    c.plant_params<pgbench::CartPoleConfig>().noise_level = 0.0;
    c.section<pgbench::RpropConfig>("rprop").eta_minus = 1.0;
    CHECK_NOTHROW(pgbench::validate(c));
  }
}

TEST_CASE("config: resolve fills the learning rate by method", "[config]") {
  const auto lr_for = [](const std::string& method) {
    Config c;
    c.estimator.method = method;
    pgbench::resolve(c);
    REQUIRE(c.updater.lr.has_value());
    return *c.updater.lr;
  };
  CHECK(lr_for("fd") == 0.001);
  CHECK(lr_for("vpg") == 0.2);
  CHECK(lr_for("enac") == 0.01);
  // an explicit rate is kept
  Config c;
  c.estimator.method = "fd";
  c.updater.lr = 0.3;
  pgbench::resolve(c);
  CHECK(c.updater.lr == 0.3);
}

TEST_CASE("config: load_config applies preset then overrides, read_json_file errors", "[config]") {
  const auto path = std::filesystem::temp_directory_path() / "pgbench_test_config_preset.json";
  {
    std::ofstream out(path);
    out << R"({"plant": {"noise_level": 0.2, "dt": 0.01}, "estimator": {"method": "fd"}})";
  }
  const Config c = pgbench::load_config(path.string(), {"plant.noise_level=0.3", "updater.name=gd"});
  CHECK(c.plant_params<pgbench::CartPoleConfig>().noise_level == 0.3);  // --set beats the preset
  CHECK(c.plant_params<pgbench::CartPoleConfig>().dt == 0.01);
  CHECK(c.estimator.method == "fd");
  CHECK(c.updater.name == "gd");
  const Config d = pgbench::load_config("", {});
  CHECK(pgbench::to_json(d) == pgbench::to_json(Config{}));
  // errors in a preset name the file
  {
    std::ofstream out(path);
    out << "{\"plant\": {\"dt\": 1,}}";
  }
  CHECK_THAT(config_error([&] { pgbench::load_config(path.string(), {}); }), Catch::StartsWith(path.string() + ":1:"));
  std::filesystem::remove(path);
  CHECK_THROWS_AS(pgbench::read_json_file(path.string()), pgbench::InputError);
}

TEST_CASE("config: config_reference_markdown documents every key", "[config]") {
  const std::string md = pgbench::config_reference_markdown();
  for (const char* section : {"/plant", "/policy", "/estimator", "/updater", "/init", "/protocol"}) {
    INFO(section);
    CHECK_THAT(md, Catch::Contains(std::string("### `") + section + "`"));
  }
  std::vector<std::string> ptrs;
  leaves(pgbench::to_json(Config{}), "", ptrs);
  CHECK(ptrs.size() > 40);
  for (const auto& p : ptrs) {
    INFO(p);
    CHECK_THAT(md, Catch::Contains("| `" + p + "` |"));
  }
  // defaults and units appear in the rows
  CHECK_THAT(md, Catch::Contains("| `/plant/dt` | number | s | `0.02` |"));
  CHECK_THAT(md, Catch::Contains("| `/updater/lr` | number or null |"));
}

TEST_CASE("config: edit_distance and did_you_mean", "[config]") {
  CHECK(pgbench::edit_distance("kitten", "sitting") == 3);
  CHECK(pgbench::edit_distance("", "abc") == 3);
  CHECK(pgbench::edit_distance("same", "same") == 0);
  CHECK(pgbench::did_you_mean("mas_cart", {"mass_pole", "mass_cart", "dt"}) == "mass_cart");
  CHECK(pgbench::did_you_mean("zzzzzzzz", {"mass_pole", "mass_cart"}).empty());
  CHECK(pgbench::did_you_mean("x", {}).empty());
}

TEST_CASE("config: invalid UTF-8 in a value is rejected with a ConfigError, not a crash", "[config]") {
  // found by fuzz_set: the message quoted the value with nlohmann's dump(), which throws on
  // invalid UTF-8; messages now replace such bytes
  pgbench::Config cfg;
  CHECK_THROWS_AS(pgbench::apply_set("init.gains=[\xc6,2,3,4]", cfg), pgbench::ConfigError);
  {  // a component name: accepted by apply_set, rejected by the registry's validate()
    pgbench::Config c;
    CHECK_THROWS_AS(
        [&] {
          pgbench::apply_set("estimator.method=\xff\xfe", c);
          pgbench::validate(c);
        }(),
        pgbench::ConfigError);
  }
  CHECK_THROWS_AS(
      pgbench::apply_json(pgbench::Json::parse("{\"init\": {\"gains\": [\"\\u00ff\", 1, 2, 3]}}"), cfg, "t"),
      pgbench::ConfigError);
}

TEST_CASE("config: the learning schedule is checked for learning runs only", "[config]") {
  pgbench::Config cfg;
  cfg.protocol.episodes_per_update = 7;  // eval_every 50 is not a multiple of 7
  pgbench::resolve(cfg);
  CHECK_THROWS_AS(pgbench::validate(cfg), pgbench::ConfigError);
  CHECK_NOTHROW(pgbench::validate(cfg, pgbench::Use::kFixedController));  // estimate, evaluate
  cfg.protocol.eval_every = 70;
  cfg.protocol.episodes = 49980;  // 714 updates of 7; the end (49,980) is one more evaluation
  CHECK_NOTHROW(pgbench::validate(cfg));
  cfg.protocol.episodes = 49990;
  CHECK_THROWS_AS(pgbench::validate(cfg), pgbench::ConfigError);
  // the recorded batch bound holds for every use
  cfg.protocol.episodes_per_update = 1000000;
  cfg.protocol.train_steps = 10000000;
  CHECK_THROWS_AS(pgbench::validate(cfg, pgbench::Use::kFixedController), pgbench::ConfigError);
}

TEST_CASE("config: a moved key is read at its old place with a deprecation warning", "[config]") {
  // /protocol/start is now /plant/start (the start distribution belongs to the plant)
  Config c;
  std::vector<std::string> warnings;
  pgbench::apply_json(pgbench::parse_json_text(R"({"protocol": {"start": {"angle": 0.1}, "episodes": 100}})", "old"), c,
                      "old.json", &warnings);
  CHECK(c.plant_params<pgbench::CartPoleConfig>().start.angle == 0.1);
  CHECK(c.protocol.episodes == 100);
  REQUIRE(warnings.size() == 1);
  CHECK_THAT(warnings[0], Catch::Contains("old.json") && Catch::Contains("/protocol/start") &&
                              Catch::Contains("deprecated") && Catch::Contains("/plant/start"));
  // the echo has it at the new place only
  const Json j = pgbench::to_json(c);
  CHECK(j.at("plant").at("start").at("angle") == 0.1);
  CHECK_FALSE(j.at("protocol").contains("start"));
  // --set with the old path
  warnings.clear();
  pgbench::apply_set("protocol.start.position=0.3", c, &warnings);
  CHECK(c.plant_params<pgbench::CartPoleConfig>().start.position == 0.3);
  CHECK(warnings.size() == 1);
  // both places at once is ambiguous
  CHECK_THAT(apply_json_error(R"({"protocol": {"start": {"angle": 0.1}}, "plant": {"start": {"angle": 0.2}}})"),
             Catch::Contains("/protocol/start") && Catch::Contains("/plant/start"));
}

TEST_CASE("config: a config copies its components' sections by value", "[config]") {
  Config a;
  a.section<pgbench::FdConfig>("fd").delta_max = 0.5;
  a.plant_params<pgbench::CartPoleConfig>().mass_cart = 2.0;
  Config b = a;
  b.section<pgbench::FdConfig>("fd").delta_max = 0.25;
  b.plant_params<pgbench::CartPoleConfig>().mass_cart = 3.0;
  CHECK(a.section<pgbench::FdConfig>("fd").delta_max == 0.5);
  CHECK(a.plant_params<pgbench::CartPoleConfig>().mass_cart == 2.0);
  CHECK(b.section<pgbench::FdConfig>("fd").delta_max == 0.25);
  a = b;
  CHECK(a.plant_params<pgbench::CartPoleConfig>().mass_cart == 3.0);
  // every registered component's section is in the whole tree, in table order
  const Json j = pgbench::to_json(Config{});
  for (const auto& e : pgbench::method_table())
    if (e.section) CHECK(j.at("estimator").contains(e.section));
  for (const auto& e : pgbench::updater_table())
    if (e.section) CHECK(j.at("updater").contains(e.section));
  // asking for a section under another type is a bug, not a config error
  CHECK_THROWS_AS(a.section<pgbench::VpgConfig>("fd"), std::logic_error);
}

TEST_CASE("config: a result echoes what ran: the chosen components' sections only", "[config]") {
  // the default, VPG with Rprop on the cart-pole: the vpg and rprop sections, no other
  const Json vpg = pgbench::echo_json(Config{});
  CHECK(vpg.at("estimator").at("method") == "vpg");
  CHECK(vpg.at("estimator").contains("scale"));
  CHECK(vpg.at("estimator").contains("vpg"));
  for (const char* other : {"fd", "enac", "pgpe", "ars", "cmaes"}) CHECK_FALSE(vpg.at("estimator").contains(other));
  CHECK(vpg.at("updater").contains("rprop"));
  for (const char* other : {"adam", "fisher_step"}) CHECK_FALSE(vpg.at("updater").contains(other));
  CHECK(vpg.at("plant").at("name") == "cartpole");
  CHECK_FALSE(vpg.at("plant").contains("A"));  // an LQR key
  // apart from the sections left out, it is the whole tree
  const Json full = pgbench::to_json(Config{});
  // but for the execution settings, which change no number (plant.early_exit)
  Json full_plant = full.at("plant");
  full_plant.erase("early_exit");
  CHECK(vpg.at("plant") == full_plant);
  for (const char* k : {"policy", "init", "protocol"}) CHECK(vpg.at(k) == full.at(k));
  // reinforce shares vpg's section; gd has none
  Config r = pgbench::load_config("", {"estimator.method=reinforce", "updater.name=gd"});
  pgbench::resolve(r);
  const Json rj = pgbench::echo_json(r);
  CHECK(rj.at("estimator").contains("vpg"));
  CHECK(rj.at("updater").size() == 2);  // name and lr
  // a direct-search method: its own section, no gradient settings and no /updater
  Config c = pgbench::load_config("", {"estimator.method=cmaes", "plant.name=lqr"});
  pgbench::resolve(c);
  const Json cj = pgbench::echo_json(c);
  CHECK(cj.at("estimator").size() == 2);  // method and cmaes
  CHECK(cj.at("estimator").contains("cmaes"));
  CHECK_FALSE(cj.contains("updater"));
  CHECK(cj.at("plant").contains("A"));
  // the echo loads back to the same config
  Config back;
  pgbench::apply_json(cj, back, "echo");
  pgbench::resolve(back);
  CHECK(pgbench::echo_json(back) == cj);
}

TEST_CASE("config: file_kind knows every section of a preset and tells the other kinds of file apart", "[config]") {
  using pgbench::file_kind;
  using pgbench::FileKind;
  // each top-level section of a resolved config, alone, is a preset
  const Json echo = pgbench::echo_json(Config{});
  for (auto it = echo.begin(); it != echo.end(); ++it) {
    INFO(it.key());
    CHECK(file_kind(Json{{it.key(), it.value()}}) == FileKind::kPreset);
  }
  CHECK(file_kind(echo) == FileKind::kPreset);
  CHECK(file_kind(Json::parse(R"({"experiments": [], "description": "d"})")) == FileKind::kSweepFile);
  CHECK(file_kind(Json::parse(R"({"configurations": 9, "methods": []})")) == FileKind::kTuneFile);
  CHECK(file_kind(Json::parse(R"({"format": "pgbench-tune/2", "configurations": 9, "methods": []})")) ==
        FileKind::kTunePicks);
  CHECK(file_kind(Json::parse(R"({"format": "x", "context": {}, "config": {}, "runs": []})")) == FileKind::kResult);
  CHECK(file_kind(Json::parse(R"({"context": {}, "sweep": "s.json", "experiments": []})")) == FileKind::kSweepIndex);
  CHECK(file_kind(Json::parse(R"({"sweep_hash": "0", "jobs": [], "experiments": []})")) == FileKind::kJobList);
  CHECK(file_kind(Json::parse(R"({"sweep_hash": "0", "run": {}})")) == FileKind::kJobFile);
  CHECK(file_kind(Json::parse(R"({"exact": true, "budget": {}})")) == FileKind::kOptimum);
  // a typo is no kind: the expected kind's reader names the key (with its "did you mean")
  CHECK(file_kind(Json::parse(R"({"experiment": []})")) == FileKind::kUnknown);
  CHECK(pgbench::wrong_kind_text(Json::parse(R"({"experiment": []})"), FileKind::kSweepFile, "s.json").empty());
  CHECK(pgbench::wrong_kind_text(echo, FileKind::kSweepFile, "p.json") ==
        "this is a preset, not a sweep file: 'pgbench sweep --preset p.json' sweeps it with --set axes");
}
