#include "io/checked_json.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.hpp"

namespace pgbench {
namespace {
std::string escape_token(const std::string& key) {
  std::string s;
  for (char ch : key) s += ch == '~' ? std::string("~0") : ch == '/' ? std::string("~1") : std::string(1, ch);
  return s;
}
std::string list(std::initializer_list<const char*> names) {
  std::string s;
  for (const char* n : names) s += std::string(s.empty() ? "" : ", ") + n;
  return s;
}
}  // namespace

std::string json_kind(const Json& j) {
  switch (j.type()) {
    case Json::value_t::null:
      return "null";
    case Json::value_t::boolean:
      return "a boolean";
    case Json::value_t::string:
      return "a string";
    case Json::value_t::array:
      return "an array of " + std::to_string(j.size());
    case Json::value_t::object:
      return "an object";
    case Json::value_t::number_float:
      return "the number " + compact_json(j);
    case Json::value_t::number_integer:
    case Json::value_t::number_unsigned:
      return "the integer " + compact_json(j);
    default:
      return "a value of another kind";
  }
}

std::string JsonIn::where() const { return *source_ + ": " + (pointer_.empty() ? "/" : pointer_); }

void JsonIn::fail(const std::string& what) const { throw ConfigError(where() + ": " + what); }

const JsonIn& JsonIn::object(std::initializer_list<const char*> allowed) const {
  if (!j_->is_object()) fail("expected an object, got " + json_kind(*j_));
  for (auto it = j_->begin(); it != j_->end(); ++it)
    if (std::none_of(allowed.begin(), allowed.end(), [&](const char* k) { return it.key() == k; }))
      at(it.key()).fail("unknown key (expected one of: " + list(allowed) + ")");
  return *this;
}

JsonIn JsonIn::at(const std::string& key) const {
  if (!j_->is_object()) fail("expected an object, got " + json_kind(*j_));
  const auto it = j_->find(key);
  if (it == j_->end()) JsonIn(*j_, *source_, pointer_ + "/" + escape_token(key)).fail("missing");
  return JsonIn(*it, *source_, pointer_ + "/" + escape_token(key));
}

std::optional<JsonIn> JsonIn::find(const std::string& key, bool null_is_absent) const {
  if (!j_->is_object()) fail("expected an object, got " + json_kind(*j_));
  const auto it = j_->find(key);
  if (it == j_->end() || (null_is_absent && it->is_null())) return std::nullopt;
  return JsonIn(*it, *source_, pointer_ + "/" + escape_token(key));
}

std::size_t JsonIn::array(std::optional<std::size_t> size) const {
  if (!j_->is_array())
    fail("expected an array" + (size ? " of " + std::to_string(*size) : std::string()) + ", got " + json_kind(*j_));
  if (size && j_->size() != *size)
    fail("expected an array of " + std::to_string(*size) + ", got " + std::to_string(j_->size()) + " elements");
  return j_->size();
}

JsonIn JsonIn::operator[](std::size_t i) const {
  array();
  if (i >= j_->size()) fail("has no element " + std::to_string(i));
  return JsonIn((*j_)[i], *source_, pointer_ + "/" + std::to_string(i));
}

double JsonIn::number() const {
  if (!j_->is_number()) fail("expected a number, got " + json_kind(*j_));
  const double x = j_->get<double>();
  if (!std::isfinite(x)) fail("expected a finite number");
  return x;
}

double JsonIn::number_or_null() const {
  if (j_->is_null()) return std::numeric_limits<double>::quiet_NaN();
  if (!j_->is_number()) fail("expected a number or null, got " + json_kind(*j_));
  return j_->get<double>();
}

double JsonIn::exact_number() const {
  if (j_->is_number()) return j_->get<double>();
  if (j_->is_string()) {
    const auto& s = j_->get_ref<const std::string&>();
    if (s == "nan") return std::numeric_limits<double>::quiet_NaN();
    if (s == "inf") return std::numeric_limits<double>::infinity();
    if (s == "-inf") return -std::numeric_limits<double>::infinity();
  }
  fail("expected a number, \"nan\", \"inf\" or \"-inf\", got " + json_kind(*j_));
}

std::int64_t JsonIn::integer(std::int64_t lo, std::int64_t hi) const {
  std::int64_t v = 0;
  if (j_->is_number_unsigned()) {
    const auto u = j_->get<std::uint64_t>();
    if (u > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max()))
      fail("expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + json_kind(*j_));
    v = static_cast<std::int64_t>(u);
  } else if (j_->is_number_integer()) {
    v = j_->get<std::int64_t>();
  } else {
    fail("expected an integer, got " + json_kind(*j_));
  }
  if (v < lo || v > hi)
    fail("expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + std::to_string(v));
  return v;
}

std::uint64_t JsonIn::uint64() const {
  if (j_->is_number_unsigned()) return j_->get<std::uint64_t>();
  if (j_->is_number_integer() && j_->get<std::int64_t>() >= 0)
    return static_cast<std::uint64_t>(j_->get<std::int64_t>());
  fail("expected a non-negative integer, got " + json_kind(*j_));
}

std::string JsonIn::string() const {
  if (!j_->is_string()) fail("expected a string, got " + json_kind(*j_));
  return j_->get<std::string>();
}

std::string JsonIn::string_in(std::initializer_list<const char*> allowed) const {
  const std::string s = string();
  if (std::none_of(allowed.begin(), allowed.end(), [&](const char* a) { return s == a; }))
    fail("expected one of " + list(allowed) + ", got " + compact_json(*j_));
  return s;
}

bool JsonIn::boolean() const {
  if (!j_->is_boolean()) fail("expected true or false, got " + json_kind(*j_));
  return j_->get<bool>();
}

std::vector<double> JsonIn::numbers_or_null(std::optional<std::size_t> size) const {
  const std::size_t n = array(size);
  std::vector<double> v;
  v.reserve(n);
  for (std::size_t i = 0; i < n; ++i) v.push_back((*this)[i].number_or_null());
  return v;
}

std::vector<std::string> JsonIn::strings() const {
  const std::size_t n = array();
  std::vector<std::string> v;
  v.reserve(n);
  for (std::size_t i = 0; i < n; ++i) v.push_back((*this)[i].string());
  return v;
}

}  // namespace pgbench
