#pragma once
// A level of a learning curve: a test return whose first crossing (the first evaluation point
// whose mean test return is at least the level) the summaries, tables and reports give. A plant
// declares its own (Plant::levels: the cart-pole's -120 and -80 are the paper's; the LQR's are
// relative to its exact optimum); protocol.levels replaces them for one run.
#include <optional>
#include <string>
#include <vector>

namespace pgbench {

struct Level {
  // its key in files, columns and metrics: an absolute level is its value's own text ("-120");
  // a plant may name a relative one ("gap_0.1": within 10% of the optimum)
  std::string name;
  double value = 0.0;  // the mean test return to reach (returns are negative costs)
};

// A level and the first evaluation episode that reached it (nullopt: never).
struct LevelReach {
  std::string name;
  double value = 0.0;
  std::optional<int> episode;
};

// The absolute level `value`, named by its shortest round-trip text ("-120").
Level absolute_level(double value);
// The value of an absolute level's name ("-120" -> -120); nullopt for a name that is not a
// finite number's text.
std::optional<double> level_value(const std::string& name);
// "-120, -80": the names of `levels`, for messages.
std::string level_names(const std::vector<Level>& levels);
// A table column's header for a level: "> -120" for an absolute level, else its name.
std::string level_header(const std::string& name);
// Why `name` cannot name a level (empty when it can): 1 to 32 characters, each a letter, a
// digit or one of . _ - + % (it becomes a CSV header, a JSON key and a compare metric).
std::string level_name_problem(const std::string& name);

}  // namespace pgbench
