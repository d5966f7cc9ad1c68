#pragma once
// The paper's reward for pole plants (Section III-A), judged on the state after each step:
// failure ends the episode with -2 (N - t), the target region earns 0, any other state -1.
#include <cstdint>

namespace pgbench {

// How a state is judged after a step.
enum class Region : std::uint8_t { kFailed, kTarget, kOther };

// The reward of step t (0-based) of an N-step episode whose resulting state lies in `region`.
inline double step_reward(Region region, int t, int n) {
  switch (region) {
    case Region::kFailed:
      return -2.0 * static_cast<double>(n - t);
    case Region::kTarget:
      return 0.0;
    case Region::kOther:
      break;
  }
  return -1.0;
}

}  // namespace pgbench
