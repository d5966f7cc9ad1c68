// The external method (methods/external, docs/external-methods.md): its messages against their
// documented form, then through the binary the faults of a misbehaving program
// (tests/external/faulty.py), the examples learning, and the Python ARS V1 against the built-in
// one on the Dean et al. LQR.
#include <catch2/catch.hpp>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "methods/external_protocol.hpp"
#include "stats/hypothesis.hpp"
#include "test_support.hpp"

using namespace pgbench;
using json = nlohmann::json;
namespace fs = std::filesystem;
using pgbench::testing::example_method;
using pgbench::testing::fresh_temp_dir;
using pgbench::testing::read_text;

namespace {

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// The ProtocolError message of a reply, "" when it is accepted
template <class F>
std::string refusal(F parse) {
  try {
    parse();
  } catch (const external::ProtocolError& e) {
    return e.what();
  }
  return "";
}

// the misbehaving program; a hang leaves a grandchild whose command line holds `marker` (one per
// test case: CTest runs them at once)
std::string faulty(const std::string& mode, const std::string& marker = "pgbench-faulty-grandchild") {
  return "PGBENCH_TEST_MARKER=" + marker + " /usr/bin/python3 " + std::string(PGBENCH_TESTS_DIR) +
         "/external/faulty.py " + mode;
}

// A short protocol on the Dean et al. LQR (9 gains): tests at 0, 20 and 40 episodes, 2 repeats
std::string short_train(const std::string& command, const std::string& extra = "") {
  return std::string(PGBENCH_EXE) + " train --preset " + PGBENCH_PRESETS_DIR +
         "/lqr/dean.json --seeds 2 --episodes 40 --set protocol.eval_every=20 --set protocol.test_episodes=5 "
         "--command '" +
         command + "' -o r.json " + extra;
}

struct Timed {
  pgbench::testing::ShellRun run;
  double seconds = 0.0;
};
Timed timed(const std::string& cmd, const fs::path& dir) {
  const auto t0 = std::chrono::steady_clock::now();
  Timed t{pgbench::testing::run_shell("cd " + dir.string() + " && " + cmd, dir), 0.0};
  t.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return t;
}

// whether a process whose command line holds `marker` still runs
bool running(const std::string& marker) {
  // "[p]attern": the shell that runs pgrep, whose command line holds the pattern, does not match it
  return std::system(("pgrep -f '[" + marker.substr(0, 1) + "]" + marker.substr(1) + "' >/dev/null").c_str()) == 0;
}

}  // namespace

TEST_CASE("external: requests have their documented form", "[external]") {
  external::InitInfo info;
  info.plant = "lqr";
  info.spec.state_names = {"x1", "x2"};
  info.spec.state_units = {"", ""};
  info.spec.action_names = {"u"};
  info.spec.action_units = {""};
  info.layout.state_dim = 2;
  info.layout.action_dim = 1;
  info.initial = Vec::Zero(2);
  info.initial[0] = 0.1;  // written in its shortest exact form
  info.seed = 18446744073709551615ull;
  info.repeat = 3;
  info.episodes = 100;
  info.batch = 10;
  info.eval_every = 50;
  info.train_steps = 20;
  info.args = R"({"nu":0.03})";
  const json init = json::parse(external::init_request(info));
  CHECK(init.at("type") == "init");
  CHECK(init.at("protocol") == external::kProtocolVersion);
  CHECK(init.at("repeat") == 3);
  CHECK(init.at("seed").get<std::uint64_t>() == 18446744073709551615ull);
  CHECK(init.at("plant").at("state").size() == 2);
  CHECK(init.at("plant").at("action").at(0).at("name") == "u");
  CHECK(init.at("policy").at("gains") == 2);
  CHECK(init.at("initial").at(0).get<double>() == 0.1);
  CHECK(contains(external::init_request(info), "[0.1,0.0]"));
  CHECK(init.at("budget") == json::parse(R"({"episodes":100,"batch":10,"eval_every":50,"train_steps":20})"));
  CHECK(init.at("args") == json::parse(R"({"nu":0.03})"));

  CHECK(json::parse(external::ask_request(4, 60, 10)) ==
        json::parse(R"({"type":"ask","update":4,"episodes_left":60,"batch":10})"));
  CHECK(json::parse(external::incumbent_request(50)) == json::parse(R"({"type":"incumbent","episode":50})"));
  CHECK(json::parse(external::done_request(100, -12.5)) ==
        json::parse(R"({"type":"done","episodes":100,"final_cost":-12.5})"));

  // tell: the returns, and with trajectories the states, actions, rewards and the noise u - K x
  std::vector<EpisodeSpec> specs(1);
  specs[0].gains = Vec::Constant(2, 2.0);
  std::vector<Trajectory> batch(1);
  Trajectory& tr = batch[0];
  tr.length = 2;
  tr.ret = -3.0;
  tr.state_dim = 2;
  tr.action_dim = 1;
  tr.states = {1, 0, 0.5, 0.5, 0, 0};
  tr.actions = {2.25, 1.0};  // K x_0 = 2, K x_1 = 2
  tr.rewards = {-1.0, -2.0};
  const json brief = json::parse(external::tell_request(7, specs, batch, false));
  CHECK(brief == json::parse(R"({"type":"tell","update":7,"episodes":[{"return":-3.0,"length":2,"failed":false}]})"));
  const json full = json::parse(external::tell_request(7, specs, batch, true)).at("episodes").at(0);
  CHECK(full.at("states") == json::parse("[[1.0,0.0],[0.5,0.5],[0.0,0.0]]"));
  CHECK(full.at("actions") == json::parse("[[2.25],[1.0]]"));
  CHECK(full.at("rewards") == json::parse("[-1.0,-2.0]"));
  CHECK(full.at("noise") == json::parse("[[0.25],[-1.0]]"));
  tr.ret = -std::numeric_limits<double>::infinity();  // an overflowed cost: null, never "-inf"
  CHECK(json::parse(external::tell_request(7, specs, batch, false)).at("episodes").at(0).at("return").is_null());
}

TEST_CASE("external: replies are read strictly, each fault named by its JSON pointer", "[external]") {
  const auto hello = external::parse_hello(R"({"name":"mine","version":"2","trajectories":true})");
  CHECK(hello.name == "mine");
  CHECK(hello.trajectories);
  CHECK(refusal([] { external::parse_hello(R"({"name":"mine"})"); }) == "/trajectories: missing");
  CHECK(refusal([] { external::parse_hello(R"({"name":"","trajectories":false})"); }) ==
        "/name: expected a non-empty string");
  CHECK(contains(refusal([] { external::parse_hello(R"({"name":"m","trajectories":false,"batch":3})"); }),
                 "/batch: unknown key"));

  const auto c = external::parse_candidates(R"({"candidates":[[1,2],{"params":[3,4],"sigma":0.5,"slot":0}]})", 2, 2);
  REQUIRE(c.size() == 2);
  CHECK(c[0].slot == 0);
  CHECK(c[1].slot == 0);
  CHECK(c[1].sigma == 0.5);
  CHECK(c[1].gains[1] == 4.0);
  const auto bad = [](const char* line) { return refusal([line] { external::parse_candidates(line, 2, 2); }); };
  CHECK(bad(R"({"candidates":[[1,2]]})") == "/candidates: expected 2 candidates (the ask's batch), got 1");
  CHECK(bad(R"({"candidates":[[1,2],[1]]})") == "/candidates/1: expected 2 numbers (the policy's gains), got 1");
  CHECK(bad(R"({"candidates":[[1,2],[1,"x"]]})") == "/candidates/1/1: expected a number, got \"x\"");
  CHECK(bad(R"({"candidates":[[1,2],[1,null]]})") == "/candidates/1/1: expected a number, got null");
  CHECK(bad(R"({"candidates":[[1,2],{"params":[1,2],"sigma":-1}]})") ==
        "/candidates/1/sigma: expected a standard deviation >= 0");
  CHECK(bad(R"({"candidates":[[1,2],{"params":[1,2],"slot":2}]})") ==
        "/candidates/1/slot: expected an integer in [0, 2), got 2");
  CHECK(bad(R"({"candidates":[[1,2],{"gains":[1,2]}]})") ==
        "/candidates/1/gains: unknown key (this reply takes params, sigma, slot)");
  CHECK(bad(R"({"candidates":[[1,2],{"sigma":1}]})") == "/candidates/1/params: missing");
  CHECK(bad(R"({"candidates":[[1,2],7]})") == "/candidates/1: expected an array of gains or an object, got number");
  CHECK(bad(R"([1,2])") == "expected a JSON object, got array");
  CHECK(contains(bad(R"({"candidates":[[1,2],[NaN,1]]})"), "not JSON"));
  CHECK(contains(bad(R"({"candidates":[[1,2],[NaN,1]]})"), "NaN and Infinity are not JSON"));
  CHECK(contains(bad(R"({"candidates":[[1,2)"), "not JSON: syntax error"));

  CHECK(refusal([] { external::parse_ack("{}"); }).empty());
  CHECK(refusal([] { external::parse_ack(R"({"ok":true})"); }) == "/ok: unknown key (this reply takes none)");
  CHECK(external::parse_incumbent(R"({"params":[1.5,2]})", 2)[0] == 1.5);
  CHECK(refusal([] { external::parse_incumbent(R"({"params":[1e999,2]})", 2); }).rfind("not JSON", 0) == 0);
}

TEST_CASE("external: a faulty program ends its own repeat only, with exit 65 or 69, and leaves no process behind",
          "[external]") {
  struct Fault {
    const char* mode;
    int code;
    const char* what;  // in the failed repeat's line
  };
  // request 1 is init, 2 the incumbent tested at episode 0, 3 the first ask
  const Fault faults[] = {
      {"garbage", 65, "reply 3 (to ask): not JSON"},
      {"nan", 65, "reply 3 (to ask): not JSON: syntax error"},
      {"dim", 65, "reply 3 (to ask): /candidates/0: expected 9 numbers (the policy's gains), got 8"},
      {"missing", 65, "reply 3 (to ask): /proposals: unknown key"},
      {"ack", 65, "reply 4 (to tell): /ok: unknown key (this reply takes none)"},
      {"half", 69, "request 3 (ask): the program exited with status 0 after half a line"},
      {"exit", 69, "request 3 (ask): the program exited with status 3"},
      // the shell ran python as its child: the shell's status, which says it
      {"kill", 69,
       "request 3 (ask): the program exited with status 137 (the shell's status for a program killed by "
       "signal 9)"},
      {"hang", 69, "request 3 (ask): no reply within 1 s"},
      // init, then per test point an incumbent and per update an ask and a tell: done is 13
      {"linger", 69, "after done (request 13), the program should exit with status 0; no reply within 1 s"},
  };
  const fs::path d = fresh_temp_dir("pgbench-external-faults");
  for (const auto& f : faults)
    for (const char* threads : {"1", "2"}) {  // 1: both repeats in one lock-step group
      INFO(f.mode << " on " << threads << " threads");
      const auto t = timed(short_train(faulty(f.mode, "pgbench-faulty-faults"),
                                       std::string("--threads ") + threads + " --set estimator.external.timeout=1"),
                           d);
      INFO(t.run.err);
      CHECK(t.run.code == f.code);
      CHECK(t.seconds < 10.0);  // within the 1 s timeout (and the grace periods), not the default 60 s
      CHECK(contains(t.run.err, std::string("train: repeat 1 failed: ") + f.what));
      CHECK_FALSE(contains(t.run.err, "repeat 0 failed"));
      if (std::string(f.mode) == "nan") CHECK(contains(t.run.err, "(NaN and Infinity are not JSON"));
      CHECK_FALSE(running("pgbench-faulty-faults"));
      const json r = json::parse(read_text(d / "r.json"));
      CHECK(r.at("runs").at(0).at("status") == "ok");
      CHECK(r.at("runs").at(1).at("status") == "error");
      CHECK(contains(r.at("runs").at(1).at("error").get<std::string>(), f.what));
    }
  // the result of a failed run is no result: every reader refuses it
  const auto report = pgbench::testing::run_shell("cd " + d.string() + " && " + PGBENCH_EXE + " report r.json", d);
  CHECK(report.code == 65);
  CHECK(contains(report.err, "/runs/1/status: repeat 1 failed ("));
  CHECK(contains(report.err, "this result is incomplete; run it again"));
  // a program that cannot start at all: every repeat fails, and no result is written
  fs::remove(d / "r.json");
  const auto none = timed(short_train("/nonexistent/program"), d);
  CHECK(none.run.code == 69);
  CHECK(contains(none.run.err,
                 "train: repeat 0 failed: request 1 (init): the program exited with status 127 (the "
                 "shell's status for a command not found)"));
  CHECK_FALSE(fs::exists(d / "r.json"));
}

TEST_CASE("external: a program that floods stderr or answers slowly works, its stderr in the log", "[external]") {
  const fs::path d = fresh_temp_dir("pgbench-external-slow");
  const auto flood = timed(short_train(faulty("flood")), d);
  INFO(flood.run.err.substr(0, 2000));
  CHECK(flood.run.code == 0);
  std::size_t lines = 0;
  for (std::size_t at = 0; (at = flood.run.err.find("repeat 1: xxxx", at)) != std::string::npos; ++at) ++lines;
  CHECK(lines == 4 * 4096);  // four asks, each 4096 lines, each passed through with its repeat
  const auto slow = timed(short_train(faulty("slow"), "--set estimator.external.timeout=2"), d);
  INFO(slow.run.err);
  CHECK(slow.run.code == 0);
  CHECK(json::parse(read_text(d / "r.json")).at("runs").at(1).at("status") == "ok");
}

TEST_CASE("external: SIGINT reaches a hanging program, pgbench exits 130 within a second and leaves none",
          "[external]") {
  const fs::path d = fresh_temp_dir("pgbench-external-sigint");
  const auto t = timed("timeout --preserve-status -s INT 2 " + short_train(faulty("hang", "pgbench-faulty-sigint")), d);
  INFO(t.run.err);
  CHECK(t.run.code == 130);
  CHECK(t.seconds < 3.5);  // the signal at 2 s, then stop, the grace periods and exit
  CHECK_FALSE(running("pgbench-faulty-sigint"));
  CHECK_FALSE(fs::exists(d / "r.json"));
}

TEST_CASE("external: a second SIGINT quits at once and still ends the programs' process groups", "[external]") {
  // the programs run in groups of their own, which a terminal's Ctrl-C does not reach: quitting
  // at once must not leave them running
  const fs::path d = fresh_temp_dir("pgbench-external-quit");
  // the second signal 50 ms after the first, while pgbench waits for the program to exit by itself
  const auto t = timed("{ " + short_train(faulty("hang", "pgbench-faulty-quit")) +
                           " & p=$!; sleep 1.5; kill -INT $p; sleep 0.05; kill -INT $p; wait $p; }",
                       d);
  INFO(t.run.err);
  CHECK(t.run.code == 130);
  CHECK(t.seconds < 3.0);
  CHECK_FALSE(running("pgbench-faulty-quit"));
  CHECK_FALSE(fs::exists(d / "r.json"));
}

TEST_CASE("external: the examples learn, and their results read like any other", "[external]") {
  const fs::path d = fresh_temp_dir("pgbench-external-examples");
  const std::string exe = PGBENCH_EXE;
  // ARS V1 on the Dean et al. LQR, with the tuned settings of docs/plants/dean.md
  const auto ars = timed(exe + " train --preset " + PGBENCH_PRESETS_DIR + "/lqr/dean.json --seeds 2 --episodes 4000 " +
                             "--command '" + example_method("random_search.py") +
                             "' --set estimator.external.args.nu=0.01 --set estimator.external.args.alpha=0.0001 "
                             "-o ars.json",
                         d);
  INFO(ars.run.err);
  REQUIRE(ars.run.code == 0);
  const json a = json::parse(read_text(d / "ars.json"));
  CHECK(a.at("summary").at("final").get<double>() > a.at("summary").at("initial").get<double>() * 0.5);
  CHECK(a.at("summary").at("optimality_gap").at("mean").get<double>() < 0.5);
  // the paper's gradient from trajectories on the cart-pole, against the built-in vpg-gd: pgbench
  // draws the same exploration for both (the repeat's streams), so the numpy estimate follows
  // the C++ one update for update, to rounding
  const std::string quick = exe + " train --preset " + PGBENCH_PRESETS_DIR + "/quick.json --seeds 2 --episodes 300 ";
  const auto vpg = timed(quick + "--command '" + example_method("reinforce.py") + "' -o vpg.json", d);
  INFO(vpg.run.err);
  REQUIRE(vpg.run.code == 0);
  REQUIRE(timed(quick + "--update gd --lr 0.02 -o vpg-gd.json", d).run.code == 0);
  const json v = json::parse(read_text(d / "vpg.json")), w = json::parse(read_text(d / "vpg-gd.json"));
  CHECK(v.at("summary").at("best").get<double>() > v.at("summary").at("initial").get<double>() + 100.0);
  for (std::size_t k = 0; k < 2; ++k) {
    const auto& p = v.at("runs").at(k).at("final").at("gains");
    const auto& q = w.at("runs").at(k).at("final").at("gains");
    for (std::size_t i = 0; i < p.size(); ++i)
      CHECK(p.at(i).get<double>() == Approx(q.at(i).get<double>()).epsilon(1e-9));
  }
  // ordinary result files: report, compare and evaluate --from read them
  for (const std::string cmd : {"report ars.json", "compare ars.json ars.json", "evaluate --from ars.json -o e.json"}) {
    INFO(cmd);
    const auto r = pgbench::testing::run_shell("cd " + d.string() + " && " + exe + " " + cmd, d);
    INFO(r.err);
    CHECK(r.code == 0);
  }
}

TEST_CASE("external: the Python ARS V1 agrees with the built-in ars-v1 on the Dean et al. LQR", "[external][slow]") {
  // the same nu, step and directions (all of them: V1) on the same protocol, 20 repeats each;
  // the Python one draws its own directions, so the two are independent samples of one method
  const fs::path d = fresh_temp_dir("pgbench-external-agree");
  const std::string common =
      std::string(PGBENCH_EXE) + " train --preset " + PGBENCH_PRESETS_DIR + "/lqr/dean.json --seeds 20 --threads 2 ";
  const auto py = timed(common + "--command '" + example_method("random_search.py") +
                            "' --set estimator.external.args.nu=0.01 --set estimator.external.args.alpha=0.0001 "
                            "-o py.json",
                        d);
  REQUIRE(py.run.code == 0);
  const auto cpp = timed(
      common + "--method ars-v1 --set estimator.ars.noise=0.01 --set estimator.ars.step_size=0.0001 -o cpp.json", d);
  REQUIRE(cpp.run.code == 0);
  const auto exact = [&](const std::string& file, double* gap) {
    const json j = json::parse(read_text(d / file));
    std::vector<double> v;
    for (const auto& r : j.at("runs")) v.push_back(r.at("final_exact_cost").get<double>());
    *gap = j.at("summary").at("optimality_gap").at("mean").get<double>();
    return v;
  };
  double gap_py = 0.0, gap_cpp = 0.0;
  const auto x = exact("py.json", &gap_py), y = exact("cpp.json", &gap_cpp);
  const MannWhitney t = mann_whitney(x, y);
  INFO("two-sided p " << t.p_two_sided << ", mean gaps " << gap_py << " (Python) and " << gap_cpp << " (built-in)");
  CHECK(t.p_two_sided > 0.01);
  CHECK(gap_py < 0.05);
  CHECK(gap_cpp < 0.05);
}

TEST_CASE("external: a sweep compares two programs and a built-in method, resumes a failed job, and reports",
          "[external]") {
  const fs::path d = fresh_temp_dir("pgbench-external-sweep");
  const json sweep = {
      {"base", std::string(PGBENCH_PRESETS_DIR) + "/lqr/dean.json"},
      {"set", {{"protocol.repeats", 2}, {"protocol.episodes", 200}, {"protocol.test_episodes", 5}}},
      {"experiments",
       {{{"name", "python-ars"},
         {"set",
          {{"estimator.method", "external"},
           {"estimator.external.command", example_method("random_search.py")},
           {"estimator.external.args", {{"nu", 0.01}, {"alpha", 0.0001}}}}}},
        {{"name", "fixed"}, {"set", {{"estimator.method", "external"}, {"estimator.external.command", faulty("ok")}}}},
        {{"name", "ars-v1"}, {"set", {{"estimator.method", "ars-v1"}}}}}}};
  std::ofstream(d / "sweep.json") << sweep.dump(2);
  const std::string exe = PGBENCH_EXE;
  // the second program's repeat 1 exits early: its job has no job file, the others are kept
  const auto failed = timed("FAULTY_MODE=exit " + exe + " sweep sweep.json -o out", d);
  INFO(failed.run.err);
  CHECK(failed.run.code == 69);
  CHECK(contains(failed.run.err, "sweep: job fixed/1 failed: request 3 (ask): the program exited with status 3"));
  CHECK(contains(failed.run.err,
                 "sweep: 1 job failed and 5 finished, kept in out/jobs; the same command runs the "
                 "failed ones again"));
  CHECK_FALSE(fs::exists(d / "out" / "index.json"));
  // the same command resumes: only the failed job runs
  const auto resumed = timed(exe + " sweep sweep.json -o out", d);
  INFO(resumed.run.err);
  REQUIRE(resumed.run.code == 0);
  CHECK(contains(resumed.run.err, "6 jobs: 1 to run, 5 already done"));
  const json index = json::parse(read_text(d / "out" / "index.json"));
  REQUIRE(index.at("context").at("external").size() == 2);
  CHECK(index.at("context").at("external").at(0).at("script").get<std::string>() ==
        std::string(PGBENCH_EXAMPLES_DIR) + "/methods/random_search.py");
  CHECK(index.at("context").at("external").at(0).at("script_fnv1a64").get<std::string>().size() == 16);
  const auto report = pgbench::testing::run_shell("cd " + d.string() + " && " + exe + " report out", d);
  INFO(report.err);
  CHECK(report.code == 0);
  CHECK(contains(read_text(d / "out" / "report.md"), "python-ars"));
}

TEST_CASE("external: the config of an external method is checked and read back without running it", "[external]") {
  const fs::path d = fresh_temp_dir("pgbench-external-config");
  const std::string train = std::string(PGBENCH_EXE) + " train --seeds 1 --episodes 20 --set protocol.eval_every=10 ";
  const auto run = [&](const std::string& args) {
    return pgbench::testing::run_shell("cd " + d.string() + " && " + train + args, d);
  };
  const auto no_command = run("--method external -o r.json");
  CHECK(no_command.code == 65);
  CHECK(contains(no_command.err, "/estimator/external/command: the external method needs the program to run"));
  const auto list = run("--command 'python3 x.py' --set estimator.external.args.step=0.1,0.2 -o r.json");
  CHECK(list.code == 65);
  CHECK(contains(list.err, "is an axis of `pgbench sweep --set`"));
  const auto slash = run("--command 'python3 x.py' --set 'estimator.external.args={\"a/b\":1}' -o r.json");
  CHECK(slash.code == 65);
  CHECK(contains(slash.err, "/estimator/external/args/\"a/b\": a key here may not contain '/' or '~'"));
  const auto flag = run("--method ars-v1 --command 'python3 x.py' -o r.json");
  CHECK(flag.code == 2);
  // args merge key by key (preset, then --set), and the echo holds them
  json preset = json::parse(read_text(std::string(PGBENCH_PRESETS_DIR) + "/lqr/double-integrator.json"));
  preset["estimator"] = json::parse(R"({"method": "external", "external": {"args": {"step": 0.1, "n": 2}}})");
  std::ofstream(d / "p.json") << preset.dump();
  std::ofstream(d / "count.sh") << "echo started >> " << (d / "starts.log").string() << "\n"
                                << "exec python3 " << PGBENCH_EXAMPLES_DIR << "/methods/minimal.py\n";
  const auto ok = run("--preset p.json --set estimator.external.args.step=0.2 --command 'sh count.sh' -o r.json");
  INFO(ok.err);
  REQUIRE(ok.code == 0);
  const json r = json::parse(read_text(d / "r.json"));
  CHECK(r.at("config").at("estimator").at("external").at("args") == json::parse(R"({"step":0.2,"n":2})"));
  CHECK(r.at("context").at("external").at(0).at("script") == "count.sh");
  // reading the result back (report, evaluate --from) never starts the program again
  CHECK(read_text(d / "starts.log") == "started\n");
  for (const std::string cmd : {"report r.json", "evaluate --from r.json -o e.json"}) {
    const auto x = pgbench::testing::run_shell("cd " + d.string() + " && " + PGBENCH_EXE + " " + cmd, d);
    INFO(cmd << ": " << x.err);
    CHECK(x.code == 0);
  }
  CHECK(read_text(d / "starts.log") == "started\n");
}
