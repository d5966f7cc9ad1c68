#pragma once
// The tuning section of the "Beyond the paper" page (report/beyond.hpp): each method's tuned
// configurations with the rule's pick, whether the reported experiment runs at it, where each
// key's grid ended (from `pgbench tune`'s picks.json, when the tuning folder has one), and every
// method's budget with its expected best score over the number of configurations tried.
#include <functional>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "io/tune_picks.hpp"
#include "report/beyond_rows.hpp"

namespace pgbench::report {

// The settings a method's tuning varied (JSON pointers): with `pgbench tune`'s picks, the keys
// it tuned for the method (not the keys tied to them), in its order; otherwise the settings its
// configurations differ in, sorted, the task's noise level aside. None for a method tuned on
// fewer than two configurations.
std::vector<std::string> tuned_keys(const std::vector<Row>& tuning, const std::string& method,
                                    const TunePicks* picks = nullptr);

struct TuningInputs {
  const std::vector<Row>* rows = nullptr;  // the tuning sweep's experiments, in its order
  std::string task;                        // the tuned task's heading ("noise-free plant")
  bool paper_plant = false;                // the paper's methods run at the paper's settings
  // a method's reported experiment on the tuned task (nullptr: none)
  std::function<const Row*(const std::string&)> reported;
  std::optional<TunePicks> picks;  // the tuning folder's picks.json, if any
};

void tuning_section(std::ostringstream& md, const TuningInputs& in);

}  // namespace pgbench::report
