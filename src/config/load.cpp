// Strict loading: JSON text, presets and --set overrides onto a config, with moved keys read at their old places.
#include "config/load.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <span>

#include "config/visitors.hpp"
#include "core/config_key.hpp"
#include "core/error.hpp"
#include "core/input.hpp"

namespace pgbench {
namespace {
using namespace config_detail;

// --- from JSON (strict) --------------------------------------------------------------------
class FromJson final : public ConfigVisitor {
 public:
  FromJson(const Json* root, std::string source) : source_(std::move(source)) { frames_.push_back({root, "", {}}); }

  void field(const char* k, double& x, const char*, const char*, const Range&) override {
    if (const Json* j = find(k)) x = number(k, *j);
  }
  void field(const char* k, std::optional<double>& x, const char*, const char*, const Range&) override {
    if (const Json* j = find(k)) {
      if (j->is_null())
        x.reset();
      else
        x = number(k, *j);
    }
  }
  void field(const char* k, int& x, const char*, const char*, const Range&) override {
    if (const Json* j = find(k)) {
      const double d = number(k, *j);
      if (d != std::floor(d) || std::abs(d) > 2147483647.0) fail(k, "expected an integer, got " + compact_json(*j));
      x = static_cast<int>(d);
    }
  }
  void field(const char* k, std::uint64_t& x, const char*, const char*, const Range&) override {
    if (const Json* j = find(k)) {
      if (j->is_number_unsigned())
        x = j->get<std::uint64_t>();
      else if (j->is_number_integer() && j->get<std::int64_t>() >= 0)
        x = static_cast<std::uint64_t>(j->get<std::int64_t>());
      else
        fail(k, "expected a non-negative integer, got " + compact_json(*j));
    }
  }
  void flag(const char* k, bool& x, const char*) override {
    if (const Json* j = find(k)) {
      if (!j->is_boolean()) fail(k, std::string("expected true or false, got ") + compact_json(*j));
      x = j->get<bool>();
    }
  }
  void choice(const char* k, std::string& x, const std::vector<std::string>& choices, const char*) override {
    if (const Json* j = find(k)) {
      if (!j->is_string()) fail(k, std::string("expected a string, got ") + j->type_name());
      const auto s = j->get<std::string>();
      if (std::find(choices.begin(), choices.end(), s) == choices.end())
        fail(k, "unknown value \"" + s + "\"" + did_you_mean_suffix(s, choices) + "; choose one of: " + join(choices));
      x = s;
    }
  }
  // a component's name: the registry checks it (registry/registry.hpp validate)
  void component(const char* k, std::string& x, const char*, const char*) override {
    if (const Json* j = find(k)) {
      if (!j->is_string()) fail(k, std::string("expected a string, got ") + j->type_name());
      x = j->get<std::string>();
    }
  }
  void text(const char* k, std::string& x, const char*) override {
    if (const Json* j = find(k)) {
      if (!j->is_string()) fail(k, std::string("expected a string, got ") + j->type_name());
      x = j->get<std::string>();
      utf8_only(k, *j);
    }
  }
  void object(const char* k, std::string& x, const char*) override {
    if (const Json* j = find(k)) {
      if (!j->is_object()) fail(k, std::string("expected an object, got ") + j->type_name());
      plain_keys(k, *j);
      utf8_only(k, *j);
      Json merged = x.empty() ? Json::object() : Json::parse(x);
      merged.merge_patch(*j);
      x = merged.dump();
    }
  }
  void vec(const char* k, std::vector<double>& x, const char*, const char*, const Range&, std::size_t size) override {
    if (const Json* j = find(k)) {
      if (size > 0 && size != kOptionalList && size != kGainList && (!j->is_array() || j->size() != size))
        fail(k, "expected an array of " + std::to_string(size) + " numbers, got " + compact_json(*j));
      if (!j->is_array() || j->empty()) fail(k, "expected a non-empty array of numbers, got " + compact_json(*j));
      std::vector<double> v(j->size());
      for (std::size_t i = 0; i < v.size(); ++i) {
        const Json& e = (*j)[i];
        if (!e.is_number() || !std::isfinite(e.get<double>()))
          throw ConfigError(source_ + ": " + path() + "/" + k + "/" + std::to_string(i) +
                            ": expected a finite number, got " + compact_json(e));
        v[i] = e.get<double>();
      }
      x = std::move(v);
    }
  }
  bool enter(const char* k, const char*) override {
    const Json* j = find(k);
    if (!j) return false;
    if (!j->is_object()) fail(k, std::string("expected an object, got ") + j->type_name());
    frames_.push_back({j, path() + "/" + k, {}});
    return true;
  }
  void leave() override {
    reject_unknown();
    frames_.pop_back();
  }
  // every key of the current object must have been visited
  void reject_unknown() const {
    const Frame& f = frames_.back();
    for (auto it = f.in->begin(); it != f.in->end(); ++it) {
      if (std::find(f.keys.begin(), f.keys.end(), it.key()) != f.keys.end()) continue;
      if (f.path.empty() && (it.key() == "$schema" || it.key() == "description")) continue;
      throw ConfigError(source_ + ": " + f.path + "/" + it.key() + ": unknown key" +
                        did_you_mean_suffix(it.key(), f.keys));
    }
  }

 private:
  struct Frame {
    const Json* in;
    std::string path;               // JSON pointer of `in`
    std::vector<std::string> keys;  // the keys visited so far
  };
  const std::string& path() const { return frames_.back().path; }
  [[noreturn]] void fail(const std::string& key, const std::string& msg) const {
    throw ConfigError(source_ + ": " + path() + "/" + key + ": " + msg);
  }
  const Json* find(const char* k) {
    Frame& f = frames_.back();
    f.keys.emplace_back(k);
    auto it = f.in->find(k);
    return it == f.in->end() ? nullptr : &*it;
  }
  // text passed on (a command, an external method's args) must be valid UTF-8 to be echoed
  void utf8_only(const char* k, const Json& j) const {
    try {
      (void)j.dump();
    } catch (const Json::exception&) {
      fail(k, "not valid UTF-8");
    }
  }
  // the keys of a free object become JSON pointers (--set, the echo's checks): no '/' or '~'
  void plain_keys(const std::string& k, const Json& j) const {
    for (auto it = j.begin(); it != j.end(); ++it) {
      if (it.key().find_first_of("/~") != std::string::npos)
        fail(k + "/" + compact_json(it.key()), "a key here may not contain '/' or '~'");
      if (it.value().is_object()) plain_keys(k + "/" + it.key(), it.value());
    }
  }
  double number(const char* k, const Json& j) const {
    if (!j.is_number()) fail(k, std::string("expected a number, got ") + j.type_name());
    const double x = j.get<double>();
    if (!std::isfinite(x)) fail(k, "expected a finite number");
    return x;
  }
  std::string source_;
  std::vector<Frame> frames_;
};

// The JSON pointer of the current section, for the visitors that only read.

class Leaves final : public PathVisitor {
 public:
  // out: every leaf's pointer; open (optional): those of free objects, whose keys below them
  // --set may name too
  explicit Leaves(std::vector<std::string>* out, std::vector<std::string>* open = nullptr) : out_(out), open_(open) {}
  void field(const char* k, double&, const char*, const char*, const Range&) override { add(k); }
  void field(const char* k, int&, const char*, const char*, const Range&) override { add(k); }
  void field(const char* k, std::uint64_t&, const char*, const char*, const Range&) override { add(k); }
  void field(const char* k, std::optional<double>&, const char*, const char*, const Range&) override { add(k); }
  void flag(const char* k, bool&, const char*) override { add(k); }
  void choice(const char* k, std::string&, const std::vector<std::string>&, const char*) override { add(k); }
  void component(const char* k, std::string&, const char*, const char*) override { add(k); }
  void text(const char* k, std::string&, const char*) override { add(k); }
  void object(const char* k, std::string&, const char*) override {
    add(k);
    if (open_) open_->push_back(pointer(k));
  }
  void vec(const char* k, std::vector<double>&, const char*, const char*, const Range&, std::size_t) override {
    add(k);
  }

 private:
  void add(const char* k) { out_->push_back(pointer(k)); }
  std::vector<std::string>* out_;
  std::vector<std::string>* open_;
};

// A deprecated pointer: the new one for `ptr` when it lies under an alias's old pointer.

std::optional<std::string> renamed(const std::string& ptr, std::span<const KeyAlias> aliases, const KeyAlias** which) {
  for (const auto& a : aliases) {
    const std::string old = a.old_pointer;
    if (ptr == old || ptr.rfind(old + "/", 0) == 0) {
      *which = &a;
      return std::string(a.new_pointer) + ptr.substr(old.size());
    }
  }
  return std::nullopt;
}

// Moves the values at deprecated pointers of `j` to their new places, with a warning each.
Json migrate(const Json& j, const ConfigBase& cfg, const std::string& source, std::vector<std::string>* warnings) {
  Json out = j;
  for (const auto& a : cfg.aliases()) {
    const Json::json_pointer old(a.old_pointer), now(a.new_pointer);
    if (!out.contains(old)) continue;
    if (out.contains(now))
      throw ConfigError(source + ": " + a.old_pointer + ": given together with its new place " + a.new_pointer +
                        "; keep only " + a.new_pointer);
    out[now] = out.at(old);
    out.at(old.parent_pointer()).erase(old.back());
    if (warnings)
      warnings->push_back(source + ": " + a.old_pointer + " is deprecated; it is now " + a.new_pointer + " (" + a.why +
                          ")");
  }
  return out;
}

}  // namespace

void apply_json(const Json& j, ConfigBase& cfg, const std::string& source, std::vector<std::string>* warnings) {
  if (!j.is_object()) throw ConfigError(source + ": the top level must be a JSON object");
  const Json m = migrate(j, cfg, source, warnings);
  FromJson v{&m, source};
  cfg.describe(v);
  v.reject_unknown();
}

Json parse_json_text(const std::string& text, const std::string& source) {
  // Duplicate keys are an error (nlohmann keeps the last one silently). One frame per open
  // object or array holds the token of its current member, so the message names the duplicate
  // by its JSON pointer.
  struct Frame {
    bool array = false;
    std::size_t index = 0;          // arrays: position of the current element
    std::string key;                // objects: the current member
    std::vector<std::string> keys;  // objects: members seen so far
  };
  std::vector<Frame> open;
  std::string duplicate;
  const auto element_done = [&open] {
    if (!open.empty() && open.back().array) ++open.back().index;
  };
  const auto callback = [&](int /*depth*/, Json::parse_event_t event, Json& parsed) {
    using E = Json::parse_event_t;
    if (event == E::object_start || event == E::array_start) {
      open.push_back(Frame{event == E::array_start, 0, {}, {}});
    } else if (event == E::object_end || event == E::array_end) {
      if (!open.empty()) open.pop_back();
      element_done();
    } else if (event == E::value) {
      element_done();
    } else if (event == E::key && !open.empty()) {
      Frame& f = open.back();
      f.key = parsed.get<std::string>();
      if (duplicate.empty() && std::find(f.keys.begin(), f.keys.end(), f.key) != f.keys.end())
        for (const Frame& g : open) duplicate += "/" + (g.array ? std::to_string(g.index) : g.key);
      f.keys.push_back(f.key);
    }
    return true;
  };
  try {
    Json j = Json::parse(text, callback);
    if (!duplicate.empty()) throw ConfigError(source + ": " + duplicate + ": duplicate key");
    return j;
  } catch (const Json::parse_error& e) {
    // locate the byte offset as line:column
    std::size_t line = 1, col = 1;
    const std::size_t end = std::min<std::size_t>(e.byte > 0 ? e.byte - 1 : 0, text.size());
    for (std::size_t i = 0; i < end; ++i) {
      if (text[i] == '\n') {
        ++line;
        col = 1;
      } else {
        ++col;
      }
    }
    std::string what = e.what();
    const auto pos = what.find("syntax error");
    throw ConfigError(source + ":" + std::to_string(line) + ":" + std::to_string(col) +
                      ": malformed JSON: " + (pos == std::string::npos ? what : what.substr(pos)));
  } catch (const Json::exception& e) {
    // e.g. out_of_range.406: a number too large to represent (1e999); the library's own tag
    // ("[json.exception.out_of_range.406] ") is not for users
    std::string what = e.what();
    if (const auto tag = what.find("] "); what.rfind("[json.exception.", 0) == 0 && tag != std::string::npos)
      what = what.substr(tag + 2);
    if (e.id == 406) what += " (a number beyond the range of a double)";
    throw ConfigError(source + ": malformed JSON: " + what);
  }
}

Json read_json_file(const std::string& path) { return parse_json_text(read_input_file(path), path); }

void apply_set(const std::string& assignment, ConfigBase& cfg, std::vector<std::string>* warnings) {
  const auto eq = assignment.find('=');
  const std::string source = "--set " + assignment;
  if (eq == std::string::npos || eq == 0) throw ConfigError(source + ": expected key=value");
  std::string key = assignment.substr(0, eq);
  const std::string value = assignment.substr(eq + 1);
  std::string ptr = key_pointer(key);
  const KeyAlias* alias = nullptr;
  if (const auto now = renamed(ptr, cfg.aliases(), &alias)) {
    if (warnings)
      warnings->push_back(source + ": " + alias->old_pointer + " is deprecated; it is now " + alias->new_pointer +
                          " (" + alias->why + ")");
    ptr = *now;
  }

  std::vector<std::string> leaves, open;
  Leaves collect{&leaves, &open};
  cfg.describe(collect);
  const bool below_open =
      std::any_of(open.begin(), open.end(), [&](const std::string& o) { return ptr.rfind(o + "/", 0) == 0; });
  if (!below_open && std::find(leaves.begin(), leaves.end(), ptr) == leaves.end())
    throw ConfigError(source + ": " + ptr + ": unknown key" + did_you_mean_suffix(ptr, leaves));
  Json v;
  try {
    v = Json::parse(value);
  } catch (const Json::parse_error&) {
    // an array or object that does not parse is a typo, not a string (nor a sweep axis)
    const auto first = value.find_first_not_of(' ');
    if (first != std::string::npos && (value[first] == '[' || value[first] == '{'))
      throw ConfigError(source + ": " + ptr + ": " + value +
                        " is not valid JSON (numbers must be finite: NaN and Infinity are not JSON)");
    v = value;  // a bare word is a string
  } catch (const Json::exception&) {
    throw ConfigError(source + ": " + ptr + ": expected a finite number");
  }
  // below a free object (an external method's args) any value goes, so a list meant as a sweep
  // axis would silently become a string
  if (below_open && v.is_string() && value.find(',') != std::string::npos && value.front() != '"')
    throw ConfigError(source + ": " + ptr + ": a list of values (key=v1,v2,...) is an axis of `pgbench sweep --set`; " +
                      "for one string with commas, quote it as JSON (key='\"a,b\"')");
  Json patch = Json::object();
  try {
    patch[Json::json_pointer(ptr)] = v;
  } catch (const Json::exception&) {
    throw ConfigError(source + ": " + ptr + ": not a valid key");
  }
  try {
    apply_json(patch, cfg, source, warnings);
  } catch (const ConfigError& e) {
    // "k=0.05,0.1" where a number was expected: a list is a sweep axis
    if (v.is_string() && value.find(',') != std::string::npos)
      throw ConfigError(std::string(e.what()) +
                        "; a list of values (key=v1,v2,...) is an axis of `pgbench sweep --set`, while this command "
                        "runs one value");
    throw;
  }
}

std::vector<std::string> config_keys(ConfigBase& cfg) {
  std::vector<std::string> leaves;
  Leaves collect{&leaves};
  cfg.describe(collect);
  return leaves;
}

}  // namespace pgbench
