#include "vdt/core/json_reader.hpp"

#include <gtest/gtest.h>

namespace vdt {
namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(JsonReader, ReadsFieldsAndRefusesUnknownOnes) {
  const Json j = parse_json(R"({"a": 1.5, "b": [1, 2, 3], "c": "x", "d": true})", {"f.json"});
  const JsonReader r(j, {"f.json"});
  EXPECT_EQ(r.number("a"), 1.5);
  EXPECT_EQ(r.vec3("b"), Vector3d(1, 2, 3));
  EXPECT_EQ(r.string("c"), "x");
  EXPECT_EQ(error_of([&] { r.finish(); }), "f.json: d: unknown field");
  EXPECT_TRUE(r.boolean("d"));
  EXPECT_NO_THROW(r.finish());
}

TEST(JsonReader, MessagesNameFileFieldAndValue) {
  const Json j = parse_json(R"({"a": "no", "b": [1, "x", 3], "n": {"m": -2}})", {"s.json"});
  const JsonReader r(j, {"s.json"});
  EXPECT_EQ(error_of([&] { r.number("a"); }), "s.json: a: expected a number, got \"no\"");
  EXPECT_EQ(error_of([&] { r.vec3("b"); }), "s.json: b[1]: expected a number, got \"x\"");
  EXPECT_EQ(error_of([&] { r.object("n").positive("m"); }),
            "s.json: n.m: expected a positive number, got -2");
  EXPECT_EQ(error_of([&] { r.number("missing"); }), "s.json: missing: missing required field");
  EXPECT_EQ(error_of([&] { r.numbers("b", 2); }), "s.json: b: expected 2 numbers, got 3");
  EXPECT_EQ(error_of([&] {
              r.choice("a", {"yes", "maybe"});
            }),
            "s.json: a: unknown value \"no\", expected one of \"yes\", \"maybe\"");
}

TEST(JsonReader, SyntaxErrorsGiveALineNumber) {
  const std::string text = "{\n  \"a\": 1,\n  \"b\": ]\n}";
  const std::string msg = error_of([&] { parse_json(text, {"bad.json"}); });
  EXPECT_EQ(msg.rfind("bad.json:3: invalid JSON", 0), 0u) << msg;
}

TEST(JsonReader, HugeNumbersAreAnInputError) {
  EXPECT_THROW(parse_json(R"({"a": 1e999})", {"big.json"}), InputError);
}

TEST(JsonReader, NonObjectIsRefused) {
  const Json j = Json::array();
  EXPECT_THROW(JsonReader(j, {"x"}), InputError);
}

TEST(JsonReader, Units) {
  const Json j = parse_json(R"({"units": {"length": "m", "angle": "deg"}})", {"u.json"});
  EXPECT_EQ(error_of([&] { check_units(JsonReader(j, {"u.json"}), "mm", "deg"); }),
            "u.json: units.length: unsupported unit \"m\", expected \"mm\"");
}

TEST(InputLocation, Formats) {
  EXPECT_EQ((InputLocation{"a.jsonl", 12, "flex"}).to_string(), "a.jsonl:12: flex");
  EXPECT_EQ((InputLocation{"", 3, ""}).to_string(), "line 3");
  EXPECT_EQ((InputLocation{"", 0, "X"}).to_string(), "X");
}

}  // namespace
}  // namespace vdt
