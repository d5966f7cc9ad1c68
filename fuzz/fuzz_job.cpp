// libFuzzer target: the job-file reader (io/jobfile.hpp), and the run checked against the
// config of the job files in the seed corpus (presets/quick.json with 2 repeats of 100 episodes,
// as scripts/fuzz.sh writes them).
#include "fuzz_reader.hpp"
#include "io/jobfile.hpp"
#include "io/result_file.hpp"
#include "registry/registry.hpp"

namespace {
const pgbench::Config& job_config() {
  static const pgbench::Config cfg = [] {
    pgbench::Config c = pgbench::load_config(PGBENCH_SOURCE_DIR "/presets/quick.json", {"protocol.repeats=2"});
    c.protocol.episodes = 100;
    pgbench::resolve(c);
    pgbench::validate(c);
    return c;
  }();
  return cfg;
}
}  // namespace

PGBENCH_FUZZ_READER({
  std::string why;
  if (const auto rec = pgbench::parse_job_text(text, "fuzz", why)) {
    const auto plant = pgbench::make_plant(job_config());
    const pgbench::Json none;
    const std::string source = "fuzz";
    const pgbench::ParamLayout layout = pgbench::param_layout(job_config(), *plant);
    static const bool affine = pgbench::method_has_offset(job_config(), layout);
    pgbench::check_run(rec->run, job_config(), layout, affine, pgbench::JsonIn(none, source, "/run"));
  }
})
