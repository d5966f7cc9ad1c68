#pragma once
// The one description of a config tree: every section has a describe(Section&, ConfigVisitor&)
// that lists its fields with key, unit, meaning and range, and the visitors of config/load.cpp
// (JSON in and out, validation, the reference docs, the list of keys) walk it. A component's
// section is described in the component's own file; config/ knows none of them.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace pgbench {

// A field's value range; nullopt ends are open.
struct Range {
  std::optional<double> lo, hi;
  bool lo_open = false, hi_open = false;
  static Range any() { return {}; }
  static Range positive() { return {0.0, std::nullopt, true, false}; }
  static Range non_negative() { return {0.0, std::nullopt, false, false}; }
  static Range at_least(double v) { return {v, std::nullopt, false, false}; }
  static Range closed(double a, double b) { return {a, b, false, false}; }
  static Range open_closed(double a, double b) { return {a, b, true, false}; }
};

// vec()'s size for an optional list: any length, and left out (none) by default.
inline constexpr std::size_t kOptionalList = static_cast<std::size_t>(-1);
// vec()'s size for a list of one number per gain (checked against the plant later), whose
// default is the chosen plant's: none when the plant has none (its size is not known before the
// plant's settings are), and then left out of the echo.
inline constexpr std::size_t kGainList = static_cast<std::size_t>(-2);

class ConfigVisitor {
 public:
  virtual ~ConfigVisitor() = default;
  virtual void field(const char* key, double& x, const char* unit, const char* doc, const Range& r) = 0;
  virtual void field(const char* key, int& x, const char* unit, const char* doc, const Range& r) = 0;
  virtual void field(const char* key, std::uint64_t& x, const char* unit, const char* doc, const Range& r) = 0;
  // null means "derived from other fields" (resolve())
  virtual void field(const char* key, std::optional<double>& x, const char* unit, const char* doc, const Range& r) = 0;
  virtual void flag(const char* key, bool& x, const char* doc) = 0;
  // an execution setting: how a result is computed, never what it is (a test shows the numbers
  // equal either way). Loaded, validated and documented as a flag, but left out of the echo of
  // what ran (echo_json), so that neither result files nor job hashes depend on it.
  virtual void execution_flag(const char* key, bool& x, const char* doc) { flag(key, x, doc); }
  // a string from a fixed set
  virtual void choice(const char* key, std::string& x, const std::vector<std::string>& choices, const char* doc) = 0;
  // the name of a registered component of `kind` ("plant", "estimator", "updater"), checked by
  // the registry
  virtual void component(const char* key, std::string& x, const char* kind, const char* doc) = 0;
  // any string (a command line)
  virtual void text(const char* key, std::string& x, const char* doc) = 0;
  // any JSON object, kept as its compact JSON text ("{}" when empty), passed on verbatim (an
  // external method's own settings). Loading merges into it (RFC 7386: a preset's keys replace
  // those before them, null deletes one), and `--set key.sub=value` reaches keys below it.
  virtual void object(const char* key, std::string& json_text, const char* doc) = 0;
  // numbers; size 0: any length but none (checked against other fields later); kOptionalList: any
  // length, none included (written out only when not empty); kGainList: the same, one per gain
  virtual void vec(const char* key, std::vector<double>& x, const char* unit, const char* doc, const Range& r,
                   std::size_t size) = 0;
  // a nested object; false: skip its fields (e.g. absent from the JSON being read)
  virtual bool enter(const char* key, const char* doc) = 0;
  virtual void leave() = 0;
  // true: visit only the settings of the chosen components (the echo of what ran), not every
  // registered component's section (loading, validation and the reference visit them all)
  virtual bool chosen_only() const { return false; }
};

// Visits `s` as the nested object `key`.
template <class S>
void section(ConfigVisitor& v, const char* key, S& s, const char* doc) {
  if (v.enter(key, doc)) {
    describe(s, v);
    v.leave();
  }
}

}  // namespace pgbench
