#include "vdt/movemaster/import.hpp"

#include <gtest/gtest.h>

#include "program/test_programs.hpp"
#include "support/input_error.hpp"
#include "vdt/core/error.hpp"
#include "vdt/core/units.hpp"
#include "vdt/movemaster/export.hpp"
#include "vdt/program/program_io.hpp"

namespace vdt {
namespace {

using test::pick_and_place;
using test::temp_path;

class Import : public ::testing::Test {
 protected:
  RobotModel model = load_robot_model("rv-m1");

  std::string import_error(const std::string& text) {
    return test::input_error_of([&] { import_movemaster(text, "prog.txt"); }, "(no error)");
  }
};

// Export, import and export again give the same bytes, directly and as a
// stored program. The import starts at the origin (OG), one waypoint ahead.
TEST_F(Import, ExportImportExportGivesTheSameText) {
  const Program p = pick_and_place(model);
  for (bool stored : {false, true}) {
    ExportOptions o;
    o.stored = stored;
    const ExportResult first = export_program(p, model, o);
    ASSERT_TRUE(first.ok()) << first.failure;
    const Program imported = import_movemaster(first.text, "first.txt");
    ASSERT_EQ(imported.waypoints.size(), p.waypoints.size() + 1);
    for (double q : imported.waypoints[0].q)
      EXPECT_EQ(q, 0);
    ASSERT_EQ(imported.events.size(), p.events.size());
    for (size_t k = 0; k < p.events.size(); ++k) {
      EXPECT_EQ(imported.events[k].waypoint, p.events[k].waypoint + 1);
      EXPECT_EQ(imported.events[k].action, p.events[k].action);
      EXPECT_TRUE(imported.events[k].object.empty());
    }
    for (size_t i = 0; i < p.waypoints.size(); ++i) {
      const Waypoint& w = imported.waypoints[i + 1];
      EXPECT_LT((w.pose.p_WT - p.waypoints[i].pose.p_WT).norm(), 0.0001);
      EXPECT_NEAR(w.q[0], p.waypoints[i].q[0], 1e-3) << "J1 of waypoint " << i;
      if (i > 0) {
        EXPECT_EQ(w.motion, p.waypoints[i].motion);
      }
    }
    const ExportResult second = export_program(imported, load_program_robot(imported), o);
    ASSERT_TRUE(second.ok()) << second.failure;
    EXPECT_EQ(second.text, first.text);
    // And the imported program is a valid program file.
    const std::string path = temp_path("imported.json");
    save_program(path, imported);
    EXPECT_NO_THROW(load_program(path));
  }
}

TEST_F(Import, SimulatesTheDriveUnit) {
  const std::string text =
      "NT\n"
      "TL 100\n"
      "SP 3, H\n"
      "GP 10, 5, 3\n"
      "PD 1, 0, 320, 180, -90, 0\n"
      "PD 2,0,320,120,-90,0\n"
      "MO 1, O\n"
      "MS 2, 10, O\n"
      "GC\n"
      "MJ 10, 0, 0, 0, 0\n"
      "HE 3\n"
      "DW 0, 0, 50.5\n"
      "MP 100, 350, 250, -80, 15.5\n"
      "MO 3\n"
      "GO\n"
      "OG\n";
  const Program p = import_movemaster(text, "unit.txt");
  EXPECT_NEAR(p.tool_length, 0.100, 1e-12);
  ASSERT_EQ(p.waypoints.size(), 7u);
  EXPECT_EQ(p.waypoints[0].motion, Motion::Joint);
  EXPECT_EQ(p.waypoints[1].motion, Motion::Straight);
  EXPECT_NEAR(p.waypoints[1].pose.p_WT.z(), 0.120, 1e-12);
  // MJ turned J1 by 10 deg.
  EXPECT_NEAR(p.waypoints[2].q[0] - p.waypoints[1].q[0], deg_to_rad(10), 1e-12);
  // DW rose 50.5 mm.
  EXPECT_NEAR(p.waypoints[3].pose.p_WT.z() - p.waypoints[2].pose.p_WT.z(), 0.0505, 1e-9);
  EXPECT_NEAR(p.waypoints[4].pose.roll, deg_to_rad(15.5), 1e-12);
  // MO 3 returns to the pose stored by HE 3 (at the unit's 0.1 mm).
  EXPECT_LT((p.waypoints[5].pose.p_WT - p.waypoints[2].pose.p_WT).norm(), 1e-4);
  // OG: the origin, joints all zero.
  for (double q : p.waypoints[6].q)
    EXPECT_EQ(q, 0);
  ASSERT_EQ(p.events.size(), 2u);
  EXPECT_EQ(p.events[0].waypoint, 1);
  EXPECT_EQ(p.events[0].action, GripperAction::Close);
  EXPECT_EQ(p.events[1].waypoint, 5);
  EXPECT_EQ(p.events[1].action, GripperAction::Open);
  // GP 10, 5, 3 before GC: recorded on the close.
  EXPECT_EQ(p.events[0].grip, (GripForce{10, 5, 0.3}));
  // The hand's opening follows GC / GO; times never decrease.
  EXPECT_EQ(p.waypoints[1].opening, model.max_opening);
  EXPECT_EQ(p.waypoints[2].opening, 0);
  for (size_t i = 1; i < p.waypoints.size(); ++i)
    EXPECT_GT(p.waypoints[i].t, p.waypoints[i - 1].t);
  EXPECT_GE(p.events[0].t, p.waypoints[1].t);
  EXPECT_LE(p.events[0].t, p.waypoints[2].t);
}

// Each close records the GP in effect (the power-on GP 10, 6, 3 before any),
// and the export writes GP again where it changes: import, export and import
// keep every close's force.
TEST_F(Import, EachCloseRecordsTheGpInEffectAndTheExportKeepsIt) {
  const std::string text =
      "NT\nPD 1, 0, 320, 180, -90, 0\nPD 2, 0, 320, 120, -90, 0\nOG\n"
      "MO 1, O\nGC\nMO 2, C\nGO\nGP 15, 15, 3\nGC\nMO 1, C\nGO\nGP 15, 6, 12\nGC\n";
  const Program p = import_movemaster(text, "gp.txt");
  ASSERT_EQ(p.events.size(), 5u);
  EXPECT_EQ(p.events[0].grip, GripForce{});
  EXPECT_EQ(p.events[2].grip, (GripForce{15, 15, 0.3}));
  EXPECT_EQ(p.events[4].grip, (GripForce{15, 6, 1.2}));
  const ExportResult exported = export_program(p, model);
  ASSERT_TRUE(exported.ok()) << exported.failure;
  EXPECT_NE(exported.text.find("GP 10, 6, 3\nGC\n"), std::string::npos) << exported.text;
  EXPECT_NE(exported.text.find("GP 15, 15, 3\nGC\n"), std::string::npos) << exported.text;
  EXPECT_NE(exported.text.find("GP 15, 6, 12\nGC\n"), std::string::npos) << exported.text;
  const Program again = import_movemaster(exported.text, "again.txt");
  ASSERT_EQ(again.events.size(), p.events.size());
  for (size_t k = 0; k < p.events.size(); ++k)
    EXPECT_EQ(again.events[k].grip, p.events[k].grip) << k;
}

TEST_F(Import, LineEndingsAndOptions) {
  const std::string lf = "NT\nPD 1, 0, 320, 180, -90, 0\nMO 1\n";
  const std::string crlf = "NT\r\nPD 1, 0, 320, 180, -90, 0\r\nMO 1\r\n";
  const std::string cr = "NT\rPD 1, 0, 320, 180, -90, 0\rMO 1\r";
  for (const std::string& t : {lf, crlf, cr})
    EXPECT_EQ(import_movemaster(t, "x").waypoints.size(), 1u);
  // The error's line number counts CR LF as one line end.
  EXPECT_NE(import_error("NT\r\n\r\nMO 2\r\n").find("prog.txt:3:"), std::string::npos);
  ImportOptions o;
  o.tool_length = 0.15;
  o.scene = {{"format", "vdt-scene"}};
  o.source = "test";
  const Program p = import_movemaster(lf, "x", o);
  EXPECT_NEAR(p.tool_length, 0.15, 1e-12);
  EXPECT_EQ(p.scene["format"], "vdt-scene");
  EXPECT_EQ(p.source, "test");
  EXPECT_EQ(p.robot_hash, model.content_hash);
  // A TL in the file overrides the option.
  EXPECT_NEAR(import_movemaster("TL 120\n" + lf, "x", o).tool_length, 0.12, 1e-12);
}

TEST_F(Import, MalformedLinesNameTheLine) {
  struct Case {
    std::string text, expected;
  };
  const std::string pd = "PD 1, 0, 320, 180, -90, 0\n";
  const Case cases[] = {
      {"NT\nXY 1\n", "prog.txt:2: unknown command \"XY\""},
      {"NT\nMC 1, 2\n", "prog.txt:2: MC: position 1 is not defined"},
      {pd + "mo 1\n", "prog.txt:2: command \"mo\" must be upper case (MO)"},
      {"NT\nMO 5\n", "prog.txt:2: MO: position 5 is not defined"},
      {"PD 1, 0, 900, 200, -90, 0\nMO 1\n",
       "prog.txt:2: MO to (0, 900, 200, -90, 0) is out of reach"},
      {"PD 1, 0, 4.0.0, 200, -90, 0\n", "prog.txt:1: PD argument 3: \"4.0.0\" is not a number"},
      {"PD 1, 0, 4e2, 200, -90, 0\n", "prog.txt:1: PD argument 3: \"4e2\" is not a number"},
      {"PD 1, 0, 400, 200, -90\n", "prog.txt:1: PD takes 6 arguments, got 5"},
      {"PD 630, 0, 400, 200, -90, 0\n", "prog.txt:1: position number 630 outside 1..629"},
      {"PD 1, 0, , 200, -90, 0\n", "prog.txt:1: empty argument 3 of PD"},
      {"MO1\n", "prog.txt:1: expected a space after the command \"MO\""},
      {pd + "MO 1, X\n", "prog.txt:2: hand flag \"X\" must be O or C"},
      {pd + "MS 1, 0\n", "prog.txt:2: number of intermediate points 0 outside 1..99"},
      {"TL 300.1\n", "prog.txt:1: TL 300.1 mm outside 0..300"},
      {"TL -5\n", "prog.txt:1: TL -5 mm outside 0..300"},
      {"SP 10\n", "prog.txt:1: speed 10 outside 0..9"},
      {"SP 5, M\n", "prog.txt:1: acceleration \"M\" must be H or L"},
      {"GP 16, 5, 3\n", "prog.txt:1: grip force 16 outside 0..15"},
      {"NT 1\n", "prog.txt:1: NT takes 0 arguments, got 1"},
      // Issue 18, defects 8 and 9: an empty file and a 309-digit number
      // ("error: stod" before); a file of commands that do not move the arm
      // stays valid (ImportAcceptsAProgramThatDoesNotMove style cases).
      {"", "prog.txt: no command in the file"},
      {"\n  \n", "prog.txt: no command in the file"},
      {"PD 1, 0, " + std::string(309, '9') + ", 200, -90, 0\n", "prog.txt:1: "},
      {"NT\nMJ 0, 0, 20, 0, 0\n", "prog.txt:2: MJ takes J3 to 20 deg, outside [-110, 0]"},
      {"12, 3\n", "prog.txt:1: expected a space after the line number"},
      {"\n' only a comment\n\n", "prog.txt: no command in the file"},
      {"10 MP 0, 300, 200, -90, 0\n", "prog.txt:1: MP runs only in direct mode"},
      {"10 GT 30\n20 ED\n", "prog.txt:1: GT 30: line 30 does not exist"},
  };
  for (const Case& c : cases) {
    const std::string msg = import_error(c.text);
    EXPECT_NE(msg.find(c.expected), std::string::npos)
        << "got: " << msg << "\nexpected: " << c.expected;
  }
}

// The kinds of program public RV-M1 projects send (written here in their
// forms, not copied): answers pasted back with signs, status commands between
// motions, TL 0 and TL changes, leading-dot numbers, more decimals, a stored
// program with comments, a counted loop, and I/O.
TEST_F(Import, ProgramsOfTheKindsPublicProjectsSend) {
  const std::string direct =
      "NT\nOG\nWH\nER\nSP 4\nMP +0.0,+420.0,+290.0,-30.0,+0.0\nER\nRS\nTL 0\n"
      "MJ 12.3457, .5, -.5, 0, 0\nTL 107\nHE 1\nPR 1\nLR 10\nGP 10, 6, 5\nGC\nTI 5\nGO\nOB +1\n";
  std::vector<std::string> log;
  ImportOptions o;
  o.log = &log;
  const Program p = import_movemaster(direct, "direct.txt", o);
  ASSERT_EQ(p.waypoints.size(), 3u);                          // OG, MP, MJ
  EXPECT_NEAR(p.tool_length, model.dims.tool_length, 1e-12);  // TL after OG: the unit's only
  EXPECT_NEAR(rad_to_deg(p.waypoints[2].q[0] - p.waypoints[1].q[0]), 12.3, 1e-9);
  ASSERT_EQ(log.size(), 1u);
  EXPECT_EQ(log[0], "line 19: OB +1: output port 2");
  // PR of an undefined position is error mode (docs/movemaster.md): the import stops there.
  try {
    import_movemaster("NT\nPR 1\nMJ 10, 0, 0, 0, 0\n", "pr.txt");
    FAIL() << "PR of an undefined position imported";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("pr.txt:2: PR: position 1 is not defined"),
              std::string::npos)
        << e.what();
  }

  const std::string stored =
      "NT\nPD 1, 0, 320, 180, -90, 0\nPD 2, 0, 320, 120, -90, 0\n"
      "10 ' pick and place, three times\n20 SC 1, 0\n30 MO 1, O\n40 MS 2, 5, O\n"
      "50 GC\n60 MS 1, 5, C\n70 GO\n80 IC 1\n90 CP 1\n100 SM 3, 30\n110 ED\n";
  const Program q = import_movemaster(stored, "stored.txt");  // no RN: runs once at the end
  EXPECT_EQ(q.waypoints.size(), 9u);
  EXPECT_EQ(q.events.size(), 6u);

  // An endless loop stops at --max-steps, naming it (exit 2 at the CLI).
  o.max_steps = 1000;
  try {
    import_movemaster("10 ' forever\n20 GT 10\n", "loop.txt", o);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("loop.txt:2: the stored program ran 1000 lines"),
              std::string::npos)
        << e.what();
  }
  // Only output, no motion: a valid program without waypoints.
  EXPECT_TRUE(import_movemaster("OB +3\n", "out.txt").waypoints.empty());
}

TEST_F(Import, MissingFile) {
  EXPECT_THROW(import_movemaster_file(temp_path("nope.txt")), InputError);
}

}  // namespace
}  // namespace vdt
