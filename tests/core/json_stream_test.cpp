#include "vdt/core/json_stream.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "support/temp_dir.hpp"

namespace vdt {
namespace {

// The top-level object's array elements go to the sink with their index and
// line and are dropped when taken; nested arrays and refused elements stay.
TEST(JsonStream, TopLevelArrayElementsAreHandedOverAndDropped) {
  const std::string text =
      "{\"a\": [\n{\"x\": 1},\n{\"x\": 2}\n],\n\"keep\": [7, 8],\n\"o\": {\"a\": [1]}}";
  std::vector<std::tuple<std::string, size_t, int, int>> seen;
  const Json doc = parse_json_streaming(
      text, {"t.json"}, [&](const std::string& key, size_t i, const Json& e, int line) {
        seen.emplace_back(key, i, e.is_object() ? e["x"].get<int>() : e.get<int>(), line);
        return key == "a";
      });
  ASSERT_EQ(seen.size(), 4u);
  EXPECT_EQ(seen[0], std::make_tuple(std::string("a"), size_t{0}, 1, 2));
  EXPECT_EQ(seen[1], std::make_tuple(std::string("a"), size_t{1}, 2, 3));
  EXPECT_EQ(seen[2], std::make_tuple(std::string("keep"), size_t{0}, 7, 5));
  EXPECT_TRUE(doc["a"].empty());
  EXPECT_EQ(doc["keep"], Json::parse("[7, 8]"));
  EXPECT_EQ(doc["o"]["a"], Json::parse("[1]"));  // not a top-level field: never offered
}

// Every check of the whole-document reader holds inside a streamed element.
TEST(JsonStream, StrictChecksHoldInsideElements) {
  const auto take = [](const std::string&, size_t, const Json&, int) { return true; };
  const auto error = [&](const std::string& text) {
    try {
      parse_json_streaming(text, {"t.json"}, take);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_NE(error("{\"a\": [\n{\"x\": 1, \"x\": 2}]}").find("t.json:2: a[0].x: duplicate key"),
            std::string::npos)
      << error("{\"a\": [\n{\"x\": 1, \"x\": 2}]}");
  EXPECT_NE(error("{\"a\": [1e999]}").find("invalid JSON"), std::string::npos);
  std::string deep = "{\"a\": [";
  for (int i = 0; i < 100; ++i)
    deep += "[";
  EXPECT_NE(error(deep).find("nesting deeper than"), std::string::npos);
}

TEST(JsonStream, FilesAreReadInPiecesWithTheSameChecks) {
  test::TempDir dir;
  const std::string path = dir.file("big.json");
  {
    std::ofstream out(path);
    out << "{\"w\": [\n";
    for (int i = 0; i < 20000; ++i)
      out << (i ? ",\n" : "") << "{\"i\": " << i << "}";
    out << "\n]}";
  }
  long sum = 0, count = 0;
  const Json doc =
      load_json_file_streaming(path, [&](const std::string&, size_t i, const Json& e, int line) {
        EXPECT_EQ(line, static_cast<int>(i) + 2);
        sum += e["i"].get<long>();
        ++count;
        return true;
      });
  EXPECT_EQ(count, 20000);
  EXPECT_EQ(sum, 20000L * 19999 / 2);
  EXPECT_TRUE(doc["w"].empty());
  EXPECT_THROW(load_json_file_streaming(
                   path, [](auto&&...) { return true; }, 100),
               InputError);
}

}  // namespace
}  // namespace vdt
