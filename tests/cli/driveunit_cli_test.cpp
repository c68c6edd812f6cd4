// vdt send through vdt drive-unit --time-scale 0 on a pseudo-terminal: a
// program ends where its verified import ends; an unreachable position stops
// the sender at its line; a stored loop runs the right number of times.

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "support/cli_runner.hpp"
#include "vdt/core/json_reader.hpp"
#include "vdt/core/units.hpp"
#include "vdt/program/program_io.hpp"

namespace vdt {
namespace {

namespace fs = std::filesystem;

using CliResult = test::CliRun;

class DriveUnitCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("vdt_du_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
    log_ = (dir_ / "unit.jsonl").string();
    start_emulator();
  }
  void TearDown() override {
    if (pid_ > 0) {
      ::kill(pid_, SIGTERM);
      int status = 0;
      ::waitpid(pid_, &status, 0);
    }
  }

  // Starts vdt drive-unit and reads its port from the first line.
  void start_emulator() {
    int fds[2];
    ASSERT_EQ(::pipe(fds), 0);
    pid_ = ::fork();
    ASSERT_GE(pid_, 0);
    if (pid_ == 0) {
      ::dup2(fds[1], 1);
      ::close(fds[0]);
      ::execl(VDT_CLI_PATH, VDT_CLI_PATH, "drive-unit", "--time-scale", "0", "--log", log_.c_str(),
              static_cast<char*>(nullptr));
      ::_exit(127);
    }
    ::close(fds[1]);
    FILE* out = ::fdopen(fds[0], "r");
    char buf[256] = {0};
    ASSERT_NE(std::fgets(buf, sizeof buf, out), nullptr);
    std::fclose(out);
    port_ = Json::parse(buf).at("port").get<std::string>();
  }

  CliResult vdt(const std::string& args) { return test::run_vdt(args, dir_); }

  std::string write(const std::string& name, const std::string& text) {
    const std::string path = (dir_ / name).string();
    std::ofstream(path) << text;
    return path;
  }

  fs::path dir_;
  std::string log_, port_;
  pid_t pid_ = -1;
};

const char* kTaught =
    "NT\nTL 110\nPD 1, 0, 320, 180, -90, 0\nPD 2, 0, 320, 120, -90, 0\n"
    "PD 3, 150.5, 280, 150, -90, 30\nSP 5\nOG\nMO 1, O\nMS 2, 6, O\nGC\nTI 5\nMS 1, 6, C\n"
    "MO 3, C\nGO\nTI 5\n";

TEST_F(DriveUnitCli, SentProgramEndsWhereVerifiedImportEnds) {
  const std::string prog = write("taught.txt", std::string(kTaught) + "WH\n");
  const CliResult imp = vdt("import " + prog + " -o " + (dir_ / "p.json").string());
  ASSERT_EQ(imp.code, 0) << imp.err;
  const Program p = load_program((dir_ / "p.json").string());
  const std::string scene =
      write("empty.json", R"({"format": "vdt-scene", "version": 2, "units": {"length": )"
                          R"("mm", "angle": "deg"}, "objects": []})");
  const CliResult verified = vdt("verify " + (dir_ / "p.json").string() + " --scene " + scene);
  ASSERT_EQ(verified.code, 0) << verified.out << verified.err;
  EXPECT_NE(verified.out.find("unit_duration_s"), std::string::npos);
  const CliResult sent = vdt("send " + prog + " --port " + port_ + " --flow none");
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
  const std::string prog = write("far.txt",
                                 "NT\nPD 1, 0, 320, 180, -90, 0\nPD 2, 0, 900, 180, -90, 0\n"
                                 "MO 1\nMO 2\nMO 1\n");
  // Verification refuses it first.
  EXPECT_EQ(vdt("send " + prog + " --port " + port_ + " --flow none").code, 2);
  const CliResult r = vdt("send " + prog + " --port " + port_ + " --flow none --no-verify");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("far.txt:5: MO 2: the unit answers error 2"), std::string::npos) << r.err;
  // The dry run prints what it would send, from --from on.
  const CliResult dry = vdt("send " + prog + " --dry-run --no-verify --from 4");
  EXPECT_EQ(dry.code, 0);
  EXPECT_EQ(dry.out, "MO 1\nMO 2\nMO 1\n");
}

TEST_F(DriveUnitCli, StoredLoopRunsTheRightNumberOfTimes) {
  const std::string prog = write("loop.txt",
                                 "NT\nPD 1, 0, 320, 180, -90, 0\nPD 2, 0, 320, 120, -90, 0\n"
                                 "10 ' pick three times\n20 RC 3\n30 MO 1\n40 MO 2\n50 NX\n"
                                 "60 ED\nRN\n");
  const CliResult r = vdt("send " + prog + " --port " + port_ + " --flow none");
  ASSERT_EQ(r.code, 0) << r.err;
  // The emulator's log: RN made 6 moves.
  std::istringstream log(read_text_file(log_));
  std::string line;
  long rn_moves = -1;
  while (std::getline(log, line)) {
    const Json j = Json::parse(line);
    if (j["command"] == "RN")
      rn_moves = j["moves"].get<long>();
  }
  EXPECT_EQ(rn_moves, 6);
}

}  // namespace
}  // namespace vdt
