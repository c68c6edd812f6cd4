#include "vdt/program/journal.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <regex>
#include <thread>

#include "support/input_error.hpp"
#include "test_programs.hpp"
#include "vdt/core/error.hpp"
#include "vdt/program/program_io.hpp"

namespace vdt {
namespace {

using test::pick_and_place;
using test::read_text;
using test::temp_path;
using test::write_text;

class Journal : public ::testing::Test {
 protected:
  RobotModel model = load_robot_model("rv-m1");

  // Writes the pick-and-place program as a journal: waypoints and events in time order.
  std::string write_journal(const std::string& name) {
    const Program p = pick_and_place(model);
    const std::string path = temp_path(name);
    JournalWriter w;
    w.open(path, p);
    size_t k = 0;
    for (size_t i = 0; i < p.waypoints.size(); ++i) {
      w.append_waypoint(p.waypoints[i]);
      for (; k < p.events.size() && p.events[k].waypoint == static_cast<int>(i); ++k)
        w.append_event(p.events[k]);
    }
    return path;
  }

  std::string recover_error(const std::string& text) {
    const std::string path = temp_path("bad.jsonl");
    write_text(path, text);
    return test::input_error_of([&] { recover_journal(path); }, "(no error)");
  }
};

// A version-1 journal (J1 counter-clockwise) is recovered with J1 negated:
// written here by mirroring today's journal's J1 and header by hand.
TEST_F(Journal, Version1IsConverted) {
  const std::string v2 = read_text(write_journal("v2.jsonl"));
  const Program p = pick_and_place(model);
  std::string v1 = v2;
  const auto replace = [&v1](const std::string& from, const std::string& to) {
    const size_t at = v1.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    v1.replace(at, from.size(), to);
  };
  replace("\"version\":4", "\"version\":1");
  // Before version 4 no quaternion was written.
  v1 = std::regex_replace(v1, std::regex(",\"quaternion\":\\[[^\\]]*\\]"), "");
  for (int i = 3; i < 6; ++i)
    replace("\"joints\":[-45,", "\"joints\":[45,");
  replace("\"joints\":[20,", "\"joints\":[-20,");
  const std::string path = temp_path("v1.jsonl");
  write_text(path, v1);
  const JournalRecovery r = recover_journal(path);
  ASSERT_EQ(r.program.waypoints.size(), p.waypoints.size());
  for (size_t i = 0; i < p.waypoints.size(); ++i)
    EXPECT_NEAR(r.program.waypoints[i].q[0], p.waypoints[i].q[0], 1e-12) << i;
}

TEST_F(Journal, RecoversTheWholeProgram) {
  const std::string path = write_journal("whole.jsonl");
  const JournalRecovery r = recover_journal(path);
  EXPECT_FALSE(r.truncated_last_line);
  EXPECT_EQ(r.lines_read, 1 + 7 + 2);
  EXPECT_DOUBLE_EQ(r.last_time, 6.25);
  // Same program as saved directly.
  EXPECT_EQ(program_to_json(r.program), program_to_json(pick_and_place(model)));
}

TEST_F(Journal, TornLastLineIsDroppedAndReported) {
  const std::string path = write_journal("torn.jsonl");
  const std::string text = read_text(path);
  write_text(path, text.substr(0, text.size() - 9));
  const JournalRecovery r = recover_journal(path);
  EXPECT_TRUE(r.truncated_last_line);
  EXPECT_EQ(r.lines_read, 9);
  EXPECT_EQ(r.program.waypoints.size(), 6u);
  EXPECT_DOUBLE_EQ(r.last_time, 5.0);
}

TEST_F(Journal, CorruptionBeforeTheEndIsRefusedWithItsLine) {
  const std::string path = write_journal("corrupt.jsonl");
  std::string text = read_text(path);
  // Damage line 3 (the second waypoint).
  size_t pos = 0;
  for (int i = 0; i < 2; ++i)
    pos = text.find('\n', pos) + 1;
  text.insert(pos, "#");
  EXPECT_NE(recover_error(text).find("bad.jsonl:3: invalid JSON"), std::string::npos)
      << recover_error(text);
}

TEST_F(Journal, InvalidLinesAreRefused) {
  const std::string header = read_text(write_journal("h.jsonl"));
  const std::string first_line = header.substr(0, header.find('\n') + 1);
  const std::string second_line = header.substr(
      first_line.size(), header.find('\n', first_line.size()) + 1 - first_line.size());
  struct Case {
    std::string text, expected;
  };
  const Case cases[] = {
      {"", "bad.jsonl: empty journal"},
      {first_line.substr(0, 20), "bad.jsonl:1: torn header line"},
      {first_line + second_line +
           "{\"event\":{\"t\":1,\"waypoint\":3,\"action\":\"close\",\"object\":null}}\n",
       "bad.jsonl:3: event.waypoint: waypoint index 3 not yet written"},
      {first_line + "{\"waypoint\":{}, \"event\":{}}\n", "bad.jsonl:2: expected {\"waypoint\""},
      {first_line + "{\"step\":{}}\n", "bad.jsonl:2: expected"},
      {second_line, "bad.jsonl:1: format: missing required field"},
      {first_line + second_line + second_line.substr(0, 20) + "\n" + second_line,
       "bad.jsonl:3: invalid JSON"},
  };
  for (const Case& c : cases) {
    const std::string msg = recover_error(c.text);
    EXPECT_NE(msg.find(c.expected), std::string::npos)
        << "got: " << msg << "\nexpected: " << c.expected;
  }
}

// A child process writes a journal slowly and is killed part-way: every
// complete line is recovered, and the result is a valid program.
TEST_F(Journal, SurvivesKillNine) {
  const std::string path = temp_path("killed.jsonl");
  std::filesystem::remove(path);
  const Program header = pick_and_place(model);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    JournalWriter w;
    w.open(path, header);
    Waypoint wp = header.waypoints[0];
    for (int i = 0; i < 1000; ++i) {
      wp.t = 0.01 * i;
      w.append_waypoint(wp);
      if (i % 100 == 50)
        w.append_event({wp.t, i, GripperAction::Close, "cube"});
      ::usleep(500);
    }
    ::_exit(0);
  }
  // Wait until a good part is written, then kill without warning.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (std::chrono::steady_clock::now() < deadline) {
    std::error_code ec;
    if (std::filesystem::file_size(path, ec) > 40'000 && !ec)
      break;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ::kill(child, SIGKILL);
  int status = 0;
  ::waitpid(child, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the child finished before it was killed";

  const std::string text = read_text(path);
  const int complete_lines = static_cast<int>(std::count(text.begin(), text.end(), '\n'));
  const JournalRecovery r = recover_journal(path);
  EXPECT_EQ(r.lines_read, complete_lines);
  EXPECT_EQ(r.truncated_last_line, !text.empty() && text.back() != '\n');
  EXPECT_EQ(static_cast<int>(r.program.waypoints.size() + r.program.events.size()),
            complete_lines - 1);
  EXPECT_GT(r.program.waypoints.size(), 10u);
  EXPECT_LT(r.program.waypoints.size(), 1000u);
  EXPECT_DOUBLE_EQ(r.last_time, r.program.waypoints.back().t);
  // Valid: it saves and loads again under the program file's checks.
  const std::string saved = temp_path("recovered.json");
  save_program(saved, r.program);
  const Program again = load_program(saved);
  EXPECT_EQ(again.waypoints.size(), r.program.waypoints.size());
  EXPECT_EQ(again.events.size(), r.program.events.size());
}

// Issue 18, defects 2 and 3: opening a journal over an existing file (the
// recording, another session's journal) or through a symlink truncated it.
TEST_F(Journal, NeverOpensOverAnExistingFileOrThroughASymlink) {
  const std::string input = temp_path("recording.jsonl");
  write_text(input, "the recording");
  JournalWriter w;
  EXPECT_THROW(w.open(input, pick_and_place(model)), InputError);
  EXPECT_EQ(read_text(input), "the recording");
  const std::string link = temp_path("link.journal");
  std::filesystem::remove(link);
  std::filesystem::create_symlink(input, link);
  EXPECT_THROW(w.open(link, pick_and_place(model)), InputError);
  EXPECT_EQ(read_text(input), "the recording");
  EXPECT_FALSE(w.is_open());
}

TEST_F(Journal, RemoveWhenDoneDeletesOnlyItsOwnFile) {
  const std::string path = temp_path("done.journal");
  std::filesystem::remove(path);
  {
    JournalWriter w;
    w.open(path, pick_and_place(model));
    w.remove_when_done(true);
    EXPECT_TRUE(std::filesystem::exists(path));
  }
  EXPECT_FALSE(std::filesystem::exists(path));
}

TEST_F(Journal, WriterIsMovable) {
  const std::string path = temp_path("moved.jsonl");
  JournalWriter a;
  a.open(path, pick_and_place(model));
  JournalWriter b = std::move(a);
  EXPECT_FALSE(a.is_open());
  EXPECT_TRUE(b.is_open());
  b.append_waypoint(pick_and_place(model).waypoints[0]);
  b.close();
  EXPECT_EQ(recover_journal(path).program.waypoints.size(), 1u);
}

}  // namespace
}  // namespace vdt
