#pragma once
// The rows of the "Beyond the paper" page (report/beyond.hpp): each experiment of a sweep with
// what the page groups it by (its method and task) and the per-repeat results its tables read.
#include <optional>
#include <string>
#include <vector>

#include "core/json.hpp"
#include "report/experiments.hpp"
#include "report/optimality.hpp"

namespace pgbench::report {

// An experiment of the sweep with what the page groups it by.
struct Row {
  const Experiment* x = nullptr;
  std::string method;  // the experiment's name without its task (or tuned value): "vpg-rprop", "pgpe", ...
  double noise = 0.0;  // plant.noise_level: the task
  Json config;
  std::vector<double> finals;    // per repeat: the last test cost (-inf: not finite)
  std::optional<Gaps> gaps;      // per repeat: the distance from the best linear controller
  std::optional<Scores> scores;  // per repeat: the score normalised by the optimum
};

// An experiment's row; `tuning`: an experiment of the tuning sweep, whose name ends in its
// tuned value ("snes-4.0"), else in its task ("pgpe-noisy", or the method alone)
Row make_row(const Experiment& x, bool tuning);

// a task's heading: "noise-free plant", or the noisy plant with its level
std::string task_name(double noise);

// The settings that differ between configs of one method (the tuned key), as JSON pointers in
// their sorted order.
std::vector<std::string> differing_keys(const std::vector<const Row*>& rows);

}  // namespace pgbench::report
