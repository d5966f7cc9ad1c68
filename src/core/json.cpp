#include "core/json.hpp"

#include <algorithm>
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

namespace {
std::string scalar_text(const Json& j) { return j.dump(-1, ' ', false, Json::error_handler_t::replace); }

// nlohmann's two-space layout, except that an array of scalars (a curve's costs, a controller's
// gains) takes one line instead of one line per number: half the size of a result file
void pretty(const Json& j, std::size_t depth, std::string& out) {
  const auto indent = [&out](std::size_t d) { out.append(2 * d, ' '); };
  if (j.is_object()) {
    if (j.empty()) {
      out += "{}";
      return;
    }
    out += "{\n";
    bool first = true;
    for (auto it = j.begin(); it != j.end(); ++it) {
      out += first ? "" : ",\n";
      first = false;
      indent(depth + 1);
      out += scalar_text(Json(it.key()));
      out += ": ";
      pretty(it.value(), depth + 1, out);
    }
    out += "\n";
    indent(depth);
    out += "}";
  } else if (j.is_array()) {
    if (j.empty()) {
      out += "[]";
      return;
    }
    const bool flat = std::none_of(j.begin(), j.end(), [](const Json& e) { return e.is_structured(); });
    out += flat ? "[" : "[\n";
    bool first = true;
    for (const auto& e : j) {
      out += first ? "" : flat ? ", " : ",\n";
      first = false;
      if (flat) {
        out += scalar_text(e);
      } else {
        indent(depth + 1);
        pretty(e, depth + 1, out);
      }
    }
    if (!flat) {
      out += "\n";
      indent(depth);
    }
    out += "]";
  } else {
    out += scalar_text(j);
  }
}
}  // namespace

std::string dump_json(const Json& j) {
  std::string out;
  pretty(j, 0, out);
  return out + "\n";
}

void dump_json_streamed(const Json& j, const std::string& key, std::size_t count,
                        const std::function<Json(std::size_t)>& element,
                        const std::function<void(const std::string&)>& sink) {
  // pretty()'s layout of a top-level object, with the array of objects at `key` written as
  // pretty() writes an array of structured elements at depth 1
  std::string out = "{\n";
  bool first = true;
  for (auto it = j.begin(); it != j.end(); ++it) {
    out += first ? "  " : ",\n  ";
    first = false;
    out += scalar_text(Json(it.key()));
    out += ": ";
    if (it.key() != key) {
      pretty(it.value(), 1, out);
      continue;
    }
    if (count == 0) {
      out += "[]";
      continue;
    }
    out += "[\n";
    for (std::size_t i = 0; i < count; ++i) {
      out += i == 0 ? "    " : ",\n    ";
      pretty(element(i), 2, out);
      sink(out);
      out.clear();
    }
    out += "\n  ]";
  }
  sink(first ? std::string("{}\n") : out + "\n}\n");
}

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
