// docs/hand.md's "Messages": every example is what vdt parses or sends. The
// page's messages parse with parse_landmark_message and vdt takes each
// without an error; vdt's messages (status, ack, scene, state, verify,
// answer), received from a live `vdt teach --live browser` over its
// WebSocket, have exactly the fields of their examples.

#include <gtest/gtest.h>

#include <csignal>
#include <map>
#include <regex>
#include <set>

#include "support/browser_page.hpp"
#include "support/bundled_files.hpp"
#include "support/temp_dir.hpp"
#include "support/vdt_process.hpp"
#include "support/web_client.hpp"
#include "vdt/core/json_reader.hpp"
#include "vdt/hand/landmarks.hpp"

namespace vdt {
namespace {

// The examples of docs/hand.md: the JSON block after each "<!-- message: TYPE -->".
std::map<std::string, std::string> doc_examples() {
  const std::string doc = read_text_file(test::source_tree_path("docs/hand.md"), 1 << 20);
  const std::regex re(R"re(<!-- message: ([a-z]+) -->\n```json\n([^\n]*)\n```)re");
  std::map<std::string, std::string> out;
  for (auto it = std::sregex_iterator(doc.begin(), doc.end(), re); it != std::sregex_iterator();
       ++it)
    out[(*it)[1].str()] = (*it)[2].str();
  return out;
}

// The field names of `j`, nested ones as "a.b" (an array's first object's
// fields as "a[].b"); fields() leaves out those in `optional` and a
// problem's own (vdt verify's schema, by kind).
void field_names(const Json& j, const std::string& prefix, std::set<std::string>& out) {
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it) {
      out.insert(prefix + it.key());
      field_names(it.value(), prefix + it.key() + ".", out);
    }
  } else if (j.is_array() && !j.empty() && j.front().is_object()) {
    field_names(j.front(), prefix.substr(0, prefix.size() - 1) + "[].", out);
  }
}
std::set<std::string> fields(const Json& j, const std::set<std::string>& optional = {}) {
  std::set<std::string> all, out;
  field_names(j, "", all);
  for (const std::string& f : all)
    if (!optional.count(f) && f.rfind("problems[].", 0) != 0)
      out.insert(f);
  return out;
}

constexpr const char* kPageTypes[] = {"landmarks", "lost", "calibrate", "mapping", "command"};
constexpr const char* kVdtTypes[] = {"status", "ack", "scene", "state", "verify", "answer"};

TEST(BrowserDocs, EveryMessageTypeHasAnExample) {
  const auto examples = doc_examples();
  for (const char* type : kPageTypes)
    EXPECT_EQ(examples.count(type), 1u) << type;
  for (const char* type : kVdtTypes)
    EXPECT_EQ(examples.count(type), 1u) << type;
  EXPECT_EQ(examples.size(), std::size(kPageTypes) + std::size(kVdtTypes));
}

TEST(BrowserDocs, ThePagesExamplesParse) {
  const auto examples = doc_examples();
  for (const char* type : kPageTypes) {
    const hand::LandmarkParse parsed = hand::parse_landmark_message(examples.at(type));
    ASSERT_TRUE(parsed.message) << type << ": " << parsed.error;
    EXPECT_EQ(Json::parse(examples.at(type))["type"], type);
  }
  // The image landmarks are three numbers each; two are refused.
  Json two = Json::parse(examples.at("landmarks"));
  for (Json& p : two["image"])
    p.erase(2);
  EXPECT_FALSE(hand::parse_landmark_message(two.dump()).message);
}

TEST(BrowserDocs, VdtsMessagesHaveTheFieldsOfTheirExamples) {
  const test::TempDir dir("browser_docs");
  test::VdtProcess vdt({"teach", "--scene", test::default_scene_path(), "--live", "browser:0",
                        "--duration", "30", "--out", (dir.path() / "out.json").string()},
                       dir.path(), "vdt");
  const std::string url = test::wait_for_page_url(vdt);
  ASSERT_FALSE(url.empty());
  test::WebSocketClient ws(test::url_port(url), "/ws?token=" + test::url_token(url), false);
  ASSERT_TRUE(ws.ok()) << ws.status_line();

  // What vdt sends, by type: at opening, then the answers to the page's
  // examples and to a stop (until every type has come).
  const auto examples = doc_examples();
  for (const char* type : kPageTypes)
    ws.send_text(examples.at(type));
  ws.send_text(R"({"type": "command", "command": "stop"})");
  std::map<std::string, Json> got;
  constexpr int kMostMessages = 40;
  for (int i = 0; i < kMostMessages && got.size() < std::size(kVdtTypes); ++i) {
    const std::string text = ws.receive_text();
    ASSERT_FALSE(text.empty()) << "no answer; got " << got.size() << " types";
    const Json j = Json::parse(text);
    EXPECT_FALSE(j.contains("error")) << text;
    got[j["type"].get<std::string>()] = j;
  }
  // Fields that only some messages have: an ack's echo, a command, an error;
  // the problems' own schema (vdt verify's) and a refused motion's (none yet).
  const std::set<std::string> optional = {"sent_ms",
                                          "command",
                                          "error",
                                          "status.refused.t",
                                          "status.refused.cause",
                                          "status.refused.reason",
                                          // a mesh's fields (the default scene has none)
                                          "meshes[].vertices",
                                          "meshes[].triangles",
                                          "meshes[].color"};
  for (const char* type : kVdtTypes) {
    ASSERT_EQ(got.count(type), 1u) << type;
    EXPECT_EQ(fields(Json::parse(examples.at(type)), optional), fields(got[type], optional))
        << type << ": " << got[type].dump().substr(0, 400);
  }
  // The state's numbers: 7 a solid of the scene.
  EXPECT_EQ(got["state"]["poses"].size(), 7 * got["scene"]["solids"].size());
  vdt.signal(SIGTERM);
  vdt.wait();
}

}  // namespace
}  // namespace vdt
