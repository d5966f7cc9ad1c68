#pragma once
// Reading a JSON document that pgbench wrote and a person may have edited: every access names
// its place. A JsonIn is a view of one value with the file it came from and its JSON pointer;
// each accessor checks the value's type (and range) and throws ConfigError as
// "FILE: /runs/0/final/gains: expected an array of 9 numbers, got 2" otherwise. The file
// readers (io/result_file.hpp, io/jobfile.hpp, io/sweep_index.hpp, io/optimum_file.hpp,
// io/paper_file.hpp) are built on it; no other code reads those files.
#include <cstdint>
#include <initializer_list>
#include <optional>
#include <string>
#include <vector>

#include "core/json.hpp"

namespace pgbench {

class JsonIn {
 public:
  JsonIn(const Json& j, const std::string& source, std::string pointer = "")
      : j_(&j), source_(&source), pointer_(std::move(pointer)) {}

  const Json& json() const { return *j_; }
  const std::string& pointer() const { return pointer_; }
  const std::string& source() const { return *source_; }
  // "FILE: /pointer" (the root is "FILE: /")
  std::string where() const;
  [[noreturn]] void fail(const std::string& what) const;

  // An object whose keys are all among `allowed` (else: "unknown key").
  const JsonIn& object(std::initializer_list<const char*> allowed) const;
  // A required member of an object; find: an optional one (absent or, if `null_is_absent`, null).
  JsonIn at(const std::string& key) const;
  std::optional<JsonIn> find(const std::string& key, bool null_is_absent = false) const;
  // An array (of exactly `size` elements when given) and its elements.
  std::size_t array(std::optional<std::size_t> size = std::nullopt) const;
  JsonIn operator[](std::size_t i) const;

  double number() const;          // a finite number
  double number_or_null() const;  // a number, or null (read as NaN: written for a non-finite value)
  // a number, or "nan", "inf", "-inf" (the exact form of job files)
  double exact_number() const;
  std::int64_t integer(std::int64_t lo, std::int64_t hi) const;  // an integer in [lo, hi]
  int int_in(int lo, int hi) const { return static_cast<int>(integer(lo, hi)); }
  std::uint64_t uint64() const;  // a non-negative integer
  std::string string() const;
  std::string string_in(std::initializer_list<const char*> allowed) const;
  bool boolean() const;
  // arrays of numbers (number_or_null per element), of exactly `size` elements when given
  std::vector<double> numbers_or_null(std::optional<std::size_t> size = std::nullopt) const;
  std::vector<std::string> strings() const;

 private:
  const Json* j_;
  const std::string* source_;
  std::string pointer_;
};

// A short description of a JSON value's type for messages ("a string", "null", "an array of 5").
std::string json_kind(const Json& j);

}  // namespace pgbench
