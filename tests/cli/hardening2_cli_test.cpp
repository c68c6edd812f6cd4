// Issue 27's reproducers run through the command line: no output over an
// input or onto a FIFO, inputs that cannot block, trailing data after JSON,
// programs and journals checked against their scene, the file-size limit,
// a killed session's recording kept.

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "support/bundled_files.hpp"
#include "support/cli_runner.hpp"
#include "support/temp_dir.hpp"
#include "vdt/core/json_reader.hpp"

namespace vdt {
namespace {

namespace fs = std::filesystem;

// Longest a command below may take before it counts as blocked [s] (a
// guard: the commands answer at once).
constexpr int kBlockedSeconds = 60;

class Hardening2Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    scene_ = p("scene.json");
    fs::copy_file(test::default_scene_path(), scene_);
    trace_ = p("in.jsonl");
    fs::copy_file(test::default_trace_path(), trace_);
    program_ = p("prog.json");
    fs::copy_file(std::string(VDT_SOURCE_DATA_DIR) + "/../tests/data/program/program.golden",
                  program_);
  }

  std::string p(const std::string& name) const { return (dir_ / name).string(); }
  test::CliRun run(const std::string& args) const { return test::run_vdt(args, dir_); }

  // `vdt ARGS` under the shell's `prefix` (a ulimit), cut after
  // kBlockedSeconds; stderr and the exit code.
  test::CliRun run_under(const std::string& prefix, const std::string& args) const {
    const std::string err = p("stderr_under.txt");
    const std::string cmd = prefix + " timeout " + std::to_string(kBlockedSeconds) + " " +
                            VDT_CLI_PATH + " " + args + " >" + p("stdout_under.txt") + " 2>" + err;
    const int status = std::system(("sh -c '" + cmd + "'").c_str());
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, "", read_text_file(err)};
  }

  // A program that is program.golden with `edit` applied.
  std::string program_with(const std::function<void(Json&)>& edit) const {
    Json program = load_json_file(program_);
    edit(program);
    const std::string path = p("edited.json");
    std::ofstream(path) << program.dump(2);
    return path;
  }

  test::TempDir temp_dir_;  // removed with the fixture
  const fs::path dir_ = temp_dir_.path();
  std::string scene_, trace_, program_;
};

// Item 1: outputs over inputs passed with exit 0.
TEST_F(Hardening2Cli, NoOutputOptionWritesOverAnInput) {
  const std::string robot = p("robot.json");
  fs::copy_file(std::string(VDT_SOURCE_DATA_DIR) + "/robots/rv-m1.json", robot);
  const struct {
    std::string args, input;
  } cases[] = {
      {"verify " + program_ + " --physics --write-mjcf " + program_, program_},
      {"robot --urdf " + robot + " --robot " + robot, robot},
      {"teach -q --scene " + scene_ + " --live trace:" + trace_ + " --out " + trace_, trace_},
      {"teach -q --scene " + scene_ + " --live trace:" + trace_ + "?rate=50 --save-trace " +
           trace_ + " --out " + p("o.json"),
       trace_},
  };
  const std::string program_before = read_text_file(program_);
  const std::string robot_before = read_text_file(robot), trace_before = read_text_file(trace_);
  for (const auto& c : cases) {
    const test::CliRun r = run(c.args);
    EXPECT_EQ(r.code, 2) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find("over its input " + c.input), std::string::npos) << c.args << "\n"
                                                                          << r.err;
  }
  EXPECT_EQ(read_text_file(program_), program_before);
  EXPECT_EQ(read_text_file(robot), robot_before);
  EXPECT_EQ(read_text_file(trace_), trace_before);
}

// Item 2: a FIFO (or a device: /dev/null) at an output was replaced by a
// regular file; a directory is refused the same way.
TEST_F(Hardening2Cli, AFifoOrADirectoryAtAnOutputIsRefused) {
  ASSERT_EQ(::mkfifo(p("fifo").c_str(), 0600), 0);
  fs::create_directory(p("dir"));
  for (const std::string& out : {p("fifo"), p("dir")}) {
    const test::CliRun r = run_under("", "refine " + program_ + " -o " + out);
    EXPECT_EQ(r.code, 2) << out << "\n" << r.err;
    EXPECT_NE(r.err.find(out + ": refusing to write"), std::string::npos) << r.err;
  }
  EXPECT_TRUE(fs::is_fifo(p("fifo")));
  EXPECT_TRUE(fs::is_directory(p("dir")));
}

// Item 9: a FIFO with no writer as input blocked for ever; a directory as
// --input or --recover said "basic_filebuf::underflow" without the path.
TEST_F(Hardening2Cli, InputsThatCannotBeReadAreNamedAtOnce) {
  ASSERT_EQ(::mkfifo(p("fifo").c_str(), 0600), 0);
  fs::create_directory(p("dir"));
  const struct {
    std::string args, named, why;
  } cases[] = {
      {"verify " + p("fifo"), p("fifo"), "a FIFO with no writer"},
      {"teach -q --scene " + p("fifo") + " --input " + trace_ + " --out " + p("o.json"),
       p("fifo"), "a FIFO with no writer"},
      {"teach -q --scene " + scene_ + " --input " + p("fifo") + " --out " + p("o.json"),
       p("fifo"), "a FIFO with no writer"},
      {"import " + p("fifo") + " -o " + p("o.json"), p("fifo"), "a FIFO with no writer"},
      {"teach -q --scene " + scene_ + " --input " + p("dir") + " --out " + p("o.json"), p("dir"),
       "is a directory"},
      {"teach -q --recover " + p("dir") + " --out " + p("o.json"), p("dir"), "is a directory"},
  };
  for (const auto& c : cases) {
    const test::CliRun r = run_under("", c.args);
    EXPECT_EQ(r.code, 2) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.named), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.why), std::string::npos) << c.args << "\n" << r.err;
  }
}

// Item 9: JSON followed by NUL and garbage was accepted.
TEST_F(Hardening2Cli, DataAfterTheJsonIsRefused) {
  std::string text = read_text_file(program_);
  text += std::string(1, '\0') + "garbage";
  std::ofstream(p("nul.json"), std::ios::binary) << text;
  const test::CliRun r = run("verify " + p("nul.json"));
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("NUL byte after the JSON value"), std::string::npos) << r.err;
}

// Item 9: "held": "ghost" and "opening": 1e9 verified.
TEST_F(Hardening2Cli, AWaypointTheSceneCannotHoldIsRefused) {
  const std::string with_scene = p("with_scene.json");
  // The golden program holds "cube": the scene's second object is named so.
  Json scene = load_json_file(scene_);
  scene["objects"][1]["name"] = "cube";
  scene["goals"][0]["object"] = "cube";
  Json program = load_json_file(program_);
  program["scene"] = scene;
  std::ofstream(with_scene) << program.dump(2);
  program_ = with_scene;
  ASSERT_NE(run("verify " + program_).code, 2);  // the program itself holds in the scene
  const std::string ghost = program_with([](Json& j) { j["waypoints"][1]["held"] = "ghost"; });
  const test::CliRun g = run("verify " + ghost);
  EXPECT_EQ(g.code, 2) << g.err;
  EXPECT_NE(g.err.find("waypoints[1].held"), std::string::npos) << g.err;
  EXPECT_NE(g.err.find("ghost"), std::string::npos) << g.err;
  const std::string wide = program_with([](Json& j) { j["waypoints"][2]["opening"] = 1e9; });
  const test::CliRun w = run("verify " + wide);
  EXPECT_EQ(w.code, 2) << w.err;
  EXPECT_NE(w.err.find("waypoints[2].opening"), std::string::npos) << w.err;
}

// Item 9: --recover accepted a journal whose embedded scene is invalid.
TEST_F(Hardening2Cli, ARecoveredJournalsSceneIsChecked) {
  const std::string journal = p("o.json.journal");
  ASSERT_NE(run("teach -q --scene " + scene_ + " --input " + trace_ + " --out " + p("o.json") +
                " --journal " + journal)
                .code,
            2);
  ASSERT_TRUE(fs::exists(journal));
  // Its header's scene with an object of negative size.
  std::ifstream in(journal);
  std::string header, rest, line;
  std::getline(in, header);
  while (std::getline(in, line))
    rest += line + "\n";
  Json j = Json::parse(header);
  ASSERT_TRUE(j["scene"]["objects"].is_array());
  j["scene"]["objects"][0]["size"] = {-10, 10, 10};
  std::ofstream(p("bad.journal")) << j.dump() << "\n" << rest;
  const test::CliRun r = run("teach --recover " + p("bad.journal") + " --out " + p("r.json"));
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("bad.journal"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(p("r.json")));
}

// Item 7: under `ulimit -f` vdt died by SIGXFSZ without a word.
TEST_F(Hardening2Cli, AFileSizeLimitEndsWithAMessageAndTheOldOutput) {
  std::ofstream(p("out.json")) << "old";
  const test::CliRun r = run_under("ulimit -f 1;", "refine " + program_ + " -o " + p("out.json"));
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("File too large"), std::string::npos) << r.err;
  EXPECT_EQ(read_text_file(p("out.json")), "old");
}

// Item 7: a killed session's TRACE.partial was replaced by the next run.
TEST_F(Hardening2Cli, AKilledSessionsRecordingIsKept) {
  std::ofstream(p("rec.jsonl.partial")) << "the killed session's samples\n";
  const test::CliRun r = run("teach -q --scene " + scene_ + " --live trace:" + trace_ +
                             "?rate=50 --save-trace " + p("rec.jsonl") + " --out " + p("o.json"));
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("rec.jsonl.partial"), std::string::npos) << r.err;
  EXPECT_EQ(read_text_file(p("rec.jsonl.partial")), "the killed session's samples\n");
  EXPECT_FALSE(fs::exists(p("rec.jsonl")));
}

// Item 9: docs/gui.md said exit 2 without a display where the binary exits 4
// (kExitEnvironment); the page and the binary now agree.
TEST_F(Hardening2Cli, TheWindowWithoutADisplayExits4) {
  const test::CliRun r = run_under("env -u DISPLAY -u WAYLAND_DISPLAY",
                                   "gui --scene " + scene_ + " --frames 1");
  EXPECT_EQ(r.code, 4) << r.err;
  const std::string page = read_text_file(std::string(VDT_SOURCE_DATA_DIR) + "/../docs/gui.md");
  EXPECT_NE(page.find("4 when no OpenGL 3.3 window can be opened"), std::string::npos);
}

// Item 9: the URDF's comment held "--" (from "--urdf"), which XML forbids.
TEST_F(Hardening2Cli, TheUrdfIsWellFormedXml) {
  const std::string robot = p("my--robot-.json");
  fs::copy_file(std::string(VDT_SOURCE_DATA_DIR) + "/robots/rv-m1.json", robot);
  ASSERT_EQ(run("robot --robot " + robot + " --urdf " + p("r.urdf")).code, 0);
  const std::string urdf = read_text_file(p("r.urdf"));
  size_t comments = 0;
  for (size_t at = urdf.find("<!--"); at != std::string::npos; at = urdf.find("<!--", at + 4)) {
    const size_t end = urdf.find("-->", at + 4);
    ASSERT_NE(end, std::string::npos);
    const std::string body = urdf.substr(at + 4, end - at - 4);
    EXPECT_EQ(body.find("--"), std::string::npos) << body;
    EXPECT_NE(body.back(), '-') << body;
    ++comments;
  }
  EXPECT_GT(comments, 0u);
}

}  // namespace
}  // namespace vdt
