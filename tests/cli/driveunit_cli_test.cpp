// vdt send through vdt drive-unit --time-scale 0 on a pseudo-terminal: a
// program ends where its verified import ends; an unreachable position stops
// the sender at its line; a stored loop runs the right number of times; in a
// scene, GC grasps a part, which moves with the hand and settles on GO where
// vdt verify says it ends.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <thread>

#include "support/cli_runner.hpp"
#include "support/json_vectors.hpp"
#include "support/scene_builder.hpp"
#include "support/temp_dir.hpp"
#include "support/vdt_process.hpp"
#include "vdt/core/json_reader.hpp"
#include "vdt/core/units.hpp"
#include "vdt/driveunit/serial.hpp"
#include "vdt/program/program_io.hpp"

namespace vdt {
namespace {

namespace fs = std::filesystem;

using CliResult = test::CliRun;

class DriveUnitCli : public ::testing::Test {
 protected:
  // Starts vdt drive-unit (with `extra` arguments) and reads its port from the first line.
  void start_emulator(const std::vector<std::string>& extra = {},
                      const std::string& time_scale = "0") {
    log_ = tmp_.file("unit.jsonl");
    std::vector<std::string> args{"drive-unit", "--time-scale", time_scale, "--log", log_};
    args.insert(args.end(), extra.begin(), extra.end());
    emulator_ = std::make_unique<test::VdtProcess>(args, dir_, "drive-unit");
    const std::string first = emulator_->wait_for_first_line();
    ASSERT_FALSE(first.empty());
    port_ = Json::parse(first).at("port").get<std::string>();
  }
  void TearDown() override {
    if (!emulator_)
      return;
    if (emulator_->wait_for(0).has_value())
      return;
    emulator_->signal(SIGTERM);
    emulator_->wait();
  }
  // The emulator's log, one JSON object a command.
  std::vector<Json> log_entries() const {
    std::istringstream log(read_text_file(log_));
    std::vector<Json> out;
    for (std::string line; std::getline(log, line);)
      out.push_back(Json::parse(line));
    return out;
  }

  CliResult vdt(const std::string& args) { return test::run_vdt(args, dir_); }

  std::string write(const std::string& name, const std::string& text) {
    const std::string path = tmp_.file(name);
    std::ofstream(path) << text;
    return path;
  }

  // A scene file with no objects (vdt send verifies in a scene).
  std::string empty_scene() {
    return write("empty.json", R"({"format": "vdt-scene", "version": 2, "units": {"length": )"
                               R"("mm", "angle": "deg"}, "objects": []})");
  }

  test::TempDir tmp_;
  const fs::path& dir_ = tmp_.path();
  std::string log_, port_;
  std::unique_ptr<test::VdtProcess> emulator_;
};

const char* kTaught =
    "NT\nTL 110\nPD 1, 0, 320, 180, -90, 0\nPD 2, 0, 320, 120, -90, 0\n"
    "PD 3, 150.5, 280, 150, -90, 30\nSP 5\nOG\nMO 1, O\nMS 2, 6, O\nGC\nTI 5\nMS 1, 6, C\n"
    "MO 3, C\nGO\nTI 5\n";

TEST_F(DriveUnitCli, SentProgramEndsWhereVerifiedImportEnds) {
  start_emulator();
  const std::string prog = write("taught.txt", std::string(kTaught) + "WH\n");
  const CliResult imp = vdt("import " + prog + " -o " + (dir_ / "p.json").string());
  ASSERT_EQ(imp.code, 0) << imp.err;
  const Program p = load_program((dir_ / "p.json").string());
  const std::string scene = empty_scene();
  const CliResult verified = vdt("verify " + (dir_ / "p.json").string() + " --scene " + scene);
  ASSERT_EQ(verified.code, 0) << verified.out << verified.err;
  EXPECT_NE(verified.out.find("unit_duration_s"), std::string::npos);
  const CliResult sent =
      vdt("send " + prog + " --scene " + scene + " --port " + port_ + " --flow none");
  ASSERT_EQ(sent.code, 0) << sent.err;
  EXPECT_NE(sent.err.find("sent 16/16"), std::string::npos) << sent.err;
  // WH's answer: x, y, z within 0.1 mm of the program's last waypoint.
  double v[5];
  ASSERT_EQ(std::sscanf(sent.out.c_str(), "%lf,%lf,%lf,%lf,%lf", &v[0], &v[1], &v[2], &v[3], &v[4]),
            5)
      << sent.out;
  const Vector3d end = p.waypoints.back().pose.p_WT * 1000.0;
  EXPECT_LT((Vector3d(v[0], v[1], v[2]) - end).norm(), 0.1);
  EXPECT_NEAR(v[4], 30, 0.1);
}

TEST_F(DriveUnitCli, UnreachablePositionStopsAtItsLine) {
  start_emulator();
  const std::string prog = write("far.txt",
                                 "NT\nPD 1, 0, 320, 180, -90, 0\nPD 2, 0, 900, 180, -90, 0\n"
                                 "MO 1\nMO 2\nMO 1\n");
  // Verification refuses it first: it does not import.
  EXPECT_EQ(
      vdt("send " + prog + " --scene " + empty_scene() + " --port " + port_ + " --flow none").code,
      2);
  const CliResult r = vdt("send " + prog + " --port " + port_ + " --flow none --no-verify");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("far.txt:5: MO 2: the unit answers error 2"), std::string::npos) << r.err;
  // The dry run prints what it would send, from --from on.
  const CliResult dry = vdt("send " + prog + " --dry-run --no-verify --from 4");
  EXPECT_EQ(dry.code, 0);
  EXPECT_EQ(dry.out, "MO 1\nMO 2\nMO 1\n");
}

TEST_F(DriveUnitCli, StoredLoopRunsTheRightNumberOfTimes) {
  start_emulator();
  const std::string prog = write("loop.txt",
                                 "NT\nPD 1, 0, 320, 180, -90, 0\nPD 2, 0, 320, 120, -90, 0\n"
                                 "10 ' pick three times\n20 RC 3\n30 MO 1\n40 MO 2\n50 NX\n"
                                 "60 ED\nRN\n");
  const CliResult r =
      vdt("send " + prog + " --scene " + empty_scene() + " --port " + port_ + " --flow none");
  ASSERT_EQ(r.code, 0) << r.err;
  // The emulator's log: RN made 6 moves.
  long rn_moves = -1;
  for (const Json& j : log_entries())
    if (j["command"] == "RN")
      rn_moves = j["moves"].get<long>();
  EXPECT_EQ(rn_moves, 6);
}

// A pick and place in a scene: GC grasps the cube in the emulator's scene, it
// moves with the hand, GO releases it and it settles where vdt verify of the
// imported program says it ends (within 0.1 mm).
const char* kPickAndPlace =
    "NT\nTL 110\nPD 1, 0, 320, 150, -90, 0\nPD 2, 0, 320, 20, -90, 0\n"
    "PD 3, 150, 280, 150, -90, 30\nPD 4, 150, 280, 20.5, -90, 30\nSP 5\nOG\n"
    "MO 1, O\nMS 2, 6, O\nGC\nTI 5\nMS 1, 6, C\nMO 3, C\nMS 4, 6, C\nGO\nTI 5\nMS 3, 6, O\n";

TEST_F(DriveUnitCli, SceneGraspMovesThePartWhereVerificationSaysItEnds) {
  const std::string scene = write(
      "cube.json", R"({"format": "vdt-scene", "version": 2, "units": {"length": "mm", "angle": )"
                   R"("deg"}, "objects": [{"name": "cube", "shape": "box", "size": [30, 30, 40], )"
                   R"("position": [0, 320, 0], "movable": true}]})");
  start_emulator({"--scene", scene});
  const std::string prog = write("pick.txt", kPickAndPlace);
  const std::string json = tmp_.file("pick.json");
  ASSERT_EQ(vdt("import " + prog + " -o " + json).code, 0);
  const CliResult verified = vdt("verify " + json + " --scene " + scene);
  ASSERT_EQ(verified.code, 0) << verified.out << verified.err;
  const Json expected = Json::parse(verified.out)["objects"]["cube"]["position"];
  const CliResult sent =
      vdt("send " + prog + " --scene " + scene + " --port " + port_ + " --flow none");
  ASSERT_EQ(sent.code, 0) << sent.err;
  const std::vector<Json> log = log_entries();
  bool held_after_gc = false;
  for (const Json& j : log)
    if (j["command"] == "GC")
      held_after_gc = j["held"] == "cube";
  EXPECT_TRUE(held_after_gc) << "GC did not grasp the cube";
  ASSERT_FALSE(log.empty());
  EXPECT_TRUE(log.back()["held"].is_null());
  const Json end = log.back()["objects"]["cube"]["position"];
  const Vector3d got = test::vector3_of(end), want = test::vector3_of(expected);
  EXPECT_LT((got - want).norm(), 0.1) << "emulator " << end << ", verify " << expected;
  // It moved with the hand to the place position and rests on the table.
  EXPECT_NEAR(got.x(), 150, 1.0);
  EXPECT_NEAR(got.y(), 280, 1.0);
  EXPECT_NEAR(got.z(), 0, 0.01);
}

// The issue's case on the emulator: an empty line after a CR-ended one is
// ignored and everything after it is answered (it used to stop answering).
TEST_F(DriveUnitCli, EmptyLineAfterCrIsIgnored) {
  start_emulator();
  const int fd = open_serial(port_, SerialSettings{});
  LineReader answers(fd);
  write_all(fd, "WH\r\rWH\r", "test");
  EXPECT_EQ(answers.read_line(10).value_or("-").substr(0, 5), "+0.0,");
  EXPECT_EQ(answers.read_line(10).value_or("-").substr(0, 5), "+0.0,");
  ::close(fd);
}

// A unit that ends its answers with CR alone, answering PR of an undefined
// position with an empty line: vdt send takes the empty line as PR's
// answer and reads ER's after it (it used to wait in vain).
TEST_F(DriveUnitCli, SendReadsAUnitThatEndsAnswersWithCr) {
  PseudoTerminal unit = open_pseudo_terminal();
  std::thread fake([&] {
    LineReader lines(unit.master);
    for (int k = 0; k < 4; ++k) {
      const std::optional<std::string> l = lines.read_line(20);
      if (!l)
        return;
      write_all(unit.master, *l == "ER" ? "0\r" : l->rfind("PR", 0) == 0 ? "\r" : "", "unit");
    }
  });
  const std::string prog = write("pr.txt", "PR 1\nPR 2\n");
  const CliResult r =
      vdt("send " + prog + " --port " + unit.path + " --flow none --no-verify --timeout 10");
  fake.join();
  close_pseudo_terminal(unit);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, "\n\n");
  EXPECT_NE(r.err.find("sent 2/2"), std::string::npos) << r.err;
}

// One byte that is not 7-bit ASCII puts the unit into error mode and is
// logged escaped; the emulator goes on (it used to end with exit 2).
TEST_F(DriveUnitCli, NonAsciiByteIsErrorModeAndLoggedEscaped) {
  start_emulator();
  const int fd = open_serial(port_, SerialSettings{});
  LineReader answers(fd);
  write_all(fd, "WH\xe9\rER\r", "test");
  EXPECT_EQ(answers.read_line(10).value_or("-"), "2");
  write_all(fd, "RS\rER\r", "test");
  EXPECT_EQ(answers.read_line(10).value_or("-"), "0");
  ::close(fd);
  const std::vector<Json> log = log_entries();
  ASSERT_GE(log.size(), 1u);
  EXPECT_EQ(log[0]["received"], "WH\\xe9");
  EXPECT_EQ(log[0]["error"], 2);
}

// A line of 2 MB without an ending is consumed and is error mode; the unit
// answers what follows.
TEST_F(DriveUnitCli, LongLineWithoutEndingIsConsumed) {
  start_emulator();
  const int fd = open_serial(port_, SerialSettings{});
  LineReader answers(fd);
  std::thread flood([&] { write_all(fd, std::string(2 << 20, 'A') + "\rER\r", "test"); });
  EXPECT_EQ(answers.read_line(60).value_or("-"), "2");
  flood.join();
  ::close(fd);
}

// --log is never written through a symbolic link, nor to a FIFO.
TEST_F(DriveUnitCli, LogThroughASymlinkIsRefused) {
  const std::string target = write("target.txt", "keep");
  const std::string link = tmp_.file("link.jsonl");
  fs::create_symlink(target, link);
  const CliResult r = vdt("drive-unit --time-scale 0 --log " + link);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("symbolic link"), std::string::npos) << r.err;
  EXPECT_EQ(read_text_file(target), "keep");
  const std::string fifo = tmp_.file("fifo");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const CliResult f = vdt("drive-unit --time-scale 0 --log " + fifo);
  EXPECT_EQ(f.code, 2);
  EXPECT_NE(f.err.find("regular file"), std::string::npos) << f.err;
}

// Issue 27: every output is refused when it is, by inode, an input. The
// command line's check knows --scene; a mesh file the scene reads is known
// only to core's check at the open, which --log did not make (it truncated
// the mesh).
TEST_F(DriveUnitCli, LogOverAnInputIsRefused) {
  test::write_stl(tmp_.file("part.stl"), test::cube_triangles(20));
  const std::string scene = write(
      "mesh.json",
      test::scene_json(Joints{},
                       Json::array({test::mesh_json("part", "part.stl", {250, 0, 0}, false)}))
          .dump());
  const std::string mesh = tmp_.file("part.stl");
  for (const std::string& log : {scene, mesh}) {
    const std::string before = read_text_file(log);
    emulator_ = std::make_unique<test::VdtProcess>(
        std::vector<std::string>{"drive-unit", "--time-scale", "0", "--scene", scene, "--log", log},
        dir_, "drive-unit");
    const std::optional<int> code = emulator_->wait_for(30);
    ASSERT_TRUE(code.has_value()) << "vdt drive-unit served with its input " << log << " as its log";
    EXPECT_EQ(*code, 2);
    EXPECT_NE(emulator_->err().find("over"), std::string::npos) << emulator_->err();
    EXPECT_EQ(read_text_file(log), before);
  }
}

// SIGTERM ends the emulator even while it is blocked writing answers that
// nobody reads.
TEST_F(DriveUnitCli, SigtermEndsItWhileBlockedWriting) {
  start_emulator();
  const int fd = open_serial(port_, SerialSettings{});
  ASSERT_EQ(::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) | O_NONBLOCK), 0);
  std::string many;
  for (int k = 0; k < 20000; ++k)
    many += "WH\r";
  // As much as the terminal takes (the emulator stops reading once blocked).
  int looks = 0;
  write_all(fd, many, "test", [&] { return ++looks > 30; });
  // Its answers fill the terminal; it blocks, and SIGTERM must still end it.
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  emulator_->signal(SIGTERM);
  const std::optional<int> code = emulator_->wait_for(10);
  ::close(fd);
  ASSERT_TRUE(code.has_value()) << "vdt drive-unit did not end on SIGTERM";
  EXPECT_EQ(*code, 0) << emulator_->err();
  emulator_.reset();
}

// pyserial's rfc2217:// client (Debian's python3-serial) against --tcp: CTS
// is high at connect, low while the unit moves and high again, each change
// notified (pyserial does not poll); the answers come back as on the cable.
const char* kPyserialClient = R"(import sys, time, serial
port = serial.serial_for_url(sys.argv[1], baudrate=9600, bytesize=7, parity='E',
                             stopbits=2, timeout=20)
def wait_cts(state, seconds):
    end = time.time() + seconds
    while time.time() < end:
        if port.cts == state:
            return True
        time.sleep(0.005)
    return False
assert port.cts, 'CTS low at connect'
port.write(b'SP 4\rMJ 90, 0, 0, 0, 0\r')
assert wait_cts(False, 20), 'CTS never went low while the unit moved'
assert wait_cts(True, 60), 'CTS never came back'
port.write(b'ER\r')
print(port.read_until(b'\r\n').decode().strip())
port.write(b'WH\r')
print(port.read_until(b'\r\n').decode().strip())
port.close()
)";

TEST_F(DriveUnitCli, PyserialOverRfc2217SeesCtsWhileMoving) {
  start_emulator({"--tcp", "0"}, "1");
  ASSERT_EQ(port_.rfind("rfc2217://127.0.0.1:", 0), 0u) << port_;
  const std::string script = write("client.py", kPyserialClient);
  test::ChildProcess client("/usr/bin/python3", {script, port_}, dir_, "pyserial");
  const std::optional<int> code = client.wait_for(120);
  ASSERT_TRUE(code.has_value()) << "the pyserial client did not end";
  ASSERT_EQ(*code, 0) << client.err();
  EXPECT_EQ(client.out(), "0\n+589.0,+0.0,+300.0,+0.0,+0.0\n") << client.err();
}

// vdt send speaks rfc2217:// too: the taught program through --tcp.
TEST_F(DriveUnitCli, SendOverRfc2217) {
  start_emulator({"--tcp", "0"});
  const std::string prog = write("taught.txt", std::string(kTaught) + "WH\n");
  const CliResult sent = vdt("send " + prog + " --scene " + empty_scene() + " --port " + port_);
  ASSERT_EQ(sent.code, 0) << sent.err;
  EXPECT_NE(sent.err.find("sent 16/16"), std::string::npos) << sent.err;
  EXPECT_EQ(sent.out.substr(0, 6), "+150.5") << sent.out;
}

// Range checks say in plain words what an option wants (issue 28), for
// every command: CLI11's own "not in range 0.000000 to 1.79e308" is gone.
TEST_F(DriveUnitCli, RangeMessagesInPlainWords) {
  const struct {
    std::string args, says;
  } cases[] = {
      {"ik 0 300 300 -90 0 --tool-length 0",
       "--tool-length: must be a positive length in mm, got 0"},
      {"send p.txt --port x --timeout 0", "--timeout: must be a positive time in seconds, got 0"},
      {"drive-unit --tcp 70000", "--tcp: must be a number from 0 to 65535, got 70000"},
      {"drive-unit --time-scale -1", "--time-scale: must be a number of 0 or more, got -1"},
  };
  for (const auto& c : cases) {
    const CliResult r = vdt(c.args);
    EXPECT_EQ(r.code, 2) << c.args;
    EXPECT_NE(r.err.find(c.says), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_EQ(r.err.find("not in range"), std::string::npos) << r.err;
  }
}

// vdt send never checks against nothing (issue 24): with neither --scene
// nor the export's .meta.json it refuses (exit 2) and sends nothing, unless
// --no-verify.
TEST_F(DriveUnitCli, SendWithoutASceneRefusesAndSendsNothingUnlessNoVerify) {
  start_emulator();
  const std::string prog = write("taught.txt", kTaught);
  const CliResult refused = vdt("send " + prog + " --port " + port_ + " --flow none");
  EXPECT_EQ(refused.code, 2) << refused.err;
  EXPECT_NE(refused.err.find("no scene to verify"), std::string::npos) << refused.err;
  EXPECT_TRUE(log_entries().empty()) << "a command reached the unit";
  EXPECT_EQ(vdt("send " + prog + " --dry-run").code, 2);
  const CliResult sent = vdt("send " + prog + " --port " + port_ + " --flow none --no-verify");
  EXPECT_EQ(sent.code, 0) << sent.err;
  EXPECT_FALSE(log_entries().empty());
}

// The issue's case: a program that drives the cube into a fixed support,
// imported in that scene and exported, is verified by vdt send in the scene
// its .meta.json embeds and refused (exit 1) before any command is sent; the
// same program in the scene without the support is sent.
TEST_F(DriveUnitCli, SendVerifiesInTheExportsSceneAndSendsNothingThatFails) {
  const auto scene_with = [&](bool support) {
    Json scene = Json::parse(
        R"({"format": "vdt-scene", "version": 2, "units": {"length": "mm", "angle": "deg"},)"
        R"( "objects": [{"name": "cube", "shape": "box", "size": [30, 30, 40],)"
        R"( "position": [0, 320, 0], "movable": true}]})");
    if (support)
      scene["objects"].push_back(Json::parse(
          R"({"name": "support", "shape": "box", "size": [60, 60, 50], "position": [150, 280, 0],)"
          R"( "movable": false})"));
    return write(support ? "with_support.json" : "without_support.json", scene.dump());
  };
  const auto exported = [&](const std::string& scene, const std::string& name) {
    const std::string json = tmp_.file(name + ".json"), text = tmp_.file(name + ".txt");
    EXPECT_EQ(vdt("import " + write(name + ".in.txt", kPickAndPlace) + " --scene " + scene +
                  " -o " + json)
                  .code,
              0);
    EXPECT_EQ(vdt("export " + json + " --format movemaster -o " + text).code, 0);
    EXPECT_TRUE(fs::exists(text + ".meta.json"));
    return text;
  };
  start_emulator();
  const std::string bad = exported(scene_with(true), "into_support");
  const CliResult refused = vdt("send " + bad + " --port " + port_ + " --flow none");
  EXPECT_EQ(refused.code, 1) << refused.err;
  EXPECT_NE(refused.err.find("fails verification"), std::string::npos) << refused.err;
  EXPECT_TRUE(log_entries().empty()) << "a command reached the unit";
  const std::string good = exported(scene_with(false), "on_table");
  const CliResult sent = vdt("send " + good + " --port " + port_ + " --flow none");
  EXPECT_EQ(sent.code, 0) << sent.err;
  EXPECT_FALSE(log_entries().empty());
}

}  // namespace
}  // namespace vdt
