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

TEST_CASE("json: dump_json_streamed writes dump_json's bytes, one element of the array at a time", "[json]") {
  Json doc = Json::object();
  doc["kind"] = "result";
  doc["runs"] = nullptr;  // the placeholder, in its place
  doc["curve"] = Json::array({Json{{"episode", 0}, {"mean", -1.5}}, Json{{"episode", 50}, {"mean", -0.25}}});
  doc["summary"] = Json{{"best", 3.0}, {"to", Json::object()}, {"list", Json::array()}};
  for (const std::size_t count : {0U, 1U, 3U}) {
    INFO(count);
    Json runs = Json::array();
    const auto element = [](std::size_t i) {
      return Json{{"repeat", i}, {"costs", Json::array({1.0, 2.5, -0.125})}, {"nested", Json{{"a", Json::array()}}}};
    };
    for (std::size_t i = 0; i < count; ++i) runs.push_back(element(i));
    Json whole = doc;
    whole["runs"] = runs;
    std::string streamed;
    std::size_t pieces = 0;
    pgbench::dump_json_streamed(doc, "runs", count, element, [&](const std::string& p) {
      streamed += p;
      ++pieces;
    });
    CHECK(streamed == pgbench::dump_json(whole));
    CHECK(pieces == count + 1);  // each element goes out as soon as it is written
  }
  std::string empty;
  pgbench::dump_json_streamed(Json::object(), "runs", 0, nullptr, [&](const std::string& p) { empty += p; });
  CHECK(empty == pgbench::dump_json(Json::object()));
}
