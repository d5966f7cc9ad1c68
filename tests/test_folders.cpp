// io/folder: an output folder shared with the user's own files. pgbench overwrites or removes
// only what its manifest lists unchanged (and job files by their header), reserves the names it
// uses itself, and lets one writer at a time in (flock; exit 75 for a second one).
#include <fcntl.h>
#include <sys/file.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "core/error.hpp"
#include "core/input.hpp"
#include "io/folder.hpp"
#include "io/jobfile.hpp"
#include "test_support.hpp"

using namespace pgbench;
namespace fs = std::filesystem;
using pgbench::testing::fresh_temp_dir;
using pgbench::testing::read_text;

namespace {
std::string exe() { return std::string(PGBENCH_EXE); }
using Ran = pgbench::testing::ShellRun;
Ran run(const std::string& cmd, const fs::path& dir) { return pgbench::testing::run_shell(cmd, dir); }
void write(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
}
std::string sweep(const fs::path& out, const std::string& methods) {
  return exe() + " sweep --preset " + std::string(PGBENCH_PRESETS_DIR) +
         "/quick.json --seeds 2 --episodes 100 --set estimator.method=" + methods + " -o " + out.string();
}
}  // namespace

TEST_CASE("folders: a sweep refuses to overwrite files it did not write, before any work", "[folders]") {
  const fs::path d = fresh_temp_dir("pgbench-folders-own");
  const fs::path out = d / "out";
  for (const char* f : {"method=vpg.json", "index.json", "summary.csv", "curves.csv.gz"}) {
    fs::remove_all(out);
    write(out / f, "the user's own data\n");
    const Ran r = run(sweep(out, "vpg,fd"), d);
    INFO(r.err);
    CHECK(r.code == 73);
    CHECK_THAT(r.err, Catch::Contains(f) && Catch::Contains("did not write"));
    CHECK(read_text(out / f) == "the user's own data\n");
    CHECK_FALSE(fs::exists(out / "jobs" / "method=fd"));  // refused before the work
  }
  // a file in a job's place that is not a job file
  fs::remove_all(out);
  write(out / "jobs" / "method=vpg" / "0.json", "{\"mine\": 1}");
  CHECK(run(sweep(out, "vpg,fd"), d).code == 73);
  CHECK(read_text(out / "jobs" / "method=vpg" / "0.json") == "{\"mine\": 1}");
  // its own files it overwrites: the same sweep again, and a result it wrote
  fs::remove_all(out);
  REQUIRE(run(sweep(out, "vpg,fd"), d).code == 0);
  CHECK(fs::exists(out / kFolderManifestName));
  REQUIRE(run(sweep(out, "vpg,fd"), d).code == 0);
  // ...but not once the user changed it
  write(out / "summary.csv", "edited\n");
  CHECK(run(sweep(out, "vpg,fd"), d).code == 73);
  CHECK(read_text(out / "summary.csv") == "edited\n");
  fs::remove_all(d);
}

TEST_CASE("folders: --force removes only the old sweep's unchanged files and names what it left", "[folders]") {
  const fs::path d = fresh_temp_dir("pgbench-folders-force");
  const fs::path out = d / "out";
  REQUIRE(run(sweep(out, "vpg,fd,cmaes"), d).code == 0);
  REQUIRE(run(exe() + " report " + out.string() + " --no-gnuplot", d).code == 0);
  REQUIRE(fs::exists(out / "report.md"));
  REQUIRE(fs::exists(out / "figures"));
  write(out / "jobs" / "method=cmaes" / "notes.txt", "my notes\n");
  fs::copy_file(out / "jobs" / "method=cmaes" / "0.json", out / "jobs" / "method=cmaes" / "0.json.bak");
  write(out / "method=fd.json", "my own data now\n");  // replaced by the user
  write(out / "mine.txt", "a user's file\n");
  const Ran r = run(sweep(out, "vpg,enac") + " --force", d);
  INFO(r.err);
  REQUIRE(r.code == 0);
  CHECK(read_text(out / "jobs" / "method=cmaes" / "notes.txt") == "my notes\n");
  CHECK(fs::exists(out / "jobs" / "method=cmaes" / "0.json.bak"));
  CHECK_FALSE(fs::exists(out / "jobs" / "method=cmaes" / "0.json"));
  CHECK_FALSE(fs::exists(out / "jobs" / "method=fd"));
  CHECK(read_text(out / "method=fd.json") == "my own data now\n");
  CHECK_FALSE(fs::exists(out / "method=cmaes.json"));
  CHECK_FALSE(fs::exists(out / "report.md"));  // the old sweep's report and figures go too
  CHECK(read_text(out / "mine.txt") == "a user's file\n");
  CHECK(fs::exists(out / "method=enac.json"));
  CHECK_THAT(r.err, Catch::Contains("notes.txt") && Catch::Contains("0.json.bak") && Catch::Contains("method=fd.json"));
  fs::remove_all(d);
}

TEST_CASE("folders: experiment names the folder uses itself are refused", "[folders]") {
  const fs::path d = fresh_temp_dir("pgbench-folders-names");
  for (const char* name : {"index", "Index", "summary", "curves", "jobs", "figures", "report", "beyond", ".hidden"}) {
    write(d / "s.json", std::string("{\"experiments\": [{\"name\": \"") + name + "\", \"set\": {}}]}");
    const Ran r = run(exe() + " sweep " + (d / "s.json").string() + " --preset " + std::string(PGBENCH_PRESETS_DIR) +
                          "/quick.json --seeds 1 --episodes 100 -o " + (d / "out").string(),
                      d);
    INFO(name << ": " << r.err);
    CHECK(r.code == 65);
    CHECK_THAT(r.err, Catch::Contains(name));
    CHECK_FALSE(fs::exists(d / "out" / "index.json"));
  }
  fs::remove_all(d);
}

TEST_CASE("folders: one writer per folder: a second is refused with exit 75, naming the holder", "[folders]") {
  const fs::path d = fresh_temp_dir("pgbench-folders-lock");
  const fs::path out = d / "out";
  fs::create_directories(out);
  const int fd = ::open((out / kFolderLockName).c_str(), O_RDWR | O_CREAT, 0644);
  REQUIRE(fd >= 0);
  REQUIRE(::write(fd, "pgbench sweep, pid 4242", 23) == 23);
  // held exclusively (a whole sweep): every writer is refused at once
  REQUIRE(::flock(fd, LOCK_EX | LOCK_NB) == 0);
  for (const std::string& cmd : {sweep(out, "vpg,fd"), sweep(out, "vpg,fd") + " --shard 0/2"}) {
    const Ran r = run(cmd, d);
    INFO(r.err);
    CHECK(r.code == 75);
    CHECK_THAT(r.err, Catch::Contains("pid 4242") && Catch::Contains(out.string()));
  }
  CHECK_FALSE(fs::exists(out / "jobs"));
  // held shared (a shard): other shards run, the whole sweep and merge wait
  ::flock(fd, LOCK_UN);
  REQUIRE(::flock(fd, LOCK_SH | LOCK_NB) == 0);
  CHECK(run(sweep(out, "vpg,fd") + " --shard 0/2", d).code == 0);
  CHECK(run(sweep(out, "vpg,fd") + " --shard 1/2", d).code == 0);
  CHECK(run(sweep(out, "vpg,fd"), d).code == 75);
  CHECK(run(exe() + " merge " + out.string(), d).code == 75);
  CHECK(run(exe() + " report " + out.string() + " --no-gnuplot", d).code == 75);
  ::flock(fd, LOCK_UN);
  ::close(fd);
  CHECK(run(exe() + " merge " + out.string(), d).code == 0);
  CHECK(fs::exists(out / "index.json"));
  fs::remove_all(d);
}

TEST_CASE("folders: two sweeps started at the same moment into one folder: one runs, the other gets 75", "[folders]") {
  const fs::path d = fresh_temp_dir("pgbench-folders-race");
  const fs::path out = d / "out";
  for (int round = 0; round < 4; ++round) {
    fs::remove_all(out);
    const std::string a =
        sweep(out, "vpg,fd") + " >/dev/null 2>" + (d / "a.log").string() + "; echo $? >" + (d / "a.rc").string();
    const std::string b =
        sweep(out, "vpg,enac") + " >/dev/null 2>" + (d / "b.log").string() + "; echo $? >" + (d / "b.rc").string();
    REQUIRE(std::system(("(" + a + ") & (" + b + ") & wait").c_str()) == 0);
    const std::string ra = read_text(d / "a.rc"), rb = read_text(d / "b.rc");
    INFO("round " << round << ": " << ra << rb << read_text(d / "a.log") << read_text(d / "b.log"));
    // one ran to the end; the other was refused at once (75), or, when it came after the
    // first had finished, as another sweep in the folder (73)
    const bool a_won = ra == "0\n";
    REQUIRE((a_won || rb == "0\n"));
    const std::string loser = a_won ? rb : ra;
    CHECK((loser == "75\n" || loser == "73\n"));
    // the folder holds one sweep's results, whole: its index names files that are there
    const std::string index = read_text(out / "index.json");
    CHECK_THAT(index, Catch::Contains(a_won ? "method=fd.json" : "method=enac.json"));
    CHECK_FALSE(fs::exists(out / (a_won ? "method=enac.json" : "method=fd.json")));
    CHECK(fs::exists(out / "method=vpg.json"));
  }
  fs::remove_all(d);
}

TEST_CASE("folders: the manifest reader refuses paths outside the folder and bad hashes", "[folders]") {
  const fs::path d = fresh_temp_dir("pgbench-folders-manifest");
  write(d / kFolderManifestName, R"({"format": "pgbench-files/1", "files": {"../x": "0123456789abcdef"}})");
  CHECK_THROWS_AS(FolderFiles(d), ConfigError);
  write(d / kFolderManifestName, R"({"format": "pgbench-files/1", "files": {"a.json": "zz"}})");
  CHECK_THROWS_WITH(FolderFiles(d), Catch::Contains("/files/a.json"));
  write(d / kFolderManifestName, R"({"format": "pgbench-files/2", "files": {}})");
  CHECK_THROWS_AS(FolderFiles(d), ConfigError);
  CHECK(is_job_file_text("{\n  \"format\": \"pgbench-job/1\",\n  \"id\""));
  CHECK_FALSE(is_job_file_text("{\"mine\": 1}"));
  fs::remove_all(d);
}

TEST_CASE("folders: a file it wrote larger than any input it reads (a tuning's curves.csv) is still its own",
          "[folders]") {
  const fs::path d = fresh_temp_dir("pgbench-folders-large");
  // a sparse file past the 256 MiB an input may have: hashed in pieces, as the manifest's
  // whole-text hash of the same content
  const auto size = static_cast<off_t>(kMaxInputBytes + (std::size_t{3} << 20) + 17);
  {
    const int fd = ::open((d / "curves.csv").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    REQUIRE(fd >= 0);
    REQUIRE(::ftruncate(fd, size) == 0);
    REQUIRE(::pwrite(fd, "x", 1, size - 1) == 1);
    ::close(fd);
  }
  {
    FolderFiles f(d);
    f.record({"curves.csv"});
  }
  FolderFiles f(d);
  REQUIRE(f.listed() == std::vector<std::string>{"curves.csv"});
  CHECK(f.ours("curves.csv"));
  CHECK(f.remove_ours({"curves.csv"}) == 1);
  CHECK_FALSE(fs::exists(d / "curves.csv"));
  // the hash in pieces is the hash of the whole text: a file written (hashed whole) across
  // several 1 MiB pieces is its own when read back (hashed in pieces)
  const std::string text = "a,b\n1,2\n";
  CHECK(fnv1a64(text.substr(4), fnv1a64(text.substr(0, 4))) == fnv1a64(text));
  std::string varied;
  for (int i = 0; varied.size() < (std::size_t{5} << 19) + 3; ++i) varied += std::to_string(i * 7919) + ",";
  f.write({{"varied.csv", varied}}, "test");
  CHECK(FolderFiles(d).ours("varied.csv"));
  fs::remove_all(d);
}

TEST_CASE("folders: remove_ours removes only unchanged listed files, names the changed, and saves the manifest once",
          "[folders]") {
  const fs::path d = fresh_temp_dir("pgbench-folders-remove");
  {
    FolderFiles f(d);
    f.write({{"a.json", "{\"a\": 1}\n"}, {"b.json", "{\"b\": 1}\n"}, {"sub/c.csv", "c\n1\n"}, {"gone.md", "x\n"}},
            "test");
  }
  write(d / "b.json", "{\"b\": 2, \"edited\": true}\n");  // the user changed it
  fs::remove(d / "gone.md");                              // the user removed it
  write(d / "mine.txt", "the user's\n");                  // never listed
  FolderFiles f(d);
  std::vector<std::string> changed;
  CHECK(f.remove_ours(f.listed(), &changed) == 2);
  CHECK(changed == std::vector<std::string>{"b.json"});
  CHECK_FALSE(fs::exists(d / "a.json"));
  CHECK_FALSE(fs::exists(d / "sub/c.csv"));
  CHECK(read_text(d / "b.json") == "{\"b\": 2, \"edited\": true}\n");
  CHECK(read_text(d / "mine.txt") == "the user's\n");
  // the manifest on disk forgets what was removed or gone, and keeps the changed file listed (still not ours)
  const FolderFiles again(d);
  CHECK(again.listed() == std::vector<std::string>{"b.json"});
  CHECK_FALSE(again.ours("b.json"));
  fs::remove_all(d);
}

TEST_CASE("folders: files written piece by piece appear together at commit, listed with their hashes", "[folders]") {
  const fs::path d = fresh_temp_dir("pgbench-folders-pieces");
  const auto entries = [&d] {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(d)) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  };
  // 3 MiB in pieces that do not line up with the 1 MiB writes, and a small file
  std::string big;
  {
    FolderFiles folder(d);
    FolderWriter w(folder, {"big.csv", "sub/small.json"}, "test");
    for (int i = 0; big.size() < (3u << 20); ++i) {
      const std::string piece = "row " + std::to_string(i) + std::string(static_cast<std::size_t>(i % 997), 'x') + "\n";
      big += piece;
      w.append(0, piece);
    }
    w.append(1, "{}\n");
    w.complete(1);
    CHECK_FALSE(fs::exists(d / "big.csv"));  // nothing in place before commit
    CHECK_FALSE(fs::exists(d / "sub/small.json"));
    w.commit();
  }
  CHECK(read_text(d / "big.csv") == big);
  CHECK(read_text(d / "sub/small.json") == "{}\n");
  CHECK(entries() == std::vector<std::string>{".pgbench-files.json", "big.csv", "sub"});  // no temporaries
  const FolderFiles again(d);
  CHECK(again.ours("big.csv"));
  CHECK(again.ours("sub/small.json"));
  // a writer destroyed before commit leaves the old files and no temporaries
  {
    FolderFiles folder(d);
    FolderWriter w(folder, {"big.csv", "other.csv"}, "test");
    w.append(0, std::string(std::size_t{2} << 20, 'y'));
    w.append(1, "z");
    w.complete(1);
  }
  CHECK(read_text(d / "big.csv") == big);
  CHECK(entries() == std::vector<std::string>{".pgbench-files.json", "big.csv", "sub"});
  CHECK(FolderFiles(d).ours("big.csv"));
}

TEST_CASE("folders: a writer of many files holds a descriptor only for those still being written", "[folders]") {
  const fs::path d = fresh_temp_dir("pgbench-folders-many");
  // a sweep of 300 experiments under a limit of 64 open files: each result file is complete
  // before the next is written, curves.csv stays open throughout
  rlimit old{};
  REQUIRE(::getrlimit(RLIMIT_NOFILE, &old) == 0);
  rlimit low = old;
  low.rlim_cur = 64;
  REQUIRE(::setrlimit(RLIMIT_NOFILE, &low) == 0);
  std::string error;
  try {
    std::vector<std::string> rels;
    for (int i = 0; i < 300; ++i) rels.push_back("e" + std::to_string(i) + ".json");
    rels.emplace_back("curves.csv");
    FolderFiles folder(d);
    FolderWriter w(folder, rels, "test");
    for (std::size_t i = 0; i + 1 < rels.size(); ++i) {
      w.append(i, "{\"i\": " + std::to_string(i) + "}\n");
      w.complete(i);
      w.append(rels.size() - 1, std::to_string(i) + "\n");
    }
    w.commit();
  } catch (const std::exception& e) {
    error = e.what();
  }
  ::setrlimit(RLIMIT_NOFILE, &old);
  CHECK(error.empty());
  CHECK(read_text(d / "e299.json") == "{\"i\": 299}\n");
  CHECK(FolderFiles(d).listed().size() == 301);
}

TEST_CASE("folders: a sweep run again replaces the plain curves.csv it wrote before, never the user's", "[folders]") {
  const fs::path d = fresh_temp_dir("pgbench-folders-old-curves");
  const fs::path out = d / "out";
  REQUIRE(run(sweep(out, "vpg,fd"), d).code == 0);
  // as an earlier version left it: a plain curves.csv, listed in the manifest
  write(out / "curves.csv", "experiment,method\n");
  FolderFiles(out).record({"curves.csv"});
  REQUIRE(FolderFiles(out).ours("curves.csv"));
  REQUIRE(run(sweep(out, "vpg,fd"), d).code == 0);  // every job done: the outputs are written again
  CHECK_FALSE(fs::exists(out / "curves.csv"));
  CHECK(FolderFiles(out).listed("curves.csv") == std::vector<std::string>{"curves.csv.gz"});
  // a curves.csv of the user's is theirs
  write(out / "curves.csv", "my own curves\n");
  REQUIRE(run(sweep(out, "vpg,fd"), d).code == 0);
  CHECK(read_text(out / "curves.csv") == "my own curves\n");
  fs::remove_all(d);
}
