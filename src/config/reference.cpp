// The Markdown reference of every key (docs/presets.md).
#include <sstream>

#include "config/load.hpp"
#include "config/visitors.hpp"
#include "core/error.hpp"

namespace pgbench {
namespace {
using namespace config_detail;

// --- reference documentation ---------------------------------------------------------------
class DocWriter final : public PathVisitor {
 public:
  DocWriter(std::ostringstream* os, const Json* defaults, const ComponentNames* names, std::string only)
      : os_(os), defaults_(defaults), names_(names), only_(std::move(only)) {}
  void field(const char* k, double&, const char* unit, const char* doc, const Range& r) override {
    row(k, "number", unit, doc, range_text(r));
  }
  void field(const char* k, int&, const char* unit, const char* doc, const Range& r) override {
    row(k, "integer", unit, doc, range_text(r));
  }
  void field(const char* k, std::uint64_t&, const char* unit, const char* doc, const Range&) override {
    row(k, "integer", unit, doc, ">= 0");
  }
  void field(const char* k, std::optional<double>&, const char* unit, const char* doc, const Range& r) override {
    row(k, "number or null", unit, doc, range_text(r));
  }
  void flag(const char* k, bool&, const char* doc) override { row(k, "boolean", "", doc, ""); }
  void choice(const char* k, std::string&, const std::vector<std::string>& choices, const char* doc) override {
    row(k, "string", "", doc, "one of " + join(choices));
  }
  void component(const char* k, std::string&, const char* kind, const char* doc) override {
    const auto it = names_->find(kind);
    row(k, "string", "", doc, it == names_->end() ? std::string("a registered ") + kind : "one of " + join(it->second));
  }
  void text(const char* k, std::string&, const char* doc) override { row(k, "string", "", doc, "any"); }
  void object(const char* k, std::string&, const char* doc) override { row(k, "object", "", doc, "any JSON object"); }
  void vec(const char* k, std::vector<double>&, const char* unit, const char* doc, const Range& r,
           std::size_t size) override {
    row(k,
        size == kOptionalList ? "array of numbers, optional"
        : size == kGainList   ? "array of numbers, one per gain (the default: the plant's)"
        : size > 0            ? std::to_string(size) + " numbers"
                              : "array of numbers, one per gain",
        unit, doc, range_text(r));
  }

 private:
  bool shown() const { return only_.empty() || path().rfind(only_, 0) == 0; }
  void entered(const char* doc) override {
    if (!shown()) return;
    *os_ << "\n### `" << path() << "`: " << doc << "\n\n"
         << "| key | type | unit | default | allowed | meaning |\n|---|---|---|---|---|---|\n";
  }
  void row(const char* k, const std::string& type, const std::string& unit, const std::string& doc,
           const std::string& range) {
    if (!shown()) return;
    const std::string ptr = pointer(k);
    // an optional list is absent by default
    const Json::json_pointer at(ptr);
    const Json d = defaults_->contains(at) ? defaults_->at(at) : Json();
    std::string cell;  // '|' would end a Markdown table cell
    for (char ch : doc) cell += ch == '|' ? std::string("\\|") : std::string(1, ch);
    *os_ << "| `" << ptr << "` | " << type << " | " << unit << " | `" << compact_json(d) << "` | " << range << " | "
         << cell << " |\n";
  }
  std::ostringstream* os_;
  const Json* defaults_;
  const ComponentNames* names_;
  std::string only_;
};

// Collects the JSON pointers of all leaves, for "did you mean" on --set paths.

}  // namespace

std::string config_reference_markdown(ConfigBase& cfg, const ComponentNames& names, const std::string& only) {
  const Json defaults = to_json(cfg);
  std::ostringstream os;
  DocWriter w{&os, &defaults, &names, only};
  cfg.describe(w);
  return os.str();
}

}  // namespace pgbench
