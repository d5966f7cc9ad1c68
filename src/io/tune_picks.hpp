#pragma once
// DIR/picks.json, the outcome of `pgbench tune` (sweep/tune.hpp): per method, its keys' grids as
// they ended (extensions included), where each key stopped, and the pick. Read back by the
// report's tuning section through the one typed reader here, which refuses a file that is not
// consistent (a pick outside its grid, a name that is not the pick's, a grid out of its bounds).
#include <string>
#include <utility>
#include <vector>

#include "core/json.hpp"
#include "io/checked_json.hpp"

namespace pgbench {

inline constexpr const char* kTunePicksFormatV2 = "pgbench-tune/2";  // 2: pick.diverged; 3: the envelope
inline constexpr const char* kTunePicksName = "picks.json";          // in the tuning's output folder
inline constexpr int kMaxTuneKeys = 3;

// Where a key's grid ended.
enum class KeyEdge {
  kInterior,  // the pick is not at an edge of this key's grid
  kBound,     // the pick is at an edge, and one more step would cross the key's bound
  kCap,       // the pick is at an edge after the most extensions allowed (max_extensions)
};
const char* key_edge_name(KeyEdge e);

struct TuneKey {
  std::string key;                          // dotted config key, "updater.rprop.delta0"
  std::vector<double> values;               // the grid, ascending and positive (a log grid)
  bool integer = false;                     // every value a whole number (a population): extensions are rounded
  double lo = 0.0, hi = 0.0;                // bounds of its values, inclusive
  int extended_low = 0, extended_high = 0;  // steps added below and above the file's grid
  KeyEdge edge = KeyEdge::kInterior;
  // keys that move with it, each set to its factor times the value (Rprop's delta_min and
  // delta_max with delta0): not tuned on their own
  std::vector<std::pair<std::string, double>> tied;
};

// A key as a tune file gives it (key, values, bounds, tied), or as a picks file records it (with
// integer, extended_low, extended_high and edge). ConfigError naming the JSON pointer.
TuneKey read_tune_key(const JsonIn& at, bool picks);

// The name of a method's experiment at `values` (one per key): "vpg-rprop@0.1_0.3".
std::string tune_experiment_name(const std::string& method, const std::vector<TuneKey>& keys,
                                 const std::vector<double>& values);
// ConfigError unless `name` can prefix experiment names (non-empty, no '@', a file name).
void check_tune_method_name(const JsonIn& at, const std::string& name);
// The number of configurations of the keys' grid (the product of their sizes).
std::size_t grid_size(const std::vector<TuneKey>& keys);
// A key's value as JSON: an integer for a whole-number key.
Json tune_value_json(const TuneKey& k, double v);

struct TunePick {
  std::string experiment;
  std::vector<double> values;  // one per key
  double iqm_final = 0.0;      // -inf when the IQM reaches a non-finite final cost
  int diverged = 0;            // its tuning repeats that diverged
};

struct TunePicks {
  struct Method {
    std::string name, preset;
    int configurations = 0;  // run, extensions included
    std::vector<TuneKey> keys;
    TunePick pick;
  };
  std::string spec, description;
  int configurations = 0;  // the tune file's budget per method, before extensions
  int max_extensions = 0;
  std::vector<Method> methods;
};
Json to_json(const TunePicks& p);
// Reads and checks a picks file (InputError: unreadable; ConfigError: not a valid one).
TunePicks read_tune_picks(const std::string& path);
TunePicks parse_tune_picks(const Json& doc, const std::string& source);

}  // namespace pgbench
