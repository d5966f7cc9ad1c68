#pragma once
// The paper-specific part of `pgbench report`: the paper's findings checked against our numbers
// by fixed rules, and which reading of its learning rates the measurements support. Every
// experiment name of the paper's sweep (presets/paper/sweep.json) that these rules read lives
// here; the rest of the report works from the data file (docs/paper-numbers.json) alone.
#include <sstream>
#include <string>
#include <vector>

#include "core/json.hpp"
#include "report/experiments.hpp"

namespace pgbench::report {

// "## The paper's findings, checked": one verdict per finding; an experiment that did not run
// gives "Not run."
void paper_findings(std::ostringstream& md, const Experiments& ex, const Json& paper);
// "## Which reading matches the paper": each GD row as printed and with the step_mean scaling
// (rows whose experiments did not run are left out).
void paper_readings(std::ostringstream& md, const Experiments& ex, const Json& paper);
// The experiments the readings compare, beyond those of the paper's tables and figures.
std::vector<std::string> reading_experiments();

}  // namespace pgbench::report
