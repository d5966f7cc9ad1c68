#pragma once
// The loader's shared pieces (config/ only): number and range text, and the base of the
// visitors that track the JSON pointer of the section they are in.
#include <sstream>
#include <string>
#include <vector>

#include "config/visitor.hpp"
#include "core/text.hpp"

namespace pgbench::config_detail {

inline std::string format_number(double x) {
  std::ostringstream os;
  os.precision(15);
  os << x;
  return os.str();
}

inline std::string range_text(const Range& r) {
  std::string s;
  if (r.lo) s += (r.lo_open ? "> " : ">= ") + format_number(*r.lo);
  if (r.hi) s += std::string(s.empty() ? "" : " and ") + (r.hi_open ? "< " : "<= ") + format_number(*r.hi);
  return s;
}

inline bool in_range(double x, const Range& r) {
  if (r.lo && (r.lo_open ? !(x > *r.lo) : !(x >= *r.lo))) return false;
  if (r.hi && (r.hi_open ? !(x < *r.hi) : !(x <= *r.hi))) return false;
  return true;
}

inline std::string join(const std::vector<std::string>& v) { return join_names(v); }

class PathVisitor : public ConfigVisitor {
 public:
  bool enter(const char* k, const char* doc) override {
    paths_.push_back(path() + "/" + k);
    entered(doc);
    return true;
  }
  void leave() override { paths_.pop_back(); }

 protected:
  std::string path() const { return paths_.empty() ? std::string() : paths_.back(); }
  std::string pointer(const char* k) const { return path() + "/" + k; }
  virtual void entered(const char*) {}

 private:
  std::vector<std::string> paths_;
};

}  // namespace pgbench::config_detail
