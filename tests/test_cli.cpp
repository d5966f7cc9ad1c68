// End-to-end tests of the pgbench executable: each test runs the real binary (PGBENCH_EXE) in a
// fresh temporary directory and checks its exit code, its stdout and the files it writes.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "cli/common.hpp"
#include "io/gzip.hpp"
#include "io/output.hpp"
#include "registry/registry.hpp"
#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const std::string kGains = "30.61,7.77,0.45,1.72";  // the paper's stabilising controller

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) {
    if (c == '\'')
      q += "'\\''";
    else
      q += c;
  }
  return q + "'";
}

using pgbench::testing::read_text;

// A fresh directory per test: `work()` is the working directory of the runs, captured output
// goes beside it so that `entries()` lists only what the tool (or the test) put there.
class TempDir {
 public:
  TempDir() {
    static std::atomic<unsigned> counter{0};
    const auto stamp = std::chrono::steady_clock::now().time_since_epoch().count();
    root_ = fs::temp_directory_path() /
            ("pgbench_cli_" + std::to_string(getpid()) + "_" + std::to_string(stamp) + "_" + std::to_string(counter++));
    fs::create_directories(root_ / "work");
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(root_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  fs::path root() const { return root_; }
  fs::path work() const { return root_ / "work"; }
  fs::path operator/(const std::string& name) const { return work() / name; }
  std::string path(const std::string& name) const { return (work() / name).string(); }

  void write(const std::string& name, const std::string& text) const {
    std::ofstream out(work() / name, std::ios::binary);
    out << text;
    REQUIRE(out.good());
  }
  std::string read(const std::string& name) const { return read_text(work() / name); }
  bool exists(const std::string& name) const { return fs::exists(work() / name); }

  std::set<std::string> entries() const {
    std::set<std::string> s;
    for (const auto& e : fs::directory_iterator(work())) s.insert(e.path().filename().string());
    return s;
  }

 private:
  fs::path root_;
};

struct Result {
  std::string cmd;
  int code = -1;
  std::string out, err;
};

Result run(const TempDir& dir, const std::vector<std::string>& args) {
  Result r;
  r.cmd = shell_quote(PGBENCH_EXE);
  for (const auto& a : args) r.cmd.append(" ").append(shell_quote(a));
  const fs::path out = dir.root() / "stdout.txt", err = dir.root() / "stderr.txt";
  std::string full = "cd ";
  full.append(shell_quote(dir.work().string())).append(" && ").append(r.cmd);
  full.append(" >").append(shell_quote(out.string())).append(" 2>").append(shell_quote(err.string()));
  const int status = std::system(full.c_str());
  r.code = status != -1 && WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = read_text(out);
  r.err = read_text(err);
  return r;
}

// Runs a command that must succeed.
Result run_ok(const TempDir& dir, const std::vector<std::string>& args) {
  Result r = run(dir, args);
  INFO(r.cmd << "\nstderr:\n" << r.err);
  REQUIRE(r.code == 0);
  return r;
}

// Runs a command that must be rejected with `code`, and checks that it leaves the working
// directory as it was (no output file, no temporary file).
Result run_rejected(const TempDir& dir, const std::vector<std::string>& args, int code) {
  const auto before = dir.entries();
  Result r = run(dir, args);
  INFO(r.cmd << "\nstdout:\n" << r.out << "\nstderr:\n" << r.err);
  CHECK(r.code == code);
  CHECK(dir.entries() == before);
  return r;
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> v;
  std::string item;
  std::istringstream ss(s);
  while (std::getline(ss, item, sep)) v.push_back(item);
  if (!s.empty() && s.back() == sep) v.emplace_back();  // a trailing empty field
  return v;
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> v;
  std::string line;
  std::istringstream ss(text);
  while (std::getline(ss, line)) v.push_back(line);
  return v;
}

// header + rows, each split on commas
struct Csv {
  std::string header;
  std::vector<std::vector<std::string>> rows;
};
Csv parse_csv(const std::string& text) {
  Csv c;
  const auto ls = lines(text);
  REQUIRE(!ls.empty());
  c.header = ls[0];
  for (std::size_t i = 1; i < ls.size(); ++i) c.rows.push_back(split(ls[i], ','));
  return c;
}

double num(const std::string& s) {
  std::size_t used = 0;
  const double x = std::stod(s, &used);
  REQUIRE(used == s.size());
  return x;
}

json parse(const std::string& text) {
  INFO(text.substr(0, 400));
  REQUIRE(json::accept(text));
  return json::parse(text);
}

double sum(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x;
  return s;
}

}  // namespace

// --- simulate --------------------------------------------------------------------------------

TEST_CASE("cli: simulate prints the trajectory as CSV", "[cli]") {
  TempDir dir;
  const auto r = run_ok(dir, {"simulate", "--gains", kGains, "--state", "0.1,0,0.3,0"});
  const Csv csv = parse_csv(r.out);
  CHECK(csv.header == "step,angle,angular_velocity,position,velocity,force,reward");
  REQUIRE(csv.rows.size() == 501);
  for (std::size_t t = 0; t < csv.rows.size(); ++t) {
    INFO("row " << t);
    REQUIRE(csv.rows[t].size() == 7);
    CHECK(csv.rows[t][0] == std::to_string(t));
  }
  // row 0: the start state, no force and no reward
  CHECK(num(csv.rows[0][1]) == 0.1);
  CHECK(num(csv.rows[0][2]) == 0.0);
  CHECK(num(csv.rows[0][3]) == 0.3);
  CHECK(num(csv.rows[0][4]) == 0.0);
  CHECK(csv.rows[0][5].empty());
  CHECK(csv.rows[0][6].empty());
  // the force of step t is the clipped policy output at the state of row t - 1
  const double g[4] = {30.61, 7.77, 0.45, 1.72};
  std::size_t first_target = 0;
  for (std::size_t t = 1; t < csv.rows.size(); ++t) {
    const auto& prev = csv.rows[t - 1];
    double u = 0.0;
    for (std::size_t k = 0; k < 4; ++k) u += g[k] * num(prev[k + 1]);
    INFO("row " << t);
    CHECK(num(csv.rows[t][5]) == Approx(std::clamp(u, -10.0, 10.0)).margin(1e-9));
    const double reward = num(csv.rows[t][6]);
    CHECK((reward == 0.0 || reward == -1.0));  // a stabilising controller never fails
    if (reward == 0.0 && first_target == 0) first_target = t;
  }
  // it enters the target (|angle| <= 0.05 and |position| <= 0.05) before the end
  CHECK(first_target > 0);
  CHECK(first_target < 500);
  CHECK(std::abs(num(csv.rows[first_target][1])) <= 0.05);
  CHECK(std::abs(num(csv.rows[first_target][3])) <= 0.05);
}

TEST_CASE("cli: simulate --format json has the CSV's columns", "[cli]") {
  TempDir dir;
  const std::vector<std::string> base{"simulate", "--gains", kGains, "--state", "0.1,0,0.3,0"};
  auto args = base;
  args.insert(args.end(), {"--format", "json"});
  const json j = parse(run_ok(dir, args).out);
  const Csv csv = parse_csv(run_ok(dir, base).out);

  const json& cols = j.at("columns");
  const std::vector<std::string> names{"step", "angle", "angular_velocity", "position", "velocity", "force", "reward"};
  CHECK(csv.header == "step,angle,angular_velocity,position,velocity,force,reward");
  for (const auto& n : names) {
    INFO(n);
    REQUIRE(cols.contains(n));
    REQUIRE(cols.at(n).is_array());
    CHECK(cols.at(n).size() == 501);
  }
  CHECK(cols.at("force").at(0).is_null());
  CHECK(cols.at("reward").at(0).is_null());
  // the same numbers as the CSV
  for (std::size_t t = 0; t < 501; t += 50) {
    INFO("step " << t);
    CHECK(cols.at("step").at(t).get<std::size_t>() == t);
    for (std::size_t k = 1; k <= 4; ++k) CHECK(cols.at(names[k]).at(t).get<double>() == num(csv.rows[t][k]));
  }
  double total = 0.0;
  for (std::size_t t = 1; t < 501; ++t) total += cols.at("reward").at(t).get<double>();
  CHECK(j.at("total_cost").get<double>() == total);
  CHECK(total < 0.0);
  CHECK(total > -500.0);  // some steps in the target
  CHECK(j.at("length").get<int>() == 500);
  CHECK(j.at("failed").get<bool>() == false);
  CHECK(j.at("gains") == json::array({30.61, 7.77, 0.45, 1.72}));
  // the context block every result file has
  REQUIRE(j.contains("context"));
  CHECK(j.at("context").at("argv").at(1) == "simulate");
  CHECK(j.at("context").contains("git_commit"));
  CHECK(j.at("context").at("wall_time_s").get<double>() >= 0.0);
}

TEST_CASE("cli: simulate of a failing controller stops early with the failure cost", "[cli]") {
  TempDir dir;
  const auto r = run_ok(dir, {"simulate", "--gains", "0,0,0,0", "--state", "0.5,0,0,0"});
  const Csv csv = parse_csv(r.out);
  REQUIRE(csv.rows.size() >= 2);
  REQUIRE(csv.rows.size() < 501);
  const std::size_t last = csv.rows.size() - 1;  // the state of row `last` failed, after step t = last - 1
  CHECK(std::abs(num(csv.rows[last][1])) > 0.7);
  for (std::size_t t = 1; t < last; ++t) {
    CHECK(std::abs(num(csv.rows[t][1])) <= 0.7);
    CHECK(num(csv.rows[t][6]) == -1.0);  // outside the target, not failed
  }
  // reward -2 (N - t) with N = 500 and t = last - 1 the 0-based step
  const double t = static_cast<double>(last - 1);
  CHECK(num(csv.rows[last][6]) == -2.0 * (500.0 - t));

  const json j = parse(run_ok(dir, {"simulate", "--gains", "0,0,0,0", "--state", "0.5,0,0,0", "--format", "json"}).out);
  CHECK(j.at("failed").get<bool>() == true);
  CHECK(j.at("length").get<std::size_t>() == last);
  CHECK(j.at("total_cost").get<double>() == -static_cast<double>(last - 1) - 2.0 * (500.0 - t));
}

TEST_CASE("cli: simulate -o writes the file instead of stdout", "[cli]") {
  TempDir dir;
  const auto r = run_ok(dir, {"simulate", "--gains", kGains, "--state", "0.1,0,0.3,0", "-o", "traj.csv"});
  CHECK(r.out.empty());
  REQUIRE(dir.exists("traj.csv"));
  const auto stdout_run = run_ok(dir, {"simulate", "--gains", kGains, "--state", "0.1,0,0.3,0"});
  CHECK(dir.read("traj.csv") == stdout_run.out);
}

// --- evaluate --------------------------------------------------------------------------------

TEST_CASE("cli: evaluate reports 50 test episodes from the start distribution", "[cli]") {
  TempDir dir;
  const json j = parse(run_ok(dir, {"evaluate", "--gains", kGains}).out);
  const auto costs = j.at("costs").get<std::vector<double>>();
  REQUIRE(costs.size() == 50);
  CHECK(j.at("lengths").size() == 50);
  CHECK(j.at("mean_cost").get<double>() == Approx(sum(costs) / 50.0).epsilon(1e-12));
  for (double c : costs) {
    CHECK(c <= 0.0);
    CHECK(c >= -500.0);  // the paper's controller does not fail from these starts
  }
  CHECK(j.at("failures").get<int>() == 0);

  const json& starts = j.at("starts");
  REQUIRE(starts.size() == 50);
  std::set<double> angles;
  for (const auto& s : starts) {
    REQUIRE(s.size() == 4);
    const auto x = s.get<std::vector<double>>();
    CHECK(std::abs(x[0]) <= 0.2);
    CHECK(x[1] == 0.0);
    CHECK(std::abs(x[2]) <= 0.5);
    CHECK(x[3] == 0.0);
    angles.insert(x[0]);
  }
  CHECK(angles.size() > 40);  // random draws, not one state repeated

  const json& cfg = j.at("config");
  for (const char* section : {"plant", "policy", "estimator", "updater", "init", "protocol"})
    CHECK(cfg.contains(section));
  CHECK(cfg.at("protocol").at("test_episodes").get<int>() == 50);
  CHECK(cfg.at("protocol").at("test_steps").get<int>() == 500);
  CHECK(cfg.at("plant").at("mass_cart").get<double>() == 1.0);
  CHECK(cfg.at("plant").at("noise_level").get<double>() == 0.0);
  CHECK(j.at("gains") == json::array({30.61, 7.77, 0.45, 1.72}));
  CHECK(j.contains("context"));
}

TEST_CASE("cli: evaluate --starts uses the given start states in order", "[cli]") {
  TempDir dir;
  const std::vector<std::string> rows{"0.1,0,0.3,0", "-0.15,0,-0.4,0", "0.05,0.1,0,-0.2"};
  std::string csv = "angle,angular_velocity,position,velocity\n";
  for (const auto& row : rows) csv += row + "\n";
  dir.write("starts.csv", csv);
  const json j = parse(run_ok(dir, {"evaluate", "--gains", kGains, "--starts", "starts.csv"}).out);
  REQUIRE(j.at("costs").size() == 3);
  REQUIRE(j.at("starts").size() == 3);
  CHECK(j.at("starts").at(0) == json::array({0.1, 0.0, 0.3, 0.0}));
  CHECK(j.at("starts").at(1) == json::array({-0.15, 0.0, -0.4, 0.0}));
  CHECK(j.at("starts").at(2) == json::array({0.05, 0.1, 0.0, -0.2}));
  // each cost is that of the episode `simulate` runs from the same state
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const json s = parse(run_ok(dir, {"simulate", "--gains", kGains, "--state", rows[i], "--format", "json"}).out);
    INFO("start " << rows[i]);
    CHECK(j.at("costs").at(i).get<double>() == s.at("total_cost").get<double>());
  }
}

TEST_CASE("cli: evaluate --format csv has one row per episode", "[cli]") {
  TempDir dir;
  const json j = parse(run_ok(dir, {"evaluate", "--gains", kGains}).out);
  const Csv csv = parse_csv(run_ok(dir, {"evaluate", "--gains", kGains, "--format", "csv"}).out);
  CHECK(csv.header == "episode,angle,angular_velocity,position,velocity,cost,length,failed");
  REQUIRE(csv.rows.size() == 50);
  for (std::size_t i = 0; i < 50; ++i) {
    INFO("episode " << i);
    REQUIRE(csv.rows[i].size() == 8);
    CHECK(csv.rows[i][0] == std::to_string(i));
    for (std::size_t k = 0; k < 4; ++k) CHECK(num(csv.rows[i][k + 1]) == j.at("starts").at(i).at(k).get<double>());
    CHECK(num(csv.rows[i][5]) == j.at("costs").at(i).get<double>());
    CHECK(csv.rows[i][6] == std::to_string(j.at("lengths").at(i).get<int>()));
    CHECK(csv.rows[i][7] == "false");
  }
}

TEST_CASE("cli: evaluate with plant noise is reproducible per seed", "[cli]") {
  TempDir dir;
  auto eval = [&](const std::vector<std::string>& extra) {
    std::vector<std::string> args{"evaluate", "--gains", kGains};
    args.insert(args.end(), extra.begin(), extra.end());
    json j = parse(run_ok(dir, args).out);
    j.erase("context");
    return j;
  };
  const json a = eval({"--noise", "0.05", "--seed", "3"});
  const json b = eval({"--noise", "0.05", "--seed", "3"});
  const json c = eval({"--noise", "0.05", "--seed", "4"});
  CHECK(a == b);
  CHECK(a.at("costs") != c.at("costs"));
  CHECK(a.at("config").at("plant").at("noise_level").get<double>() == 0.05);

  // the same start states: the noise streams alone make the difference
  dir.write("starts.csv", "angle,angular_velocity,position,velocity\n0.1,0,0.3,0\n-0.1,0,-0.2,0\n0.15,0,0.1,0\n");
  const json s3 = eval({"--noise", "0.05", "--seed", "3", "--starts", "starts.csv"});
  const json s3b = eval({"--noise", "0.05", "--seed", "3", "--starts", "starts.csv"});
  const json s4 = eval({"--noise", "0.05", "--seed", "4", "--starts", "starts.csv"});
  const json s0 = eval({"--seed", "3", "--starts", "starts.csv"});
  CHECK(s3.at("costs") == s3b.at("costs"));
  CHECK(s3.at("costs") != s4.at("costs"));
  CHECK(s3.at("costs") != s0.at("costs"));
}

// --- train -----------------------------------------------------------------------------------

TEST_CASE("cli: train writes the result JSON and the learning-curve CSV", "[cli]") {
  TempDir dir;
  const auto r = run_ok(dir, {"train", "--method", "vpg", "--update", "rprop", "--seeds", "2", "--episodes", "100",
                              "-o", "r.json", "--csv", "c.csv"});
  REQUIRE(dir.exists("r.json"));
  REQUIRE(dir.exists("c.csv"));
  CHECK(dir.entries() == std::set<std::string>{"r.json", "c.csv"});  // no temporary files left
  const json j = parse(dir.read("r.json"));
  for (const char* key : {"context", "config", "runs", "curve", "summary"}) {
    INFO(key);
    CHECK(j.contains(key));
  }
  CHECK(j.at("config").at("estimator").at("method") == "vpg");
  CHECK(j.at("config").at("updater").at("name") == "rprop");
  CHECK(j.at("config").at("protocol").at("repeats").get<int>() == 2);
  CHECK(j.at("config").at("protocol").at("episodes").get<int>() == 100);

  const json& runs = j.at("runs");
  REQUIRE(runs.size() == 2);
  for (std::size_t k = 0; k < 2; ++k) {
    INFO("repeat " << k);
    CHECK(runs[k].at("repeat").get<std::size_t>() == k);
    CHECK(runs[k].at("curve").at("episode") == json::array({0, 50, 100}));
    CHECK(runs[k].at("curve").at("cost").size() == 3);
    CHECK(runs[k].at("updates").get<int>() == 10);  // 100 episodes / 10 per update
    CHECK(runs[k].at("episodes_used").get<int>() == 100);
  }
  CHECK(runs[0].at("seed") != runs[1].at("seed"));

  const json& curve = j.at("curve");
  REQUIRE(curve.size() == 3);
  for (std::size_t p = 0; p < 3; ++p) {
    INFO("point " << p);
    CHECK(curve[p].at("episode").get<std::size_t>() == 50 * p);
    CHECK(curve[p].at("n").get<int>() == 2);
    const double m =
        0.5 * (runs[0].at("curve").at("cost").at(p).get<double>() + runs[1].at("curve").at("cost").at(p).get<double>());
    CHECK(curve[p].at("mean").get<double>() == Approx(m).epsilon(1e-12));
  }

  const json& summary = j.at("summary");
  CHECK(summary.at("initial").get<double>() == curve[0].at("mean").get<double>());
  const json& to = summary.at("episodes_to");
  REQUIRE(to.contains("-120"));
  REQUIRE(to.contains("-80"));
  CHECK(to.size() == 2);
  for (const char* level : {"-120", "-80"}) CHECK((to.at(level).is_null() || to.at(level).is_number_integer()));

  const Csv csv = parse_csv(dir.read("c.csv"));
  CHECK(csv.header == "experiment,method,updater,repeat,seed,episode,cost,status");
  REQUIRE(csv.rows.size() == 2 * 3);
  for (std::size_t k = 0; k < 2; ++k)
    for (std::size_t p = 0; p < 3; ++p) {
      const auto& full = csv.rows[3 * k + p];
      INFO("row " << 3 * k + p);
      REQUIRE(full.size() == 8);
      CHECK(full[0] == full[1] + "-" + full[2]);  // vpg-rprop, as train names the run
      const std::vector<std::string> row(full.begin() + 3, full.end());
      CHECK(row[0] == std::to_string(k));
      CHECK(row[1] == std::to_string(runs[k].at("seed").get<std::uint64_t>()));
      CHECK(row[2] == std::to_string(50 * p));
      CHECK(num(row[3]) == runs[k].at("curve").at("cost").at(p).get<double>());
      CHECK(row[4] == "ok");
    }
}

TEST_CASE("cli: train results do not depend on the number of threads", "[cli]") {
  TempDir dir;
  const std::vector<std::string> base{"train",   "--method", "vpg",        "--update", "rprop",
                                      "--seeds", "3",        "--episodes", "100"};
  auto one = base, two = base;
  one.insert(one.end(), {"--threads", "1", "-o", "r1.json", "--csv", "c1.csv"});
  two.insert(two.end(), {"--threads", "2", "-o", "r2.json", "--csv", "c2.csv"});
  run_ok(dir, one);
  run_ok(dir, two);
  json a = parse(dir.read("r1.json")), b = parse(dir.read("r2.json"));
  CHECK(a.at("context").at("threads").get<int>() == 1);
  CHECK(b.at("context").at("threads").get<int>() == 2);
  a.erase("context");
  b.erase("context");
  CHECK(a == b);
  CHECK(dir.read("c1.csv") == dir.read("c2.csv"));

  // and they do depend on the seed
  auto other = base;
  other.insert(other.end(), {"--seed", "2", "-o", "r3.json"});
  run_ok(dir, other);
  json c = parse(dir.read("r3.json"));
  CHECK(c.at("runs") != a.at("runs"));
}

// --- estimate --------------------------------------------------------------------------------

TEST_CASE("cli: estimate writes mean, covariance, estimates and a rollout dump", "[cli]") {
  TempDir dir;
  const auto r = run_ok(dir, {"estimate", "--method", "vpg", "--gains", kGains, "--repeats", "5", "--dump", "d.json"});
  const json j = parse(r.out);
  CHECK(j.at("repeats").get<int>() == 5);
  const json& est = j.at("estimates");
  REQUIRE(est.size() == 5);
  for (const auto& e : est) REQUIRE(e.size() == 4);
  const json& mean = j.at("mean");
  const json& cov = j.at("covariance");
  REQUIRE(mean.size() == 4);
  REQUIRE(cov.size() == 4);
  for (std::size_t i = 0; i < 4; ++i) {
    INFO("component " << i);
    std::vector<double> col;
    for (const auto& e : est) col.push_back(e.at(i).get<double>());
    const double m = sum(col) / 5.0;
    double var = 0.0;
    for (double x : col) var += (x - m) * (x - m);
    var /= 4.0;
    CHECK(mean.at(i).get<double>() == Approx(m).epsilon(1e-9));
    REQUIRE(cov.at(i).size() == 4);
    CHECK(cov.at(i).at(i).get<double>() == Approx(var).epsilon(1e-9));
    CHECK(var > 0.0);  // the estimates differ
    for (std::size_t k = 0; k < 4; ++k) CHECK(cov.at(i).at(k).get<double>() == Approx(cov.at(k).at(i).get<double>()));
  }

  REQUIRE(dir.exists("d.json"));
  const json d = parse(dir.read("d.json"));
  const json& dumped = d.at("estimates");
  REQUIRE(dumped.size() == 5);
  for (std::size_t k = 0; k < 5; ++k) {
    INFO("estimate " << k);
    CHECK(dumped[k].at("estimate") == est[k]);
    const json& eps = dumped[k].at("episodes");
    REQUIRE(eps.size() == 10);  // protocol.episodes_per_update
    for (const auto& ep : eps) {
      const auto len = ep.at("length").get<std::size_t>();
      REQUIRE(len > 0);
      CHECK(ep.at("states").size() == len + 1);
      CHECK(ep.at("states").at(0).size() == 4);
      CHECK(ep.at("actions").size() == len);
      const auto rewards = ep.at("rewards").get<std::vector<double>>();
      CHECK(rewards.size() == len);
      CHECK(ep.at("return").get<double>() == sum(rewards));
      CHECK(ep.at("gains") == json::array({30.61, 7.77, 0.45, 1.72}));
    }
  }
}

// --- validate, config, list ------------------------------------------------------------------

TEST_CASE("cli: validate accepts a good preset", "[cli]") {
  TempDir dir;
  dir.write("good.json", R"({
  "description": "a small preset",
  "plant": {"dt": 0.01, "noise_level": 0.02},
  "updater": {"name": "irprop+", "rprop": {"delta0": 0.2}},
  "protocol": {"episodes": 100, "seed": 7}
})");
  const auto r = run_ok(dir, {"validate", "good.json"});
  CHECK(contains(r.out, "ok"));
  const json cfg = parse(run_ok(dir, {"config", "--preset", "good.json"}).out);
  CHECK(cfg.at("plant").at("dt").get<double>() == 0.01);
  CHECK(cfg.at("plant").at("noise_level").get<double>() == 0.02);
  CHECK(cfg.at("updater").at("name") == "irprop+");
  CHECK(cfg.at("updater").at("rprop").at("delta0").get<double>() == 0.2);
  CHECK(cfg.at("protocol").at("seed").get<int>() == 7);
  CHECK(cfg.at("plant").at("mass_cart").get<double>() == 1.0);  // untouched defaults stay
  // --set overrides the preset
  const json over = parse(run_ok(dir, {"config", "--preset", "good.json", "--set", "plant.dt=0.005"}).out);
  CHECK(over.at("plant").at("dt").get<double>() == 0.005);
}

TEST_CASE("cli: every shipped preset validates", "[cli]") {
  TempDir dir;
  std::size_t count = 0;
  for (const auto& e : fs::recursive_directory_iterator(PGBENCH_PRESETS_DIR)) {
    if (!e.is_regular_file() || e.path().extension() != ".json") continue;
    ++count;
    const auto r = run(dir, {"validate", e.path().string()});
    INFO(r.cmd << "\n" << r.err);
    CHECK(r.code == 0);
  }
  CHECK(count > 0);
}

TEST_CASE("cli: validate rejects bad presets naming the JSON pointer", "[cli]") {
  TempDir dir;
  dir.write("good.json", R"({"plant": {"dt": 0.01}})");
  struct Case {
    const char* name;
    const char* text;
    std::vector<const char*> expect;
  };
  const std::vector<Case> cases{
      {"unknown key", R"({"plant": {"mas_cart": 1.0}})", {"/plant/mas_cart", "did you mean", "mass_cart"}},
      {"unknown section", R"({"plnat": {"dt": 0.01}})", {"/plnat", "did you mean", "plant"}},
      {"wrong type", R"({"plant": {"mass_cart": "heavy"}})", {"/plant/mass_cart", "number"}},
      {"not an integer", R"({"protocol": {"episodes": 1.5}})", {"/protocol/episodes"}},
      {"dt zero", R"({"plant": {"dt": 0}})", {"/plant/dt"}},
      {"dt negative", R"({"plant": {"dt": -0.01}})", {"/plant/dt"}},
      {"unknown choice", R"({"updater": {"name": "rpropp"}})", {"/updater/name", "rprop"}},
  };
  for (const auto& c : cases) {
    SECTION(c.name) {
      dir.write("bad.json", c.text);
      const auto r = run_rejected(dir, {"validate", "bad.json"}, 65);
      for (const char* e : c.expect) {
        INFO(r.err);
        CHECK(contains(r.err, e));
      }
    }
  }
  SECTION("malformed JSON names line and column") {
    // the second comma on line 3 is at column 16
    dir.write("bad.json", "{\n  \"plant\": {\n    \"dt\": 0.02,,\n  }\n}\n");
    const auto r = run_rejected(dir, {"validate", "bad.json"}, 65);
    INFO(r.err);
    CHECK(contains(r.err, "bad.json:3:16"));
  }
  SECTION("--set with an out-of-range value") {
    const auto r = run_rejected(dir, {"validate", "good.json", "--set", "plant.dt=0"}, 65);
    INFO(r.err);
    CHECK(contains(r.err, "/plant/dt"));
  }
  SECTION("--set with an unknown key") {
    const auto r = run_rejected(dir, {"validate", "good.json", "--set", "plant.dtt=0.01"}, 65);
    INFO(r.err);
    CHECK(contains(r.err, "/plant/dtt"));
    CHECK(contains(r.err, "did you mean \"/plant/dt\""));
  }
  SECTION("--set with a non-number") {
    const auto r = run_rejected(dir, {"validate", "good.json", "--set", "plant.dt=nan"}, 65);
    INFO(r.err);
    CHECK(contains(r.err, "/plant/dt"));
  }
  SECTION("a missing preset is an I/O error") {
    const auto r = run_rejected(dir, {"validate", "missing.json"}, 66);
    INFO(r.err);
    CHECK(contains(r.err, "missing.json"));
  }
}

TEST_CASE("cli: non-finite numbers are config errors", "[cli]") {
  TempDir dir;
  dir.write("good.json", R"({"plant": {"dt": 0.01}})");
  SECTION("--set plant.dt=1e999") {
    const auto r = run_rejected(dir, {"validate", "good.json", "--set", "plant.dt=1e999"}, 65);
    INFO(r.err);
    CHECK(contains(r.err, "/plant/dt"));
  }
  SECTION("1e999 in a preset") {
    dir.write("inf.json", R"({"plant": {"dt": 1e999}})");
    const auto r = run_rejected(dir, {"validate", "inf.json"}, 65);
    INFO(r.err);
    CHECK(contains(r.err, "inf.json"));
  }
  SECTION("--set on a run command") {
    run_rejected(dir, {"evaluate", "--gains", kGains, "--set", "plant.mass_cart=-1e999", "-o", "out.json"}, 65);
  }
}

TEST_CASE("cli: config --reference prints the Markdown table of every key", "[cli]") {
  TempDir dir;
  const auto r = run_ok(dir, {"config", "--reference"});
  CHECK(contains(r.out, "| key | type | unit | default | allowed | meaning |"));
  CHECK(contains(r.out, "`/plant/mass_cart`"));
  CHECK(contains(r.out, "`/updater/rprop/eta_plus`"));
  CHECK(contains(r.out, "`/protocol/test_episodes`"));
}

TEST_CASE("cli: list prints every registered component", "[cli]") {
  TempDir dir;
  const auto r = run_ok(dir, {"list"});
  std::set<std::string> names;
  for (const auto& line : lines(r.out)) {
    if (line.rfind("  ", 0) != 0) continue;  // entries are indented, headings are not
    std::istringstream ss(line);
    std::string first;
    ss >> first;
    names.insert(first);
  }
  std::vector<std::string> registered;
  for (const auto& e : pgbench::plant_table()) registered.emplace_back(e.name);
  for (const auto& e : pgbench::method_table()) registered.emplace_back(e.name);
  for (const auto& e : pgbench::updater_table()) registered.emplace_back(e.name);
  CHECK(registered.size() >= 17);
  for (const auto& n : registered) {
    INFO(n);
    CHECK(names.count(n) == 1);
  }
  // one list of methods, each with its kind
  for (const auto& m : pgbench::method_table()) {
    INFO(m.name);
    CHECK(contains(r.out, "  " + std::string(m.name) + "  [" + m.kind_text() + "]"));
  }
  CHECK_FALSE(contains(r.out, "estimators (--method)"));
  const auto help = run_ok(dir, {"train", "--help"});
  for (const auto& m : pgbench::method_table()) CHECK(contains(help.out, std::string(m.name)));
  CHECK(contains(help.out, "cmaes (direct search)"));
  // each plant's state and action components with their units
  CHECK(contains(r.out, "state: angle [rad] angular_velocity [rad/s] position [m] velocity [m/s]"));
  CHECK(contains(r.out, "action: force [N]"));
}

TEST_CASE("cli: ARS V2's learned controller in raw-state form evaluates to its test cost", "[cli]") {
  // the run's last test cost is that of the affine controller u = K x + u0 on repeat 0's test set,
  // which `evaluate --gains K --offset u0` rebuilds from the same root seed
  TempDir dir;
  run_ok(dir, {"train", "--method", "ars-v2", "--set", "estimator.ars.hold_raw_gains=true", "--set",
               "estimator.ars.noise=0.03", "--episodes", "300", "--seeds", "1", "-o", "r.json"});
  const json run = json::parse(dir.read("r.json")).at("runs").at(0);
  const auto csv = [](const json& a) {
    std::string s;
    for (const auto& v : a) s += (s.empty() ? "" : ",") + pgbench::format_double(v.get<double>());
    return s;
  };
  REQUIRE(run.contains("final_offset"));
  CHECK(run.at("final_offset").at(0).get<double>() != 0.0);
  run_ok(dir, {"evaluate", "--gains", csv(run.at("final").at("gains")), "--offset", csv(run.at("final_offset")), "-o",
               "e.json"});
  const json e = json::parse(dir.read("e.json"));
  CHECK(e.at("mean_cost").get<double>() == run.at("curve").at("cost").back().get<double>());
  // without the offset it is another controller
  run_ok(dir, {"evaluate", "--gains", csv(run.at("final").at("gains")), "-o", "k.json"});
  CHECK(json::parse(dir.read("k.json")).at("mean_cost") != e.at("mean_cost"));
}

TEST_CASE("cli: optimum prints the LQR's exact optimum, and evaluate its exact cost", "[cli]") {
  TempDir dir;
  const std::string preset = std::string(PGBENCH_PRESETS_DIR) + "/lqr/dean.json";
  run_ok(dir, {"optimum", "--preset", preset, "-o", "o.json"});
  const json o = json::parse(dir.read("o.json"));
  CHECK(o.at("exact") == true);
  CHECK(o.at("horizon") == 100);
  CHECK(o.at("optimum").at("gains").size() == 9);
  // J* and the DARE gain's finite-horizon cost (tests/test_lqr_math.cpp derives both)
  CHECK(o.at("optimum").at("cost").get<double>() == Approx(-11.5743836194).epsilon(1e-9));
  CHECK(o.at("dare").at("cost").get<double>() == Approx(-11.8629980731).epsilon(1e-9));
  CHECK(o.at("dare").at("residual").get<double>() < 1e-10);
  CHECK(o.contains("context"));
  CHECK(o.at("config").at("plant").at("name") == "lqr");
  // evaluate reports the exact cost of any gain beside its Monte-Carlo test cost
  std::string gains;
  for (const auto& g : o.at("optimum").at("gains"))
    gains += (gains.empty() ? "" : ",") + pgbench::format_double(g.get<double>());
  run_ok(dir, {"evaluate", "--preset", preset, "--gains", gains, "--episodes", "200", "-o", "e.json"});
  const json e = json::parse(dir.read("e.json"));
  CHECK(e.at("exact_cost").get<double>() == Approx(-11.5743836194).epsilon(1e-9));
  CHECK(std::abs(e.at("mean_cost").get<double>() - e.at("exact_cost").get<double>()) <
        5.0 * e.at("std_cost").get<double>() / std::sqrt(200.0));
  // a gain vector of the cart-pole's size is refused, naming the plant's
  const auto r = run_rejected(dir, {"evaluate", "--preset", preset, "--gains", "1,2,3,4", "-o", "x.json"}, 65);
  CHECK(contains(r.err, "9"));
}

TEST_CASE("cli: every registered component trains from the command line", "[cli]") {
  // a smoke run of `pgbench train` for every row of every registry table: a new plant,
  // estimator or updater gets one without anyone editing this test
  TempDir dir;
  const auto train = [&](const std::string& plant, const std::string& method, const std::string& update) {
    INFO(plant << " " << method << " " << update);
    // 50 episodes per update: a regression (eNAC, FD) on the LQR's 9 gains needs at least 11
    std::vector<std::string> args{"train",
                                  "--set",
                                  "plant.name=" + plant,
                                  "--set",
                                  "protocol.episodes_per_update=50",
                                  "--method",
                                  method,
                                  "--episodes",
                                  "100",
                                  "--seeds",
                                  "2",
                                  "--threads",
                                  "2",
                                  "-o",
                                  "r.json"};
    if (!update.empty()) args.insert(args.end(), {"--update", update});
    if (pgbench::find_method(method).kind == pgbench::MethodKind::kExternal)
      args.insert(args.end(), {"--command", pgbench::testing::example_method("random_search.py")});
    const auto r = run_ok(dir, args);
    const json j = json::parse(dir.read("r.json"));
    CHECK(j.at("config").at("plant").at("name") == plant);
    CHECK(j.at("config").at("estimator").at("method") == method);
    if (!update.empty()) CHECK(j.at("config").at("updater").at("name") == update);
    REQUIRE(j.at("runs").size() == 2);
    for (const auto& run : j.at("runs")) CHECK(run.at("curve").at("cost").size() == 3);  // episodes 0, 50, 100
  };
  const auto& methods = pgbench::method_table();
  const auto& updaters = pgbench::updater_table();
  // every plant with the first pair, every gradient method with every updater on the first plant
  REQUIRE(methods.front().uses_updater());
  for (const auto& p : pgbench::plant_table()) train(p.name, methods.front().name, updaters.front().name);
  for (const auto& e : methods)
    for (const auto& u : updaters) {
      if (!e.uses_updater()) break;
      if (std::string(u.name) == "fisher-step" && !e.stochastic) {  // refused: it needs the policy's scores
        const auto r = run_rejected(dir, {"train", "--method", e.name, "--update", u.name, "-o", "r.json"}, 65);
        CHECK(contains(r.err, "Fisher"));
        continue;
      }
      train(pgbench::plant_table().front().name, e.name, u.name);
    }
  // the direct-search methods, with their defaults
  for (const auto& m : pgbench::method_table()) {
    if (m.uses_updater()) continue;
    train(pgbench::plant_table().front().name, m.name, "");
    // a direct-search method takes no update rule: refused in one line, not ignored
    std::vector<std::string> args{"train", "--method", m.name, "--update", "rprop", "-o", "r.json"};
    if (m.kind == pgbench::MethodKind::kExternal)
      args.insert(args.end(), {"--command", pgbench::testing::example_method("random_search.py")});
    const auto r = run_rejected(dir, args, 2);
    CHECK(contains(r.err, std::string(m.name) + " is " +
                              (m.kind == pgbench::MethodKind::kExternal ? "an external" : "a direct-search") +
                              " method and takes no update rule"));
  }
}

// --- rejected command lines ------------------------------------------------------------------

TEST_CASE("cli: malformed --gains, --state and --starts are config errors", "[cli]") {
  TempDir dir;
  for (const char* gains : {"1,2,3", "1,2,3,4,5", "1,x,3,4", "1,2,3,inf", ""}) {
    INFO("--gains '" << gains << "'");
    const auto r = run_rejected(dir, {"evaluate", "--gains", gains, "-o", "out.json"}, 65);
    CHECK(contains(r.err, "--gains"));
  }
  run_rejected(dir, {"simulate", "--gains", "1,2,3", "-o", "out.csv"}, 65);
  run_rejected(dir, {"estimate", "--gains", "1,2,3", "-o", "out.json"}, 65);
  run_rejected(dir, {"simulate", "--gains", kGains, "--state", "0.1,0,0.3", "-o", "out.csv"}, 65);

  dir.write("header.csv", "a,b,c,d\n0.1,0,0,0\n");
  dir.write("row.csv", "angle,angular_velocity,position,velocity\n0.1,0,0,0\n0.1,zero,0,0\n");
  const auto h = run_rejected(dir, {"evaluate", "--gains", kGains, "--starts", "header.csv", "-o", "out.json"}, 65);
  CHECK(contains(h.err, "header.csv:1"));
  const auto w = run_rejected(dir, {"evaluate", "--gains", kGains, "--starts", "row.csv", "-o", "out.json"}, 65);
  CHECK(contains(w.err, "row.csv:3"));
  run_rejected(dir, {"evaluate", "--gains", kGains, "--starts", "missing.csv", "-o", "out.json"}, 66);
}

TEST_CASE("cli: command-line errors exit 2", "[cli]") {
  TempDir dir;
  run_rejected(dir, {"frobnicate"}, 2);
  run_rejected(dir, {}, 2);
  run_rejected(dir, {"train", "--bogus", "--episodes", "10", "-o", "r.json"}, 2);
  run_rejected(dir, {"train", "--seeds", "many", "-o", "r.json"}, 2);
  run_rejected(dir, {"evaluate", "-o", "out.json"}, 2);  // --gains is required
  run_rejected(dir, {"simulate", "--gains", kGains, "--format", "xml", "-o", "out.txt"}, 2);
  run_rejected(dir, {"list", "--bogus"}, 2);
}

TEST_CASE("cli: every usage error is one line in the house style, exit 2", "[cli]") {
  TempDir d;
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases{
      {{"train", "--seeds", "many"}, "pgbench train: --seeds: \"many\" is not an integer"},
      {{"train", "--seeds", "1.5"}, "pgbench train: --seeds: \"1.5\" is not an integer"},
      {{"train", "--episodes", "1000000000000"},
       "pgbench train: --episodes: 1000000000000 is too large (at most 2147483647)"},
      {{"train", "--episodes=-1000000000000"},
       "pgbench train: --episodes: -1000000000000 is too small (at least -2147483648)"},
      {{"train", "--noise", "x"}, "pgbench train: --noise: \"x\" is not a number"},
      {{"train", "--lr", "nan"}, "pgbench train: --lr: \"nan\" is not a finite number"},
      {{"train", "--seed", "-1"}, "pgbench train: --seed: \"-1\" is not a whole number >= 0"},
      {{"train", "--threads", "5000"}, "pgbench train: --threads: \"5000\" is out of range (must be in [0, 1024])"},
      {{"optimum", "--sigma0", "0"}, "pgbench optimum: --sigma0: \"0\" is not > 0"},
      {{"optimum", "--evaluations", "5"},
       "pgbench optimum: --evaluations: \"5\" is out of range (must be in [10, 100000000])"},
      {{"compare", "--mode", "foo", "a", "b"}, "pgbench compare: --mode: \"foo\" is not one of exact, stat"},
      {{"train", "--seeds"}, "pgbench train: --seeds needs an integer"},
      {{"train", "--method", "vpg", "--method", "enac"}, "pgbench train: --method is given 2 times; give it once"},
      {{"estimate"}, "pgbench estimate: --gains is required; 'pgbench help estimate' lists its options"},
      {{"compare", "a"}, "pgbench compare: REFERENCE is required; 'pgbench help compare' lists its options"},
      {{"compare", "a", "b", "c"},
       "pgbench compare: unexpected argument \"c\"; 'pgbench help compare' lists its options"},
      {{"train", "--episode", "5"},
       "pgbench train: unknown option --episode (did you mean --episodes?); 'pgbench help train' lists its options"},
      {{"trian"}, "pgbench: unknown command \"trian\" (did you mean \"train\"?); 'pgbench help' lists the commands"},
      {{"-q"}, "pgbench: a command is required; 'pgbench help' lists the commands"},
      {{"train", "-q", "-v"}, "pgbench train: --quiet and --verbose exclude each other"},
      {{"sweep", "--shard", "0/2", "--job", "x/1"}, "pgbench sweep: --shard and --job exclude each other"},
  };
  for (const auto& [args, line] : cases) {
    const Result r = run_rejected(d, args, 2);
    CHECK(r.err == line + "\n");
    CHECK(r.out.empty());
  }
}

TEST_CASE("cli: -q draws no progress line on a terminal, -v adds debug lines", "[cli]") {
  TempDir d;
  // on a terminal (script(1) gives the run a pseudo-terminal): the progress line is drawn with
  // \r and a clear-line escape, unless -q asks for warnings and errors only
  const auto on_terminal = [&](const std::string& flags) {
    const std::string inner = shell_quote(PGBENCH_EXE) + flags + " train --seeds 2 --episodes 2000 -o t.json";
    const std::string cmd =
        "cd " + shell_quote(d.work().string()) + " && script -qec " + shell_quote(inner) + " /dev/null > tty.txt 2>&1";
    REQUIRE(std::system(cmd.c_str()) == 0);
    return d.read("tty.txt");
  };
  const std::string plain = on_terminal("");
  CHECK(contains(plain, "\r\033[K"));
  CHECK(contains(plain, "info"));
  const std::string quiet = on_terminal(" -q");
  CHECK_FALSE(contains(quiet, "\r\033[K"));
  CHECK_FALSE(contains(quiet, "info"));
  // -v: the resolved config and the run's context as debug lines; none without it
  const Result v = run_ok(d, {"-v", "train", "--seeds", "1", "--episodes", "10", "-o", "v.json"});
  CHECK(contains(v.err, "] debug config: defaults"));
  CHECK(contains(v.err, "] debug run: pgbench "));
  CHECK(contains(v.err, "1 repeat x 10 episodes"));
  const Result n = run_ok(d, {"train", "--seeds", "1", "--episodes", "10", "-o", "n.json"});
  CHECK_FALSE(contains(n.err, "debug"));
}

TEST_CASE("cli: a file of another kind is refused with what it is, and --preset - reads standard input", "[cli]") {
  TempDir d;
  const std::string quick = std::string(PGBENCH_PRESETS_DIR) + "/quick.json";
  const std::string sweep = std::string(PGBENCH_PRESETS_DIR) + "/ci-sweep.json";
  const std::string tune = std::string(PGBENCH_PRESETS_DIR) + "/lqr/tune-dean.json";
  run_ok(d, {"train", "--preset", quick, "--seeds", "1", "--episodes", "50", "-o", "r.json"});
  // a result, a sweep file and a tune file as --preset: what it is and the command that reads it
  CHECK(contains(run_rejected(d, {"train", "--preset", "r.json"}, 65).err,
                 "r.json: this is a result file, not a preset: 'pgbench evaluate --from r.json' tests its controller"));
  CHECK(contains(run_rejected(d, {"evaluate", "--preset", sweep, "--gains", kGains}, 65).err,
                 "this is a sweep file, not a preset: 'pgbench sweep " + sweep + "' runs it"));
  CHECK(contains(run_rejected(d, {"config", "--preset", tune}, 65).err,
                 "this is a tune file, not a preset: 'pgbench tune " + tune + "' runs it"));
  // a preset as the sweep file, and a result as the sweep's base preset
  CHECK(contains(run_rejected(d, {"sweep", quick, "-o", "s"}, 65).err,
                 "this is a preset, not a sweep file: 'pgbench sweep --preset " + quick + "' sweeps it"));
  CHECK(contains(run_rejected(d, {"sweep", "--preset", "r.json", "--set", "policy.sigma=1,2", "-o", "s"}, 65).err,
                 "r.json: this is a result file, not a preset"));
  // validate takes --preset like every other command, or the file as its argument, or stdin
  CHECK(run_ok(d, {"validate", "--preset", quick}).out == quick + ": ok\n");
  CHECK(run_ok(d, {"validate", quick}).out == quick + ": ok\n");
  d.write("p.json", R"({"protocol": {"episodes": 50, "repeats": 1}})");
  const auto piped = [&](const std::string& args) {
    const std::string cmd = "cd " + shell_quote(d.work().string()) + " && " + shell_quote(PGBENCH_EXE) + " " + args +
                            " < p.json > piped.txt 2>&1";
    const int status = std::system(cmd.c_str());
    return std::make_pair(WIFEXITED(status) ? WEXITSTATUS(status) : -1, d.read("piped.txt"));
  };
  CHECK(piped("validate -") == std::make_pair(0, std::string("stdin: ok\n")));
  CHECK(piped("validate --preset -").first == 0);
  CHECK(piped("-q train --preset - -o piped.json").first == 0);
  CHECK(parse(d.read("piped.json")).at("config").at("protocol").at("episodes") == 50);
  // a list of values on a command that runs one: the name of the sweep that takes it
  CHECK(contains(run_rejected(d, {"train", "--set", "updater.name=gd,rprop"}, 65).err,
                 "is an axis of `pgbench sweep --set`, while this command runs one value"));
  // report names a missing or wrong results folder as an input (66), not as an output it cannot write
  CHECK(contains(run_rejected(d, {"report", "missing"}, 66).err, "cannot read missing: no such folder"));
  // a file is one train result: a preset is none
  CHECK(contains(run_rejected(d, {"report", "p.json"}, 65).err, "p.json: /: not a train result"));
}

TEST_CASE("cli: a sweep's tables load without cleaning: updater none, one missing value, keys only where they apply",
          "[cli]") {
  TempDir d;
  run_ok(d, {"sweep", "--set", "estimator.method=vpg,cmaes", "--set", "updater.lr=0.1", "--set",
             "estimator.cmaes.sigma0=1,2", "--seeds", "1", "--episodes", "100", "-o", "s"});
  const std::string summary = d.read("s/summary.csv"),
                    curves = pgbench::gunzip(d.read("s/curves.csv.gz"), "curves.csv.gz");
  for (const std::string* t : {&summary, &curves}) CHECK_FALSE(contains(*t, "null"));  // missing is empty
  // a row, its quoted fields (the experiment names hold commas) unquoted
  const auto fields = [](const std::string& line) {
    std::vector<std::string> f(1);
    bool quoted = false;
    for (std::size_t i = 0; i < line.size(); ++i) {
      if (line[i] == '"' && quoted && i + 1 < line.size() && line[i + 1] == '"') {
        f.back() += '"';
        ++i;
      } else if (line[i] == '"') {
        quoted = !quoted;
      } else if (line[i] == ',' && !quoted) {
        f.emplace_back();
      } else {
        f.back() += line[i];
      }
    }
    return f;
  };
  Csv csv;
  const auto ls = lines(summary);
  REQUIRE(ls.size() == 5);
  csv.header = ls[0];
  for (std::size_t i = 1; i < ls.size(); ++i) csv.rows.push_back(fields(ls[i]));
  const auto header = split(csv.header, ',');
  const auto col = [&](const std::string& name) {
    const auto it = std::find(header.begin(), header.end(), name);
    REQUIRE(it != header.end());
    return static_cast<std::size_t>(it - header.begin());
  };
  bool saw_cmaes = false, saw_vpg = false;
  for (const auto& row : csv.rows) {
    INFO(row[0]);
    if (row[col("method")] == "cmaes") {
      saw_cmaes = true;
      CHECK(row[col("updater")] == "none");  // a direct-search method has no updater
      CHECK(row[col("estimator.cmaes.sigma0")] != "");
    } else {
      saw_vpg = true;
      CHECK(row[col("updater")] == "rprop");
      CHECK(row[col("estimator.cmaes.sigma0")].empty());  // CMA-ES's key means nothing to VPG
    }
  }
  CHECK((saw_cmaes && saw_vpg));
  // index.json: null, not "", for the updater of a direct-search method and for a sweep without a file
  const json index = parse(d.read("s/index.json"));
  CHECK(index.at("sweep").is_null());
  for (const auto& e : index.at("experiments")) CHECK(e.at("updater").is_null() == (e.at("method") == "cmaes"));
  // train --csv says none too
  run_ok(d, {"train", "--method", "cmaes", "--seeds", "1", "--episodes", "100", "-o", "c.json", "--csv", "c.csv"});
  CHECK(split(lines(d.read("c.csv")).at(1), ',').at(2) == "none");
}

TEST_CASE("cli: the context names the machine: CPU model, cores and the SIMD code path that ran", "[cli]") {
  TempDir d;
  run_ok(d, {"train", "--seeds", "1", "--episodes", "10", "-o", "r.json"});
  const json ctx = parse(d.read("r.json")).at("context");
  CHECK(ctx.at("cpu").is_string());
  CHECK(ctx.at("cores").get<int>() >= 1);
  // the same path --version names
  const std::string version = run_ok(d, {"--version"}).out;
  CHECK(contains(version, "SIMD code path " + ctx.at("simd_path").get<std::string>()));
  // a result of an earlier version, without them, still reads: evaluate --from takes its controller
  json old = parse(d.read("r.json"));
  for (const char* k : {"cpu", "cores", "simd_path"}) old["context"].erase(k);
  d.write("old.json", old.dump());
  run_ok(d, {"evaluate", "--from", "old.json"});
  // and an unknown key in it is still refused
  old["context"]["gpu"] = "none";
  d.write("bad.json", old.dump());
  CHECK(contains(run_rejected(d, {"evaluate", "--from", "bad.json"}, 65).err, "/context/gpu"));
}

TEST_CASE("cli: unknown component names exit 65 with a suggestion", "[cli]") {
  TempDir dir;
  SECTION("train --method") {
    const auto r =
        run_rejected(dir, {"train", "--method", "vpgg", "--episodes", "10", "--seeds", "1", "-o", "r.json"}, 65);
    INFO(r.err);
    CHECK(contains(r.err, "vpgg"));
    CHECK(contains(r.err, "did you mean \"vpg\""));
  }
  SECTION("estimate --method") {
    const auto r = run_rejected(dir, {"estimate", "--method", "enak", "--gains", kGains, "-o", "e.json"}, 65);
    INFO(r.err);
    CHECK(contains(r.err, "did you mean \"enac\""));
  }
  SECTION("train --update") {
    const auto r =
        run_rejected(dir, {"train", "--update", "irprop", "--episodes", "10", "--seeds", "1", "-o", "r.json"}, 65);
    INFO(r.err);
    CHECK(contains(r.err, "did you mean"));
  }
}

TEST_CASE("cli: unwritable output paths exit 73 before any work", "[cli]") {
  TempDir dir;
  run_rejected(dir, {"train", "--seeds", "1", "--episodes", "10", "-o", "/nonexistent/dir/x.json"}, 73);
  run_rejected(dir, {"evaluate", "--gains", kGains, "-o", "/nonexistent/dir/x.json"}, 73);
  run_rejected(dir, {"simulate", "--gains", kGains, "-o", "/nonexistent/dir/x.csv"}, 73);
  run_rejected(dir, {"estimate", "--gains", kGains, "--repeats", "2", "-o", "/nonexistent/dir/x.json"}, 73);
  // a bad second output must not leave the first one behind
  run_rejected(dir, {"train", "--seeds", "1", "--episodes", "10", "-o", "r.json", "--csv", "/nonexistent/dir/c.csv"},
               73);
  run_rejected(dir, {"estimate", "--gains", kGains, "--repeats", "2", "-o", "e.json", "--dump", "/nonexistent/d.json"},
               73);
  // a directory is not a file
  fs::create_directory(dir / "sub");
  run_rejected(dir, {"evaluate", "--gains", kGains, "-o", "sub"}, 73);
  CHECK(fs::is_empty(dir / "sub"));
  CHECK(!fs::exists("/nonexistent/dir/x.json"));
}

TEST_CASE("cli: the conventions a new user expects (listing, help, typos, global flags, no-ops)", "[cli]") {
  TempDir dir;
  // `pgbench` alone lists every subcommand, one line each; `pgbench help` too, with exit 0
  const Result bare = run(dir, {});
  CHECK(bare.code == 2);
  for (const char* c : {"train", "evaluate", "simulate", "optimum", "sweep", "report", "compare", "list"})
    CHECK(bare.out.find(std::string("\n  ") + c + " ") != std::string::npos);
  const Result help = run(dir, {"help"});
  CHECK(help.code == 0);
  CHECK(help.out == bare.out);
  // `pgbench help CMD` is CMD's --help, with defaults and examples
  const Result ht = run_ok(dir, {"help", "train"});
  CHECK(ht.out == run_ok(dir, {"train", "--help"}).out);
  CHECK(ht.out.find("--episodes INT=the preset's") != std::string::npos);  // set only when given
  CHECK(ht.out.find("Examples:\n  pgbench train ") != std::string::npos);
  // a mistyped flag gets the nearest of the command's own flags
  const Result typo = run(dir, {"train", "--episode", "500"});
  CHECK(typo.code == 2);
  CHECK(typo.err.find("unknown option --episode (did you mean --episodes?)") != std::string::npos);
  // the global flags also come after the subcommand
  const Result q = run_ok(dir, {"evaluate", "-q", "--gains", kGains, "-o", "e.json"});
  CHECK(q.err.empty());
  // names are lower-case; a list belongs to sweep; --lr is gd's
  CHECK(run(dir, {"train", "--method", "VPG", "--episodes", "10"})
            .err.find("names are lower-case: did you mean "
                      "\"vpg\"") != std::string::npos);
  const Result list = run(dir, {"train", "--set", "plant.noise_level=0.05,0.1", "--episodes", "10"});
  CHECK(list.code == 65);
  CHECK(list.err.find("is an axis of `pgbench sweep --set`") != std::string::npos);
  const Result lr =
      run_ok(dir, {"train", "--update", "rprop", "--lr", "0.1", "--seeds", "1", "--episodes", "10", "-o", "t.json"});
  CHECK(lr.err.find("--lr is the learning rate of gd and does not apply to rprop") != std::string::npos);
  // evaluate's --episodes cannot disagree with a starts file's rows
  dir.write("s.csv", "angle,angular_velocity,position,velocity\n0.1,0,0,0\n-0.1,0,0.2,0\n");
  const Result starts = run(dir, {"evaluate", "--gains", kGains, "--starts", "s.csv", "--episodes", "10"});
  CHECK(starts.code == 2);
  CHECK(starts.err.find("whose 2 rows are the episodes") != std::string::npos);
  // a bare sweep refuses rather than start the full default protocol into ./sweep
  const Result sweep = run(dir, {"sweep"});
  CHECK(sweep.code == 2);
  CHECK_FALSE(dir.exists("sweep"));
  // --version says which pgbench this is
  CHECK(run_ok(dir, {"--version"}).out.find("not PostgreSQL's pgbench") != std::string::npos);
}

TEST_CASE("cli: evaluate --from and simulate --from take a learned controller from a result file", "[cli]") {
  TempDir dir;
  run_ok(dir,
         {"-q", "train", "--method", "vpg", "--update", "rprop", "--seeds", "2", "--episodes", "100", "-o", "r.json"});
  const json r = json::parse(dir.read("r.json"));
  // repeat 1's final controller on repeat 1's test set gives the run's last test cost exactly
  const json e = json::parse(run_ok(dir, {"-q", "evaluate", "--from", "r.json", "--repeat", "1"}).out);
  CHECK(e.at("mean_cost").get<double>() == r.at("runs").at(1).at("curve").at("cost").back().get<double>());
  CHECK(e.at("gains") == r.at("runs").at(1).at("final").at("gains"));
  // simulate runs the same controller from that repeat's first test start
  const Result s = run_ok(dir, {"-q", "simulate", "--from", "r.json", "--repeat", "1", "--format", "json"});
  CHECK(json::parse(s.out).at("gains") == r.at("runs").at(1).at("final").at("gains"));
  // conflicts and mistakes are named
  CHECK(run(dir, {"evaluate", "--from", "r.json", "--gains", kGains}).code == 2);
  CHECK(run(dir, {"evaluate"}).code == 2);
  const Result missing = run(dir, {"evaluate", "--from", "r.json", "--repeat", "2"});
  CHECK(missing.code == 65);
  CHECK(missing.err.find("the result has 2 repeats") != std::string::npos);
  dir.write("x.json", R"({"a": 1})");
  CHECK(run(dir, {"evaluate", "--from", "x.json"}).err.find("not a train result") != std::string::npos);
}

TEST_CASE("cli: compare --help's examples give the new result first, as its positionals are", "[cli]") {
  TempDir d;
  const Result r = run(d, {"compare", "--help"});
  CHECK(r.code == 0);
  // the reference first would let a regression pass (issue 28)
  CHECK(r.out.find("pgbench compare results/ci tests/golden/ci-sweep") != std::string::npos);
  CHECK(r.out.find("compare tests/golden/ci-sweep results/ci") == std::string::npos);
  CHECK(r.out.find("compare old.json new.json") == std::string::npos);
}

TEST_CASE("cli: every flag of every --help example is one of its command's own, and the shown defaults are real",
          "[cli]") {
  TempDir d;
  for (const auto& c : pgbench::cli::commands()) {
    const std::string name = c.name;
    const Result h = run(d, {name, "--help"});
    REQUIRE(h.code == 0);
    // a type is a type: a bound is said in the flag's help, not as CLI11's "INT:INT in [0 - 1024]"
    CHECK(h.out.find(":INT") == std::string::npos);
    CHECK(h.out.find(" in [") == std::string::npos);
    // the command's flags, as its --help lists them, and the global ones
    std::set<std::string> flags{"-q", "--quiet", "-v", "--verbose", "-h", "--help"};
    const std::regex flag_re(R"((?:^|[ ,])(--?[A-Za-z][A-Za-z0-9-]*))");
    std::istringstream lines(h.out.substr(0, h.out.find("\nExamples:")));
    for (std::string line; std::getline(lines, line);) {
      if (line.rfind("  -", 0) != 0) continue;
      const std::string column = line.substr(0, line.find("  ", 2));  // "  -o,--output TEXT=-"
      for (std::sregex_iterator it(column.begin(), column.end(), flag_re), end; it != end; ++it) flags.insert((*it)[1]);
    }
    // every example, as the help prints it
    std::istringstream ex(c.examples);
    for (std::string line; std::getline(ex, line);) {
      INFO(line);
      CHECK(line.rfind("pgbench " + name, 0) == 0);
      line = line.substr(0, line.find('#'));
      std::istringstream words(line);
      for (std::string w; words >> w;) {
        if (w.size() < 2 || w[0] != '-' || std::isdigit(static_cast<unsigned char>(w[1])) || w[1] == '.') continue;
        w = w.substr(0, w.find('='));  // --gains=-0.68,...
        CHECK(flags.count(w) == 1);
      }
    }
  }
  // a flag that sets its key only when given shows the preset's value as its default, not a
  // sentinel (optimum searched 20 test sets while --help said 1)
  CHECK(run(d, {"optimum", "--help"}).out.find("--repeats INT=the preset's") != std::string::npos);
  CHECK(run(d, {"simulate", "--help"}).out.find("=-1") == std::string::npos);
  CHECK(run(d, {"sweep", "--help"}).out.find("--seeds INT=the preset's") != std::string::npos);
  // -V is --version; completion is listed in pgbench --help and has a help of its own
  CHECK(run_ok(d, {"-V"}).out == run_ok(d, {"--version"}).out);
  CHECK(run_ok(d, {"--help"}).out.find("pgbench completion bash") != std::string::npos);
  const Result ch = run(d, {"completion", "--help"});
  CHECK(ch.code == 0);
  CHECK(ch.out.find("Usage: pgbench completion bash") != std::string::npos);
}

// Every example of every command's --help runs as printed (issue 28: an example that reversed
// compare's arguments let a regression pass). The folder holds copies of presets/ and
// tests/golden, and the few inputs that an example names but no earlier example writes; the
// examples run in --help order, so the sweep's results/ci is there for compare. The commands
// that train (train, sweep, optimum) get a smaller budget as --set, which an example's own flags
// still override; a tune file is shrunk the same way in the copy. presets/ci-sweep.json runs as
// it is: compare checks its results against the golden ones, exactly.
TEST_CASE("cli: every --help example runs as printed, in a folder with the files it names", "[cli][slow]") {
  TempDir d;
  fs::copy(PGBENCH_PRESETS_DIR, d / "presets", fs::copy_options::recursive);
  fs::create_directories(d / "tests");
  fs::copy(fs::path(PGBENCH_TESTS_DIR) / "golden", d / "tests" / "golden", fs::copy_options::recursive);
  fs::create_directories(d / "docs");  // report's example writes docs/reproduction.md
  const std::vector<std::string> budget{"--set", "protocol.repeats=2",      "--set", "protocol.episodes=450",
                                        "--set", "protocol.test_episodes=5"};
  const auto with_budget = [&](std::vector<std::string> args) {
    args.insert(args.end(), budget.begin(), budget.end());
    return args;
  };
  const auto shrink_tune_file = [&](const std::string& path) {
    json spec = parse(d.read(path));
    spec["set"]["protocol.repeats"] = 2;
    spec["set"]["protocol.episodes"] = 400;
    d.write(path, spec.dump(1));
  };
  for (const char* spec : {"presets/lqr/tune-double-integrator.json", "presets/beyond/tune.json"})
    shrink_tune_file(spec);
  // what the examples read and no example before them writes
  run_ok(d, with_budget({"train", "--preset", "presets/quick.json", "-o", "new.json"}));
  run_ok(d, with_budget({"train", "--preset", "presets/quick.json", "-o", "old.json"}));
  run_ok(d, with_budget({"sweep", "--preset", "presets/quick.json", "-o", "my-sweep"}));
  for (const char* shard : {"1/4", "2/4", "3/4"})  // the example runs shard 0/4, merge the four
    run_ok(d, with_budget({"sweep", "presets/paper/sweep.json", "--shard", shard, "-o", "results/paper"}));
  run_ok(d, {"tune", "presets/beyond/tune.json", "-o", "results/beyond-tuning"});
  run_ok(d, with_budget({"sweep", "presets/beyond/sweep.json", "-o", "results/beyond"}));

  std::size_t examples = 0;
  for (const auto& c : pgbench::cli::commands()) {
    std::istringstream ex(c.examples);
    for (std::string line; std::getline(ex, line);) {
      std::istringstream words(line.substr(0, line.find('#')));
      std::vector<std::string> args;
      for (std::string w; words >> w;) args.push_back(w);
      REQUIRE(args.size() >= 2);
      REQUIRE(args[0] == "pgbench");
      args.erase(args.begin());
      const std::string& name = args[0];
      const bool trains = name == "train" || name == "sweep" || name == "optimum";
      if (trains && line.find("presets/ci-sweep.json") == std::string::npos) args = with_budget(args);
      const Result r = run(d, args);
      INFO(line << "\nran: " << r.cmd << "\nstderr:\n" << r.err);
      CHECK(r.code == 0);
      ++examples;
    }
  }
  CHECK(examples >= pgbench::cli::commands().size());
  // the examples wrote what they say
  for (const char* f : {"vpg.json", "curves.csv", "trajectory.csv", "optimum.json", "results/ci/index.json",
                        "results/pair/index.json", "results/paper/index.json", "results/tune-di/picks.json",
                        "my-sweep/report.md", "docs/reproduction.md", "results/beyond/beyond.md"}) {
    INFO(f);
    CHECK(d.exists(f));
  }
}

TEST_CASE("cli: completion bash completes subcommands, their flags and the registry's names", "[cli]") {
  TempDir d;
  const Result r = run_ok(d, {"completion", "bash"});
  d.write("pgbench.bash", r.out);
  // bash sources the script and asks it, as readline would, for the words at the cursor
  const auto complete = [&](const std::string& line) {
    d.write("ask.sh", "source pgbench.bash\nCOMP_WORDS=(" + line +
                          ")\nCOMP_CWORD=$((${#COMP_WORDS[@]} - 1))\n_pgbench\nprintf '%s\\n' \"${COMPREPLY[@]}\"\n");
    const std::string cmd = "cd " + shell_quote(d.work().string()) + " && bash ask.sh > out.txt 2>&1";
    REQUIRE(std::system(cmd.c_str()) == 0);
    return d.read("out.txt");
  };
  CHECK(complete("pgbench tr") == "train\n");
  CHECK(complete("pgbench -q ev") == "evaluate\n");
  CHECK(complete("pgbench help sw") == "sweep\n");
  CHECK(complete("pgbench train --epi") == "--episodes\n");
  CHECK(complete("pgbench train --method ars-v1") == "ars-v1\nars-v1t\n");
  CHECK(complete("pgbench train --update irp") == "irprop-\nirprop+\n");
  CHECK(complete("pgbench compare a b --mode e") == "exact\n");
  CHECK(complete("pgbench sweep --set plant.noise_l") == "plant.noise_level=\n");
  // a flag of another subcommand is not offered
  CHECK(complete("pgbench list --epi") == "\n");
  CHECK(complete("pgbench completion z") == "zsh\n");
  CHECK(run(d, {"completion", "tcsh"}).code == 2);
}

TEST_CASE("cli: completion zsh and fish complete what bash does, from the same command table", "[cli]") {
  // the shells are test dependencies (scripts/install-deps.sh): a machine without them fails here
  REQUIRE(std::system("command -v zsh >/dev/null && command -v fish >/dev/null") == 0);
  TempDir d;
  std::filesystem::create_directories(d.work() / "zfunc");
  d.write("zfunc/_pgbench", run_ok(d, {"completion", "zsh"}).out);
  d.write("pgbench.fish", run_ok(d, {"completion", "fish"}).out);
  const std::string in = "cd " + shell_quote(d.work().string()) + " && ";
  REQUIRE(std::system((in + "zsh -n zfunc/_pgbench && fish --no-execute pgbench.fish").c_str()) == 0);
  // each line as typed, and what TAB makes of it (or the words offered)
  const std::vector<std::pair<std::string, std::string>> cases{
      {"pgbench tr", "train"},
      {"pgbench -q ev", "evaluate"},
      {"pgbench help sw", "sweep"},
      {"pgbench train --epi", "--episodes"},
      {"pgbench train --update rp", "rprop"},
      {"pgbench compare a b --mode e", "exact"},
      {"pgbench sweep --set plant.noise_l", "plant.noise_level="},
      {"pgbench completion f", "fish"}};
  // fish answers `complete -C LINE` without a terminal
  for (const auto& [line, want] : cases) {
    INFO("fish: " << line);
    REQUIRE(std::system(
                (in + "fish -N -c \"source pgbench.fish; complete -C '" + line + "'\" | cut -f1 > fish.txt").c_str()) ==
            0);
    CHECK(d.read("fish.txt") == want + "\n");
  }
  d.write("fish-ask.sh", "fish -N -c \"source pgbench.fish; complete -C 'pgbench train --method ars-v1'\" | cut -f1\n");
  REQUIRE(std::system((in + "bash fish-ask.sh > fish.txt").c_str()) == 0);
  CHECK(d.read("fish.txt") == "ars-v1\nars-v1t\n");
  REQUIRE(std::system(
              (in + "fish -N -c \"source pgbench.fish; complete -C 'pgbench list --epi'\" > fish.txt").c_str()) == 0);
  CHECK(d.read("fish.txt").empty());  // a flag of another command is not offered
  // zsh completes only inside its line editor: tests/zsh-complete.zsh types each line and a TAB
  // into an interactive zsh on a pseudo-terminal
  std::string args;
  for (const auto& [line, want] : cases)
    args += " " + shell_quote(line + "|" + line.substr(0, line.rfind(' ') + 1) + want);
  REQUIRE(std::system((in + "zsh -f " + shell_quote(std::string(PGBENCH_SOURCE_DIR) + "/tests/zsh-complete.zsh") +
                       " zfunc" + args + " > zsh.txt 2>&1")
                          .c_str()) == 0);
  std::string expected;
  for (const auto& [line, want] : cases)
    expected += "[" + line + "] -> [" + line.substr(0, line.rfind(' ') + 1) + want + " ]\n";
  CHECK(d.read("zsh.txt") == expected);
}
