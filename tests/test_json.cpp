// core/json: the leaves of a JSON tree and the paths that differ between documents, on
// hand-made documents.
#include <catch2/catch.hpp>

#include "core/json.hpp"

using pgbench::differing_leaves;
using pgbench::Json;
using pgbench::json_leaves;

TEST_CASE("json: leaves are the non-object values, in document order, with dotted or pointer paths", "[json]") {
  const Json j = Json::parse(R"({"plant": {"name": "cartpole", "noise": [0.5, 2]}, "seed": 1})");
  const auto dotted = json_leaves(j, ".");
  REQUIRE(dotted.size() == 3);
  CHECK(dotted[0].first == "plant.name");
  CHECK(*dotted[0].second == "cartpole");
  CHECK(dotted[1].first == "plant.noise");  // an array is a leaf
  CHECK(dotted[2].first == "seed");
  const auto pointers = json_leaves(j, "/");
  CHECK(pointers[0].first == "/plant/name");
  CHECK(pointers[2].first == "/seed");
}

TEST_CASE("json: differing leaves are those with another value or absent somewhere, in first-seen order", "[json]") {
  const Json a = Json::parse(R"({"x": 1, "s": {"lr": 0.1, "name": "gd"}})");
  const Json b = Json::parse(R"({"x": 1, "s": {"lr": 0.2, "name": "gd"}})");
  const Json c = Json::parse(R"({"x": 1, "s": {"lr": 0.1, "name": "gd", "extra": true}})");
  CHECK(differing_leaves({&a, &b}, ".") == std::vector<std::string>{"s.lr"});
  // a key only the second document has differs too
  CHECK(differing_leaves({&a, &c}, ".") == std::vector<std::string>{"s.extra"});
  CHECK(differing_leaves({&c, &b, &a}, "/") == std::vector<std::string>{"/s/lr", "/s/extra"});
  CHECK(differing_leaves({&a}, ".").empty());
  CHECK(differing_leaves({&a, &a}, ".").empty());
  // 1 and 1.0 are the same number
  const Json i = Json::parse(R"({"v": 1})"), f = Json::parse(R"({"v": 1.0})");
  CHECK(differing_leaves({&i, &f}, ".").empty());
}
