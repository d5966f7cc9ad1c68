#pragma once
// A config key in its two spellings: dotted, as `--set`, sweep files and tune files write it
// ("plant.noise_level"), and the JSON pointer the config tree is read with
// ("/plant/noise_level"). Each function takes either spelling. Keys never hold '.' or '/' in a
// name (the config's sections and fields are identifiers), so the conversion is exact.
#include <algorithm>
#include <string>
#include <string_view>

namespace pgbench {

// "plant.noise_level" or "/plant/noise_level" -> "/plant/noise_level"
inline std::string key_pointer(std::string_view key) {
  if (!key.empty() && key.front() == '/') return std::string(key);
  std::string p = "/" + std::string(key);
  std::replace(p.begin(), p.end(), '.', '/');
  return p;
}

// "/plant/noise_level" or "plant.noise_level" -> "plant.noise_level"
inline std::string key_dotted(std::string_view key) {
  std::string k(key.substr(!key.empty() && key.front() == '/' ? 1 : 0));
  std::replace(k.begin(), k.end(), '/', '.');
  return k;
}

}  // namespace pgbench
