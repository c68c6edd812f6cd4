#include "vdt/movemaster/drive_unit.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "vdt/core/error.hpp"
#include "vdt/core/units.hpp"
#include "vdt/program/segment.hpp"

namespace vdt {
namespace {

/// Records what the unit asks of the arm.
struct FakeArm : ArmDriver {
  std::vector<UnitMove> moves;
  std::vector<std::pair<bool, bool>> grips;  ///< (close, first)
  double dwelt = 0;
  double tool = -1;
  std::vector<std::string> notes;
  std::string refuse;  ///< when set, every move fails with it

  std::string move(const UnitMove& m) override {
    if (!refuse.empty())
      return refuse;
    moves.push_back(m);
    return "";
  }
  void grip(bool close, double, bool first) override { grips.push_back({close, first}); }
  void dwell(double s) override { dwelt += s; }
  void tool_length(double l) override { tool = l; }
  void note(int, const std::string& t) override { notes.push_back(t); }
};

class Unit : public ::testing::Test {
 protected:
  RobotModel model = load_robot_model("rv-m1");
  FakeArm arm;
  DriveUnitOptions options;
  std::unique_ptr<DriveUnit> unit;

  void SetUp() override { make(); }
  void make() { unit = std::make_unique<DriveUnit>(model, arm, options); }

  // Runs each line; returns the last reply.
  UnitReply run(const std::string& text) {
    UnitReply last;
    for (const UnitCommand& c : parse_movemaster(text, "t.txt"))
      last = unit->execute(c);
    return last;
  }
  std::string answer(const std::string& text) { return run(text).answer.value_or("(none)"); }
  double j(int k) const { return rad_to_deg(unit->joints()[k]); }
  Vector3d tcp_mm() const { return tool_pose(model, unit->joints()).translation() * 1000.0; }
};

const char* kPd = "PD 1, 0, 320, 180, -90, 0\nPD 2, 0, 320, 120, -90, 0\n";

TEST_F(Unit, NestOriginAndHome) {
  run("MJ 20, 0, 0, 0, 0\nNT\n");
  EXPECT_EQ(arm.moves.back().command, "NT");
  EXPECT_EQ(j(0), 0);
  // HO makes the current joints the origin OG returns to.
  run("MJ 20, 10, 0, 0, 0\nHO\nNT\nOG\n");
  EXPECT_NEAR(j(0), 20, 1e-9);
  EXPECT_NEAR(j(1), 10, 1e-9);
}

TEST_F(Unit, MoveJointSenseIsTheUnits) {
  run("MJ 90, 0, 0, 0, 0\n");
  EXPECT_LT((tcp_mm() - Vector3d(592, 0, 300)).norm(), 1e-9);
  EXPECT_TRUE(run("MJ 0, 0, 20, 0, 0\n").error);  // J3 past 0
}

TEST_F(Unit, MoveAndMoveStraight) {
  run(std::string(kPd) + "MO 1, O\nMS 2, 4, C\n");
  ASSERT_EQ(arm.moves.size(), 2u);
  EXPECT_EQ(arm.moves[0].motion, Motion::Joint);
  EXPECT_EQ(arm.moves[1].motion, Motion::Straight);
  EXPECT_EQ(arm.moves[1].via.size(), 4u);
  EXPECT_NEAR(tcp_mm().z(), 120, 1e-6);
  // O then C: the first flag gives the state, the second is a grip.
  ASSERT_EQ(arm.grips.size(), 2u);
  EXPECT_TRUE(arm.grips[0].second);
  EXPECT_TRUE(arm.grips[1].first);
  EXPECT_FALSE(arm.grips[1].second);
}

TEST_F(Unit, TheIntermediatePointsOfMsAreTheOneMotionRulesAtTheirFractions) {
  // MS 2, 4 across azimuths with pitch and roll changing: the unit's points
  // at k / 5 of the segment (program/segment.hpp), which verification,
  // the emulator and the physical run follow too.
  run("PD 1, 0, 320, 180, -90, 0\nPD 2, 120, 300, 150, -80, 30\nMO 1\nMS 2, 4\n");
  ASSERT_EQ(arm.moves.size(), 2u);
  const UnitMove& ms = arm.moves[1];
  ASSERT_EQ(ms.via.size(), 4u);
  const MotionSegment line(model, ms.from, ms.to, Motion::Straight);
  for (int k = 1; k <= 4; ++k) {
    EXPECT_EQ(ms.via[k - 1], line.at(k / 5.0).q);
    const Pose5 p = tool_pose5(model, ms.via[k - 1]);
    EXPECT_NEAR(rad_to_deg(p.pitch), -90 + 10 * k / 5.0, 1e-9);
    EXPECT_NEAR(rad_to_deg(p.roll), 30 * k / 5.0, 1e-9);
  }
}

TEST_F(Unit, IncrementAndDecrementPosition) {
  run(std::string(kPd) + "MO 1\nIP\n");
  EXPECT_NEAR(tcp_mm().z(), 120, 1e-6);
  run("DP\n");
  EXPECT_NEAR(tcp_mm().z(), 180, 1e-6);
  EXPECT_TRUE(run("DP\n").error);  // position 0 does not exist
}

TEST_F(Unit, MoveContinuousApproachAndTool) {
  run(std::string(kPd) + "PD 3, 0, 0, 30, 0, 0\nMC 1, 2\n");
  EXPECT_EQ(arm.moves.size(), 2u);
  EXPECT_NEAR(tcp_mm().z(), 120, 1e-6);
  run("MA 2, 3\n");  // position 2 plus 30 mm in z
  EXPECT_NEAR(tcp_mm().z(), 150, 1e-6);
  run("MT 2, -20\n");  // 20 mm back along the downward approach: up
  EXPECT_NEAR(tcp_mm().z(), 140, 1e-6);
}

TEST_F(Unit, MovePositionAndDraw) {
  run("MP 0, 320, 180, -90, 0\nDW 10, 0, -20.05\n");
  EXPECT_LT((tcp_mm() - Vector3d(10, 320, 159.9)).norm(), 0.06);
  const UnitReply r = run("MP 0, 900, 200, -90, 0\n");
  EXPECT_TRUE(r.error);
  EXPECT_NE(r.message.find("out of reach"), std::string::npos);
  // A roll outside J5's range is refused as the unit does, not wrapped.
  run("RS\n");
  EXPECT_NE(run("MP 0, 320, 180, -90, 190\n").message.find("outside J5's range"),
            std::string::npos);
}

TEST_F(Unit, PositionTable) {
  run(std::string(kPd) + "PL 5, 1\nPX 1, 2\n");
  EXPECT_EQ(answer("PR 5\n"), "+0.0,+320.0,+180.0,-90.0,+0.0");
  EXPECT_EQ(answer("PR 1\n"), "+0.0,+320.0,+120.0,-90.0,+0.0");
  run("PD 6, 1, 2, 3, 0, 0\nSF 5, 6\n");
  EXPECT_EQ(answer("PR 5\n"), "+1.0,+322.0,+183.0,-90.0,+0.0");
  run("PC 5, 6\n");
  EXPECT_EQ(answer("PR 5\n"), "");  // cleared: error mode, left with RS
  EXPECT_EQ(unit->error_state(), 2);
  run("RS\nMO 2\nHE 7\n");
  EXPECT_EQ(answer("PR 7\n"), "+0.0,+320.0,+180.0,-90.0,+0.0");
  EXPECT_TRUE(run("PL 8, 9\n").error);
}

TEST_F(Unit, PalletAssignAndPallet) {
  EXPECT_FALSE(run("PA 1, 3, 4\n").error);
  EXPECT_NE(run("PT 1\n").message.find("does not model"), std::string::npos);
}

TEST_F(Unit, HandCommands) {
  run("GP 10, 6, 5\nGF 1\nGC\nGO\n");
  ASSERT_EQ(arm.grips.size(), 2u);
  EXPECT_TRUE(arm.grips[0].first);
  EXPECT_FALSE(arm.grips[0].second);  // a command, not a flag: always a grip
  EXPECT_FALSE(arm.grips[1].first);
  EXPECT_FALSE(unit->hand_closed());
}

TEST_F(Unit, SpeedToolAndTimer) {
  run("SP 9, H\n");
  EXPECT_EQ(unit->speed(), 9);
  run("MJ 120, 0, 0, 0, 0\n");
  // 120 deg at 120 deg/s, and the ramp to and from it.
  EXPECT_NEAR(arm.moves.back().duration, 1.0 + kUnitRampTime, 1e-9);
  run("SP 0\nMJ -12, 0, 0, 0, 0\n");
  EXPECT_NEAR(arm.moves.back().duration, 1.0 + kUnitRampTime, 1e-9);  // a tenth of the speed
  run("TL 0\n");
  EXPECT_EQ(arm.tool, 0);
  run("NT\n");
  EXPECT_LT((tcp_mm() - Vector3d(0, 592, 300)).norm(), 1e-9);  // the arm's own tool
  EXPECT_EQ(answer("WH\n"), "+0.0,+482.0,+300.0,+0.0,+0.0");   // the unit's, TL 0
  run("TI 15\n");
  EXPECT_NEAR(arm.dwelt, 1.5, 1e-12);
}

TEST_F(Unit, StoredProgramRunsOnRn) {
  run(std::string(kPd) + "10 ' pick\n20 MO 1\n30 MO 2\n40 ED\n50 MO 1\n");
  EXPECT_TRUE(arm.moves.empty());
  EXPECT_EQ(answer("LR 20\n"), "20 MO 1");
  run("RN\n");
  EXPECT_EQ(arm.moves.size(), 2u);  // ED stops before line 50
  run("RN 30, 40\n");
  EXPECT_EQ(arm.moves.size(), 3u);  // line 30 only
}

TEST_F(Unit, RepeatLoopAndCounters) {
  run(std::string(kPd) + "10 SC 1, 0\n20 RC 3\n30 MO 1\n40 MO 2\n50 IC 1\n60 NX\n70 ED\nRN\n");
  EXPECT_EQ(arm.moves.size(), 6u);
  EXPECT_EQ(answer("CR 1\n"), "3");
  run("NW\n10 SC 2, 5\n20 DC 2\n30 CP 2\n40 ED\nRN\n");
  EXPECT_EQ(answer("CR 2\n"), "4");
}

TEST_F(Unit, JumpsAndComparisons) {
  // Counts counter 1 up to 4 with GT and a comparison: EQ, NE, LG, SM.
  run("10 SC 1, 0\n20 IC 1\n30 CP 1\n40 EQ 4, 60\n50 GT 20\n60 ED\nRN\n");
  EXPECT_EQ(answer("CR 1\n"), "4");
  run("NW\n10 SC 1, 0\n20 IC 1\n30 CP 1\n40 NE 3, 20\n50 ED\nRN\n");
  EXPECT_EQ(answer("CR 1\n"), "3");
  run("NW\n10 SC 1, 0\n20 IC 1\n30 CP 1\n40 SM 5, 20\n50 ED\nRN\n");
  EXPECT_EQ(answer("CR 1\n"), "5");
  run("NW\n10 SC 1, 9\n20 DC 1\n30 CP 1\n40 LG 2, 20\n50 ED\nRN\n");
  EXPECT_EQ(answer("CR 1\n"), "2");
  EXPECT_NE(run("NW\n10 GT 99\nRN\n").message.find("line 99 does not exist"), std::string::npos);
}

TEST_F(Unit, SubroutinesReturn) {
  run("10 GS 100\n20 GS 100\n30 ED\n100 IC 7\n110 RT\nRN\n");
  EXPECT_EQ(answer("CR 7\n"), "2");
  EXPECT_NE(run("NW\nRS\n10 RT\nRN\n").message.find("without GS"), std::string::npos);
  EXPECT_NE(run("NW\nRS\n10 NX\nRN\n").message.find("without RC"), std::string::npos);
}

TEST_F(Unit, StepLimitNamesTheLoop) {
  options.max_steps = 50;
  make();
  const UnitReply r = run("10 IC 1\n20 GT 10\nRN\n");
  EXPECT_TRUE(r.step_limit);
  EXPECT_NE(r.message.find("the loop at line 20 (GT 10)"), std::string::npos) << r.message;
}

TEST_F(Unit, InputsOutputsAndInterrupts) {
  options.inputs = {5, 2};
  make();
  run("ID\n");
  EXPECT_EQ(answer("DR\n"), "5");
  run("IN\n");
  EXPECT_EQ(answer("DR\n"), "2");
  run("IN\n");  // the last value repeats
  EXPECT_EQ(answer("DR\n"), "2");
  // TB +1: input 2 has bit 1 on.
  run("10 TB +1, 40\n20 IC 1\n30 ED\n40 IC 2\n50 ED\nRN\n");
  EXPECT_EQ(answer("CR 2\n"), "1");
  EXPECT_EQ(answer("CR 1\n"), "0");
  run("NW\n10 TB -1, 40\n20 IC 1\n30 ED\n40 IC 2\n50 ED\nRN\n");
  EXPECT_EQ(answer("CR 1\n"), "1");
  run("OB +3\nOB +0\nOB -3\nOD 12\nOT 7\n");
  ASSERT_EQ(arm.notes.size(), 5u);
  EXPECT_NE(arm.notes[0].find("output port 8"), std::string::npos);
  EXPECT_NE(arm.notes[2].find("output port 1"), std::string::npos);
  EXPECT_NE(arm.notes[4].find("output port 7"), std::string::npos);
}

// EA +1, 40: once the input's bit 1 is on, the next line jumps to 40; DA
// disables it first.
TEST_F(Unit, EnableAndDisableAct) {
  options.inputs = {0, 2};
  make();
  run("10 EA +1, 40\n20 ' DA goes here\n30 IN\n35 IC 5\n38 ED\n40 IC 6\n50 ED\nRN\n");
  EXPECT_EQ(answer("CR 5\n"), "0");
  EXPECT_EQ(answer("CR 6\n"), "1");
  make();
  run("10 EA +1, 40\n20 DA 1\n30 IN\n35 IC 5\n38 ED\n40 IC 6\n50 ED\nRN\n");
  EXPECT_EQ(answer("CR 5\n"), "1");
  EXPECT_EQ(answer("CR 6\n"), "0");
}

TEST_F(Unit, ErrorModeIgnoresMotionUntilReset) {
  EXPECT_EQ(answer("ER\n"), "0");
  run("MO 9\n");  // undefined position
  EXPECT_EQ(answer("ER\n"), "2");
  run("MJ 10, 0, 0, 0, 0\n");
  EXPECT_TRUE(arm.moves.empty());
  run("RS\n");
  EXPECT_EQ(answer("ER\n"), "0");
  run("MJ 10, 0, 0, 0, 0\n");
  EXPECT_EQ(arm.moves.size(), 1u);
  // The arm's refusal (a collision) is an error too.
  arm.refuse = "collides with box";
  EXPECT_NE(run("MJ 10, 0, 0, 0, 0\n").message.find("collides with box"), std::string::npos);
}

TEST_F(Unit, WhereAndEprom) {
  EXPECT_EQ(answer("WH\n"), "+0.0,+592.0,+300.0,+0.0,+0.0");
  run(std::string(kPd) + "10 MO 1\nWR\nNW\n");
  // PR of an undefined position: an empty answer and error mode (FORTRONIQ's error II).
  EXPECT_EQ(answer("PR 1\n"), "");
  EXPECT_EQ(answer("ER\n"), "2");
  run("RS\nTR\n");
  EXPECT_EQ(answer("PR 1\n"), "+0.0,+320.0,+180.0,-90.0,+0.0");
  EXPECT_EQ(answer("LR 10\n"), "10 MO 1");
  run("DL 10\n");
  EXPECT_EQ(answer("LR 10\n"), "");
}

TEST_F(Unit, ControlOutsideAProgramIsAnError) {
  EXPECT_TRUE(run("GT 10\n").error);
}

}  // namespace
}  // namespace vdt
