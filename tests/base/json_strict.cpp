// base/json_strict: the strict reader refuses what nlohmann-json alone lets
// through (a key twice, the last winning) and all it refuses.
#include "base/json_strict.h"

#include <catch2/catch.hpp>

using namespace s2f;

TEST_CASE("json_parse_strict refuses a key named twice in one object, at any depth") {
  nlohmann::json j;
  std::string error;
  REQUIRE(json_parse_strict(R"({"a": 1, "b": {"a": 2, "c": [{"a": 3}, {"a": 4}]}})", j, error));
  CHECK(j["b"]["c"][1]["a"] == 4);
  CHECK_FALSE(json_parse_strict(R"({"ops": [], "x": 1, "ops": [1]})", j, error));
  CHECK(error == "the key \"ops\" appears twice in one object");
  CHECK(j.is_null());
  CHECK_FALSE(json_parse_strict(R"({"a": {"k": 1, "k": 2}})", j, error));
  CHECK(error.find("\"k\"") != std::string::npos);
  // Spelled differently but equal once unescaped: the same key.
  CHECK_FALSE(json_parse_strict(R"({"ab": 1, "a\u0062": 2})", j, error));
  nlohmann::ordered_json o;
  CHECK_FALSE(json_parse_strict(R"({"z": 1, "z": 1})", o, error));
  for (const char* bad : {"{\"a\": 1,}", "{\"a\": 0x10}", "{} x", "// c\n{}", ""}) {
    INFO(bad);
    CHECK_FALSE(json_parse_strict(bad, j, error));
    CHECK(error == "not valid JSON");
  }
}
