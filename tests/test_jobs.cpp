// Job files, resumable sweeps, shards and merge: exact round trips, a sweep killed with SIGKILL
// and resumed (byte-identical to an uninterrupted one), SIGINT/SIGTERM (exit 130, finished
// jobs kept), --list/--shard/--job and `pgbench merge` against the unsharded run.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <thread>

#include "config/load.hpp"
#include "core/error.hpp"
#include "io/folder.hpp"
#include "io/jobfile.hpp"
#include "registry/registry.hpp"
#include "runner/thread_pool.hpp"
#include "sweep/sweep.hpp"
#include "test_support.hpp"

using namespace pgbench;
namespace fs = std::filesystem;
using pgbench::testing::read_text;

namespace {

fs::path temp_dir(const std::string& tag) { return pgbench::testing::fresh_temp_dir("pgbench-jobs-" + tag); }

// exit code of a shell command (-1 when it did not exit normally)
int sh(const std::string& cmd) {
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string exe() { return std::string(PGBENCH_EXE); }

// starts pgbench with `args`, stderr to `log`; returns its pid
pid_t spawn(const std::vector<std::string>& args, const fs::path& log) {
  const pid_t pid = fork();
  if (pid == 0) {
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, 2);
    const int devnull = open("/dev/null", O_WRONLY);
    dup2(devnull, 1);
    std::vector<char*> argv;
    std::string path = exe();
    argv.push_back(path.data());
    std::vector<std::string> copy = args;
    for (auto& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(path.c_str(), argv.data());
    _exit(127);
  }
  return pid;
}

// waits up to `timeout` for `pid`; its wait status, or -1 on timeout (then it is killed)
int wait_for(pid_t pid, std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  int status = 0;
  while (std::chrono::steady_clock::now() < end) {
    if (waitpid(pid, &status, WNOHANG) == pid) return status;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  kill(pid, SIGKILL);
  waitpid(pid, &status, 0);
  return -1;
}

// polls until `pred` holds (true) or `timeout` passes (false)
template <class Pred>
bool wait_until(Pred pred, std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    if (pred()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return false;
}

std::size_t count_job_files(const fs::path& dir) {
  std::size_t n = 0;
  std::error_code ec;
  if (!fs::exists(dir / "jobs", ec)) return 0;
  for (fs::recursive_directory_iterator it(dir / "jobs", ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (it->is_regular_file() && name != "sweep.json" && name.size() > 5 && name.substr(name.size() - 5) == ".json")
      ++n;
  }
  return n;
}

// a result file without its `context` block (JSON), or as it is (CSV, Markdown)
std::string without_context(const fs::path& p) {
  const std::string text = read_text(p);
  if (p.extension() != ".json") return text;
  auto j = nlohmann::ordered_json::parse(text);
  j.erase("context");
  return j.dump(2);
}

// the results of a sweep folder compare equal outside `context`, file by file
void check_same_results(const fs::path& a, const fs::path& b, const std::vector<std::string>& experiments) {
  std::vector<std::string> files{"index.json", "summary.csv", "summary.md"};
  for (const auto& e : experiments) files.push_back(e + ".json");
  for (const auto& f : files) {
    INFO(f);
    REQUIRE(fs::exists(a / f));
    REQUIRE(fs::exists(b / f));
    CHECK(without_context(a / f) == without_context(b / f));
  }
}

bool same_bits(double x, double y) {
  if (std::isnan(x)) return std::isnan(y);
  return std::memcmp(&x, &y, sizeof x) == 0;
}

// 2 experiments x 3 repeats, each job a few tenths of a second
void write_long_sweep(const fs::path& file, int episodes, const std::string& extra = "") {
  std::ofstream(file) << R"({"set": {"protocol.repeats": 3, "protocol.episodes": )" << episodes << extra << R"(},
    "experiments": [{"name": "vpg", "set": {"estimator.method": "vpg", "updater.name": "rprop"}},
                    {"name": "enac", "set": {"estimator.method": "enac", "updater.name": "rprop"}}]})";
}

// writes the 2 x 3 sweep d/s.json, starts it into `out` (stderr to `log`) and returns its pid once
// at least one job file exists, i.e. mid-run
pid_t start_sweep_mid_run(const fs::path& d, const fs::path& out, const fs::path& log) {
  write_long_sweep(d / "s.json", 4000);
  const pid_t pid = spawn({"sweep", (d / "s.json").string(), "-o", out.string(), "--threads", "2"}, log);
  REQUIRE(wait_until([&] { return count_job_files(out) >= 1; }, std::chrono::seconds(60)));
  return pid;
}

}  // namespace

TEST_CASE("jobs: FNV-1a 64 matches its reference values, and job hashes follow config and repeat", "[jobs]") {
  CHECK(hex64(fnv1a64("")) == "cbf29ce484222325");
  CHECK(hex64(fnv1a64("a")) == "af63dc4c8601ec8c");
  CHECK(hex64(fnv1a64("foobar")) == "85944171f73967e8");
  Config a = load_config("", {"protocol.episodes=100"});
  resolve(a);
  Config b = a;
  b.updater.lr = 0.5;
  CHECK(job_config_hash(a, 0) == job_config_hash(a, 0));
  CHECK(job_config_hash(a, 0) != job_config_hash(a, 1));
  CHECK(job_config_hash(a, 0) != job_config_hash(b, 0));
}

TEST_CASE("jobs: a run read back from its job file is bit-identical, non-finite values included", "[jobs]") {
  Config cfg = load_config("", {"protocol.episodes=200", "estimator.method=vpg", "updater.name=rprop"});
  resolve(cfg);
  validate(cfg);
  RunResult r = run_learning(cfg, 1);
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  r.final_params << nan, inf, -inf, -0.0;
  r.eval_costs.push_back(0.1 + 0.2);
  r.eval_costs.push_back(4.9406564584124654e-324);
  r.eval_costs.push_back(std::numeric_limits<double>::max());
  r.eval_episodes.insert(r.eval_episodes.end(), {1, 2, 3});
  r.diverged = true;
  r.diverged_at_episode = 120;
  JobRecord rec{"x/1", "x", 1, job_config_hash(cfg, 1), "0123456789abcdef", 0.25, "abc", r};
  const fs::path d = temp_dir("roundtrip");
  write_output((d / "1.json").string(), job_file_text(rec, RunContext{}));
  std::string why;
  const auto back = read_job_file(d / "1.json", why);
  REQUIRE(back);
  CHECK(back->config_hash == rec.config_hash);
  CHECK(back->wall_time_s == 0.25);
  const RunResult& b = back->run;
  CHECK(b.seed == r.seed);
  CHECK(b.diverged);
  CHECK(b.diverged_at_episode == 120);
  CHECK(b.updates == r.updates);
  CHECK(b.episodes_used == r.episodes_used);
  CHECK(b.eval_episodes == r.eval_episodes);
  REQUIRE(b.eval_costs.size() == r.eval_costs.size());
  for (std::size_t i = 0; i < r.eval_costs.size(); ++i) CHECK(same_bits(b.eval_costs[i], r.eval_costs[i]));
  REQUIRE(b.initial_params.size() == r.initial_params.size());
  REQUIRE(b.final_params.size() == r.final_params.size());
  for (Eigen::Index i = 0; i < r.final_params.size(); ++i) {
    CHECK(same_bits(b.initial_params(i), r.initial_params(i)));
    CHECK(same_bits(b.final_params(i), r.final_params(i)));
  }
  CHECK(run_to_json(b).dump() == run_to_json(r).dump());
  // a job file of version 1 ("format" where the envelope is) is read too: a sweep of an earlier
  // pgbench resumes with its jobs; a version this build does not know is not a job
  {
    Json j = Json::parse(read_text(d / "1.json"));
    REQUIRE(j.at("kind") == "job");
    CHECK(is_job_file_text(j.dump()));
    Json v1 = {{"format", kJobFormatV1}};
    for (auto it = j.begin(); it != j.end(); ++it)
      if (it.key() != "kind" && it.key() != "schema_version") v1[it.key()] = it.value();
    CHECK(is_job_file_text(v1.dump()));
    std::ofstream(d / "v1.json") << v1.dump();
    const auto old = read_job_file(d / "v1.json", why);
    REQUIRE(old);
    CHECK(run_to_json(old->run).dump() == run_to_json(r).dump());
    j["schema_version"] = 3;
    std::ofstream(d / "v3.json") << j.dump();
    CHECK_FALSE(read_job_file(d / "v3.json", why));
    CHECK_THAT(why, Catch::Contains("/schema_version") && Catch::Contains("later pgbench"));
  }

  // truncated, foreign and temporary files are never a job
  const std::string text = read_text(d / "1.json");
  std::ofstream(d / "2.json") << text.substr(0, text.size() / 2);
  CHECK_FALSE(read_job_file(d / "2.json", why));
  CHECK_THAT(why, Catch::Contains("not valid JSON"));
  std::ofstream(d / "3.json") << R"({"format": "something-else"})";
  CHECK_FALSE(read_job_file(d / "3.json", why));
  CHECK_FALSE(read_job_file(d / "4.json", why));
  CHECK(is_temporary_name("1.json.tmp.1234"));
  CHECK(is_temporary_name("1.json.tmp.1234.7"));  // write_output: pid and counter
  CHECK_FALSE(is_temporary_name("1.json.tmp..7"));
  CHECK_FALSE(is_temporary_name("1.json"));
  CHECK_FALSE(is_temporary_name("a.tmp.x"));
  std::ofstream(d / "5.json.tmp.99") << "{";
  std::ofstream(d / "6.json.tmp.98") << "{";
  fs::last_write_time(d / "5.json.tmp.99", fs::file_time_type::clock::now() - std::chrono::hours(1));
  CHECK(remove_stale_temporaries(d, std::chrono::seconds(60)) == 1);
  CHECK_FALSE(fs::exists(d / "5.json.tmp.99"));
  CHECK(fs::exists(d / "6.json.tmp.98"));  // young: it may belong to a live writer
  fs::remove_all(d);
}

TEST_CASE("jobs: the sweep manifest reads back to the same experiments and hash", "[jobs]") {
  const auto ex = expand_sweep(std::string(PGBENCH_PRESETS_DIR) + "/ci-sweep.json", "", {}, {}, {});
  const fs::path d = temp_dir("manifest");
  const SweepManifest m{sweep_definition_hash(ex), "ci-sweep.json", ex};
  write_sweep_manifest(d, m);
  const SweepManifest back = read_sweep_manifest(d);
  CHECK(back.hash == m.hash);
  CHECK(back.sweep == "ci-sweep.json");
  REQUIRE(back.experiments.size() == ex.size());
  for (std::size_t i = 0; i < ex.size(); ++i) {
    CHECK(back.experiments[i].name == ex[i].name);
    CHECK(to_json(back.experiments[i].config).dump() == to_json(ex[i].config).dump());
  }
  // the hash is of the definition alone, and changes with any config
  auto other = ex;
  other[0].config.protocol.seed = 7;
  CHECK(sweep_definition_hash(other) != m.hash);
  CHECK_THROWS_AS(read_sweep_manifest(d / "nowhere"), InputError);
  // version 1 had "format": "pgbench-sweep/1" where the envelope is: read, and rewritten in place
  {
    Json j = Json::parse(read_text(d / "jobs" / "sweep.json"));
    REQUIRE(j.at("kind") == "job-list");
    Json v1 = {{"format", "pgbench-sweep/1"}};
    for (auto it = j.begin(); it != j.end(); ++it)
      if (it.key() != "kind" && it.key() != "schema_version") v1[it.key()] = it.value();
    std::ofstream(d / "jobs" / "sweep.json") << v1.dump();
    CHECK(read_sweep_manifest(d).hash == m.hash);
    write_sweep_manifest(d, m);
    CHECK(Json::parse(read_text(d / "jobs" / "sweep.json")).at("kind") == "job-list");
  }
  // a manifest of what an earlier version ran reads as a record (merge, --force): eNAC on the
  // Dean LQR with 10 episodes per update, refused for a new run since it is a square regression
  auto old = expand_sweep("", std::string(PGBENCH_PRESETS_DIR) + "/lqr/dean.json", {}, {}, {});
  REQUIRE(old.size() == 1);
  old[0].config.estimator.method = "enac";
  old[0].config.protocol.episodes_per_update = 10;
  CHECK_THROWS_AS(validate(old[0].config), ConfigError);
  write_sweep_manifest(d, {sweep_definition_hash(old), "dean.json", old});
  CHECK(read_sweep_manifest(d).experiments.at(0).config.protocol.episodes_per_update == 10);
  fs::remove_all(d);
}

TEST_CASE("jobs: a sweep killed with SIGKILL mid-run and resumed equals an uninterrupted one byte for byte",
          "[jobs][signals]") {
  const fs::path d = temp_dir("kill");
  const fs::path out = d / "killed";
  const pid_t pid = start_sweep_mid_run(d, out, d / "killed.log");
  const std::string sweep = (d / "s.json").string();
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  REQUIRE(WIFSIGNALED(status));
  const std::size_t kept = count_job_files(out);
  INFO("job files after SIGKILL: " << kept);
  REQUIRE(kept >= 1);
  REQUIRE(kept < 6);  // killed mid-run
  CHECK_FALSE(fs::exists(out / "index.json"));
  REQUIRE(sh(exe() + " -q sweep " + sweep + " -o " + (d / "ref").string() + " --threads 2") == 0);
  // what a killed run may also leave: a stale temporary file, a truncated or foreign job file
  fs::create_directories(out / "jobs" / "enac");
  std::ofstream(out / "jobs" / "enac" / "2.json.tmp.4242") << "{\"format\": \"pgbench-job/1\"";
  fs::last_write_time(out / "jobs" / "enac" / "2.json.tmp.4242",
                      fs::file_time_type::clock::now() - std::chrono::hours(1));
  std::ofstream(out / "jobs" / "enac" / "1.json") << "{\"format\": \"pgbench-job/1\", \"id\": \"enac/1\"";
  fs::copy_file(d / "ref" / "jobs" / "vpg" / "0.json", out / "jobs" / "enac" / "0.json",
                fs::copy_options::overwrite_existing);  // another job's file in its place

  REQUIRE(sh(exe() + " sweep " + sweep + " -o " + out.string() + " --threads 1 2>" + (d / "resume.log").string()) == 0);
  const std::string log = read_text(d / "resume.log");
  CHECK_THAT(log, Catch::Contains("job enac/1") && Catch::Contains("not valid JSON"));
  CHECK_THAT(log, Catch::Contains("job enac/0") && Catch::Contains("another config"));
  CHECK_THAT(log, Catch::Contains("removed 1 temporary"));
  CHECK_FALSE(fs::exists(out / "jobs" / "enac" / "2.json.tmp.4242"));
  check_same_results(d / "ref", out, {"vpg", "enac"});

  // a third run finds every job done and runs none
  REQUIRE(sh(exe() + " sweep " + sweep + " -o " + out.string() + " 2>" + (d / "again.log").string()) == 0);
  CHECK_THAT(read_text(d / "again.log"), Catch::Contains("0 to run, 6 already done"));
  check_same_results(d / "ref", out, {"vpg", "enac"});
  fs::remove_all(d);
}

TEST_CASE("jobs: SIGINT stops a sweep at a job boundary with exit 130, keeps finished jobs, and it resumes",
          "[jobs][signals]") {
  const fs::path d = temp_dir("sigint");
  const fs::path out = d / "out";
  const pid_t pid = start_sweep_mid_run(d, out, d / "int.log");
  const std::string sweep = (d / "s.json").string();
  kill(pid, SIGINT);
  const int status = wait_for(pid, std::chrono::seconds(30));
  REQUIRE(status != -1);
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 130);
  const std::size_t kept = count_job_files(out);
  CHECK(kept >= 1);
  CHECK(kept < 6);
  CHECK_FALSE(fs::exists(out / "index.json"));
  CHECK_FALSE(fs::exists(out / "summary.csv"));
  CHECK_THAT(read_text(d / "int.log"), Catch::Contains("interrupted") && Catch::Contains("the same command resumes"));
  // every job file left is a whole job, and the resumed run runs only the rest
  REQUIRE(sh(exe() + " sweep " + sweep + " -o " + out.string() + " 2>" + (d / "resume.log").string()) == 0);
  CHECK_THAT(read_text(d / "resume.log"),
             Catch::Contains(std::to_string(6 - kept) + " to run, " + std::to_string(kept) + " already done"));
  CHECK_THAT(read_text(d / "resume.log"), !Catch::Contains("running it again"));
  REQUIRE(sh(exe() + " -q sweep " + sweep + " -o " + (d / "ref").string()) == 0);
  check_same_results(d / "ref", out, {"vpg", "enac"});
  fs::remove_all(d);
}

TEST_CASE("jobs: a second SIGINT quits at once, and train on SIGTERM exits 130 and writes no result",
          "[jobs][signals]") {
  const fs::path d = temp_dir("second");
  // one evaluation point at the end: the first SIGINT alone would wait for the whole job
  std::ofstream(d / "s.json")
      << R"({"set": {"protocol.repeats": 2, "protocol.episodes": 200000, "protocol.eval_every": 200000}})";
  const fs::path out = d / "out";
  const pid_t pid = spawn({"sweep", (d / "s.json").string(), "-o", out.string(), "--threads", "2"}, d / "s.log");
  REQUIRE(wait_until([&] { return read_text(d / "s.log").find(" threads") != std::string::npos; },
                     std::chrono::seconds(30)));
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  kill(pid, SIGINT);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  const auto t0 = std::chrono::steady_clock::now();
  kill(pid, SIGINT);
  const int status = wait_for(pid, std::chrono::seconds(20));
  REQUIRE(status != -1);
  CHECK(std::chrono::steady_clock::now() - t0 < std::chrono::seconds(3));
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 130);
  CHECK(count_job_files(out) == 0);

  const fs::path result = d / "t.json";
  const pid_t t =
      spawn({"train", "--episodes", "200000", "--seeds", "2", "--threads", "2", "-o", result.string()}, d / "t.log");
  REQUIRE(
      wait_until([&] { return read_text(d / "t.log").find("train:") != std::string::npos; }, std::chrono::seconds(30)));
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  kill(t, SIGTERM);
  const int tstatus = wait_for(t, std::chrono::seconds(30));
  REQUIRE(tstatus != -1);
  REQUIRE(WIFEXITED(tstatus));
  CHECK(WEXITSTATUS(tstatus) == 130);
  CHECK_FALSE(fs::exists(result));
  CHECK_THAT(read_text(d / "t.log"), Catch::Contains("no result written"));
  fs::remove_all(d);
}

TEST_CASE("jobs: one SIGTERM stops a run inside a long evaluation interval, at the next update", "[jobs][signals]") {
  const fs::path d = temp_dir("interval");
  // one evaluation interval of 2e7 episodes (minutes of work): the stop must not wait for its end
  const fs::path result = d / "t.json";
  const pid_t t = spawn({"train", "--episodes", "20000000", "--set", "protocol.eval_every=20000000", "--seeds", "1",
                         "--threads", "1", "-o", result.string()},
                        d / "t.log");
  REQUIRE(
      wait_until([&] { return read_text(d / "t.log").find("train:") != std::string::npos; }, std::chrono::seconds(30)));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  kill(t, SIGTERM);
  const int status = wait_for(t, std::chrono::seconds(20));
  REQUIRE(status != -1);  // not killed by wait_for's deadline
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 130);
  CHECK_FALSE(fs::exists(result));
  fs::remove_all(d);
}

TEST_CASE("jobs: --list, --shard, --job, Slurm array variables and merge give the unsharded results", "[jobs][merge]") {
  const fs::path d = temp_dir("shards");
  const std::string sweep = std::string(PGBENCH_PRESETS_DIR) + "/ci-sweep.json";
  const std::vector<std::string> names{"fd-gd",      "fd-rprop",         "vpg-gd",          "vpg-rprop", "enac-gd",
                                       "enac-rprop", "vpg-irprop-minus", "vpg-irprop-plus", "fd-noisy"};
  const std::string base = exe() + " -q sweep " + sweep + " --threads 1 -o ";
  REQUIRE(sh(base + (d / "full").string()) == 0);

  // --list: one line per job, index, id, hash, command; the command runs that job alone
  REQUIRE(sh(base + (d / "one").string() + " --list > " + (d / "list.txt").string()) == 0);
  std::ifstream list(d / "list.txt");
  std::vector<std::string> lines;
  for (std::string line; std::getline(list, line);) lines.push_back(line);
  REQUIRE(lines.size() == 18);
  std::vector<std::string> fields;
  {
    std::stringstream ss(lines[5]);
    for (std::string f; std::getline(ss, f, '\t');) fields.push_back(f);
  }
  REQUIRE(fields.size() == 5);  // no header: stdout is not a terminal
  CHECK(fields[0] == "5");
  CHECK(fields[1] == "vpg-gd/1");
  CHECK(fields[2].size() == 16);
  CHECK_THAT(fields[3], Catch::EndsWith("--job vpg-gd/1") && !Catch::Contains("--list"));
  CHECK(fields[4] == "todo");
  CHECK_FALSE(fs::exists(d / "one" / "jobs"));  // --list runs nothing
  REQUIRE(sh(fields[3]) == 0);
  CHECK(count_job_files(d / "one") == 1);
  // the job it ran is marked done, the others still todo
  REQUIRE(sh(base + (d / "one").string() + " --list > " + (d / "list2.txt").string()) == 0);
  const std::string again = pgbench::testing::read_text(d / "list2.txt");
  CHECK(again.find("\tvpg-gd/1\t") != std::string::npos);
  std::size_t done = 0, todo = 0;
  for (std::size_t p = 0; (p = again.find('\n', p)) != std::string::npos; ++p) {
    const std::size_t start = again.rfind('\n', p - 1) == std::string::npos ? 0 : again.rfind('\n', p - 1) + 1;
    const std::string line = again.substr(start, p - start);
    if (line.size() >= 5 && line.compare(line.size() - 5, 5, "\tdone") == 0) {
      ++done;
      CHECK(line.find("\tvpg-gd/1\t") != std::string::npos);
    } else {
      ++todo;
    }
  }
  CHECK(done == 1);
  CHECK(todo == 17);
  CHECK(fs::exists(d / "one" / "jobs" / "vpg-gd" / "1.json"));
  CHECK_FALSE(fs::exists(d / "one" / "index.json"));  // one job does not merge
  CHECK(sh(base + (d / "one").string() + " --job nope/3 2>/dev/null") == 2);
  CHECK(sh(base + (d / "one").string() + " --shard 3/3 2>/dev/null") == 2);

  // three shards into separate folders: two by --shard, one as Slurm array task 7 of 5-7
  REQUIRE(sh(base + (d / "s0").string() + " --shard 0/3") == 0);
  REQUIRE(sh(base + (d / "s1").string() + " --shard 1/3") == 0);
  REQUIRE(sh("SLURM_ARRAY_TASK_ID=7 SLURM_ARRAY_TASK_MIN=5 SLURM_ARRAY_TASK_COUNT=3 " + base + (d / "s2").string()) ==
          0);
  CHECK(count_job_files(d / "s0") == 6);
  CHECK(count_job_files(d / "s2") == 6);
  CHECK(fs::exists(d / "s2" / "jobs" / "fd-rprop" / "0.json"));        // index 2 = 7 - 5
  CHECK_FALSE(fs::exists(d / "s2" / "jobs" / "fd-rprop" / "1.json"));  // index 3
  CHECK_FALSE(fs::exists(d / "s0" / "index.json"));

  // incomplete: missing jobs are listed and nothing is written
  CHECK(sh(exe() + " merge " + (d / "s0").string() + " " + (d / "s1").string() + " -o " + (d / "m").string() + " 2>" +
           (d / "missing.log").string()) == 65);
  CHECK_THAT(read_text(d / "missing.log"), Catch::Contains("missing   2 fd-rprop/0") && Catch::Contains("6 missing"));
  CHECK_FALSE(fs::exists(d / "m" / "index.json"));
  // complete: byte-identical to the unsharded run outside context
  REQUIRE(sh(exe() + " -q merge " + (d / "s0").string() + " " + (d / "s1").string() + " " + (d / "s2").string() +
             " -o " + (d / "m").string()) == 0);
  check_same_results(d / "full", d / "m", names);
  // the statistics on one thread give the same files
  REQUIRE(sh(exe() + " -q merge " + (d / "s0").string() + " " + (d / "s1").string() + " " + (d / "s2").string() +
             " --threads 1 -o " + (d / "m1").string()) == 0);
  check_same_results(d / "full", d / "m1", names);
  // a job in two folders is a duplicate; another sweep's folder is refused
  CHECK(sh(exe() + " merge " + (d / "s0").string() + " " + (d / "s1").string() + " " + (d / "s2").string() + " " +
           (d / "one").string() + " -o " + (d / "m2").string() + " 2>" + (d / "dup.log").string()) == 65);
  CHECK_THAT(read_text(d / "dup.log"), Catch::Contains("duplicate 5 vpg-gd/1"));
  REQUIRE(sh(base + (d / "other").string() + " --seed 2 --job 0") == 0);
  CHECK(sh(exe() + " merge " + (d / "s0").string() + " " + (d / "other").string() + " 2>" +
           (d / "other.log").string()) == 65);
  CHECK_THAT(read_text(d / "other.log"), Catch::Contains("not shards of one sweep"));
  CHECK(sh(exe() + " merge " + (d / "nothing").string() + " 2>/dev/null") == 66);
  fs::remove_all(d);
}

TEST_CASE("jobs: a sweep that resumes gives its jobs' summed wall time, not its own run's", "[jobs]") {
  // a whole run gives its own wall clock on its threads; one that took some jobs from an earlier
  // run gives what merge gives: the sum of the jobs' wall times, on one thread
  const fs::path d = temp_dir("resumed-time");
  const std::string base = exe() + " -q sweep " + std::string(PGBENCH_PRESETS_DIR) + "/ci-sweep.json --threads 2 -o ";
  REQUIRE(sh(base + (d / "fresh").string()) == 0);
  const Json fresh = Json::parse(read_text(d / "fresh" / "index.json")).at("context");
  CHECK(fresh.at("threads") == 2);
  CHECK_FALSE(fresh.contains("summed_jobs"));
  // a shard says "done" for itself, and whether the sweep is: half of it is still to run
  const std::string verbose = exe() + " sweep " + std::string(PGBENCH_PRESETS_DIR) + "/ci-sweep.json --threads 2 -o ";
  REQUIRE(sh(verbose + (d / "parts").string() + " --shard 0/2 2>" + (d / "shard.log").string()) == 0);
  CHECK_THAT(read_text(d / "shard.log"),
             Catch::Contains("shard 0/2 done") && Catch::Contains("9 of the sweep's 18 jobs are still to run"));
  REQUIRE(sh(verbose + (d / "parts").string() + " --shard 1/2 2>" + (d / "whole.log").string()) == 0);
  CHECK_THAT(read_text(d / "whole.log"), Catch::Contains("every job of the sweep is done"));
  REQUIRE(sh(base + (d / "parts").string()) == 0);
  const Json parts = Json::parse(read_text(d / "parts" / "index.json")).at("context");
  CHECK(parts.at("threads") == 1);
  CHECK(parts.at("summed_jobs") == 18);
  // and the report states it as the jobs' total, not as a run on one thread
  REQUIRE(sh(exe() + " -q report " + (d / "parts").string() + " --no-gnuplot") == 0);
  CHECK_THAT(read_text(d / "parts" / "report.md"), Catch::Contains("The sweep's 18 jobs took ") &&
                                                       Catch::Contains("the sum of their wall times") &&
                                                       !Catch::Contains("on 1 thread"));
  REQUIRE(sh(exe() + " -q report " + (d / "fresh").string() + " --no-gnuplot") == 0);
  CHECK_THAT(read_text(d / "fresh" / "report.md"), Catch::Contains(" on 2 threads (host"));
  double sum = 0.0;
  for (const auto& e : fs::recursive_directory_iterator(d / "parts" / "jobs"))
    if (e.is_regular_file() && e.path().parent_path() != d / "parts" / "jobs")  // jobs/<experiment>/<repeat>.json
      sum += Json::parse(read_text(e.path())).at("context").at("wall_time_s").get<double>();
  CHECK(parts.at("wall_time_s").get<double>() == Approx(sum).epsilon(1e-12));
  fs::remove_all(d);
}

TEST_CASE("jobs: docs/cluster.md shows the Slurm scripts that the CI test submits, verbatim", "[jobs][docs]") {
  const std::string doc = read_text(fs::path(PGBENCH_SOURCE_DIR) / "docs" / "cluster.md");
  for (const char* f : {"sweep.sbatch", "merge.sbatch"}) {
    INFO(f);
    const std::string script = read_text(fs::path(PGBENCH_TESTS_DIR) / "cluster" / f);
    REQUIRE_FALSE(script.empty());
    CHECK(doc.find("```bash\n" + script + "```") != std::string::npos);
  }
}

TEST_CASE("runner: parallel_for hands out no job once the stop flag is set", "[runner][signals]") {
  std::atomic<bool> stop{false};
  std::atomic<int> ran{0};
  // one worker: the jobs after the one that sets the flag are never started
  parallel_for(
      1000, 1,
      [&](std::size_t i) {
        ran.fetch_add(1);
        if (i == 3) stop.store(true);
      },
      {}, 250, &stop);
  CHECK(ran.load() == 4);
  ran = 0;
  parallel_for(
      10, 2, [&](std::size_t) { ran.fetch_add(1); }, {}, 250, &stop);
  CHECK(ran.load() == 0);
}

TEST_CASE("jobs: a sweep refuses a folder that holds another sweep, and --force replaces only that sweep's files",
          "[jobs][sweep]") {
  const fs::path d = fs::temp_directory_path() / ("pgbench_stale_" + std::to_string(getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  const std::string base = exe() + " -q sweep --preset " + std::string(PGBENCH_PRESETS_DIR) +
                           "/quick.json --seeds 2 --episodes 100 -o " + (d / "out").string();
  REQUIRE(sh(base + " --set estimator.method=vpg,fd") == 0);
  std::ofstream(d / "out" / "mine.txt") << "a user's file";
  // the same sweep again: resumes, nothing to refuse
  REQUIRE(sh(base + " --set estimator.method=vpg,fd") == 0);
  // another sweep: refused with exit 73, naming the folder, and nothing changes
  CHECK(sh(base + " --set estimator.method=vpg,enac 2>" + (d / "refused.log").string()) == 73);
  CHECK_THAT(
      read_text(d / "refused.log"),
      Catch::Contains((d / "out").string() + " holds the results of another sweep") && Catch::Contains("--force"));
  CHECK(fs::exists(d / "out" / "method=fd.json"));
  // --force: the old sweep's experiment that the new one lacks goes, with its jobs; the shared
  // experiment's jobs are taken again (same config hash); the user's own file stays
  const std::string shared = read_text(d / "out" / "jobs" / "method=vpg" / "0.json");
  REQUIRE(sh(base + " --set estimator.method=vpg,enac --force 2>/dev/null") == 0);
  CHECK_FALSE(fs::exists(d / "out" / "method=fd.json"));
  CHECK_FALSE(fs::exists(d / "out" / "jobs" / "method=fd"));
  CHECK(fs::exists(d / "out" / "method=enac.json"));
  CHECK(read_text(d / "out" / "jobs" / "method=vpg" / "0.json") == shared);
  CHECK(read_text(d / "out" / "mine.txt") == "a user's file");
  fs::remove_all(d);
}
