#include "core/json.hpp"

#include <charconv>
#include <cmath>
#include <map>
#include <set>

namespace pgbench {

std::string format_double(double x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, res.ptr);
}

std::string dump_json(const Json& j) { return j.dump(2, ' ', false, Json::error_handler_t::replace) + "\n"; }

std::string compact_json(const Json& j) { return j.dump(-1, ' ', false, Json::error_handler_t::replace); }

Json finite_or_null(double x) { return std::isfinite(x) ? Json(x) : Json(nullptr); }

namespace {
void collect_leaves(const Json& j, const std::string& at, const std::string& sep,
                    std::vector<std::pair<std::string, const Json*>>& out) {
  if (!j.is_object()) {
    out.emplace_back(at, &j);
    return;
  }
  for (auto it = j.begin(); it != j.end(); ++it)
    collect_leaves(it.value(), at.empty() && sep != "/" ? it.key() : at + sep + it.key(), sep, out);
}
}  // namespace

std::vector<std::pair<std::string, const Json*>> json_leaves(const Json& j, const std::string& sep) {
  std::vector<std::pair<std::string, const Json*>> out;
  collect_leaves(j, "", sep, out);
  return out;
}

std::vector<std::string> differing_leaves(const std::vector<const Json*>& docs, const std::string& sep) {
  std::vector<std::map<std::string, const Json*>> maps;
  std::vector<std::string> order;
  std::set<std::string> seen;
  for (const Json* d : docs) {
    auto& m = maps.emplace_back();
    for (const auto& [path, v] : json_leaves(*d, sep)) {
      m.emplace(path, v);
      if (seen.insert(path).second) order.push_back(path);
    }
  }
  std::vector<std::string> out;
  for (const auto& path : order) {
    const auto first = maps.front().find(path);
    for (const auto& m : maps) {
      const auto it = m.find(path);
      const bool same = it != m.end() && first != maps.front().end() && *it->second == *first->second;
      if (!same) {
        out.push_back(path);
        break;
      }
    }
  }
  return out;
}

}  // namespace pgbench
