// The config as JSON: the whole tree, or what a result file echoes (the chosen components only).
#include "config/load.hpp"
#include "config/visitors.hpp"
#include "core/error.hpp"

namespace pgbench {
namespace {
using namespace config_detail;

// --- to JSON -------------------------------------------------------------------------------
class ToJson final : public ConfigVisitor {
 public:
  ToJson(Json* root, bool chosen_only) : stack_{root}, chosen_only_(chosen_only) {}
  bool chosen_only() const override { return chosen_only_; }
  void field(const char* k, double& x, const char*, const char*, const Range&) override { top()[k] = x; }
  void field(const char* k, int& x, const char*, const char*, const Range&) override { top()[k] = x; }
  void field(const char* k, std::uint64_t& x, const char*, const char*, const Range&) override { top()[k] = x; }
  void field(const char* k, std::optional<double>& x, const char*, const char*, const Range&) override {
    if (x)
      top()[k] = *x;
    else
      top()[k] = nullptr;
  }
  void flag(const char* k, bool& x, const char*) override { top()[k] = x; }
  void execution_flag(const char* k, bool& x, const char*) override {
    if (!chosen_only_) top()[k] = x;
  }
  void choice(const char* k, std::string& x, const std::vector<std::string>&, const char*) override { top()[k] = x; }
  void component(const char* k, std::string& x, const char*, const char*) override { top()[k] = x; }
  void text(const char* k, std::string& x, const char*) override { top()[k] = x; }
  void object(const char* k, std::string& x, const char*) override {
    top()[k] = x.empty() ? Json::object() : Json::parse(x);
  }
  void vec(const char* k, std::vector<double>& x, const char*, const char*, const Range&, std::size_t size) override {
    // an optional list left empty (protocol.levels: the plant's own) is left out, as loading
    // refuses []; so an optional list added later changes no existing echo
    if ((size != kOptionalList && size != kGainList) || !x.empty()) top()[k] = x;
  }
  bool enter(const char* k, const char*) override {
    top()[k] = Json::object();
    stack_.push_back(&top()[k]);
    return true;
  }
  void leave() override { stack_.pop_back(); }

 private:
  Json& top() { return *stack_.back(); }
  std::vector<Json*> stack_;
  bool chosen_only_;
};

Json describe_to_json(const ConfigBase& cfg, bool chosen_only) {
  Json j = Json::object();
  ToJson v{&j, chosen_only};
  const_cast<ConfigBase&>(cfg).describe(v);  // describe() only reads through ToJson
  return j;
}

}  // namespace

Json to_json(const ConfigBase& cfg) { return describe_to_json(cfg, false); }
Json echo_json(const ConfigBase& cfg) { return describe_to_json(cfg, true); }

}  // namespace pgbench
