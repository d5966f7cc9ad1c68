// The job list of a sweep, its definition hash, the manifest and which jobs are still to run.
#include <algorithm>
#include <filesystem>
#include <optional>
#include <set>

#include "core/error.hpp"
#include "core/input.hpp"
#include "io/checked_json.hpp"
#include "io/envelope.hpp"
#include "io/folder.hpp"
#include "io/jobfile.hpp"
#include "io/output.hpp"
#include "io/result_file.hpp"
#include "io/sweep_index.hpp"
#include "pgbench/build_info.hpp"
#include "registry/registry.hpp"
#include "sweep/sweep.hpp"

namespace pgbench {
namespace fs = std::filesystem;

std::vector<SweepJob> sweep_jobs(const std::vector<SweepExperiment>& experiments) {
  std::vector<SweepJob> jobs;
  for (std::size_t e = 0; e < experiments.size(); ++e)
    for (int r = 0; r < experiments[e].config.protocol.repeats; ++r)
      jobs.push_back({jobs.size(), e, r, experiments[e].name + "/" + std::to_string(r),
                      job_config_hash(experiments[e].config, r)});
  return jobs;
}

std::string sweep_definition_hash(const std::vector<SweepExperiment>& experiments) {
  std::string text = "pgbench-sweep/1\n";
  for (const auto& e : experiments) text += e.name + "\n" + echo_json(e.config).dump() + "\n";
  return hex64(fnv1a64(text));
}

fs::path job_file_path(const fs::path& dir, const std::string& experiment, int repeat) {
  return dir / "jobs" / experiment / (std::to_string(repeat) + ".json");
}

namespace {
constexpr const char* kManifestFormatV1 = "pgbench-sweep/1";  // version 1; 2 has the envelope
fs::path manifest_path(const fs::path& dir) { return dir / "jobs" / "sweep.json"; }

std::string manifest_text(const SweepManifest& m) {
  Json j = envelope(FileKind::kJobList);
  j["sweep_hash"] = m.hash;
  j["sweep"] = m.sweep;
  std::size_t jobs = 0;
  Json list = Json::array();
  for (const auto& e : m.experiments) {
    jobs += static_cast<std::size_t>(e.config.protocol.repeats);
    Json x;
    x["name"] = e.name;
    if (!e.description.empty()) x["description"] = e.description;
    x["config"] = echo_json(e.config);
    list.push_back(x);
  }
  j["jobs"] = jobs;
  j["experiments"] = list;
  return dump_json(j);
}
}  // namespace

void write_sweep_manifest(const fs::path& dir, const SweepManifest& m, Observer* observer) {
  const fs::path p = manifest_path(dir);
  const std::string text = manifest_text(m);
  std::error_code ec;
  fs::create_directories(p.parent_path(), ec);
  if (ec) throw OutputError("cannot create " + p.parent_path().string() + ": " + ec.message());
  if (fs::exists(p, ec)) {
    std::string old;
    try {
      old = read_input_file(p.string());
    } catch (const std::exception&) {
    }
    if (old == text) return;  // shards of one sweep write the same manifest
    const Json j = Json::parse(old, nullptr, false);
    if (file_kind(j) != FileKind::kJobList)
      throw OutputError("sweep: " + p.string() + " is not a sweep's job list (kind " +
                        schema_of(FileKind::kJobList).kind +
                        "); pgbench will not overwrite a file it did not write: move it");
    const std::string old_hash = j.is_object() ? j.value("sweep_hash", "") : "";
    if (old_hash != m.hash && observer)
      observer->warning("sweep: " + p.string() + " held sweep " + (old_hash.empty() ? "(unreadable)" : old_hash) +
                        ", now " + m.hash + "; job files whose config hash matches are kept");
  }
  write_output(p.string(), text);
}

std::optional<SweepManifest> other_sweep_in(const fs::path& dir, const SweepManifest& m) {
  std::error_code ec;
  if (!fs::exists(manifest_path(dir), ec)) return std::nullopt;
  try {
    SweepManifest old = read_sweep_manifest(dir);
    if (old.hash == m.hash) return std::nullopt;
    return old;
  } catch (const std::exception&) {
    return SweepManifest{};
  }
}

std::size_t remove_sweep_files(const fs::path& dir, const SweepManifest& old, const SweepManifest& m,
                               std::vector<std::string>* left) {
  std::set<std::string> keep;
  for (const auto& e : m.experiments) keep.insert(e.name);
  std::size_t removed = 0;
  std::error_code ec;
  FolderFiles folder(dir);
  std::vector<std::string> changed;
  removed += folder.remove_ours(folder.listed(), &changed);
  if (left)
    for (const auto& rel : changed) left->push_back(rel + " (changed since pgbench wrote it)");
  for (const auto& e : old.experiments) {
    if (keep.count(e.name)) continue;
    const fs::path jobs = dir / "jobs" / e.name;
    if (!fs::is_directory(jobs, ec)) continue;
    for (fs::directory_iterator it(jobs, ec), end; !ec && it != end; it.increment(ec)) {
      const std::string name = it->path().filename().string();
      std::string text;
      bool job = false;
      if (it->is_regular_file() && name.size() > 5 && name.compare(name.size() - 5, 5, ".json") == 0 &&
          name.find_first_not_of("0123456789") == name.size() - 5) {
        try {
          text = read_input_file(it->path().string());
          job = is_job_file_text(text);
        } catch (const std::exception&) {
        }
      }
      std::error_code e2;
      if (job && fs::remove(it->path(), e2))
        ++removed;
      else if (left)
        left->push_back((fs::path("jobs") / e.name / name).string());
    }
    fs::remove(jobs, ec);  // only when empty
  }
  return removed;
}

SweepManifest read_sweep_manifest(const fs::path& dir) {
  const fs::path p = manifest_path(dir);
  std::error_code ec;
  if (!fs::exists(p, ec))
    throw InputError(dir.string() + " is not a sweep's output folder (no " + p.string() + "; run pgbench sweep -o " +
                     dir.string() + " first)");
  const Json j = parse_json_text(read_input_file(p.string()), p.string());
  const std::string source = p.string();
  const JsonIn root(j, source);
  SweepManifest m;
  if (read_envelope(root, FileKind::kJobList, {{kManifestFormatV1, 1}}) == 0)
    root.fail("not a sweep's job list (no kind \"job-list\")");
  root.object({"kind", "schema_version", "format", "sweep_hash", "sweep", "jobs", "experiments"});
  m.hash = root.at("sweep_hash").string();
  m.sweep = root.at("sweep").string();
  const JsonIn list = root.at("experiments");
  std::size_t jobs = 0;
  for (std::size_t i = 0, n = list.array(); i < n; ++i) {
    const JsonIn x = list[i];
    x.object({"name", "description", "config"});
    SweepExperiment e;
    e.name = x.at("name").string();
    if (const std::string why = experiment_name_problem(e.name); !why.empty()) x.at("name").fail(why);
    if (const auto d = x.find("description")) e.description = d->string();
    // a record of what the sweep ran, readable whatever checks new runs have gained since
    e.config = config_from_echo(x.at("config"), Use::kRecord);
    jobs += static_cast<std::size_t>(e.config.protocol.repeats);
    m.experiments.push_back(e);
  }
  if (root.at("jobs").uint64() != jobs)
    root.at("jobs").fail("is not the experiments' " + std::to_string(jobs) + " jobs");
  check_experiment_names(m.experiments);
  if (sweep_definition_hash(m.experiments) != m.hash)
    throw ConfigError(p.string() + ": the experiments do not match sweep_hash " + m.hash +
                      " (an edited manifest, or one from another pgbench version)");
  return m;
}

// A job file that is a finished run of `job`, or nullopt with the reason.
std::optional<JobRecord> valid_job(const fs::path& path, const SweepJob& job, const Config& cfg, std::string& why) {
  auto rec = read_job_for(path, cfg, why);
  if (!rec) return std::nullopt;
  if (rec->config_hash != job.hash) {
    why = "config hash " + rec->config_hash + ", expected " + job.hash + " (another config)";
    return std::nullopt;
  }
  if (rec->repeat != job.repeat || rec->id != job.id) {
    why = "it holds job " + rec->id + ", not " + job.id;
    return std::nullopt;
  }
  return rec;
}

std::vector<std::vector<std::size_t>> group_jobs(const std::vector<SweepJob>& jobs, int threads,
                                                 std::size_t group_size) {
  // runs of consecutive jobs of one experiment, each split into groups of at most group_size;
  // smaller groups when there are few jobs, so that every worker gets about 8 groups to keep
  // the load even (the groups' run times differ between experiments)
  const std::size_t workers = threads > 0 ? static_cast<std::size_t>(threads) : 1;
  group_size = std::clamp<std::size_t>(jobs.size() / (8 * workers), 1, std::max<std::size_t>(group_size, 1));
  std::vector<std::vector<std::size_t>> out;
  for (std::size_t begin = 0; begin < jobs.size();) {
    std::size_t end = begin;
    while (end < jobs.size() && jobs[end].experiment == jobs[begin].experiment) ++end;
    // enough groups per experiment for the workers only when the sweep is a single experiment
    const bool alone = begin == 0 && end == jobs.size();
    for (const auto& g : make_groups(end - begin, alone ? threads : 1, group_size)) {
      std::vector<std::size_t> group;
      for (std::size_t i : g) group.push_back(begin + i);
      out.push_back(std::move(group));
    }
    begin = end;
  }
  return out;
}

std::vector<SweepJob> pending_jobs(const std::vector<SweepExperiment>& experiments,
                                   const std::vector<SweepJob>& selected, const fs::path& dir, Observer* observer) {
  std::vector<SweepJob> out;
  std::size_t other_builds = 0;
  std::string other_commit;
  for (const auto& job : selected) {
    std::string why;
    const fs::path p = job_file_path(dir, experiments[job.experiment].name, job.repeat);
    if (const auto rec = valid_job(p, job, experiments[job.experiment].config, why)) {
      if (rec->git_commit != build::kGitCommit) {
        ++other_builds;
        other_commit = rec->git_commit;
      }
      continue;
    }
    if (fs::exists(p)) {
      std::string text;
      try {
        text = read_input_file(p.string());
      } catch (const std::exception&) {
      }
      if (!is_job_file_text(text))
        throw OutputError("sweep: job " + job.id + ": " + p.string() +
                          " is not a pgbench job file; pgbench will not overwrite a file it did not write: move it");
      if (observer)
        observer->warning("sweep: job " + job.id + ": " + p.string() + " is not taken (" + why + "); running it again");
    }
    out.push_back(job);
  }
  if (other_builds && observer)
    observer->warning("sweep: " + std::to_string(other_builds) + " finished jobs were run by pgbench " + other_commit +
                      " (this is " + build::kGitCommit +
                      "); they are kept, as their configs match. If the numerical code changed in between, remove " +
                      (dir / "jobs").string() + " to run them again");
  return out;
}

}  // namespace pgbench
