#include "vdt/movemaster/export.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>

#include "program/test_programs.hpp"
#include "support/cli_runner.hpp"
#include "support/input_error.hpp"
#include "support/test_arms.hpp"
#include "vdt/core/error.hpp"
#include "vdt/program/program_io.hpp"

namespace vdt {
namespace {

using test::pick_and_place;
using test::read_text;
using test::temp_path;
using test::write_text;

class Export : public ::testing::Test {
 protected:
  RobotModel model = load_robot_model("rv-m1");

  // Compares `text` with tests/data/program/NAME byte for byte; with
  // VDT_UPDATE_GOLDEN=1 in the environment it rewrites the golden file instead.
  static void expect_golden(const std::string& name, const std::string& text) {
    const std::string path = test::data_path(name);
    if (std::getenv("VDT_UPDATE_GOLDEN"))
      write_text(path, text);
    EXPECT_EQ(text, read_text(path)) << name << " differs; regenerate with VDT_UPDATE_GOLDEN=1";
  }

  ExportResult run(ExportFormat f, const Program& p) {
    ExportOptions o;
    o.format = f;
    return export_program(p, model, o);
  }
};

TEST_F(Export, GoldenMovemaster) {
  const ExportResult r = run(ExportFormat::Movemaster, pick_and_place(model));
  ASSERT_TRUE(r.ok()) << r.failure;
  expect_golden("movemaster.golden", r.text);
  expect_golden("movemaster.meta.golden", r.meta);
}

TEST_F(Export, GoldenCsv) {
  const ExportResult r = run(ExportFormat::Csv, pick_and_place(model));
  ASSERT_TRUE(r.ok());
  EXPECT_TRUE(r.meta.empty());
  expect_golden("csv.golden", r.text);
}

TEST_F(Export, GoldenJson) {
  const ExportResult r = run(ExportFormat::Json, pick_and_place(model));
  ASSERT_TRUE(r.ok());
  expect_golden("json.golden", r.text);
  EXPECT_TRUE(nlohmann::json::accept(r.text));
}

TEST_F(Export, MovemasterStructure) {
  const ExportResult r = run(ExportFormat::Movemaster, pick_and_place(model));
  const std::string& t = r.text;
  EXPECT_EQ(t.rfind("NT\nTL 110\nPD 1, ", 0), 0u) << t;
  EXPECT_NE(t.find("\nSP 5\nOG\nMO 1, O\n"), std::string::npos) << t;
  EXPECT_EQ(t.find('\r'), std::string::npos);
  EXPECT_EQ(t.find('\''), std::string::npos);  // no comments
  // Hand closed between the GC and the GO, each followed by TI 5, the GC
  // after the GP of its close; the pose of waypoint 2 is waypoint 0's, so it
  // reuses position 1.
  EXPECT_NE(t.find("MS 2, "), std::string::npos);
  EXPECT_NE(t.find(", O\nGP 10, 6, 3\nGC\nTI 5\nMS 1, 7, C\n"), std::string::npos) << t;
  EXPECT_NE(t.find("MO 3, C\n"), std::string::npos) << t;
  EXPECT_NE(t.find(", C\nGO\nTI 5\nMS 3, "), std::string::npos) << t;
  EXPECT_NE(t.find("MO 5, O\n"), std::string::npos) << t;
  EXPECT_EQ(t.find("PD 6"), std::string::npos) << t;

  ExportOptions o;
  o.speed = 9;
  o.crlf = true;
  o.grip_dwell = 1.25;
  const ExportResult crlf = export_program(pick_and_place(model), model, o);
  EXPECT_EQ(crlf.text.rfind("NT\r\nTL 110\r\n", 0), 0u);
  EXPECT_NE(crlf.text.find("\r\nSP 9\r\nOG\r\n"), std::string::npos);
  EXPECT_NE(crlf.text.find("\r\nTI 13\r\n"), std::string::npos);  // 1.25 s rounded to 0.1 s
  o.grip_dwell = 0;
  EXPECT_EQ(export_program(pick_and_place(model), model, o).text.find("TI"), std::string::npos);
}

// --stored: PD in direct mode, the rest numbered, ED, then RN.
TEST_F(Export, StoredProgram) {
  ExportOptions o;
  o.stored = true;
  const std::string t = export_program(pick_and_place(model), model, o).text;
  EXPECT_EQ(t.rfind("NT\nTL 110\nPD 1, ", 0), 0u) << t;
  EXPECT_NE(t.find("\n10 SP 5\n20 OG\n30 MO 1, O\n"), std::string::npos) << t;
  EXPECT_EQ(t.substr(t.size() - 7), " ED\nRN\n") << t;
  EXPECT_EQ(t.find("\n10 PD"), std::string::npos);
}

// --stored never writes more lines than the unit's 2048: the numbers step
// by 10 while that fits, then closer; past 2048 lines the export refuses,
// naming the counts and the refinement tolerance that would make it fit.
TEST_F(Export, StoredLineLimit) {
  Program p = pick_and_place(model);
  p.events.clear();
  const Waypoint w = p.waypoints[0];
  // Legs to and fro along a short arc of 300 poses (0.02 deg of J1 apart).
  const auto legs = [&](int count) {
    p.waypoints.clear();
    for (int leg = 0; leg < count; ++leg)
      for (int i = 0; i < 300; ++i) {
        Joints q = w.q;
        q[0] += deg_to_rad(0.02 * (leg % 2 == 0 ? i : 299 - i));
        p.waypoints.push_back(
            test::make_waypoint(model, static_cast<double>(p.waypoints.size()), q, 30, "",
                                Motion::Joint));
      }
  };
  ExportOptions o;
  o.stored = true;
  legs(3);  // about 900 lines: numbered 2 apart
  const ExportResult two = export_program(p, model, o);
  EXPECT_NE(two.text.find("\n2 SP 5\n4 OG\n"), std::string::npos) << two.text.substr(0, 400);
  const size_t last = two.text.rfind(" ED\n");
  const int last_label = std::stoi(two.text.substr(two.text.rfind('\n', last) + 1));
  EXPECT_LE(last_label, kMaxStoredLines);
  legs(7);  // about 2100 lines: refused
  try {
    export_program(p, model, o);
    FAIL() << "2100 stored lines accepted";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("stored lines but the drive unit holds at most 629 positions and 2048 lines"),
              std::string::npos)
        << msg;
    EXPECT_NE(msg.find("--tolerance-mm 1 --tolerance-deg 1 would make it fit"), std::string::npos)
        << msg;
  }
  // Not stored, the same program is only bounded by its positions.
  EXPECT_TRUE(export_program(p, model, {}).ok());
}

// A program that starts at the origin gets no motion to it (OG goes there).
TEST_F(Export, NoMotionToThePoseTheArmIsAt) {
  Program p = pick_and_place(model);
  p.waypoints.insert(p.waypoints.begin(), test::make_waypoint(model, 0, Joints{}, 30, "",
                                                              Motion::Joint));
  for (auto& e : p.events)
    ++e.waypoint;
  const std::string with_origin = export_program(p, model, {}).text;
  EXPECT_NE(with_origin.find("OG\nMO 1, O\n"), std::string::npos) << with_origin;
  EXPECT_EQ(with_origin, export_program(pick_and_place(model), model, {}).text);
}

TEST_F(Export, PositionLimit) {
  Program p = pick_and_place(model);
  p.events.clear();
  // 629 distinct poses fit; one more is refused.
  const Waypoint w = p.waypoints[0];
  p.waypoints.clear();
  for (int i = 0; i < kMaxDrivePositions + 1; ++i) {
    Joints q = w.q;
    q[0] = deg_to_rad(-100 + 0.3 * i);
    p.waypoints.push_back(test::make_waypoint(model, i, q, 30, "", Motion::Joint));
  }
  p.waypoints.pop_back();
  EXPECT_TRUE(run(ExportFormat::Movemaster, p).ok());
  Joints q = w.q;
  q[0] = deg_to_rad(100);
  p.waypoints.push_back(test::make_waypoint(model, 700, q, 30, "", Motion::Joint));
  try {
    run(ExportFormat::Movemaster, p);
    FAIL() << "630 positions accepted";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("needs 630 positions"), std::string::npos) << msg;
    EXPECT_NE(msg.find("at most 629"), std::string::npos) << msg;
    EXPECT_NE(msg.find("vdt refine"), std::string::npos) << msg;
  }
  // Equal poses share a position: 700 copies of one waypoint need one.
  Program same = pick_and_place(model);
  same.events.clear();
  same.waypoints.assign(700, w);
  EXPECT_TRUE(run(ExportFormat::Movemaster, same).ok());
  // CSV and JSON have no limit.
  EXPECT_TRUE(run(ExportFormat::Csv, p).ok());
}

TEST_F(Export, UnreachablePoseIsReportedWithItsWaypoint) {
  Program p = pick_and_place(model);
  p.waypoints[3].pose.p_WT = Vector3d(0, 0.7, 0.3);  // 700 mm out: beyond the arm's reach
  const ExportResult r = run(ExportFormat::Movemaster, p);
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.failed_waypoint, 3);
  EXPECT_NE(r.failure.find("waypoint 3"), std::string::npos) << r.failure;
  EXPECT_NE(r.failure.find("out of reach"), std::string::npos) << r.failure;
}

TEST_F(Export, BadOptionsAndToolLength) {
  ExportOptions o;
  o.speed = 10;
  EXPECT_THROW(export_program(pick_and_place(model), model, o), InputError);
  EXPECT_THROW(parse_export_format("pdf"), InputError);
  EXPECT_EQ(parse_export_format("csv"), ExportFormat::Csv);
  const RobotModel odd = load_robot_model("rv-m1", 0.11234);
  Program p = pick_and_place(odd);
  try {
    export_program(p, odd, {});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("robot.tool_length"), std::string::npos) << e.what();
  }
}

// The command line: exit codes and messages.
class ExportCli : public Export {
 protected:
  // Runs vdt with `args` (tests/support's run_vdt); returns the exit code
  // and fills `output` (stdout, then stderr).
  static int vdt(const std::string& args, std::string* output = nullptr) {
    const test::CliRun run = test::run_vdt(args, test::temp_dir());
    if (output)
      *output = run.out + run.err;
    return run.code;
  }
};

TEST_F(ExportCli, ExportImportRefine) {
  const std::string prog = temp_path("cli_prog.json");
  save_program(prog, pick_and_place(model));
  const std::string out = temp_path("cli_prog.txt");
  std::string log;
  ASSERT_EQ(vdt("export " + prog + " --format movemaster -o " + out, &log), 0) << log;
  EXPECT_EQ(read_text(out), read_text(test::data_path("movemaster.golden")));
  EXPECT_FALSE(read_text(out + ".meta.json").empty());
  ASSERT_EQ(vdt("export " + prog + " --format csv -o " + out + ".csv", &log), 0) << log;
  EXPECT_EQ(read_text(out + ".csv"), read_text(test::data_path("csv.golden")));

  // Import it back and export again: the same text.
  const std::string imported = temp_path("cli_imported.json");
  ASSERT_EQ(vdt("import " + out + " -o " + imported, &log), 0) << log;
  ASSERT_EQ(vdt("export " + imported + " -o " + out + ".2", &log), 0) << log;
  EXPECT_EQ(read_text(out + ".2"), read_text(out));

  // Refine prints one JSON line.
  ASSERT_EQ(
      vdt("refine " + prog + " -o " + temp_path("cli_refined.json") + " --tolerance-mm 2", &log), 0)
      << log;
  const auto j = nlohmann::json::parse(log);
  EXPECT_EQ(j["points_before"], 7);
  EXPECT_TRUE(j.contains("max_deviation_mm"));
  EXPECT_TRUE(j.contains("max_deviation_deg"));
  EXPECT_NO_THROW(load_program(temp_path("cli_refined.json")));
}

TEST_F(ExportCli, BadInputExitsTwoWithTheLocation) {
  std::string log;
  // A drive-unit file with an unknown command on line 3.
  const std::string txt = temp_path("bad_unit.txt");
  write_text(txt, "NT\nPD 1, 0, 400, 300, -90, 0\nXY 1\n");
  EXPECT_EQ(vdt("import " + txt + " -o " + temp_path("x.json"), &log), 2);
  EXPECT_NE(log.find("bad_unit.txt:3:"), std::string::npos) << log;
  // A program with a bad field.
  const std::string prog = temp_path("bad_prog.json");
  write_text(prog, "{\"format\": \"vdt-program\", \"version\": 1, \"units\": 3}");
  EXPECT_EQ(vdt("export " + prog + " -o " + temp_path("x.txt"), &log), 2);
  EXPECT_NE(log.find("bad_prog.json: units: expected an object"), std::string::npos) << log;
  // Too many positions: 700 distinct poses.
  Program p = pick_and_place(model);
  p.events.clear();
  const Waypoint w = p.waypoints[0];
  p.waypoints.clear();
  for (int i = 0; i < 700; ++i) {
    Joints q = w.q;
    q[0] = deg_to_rad(-140 + 0.4 * i);
    p.waypoints.push_back(test::make_waypoint(model, i, q, 30, "", Motion::Joint));
  }
  save_program(prog, p);
  EXPECT_EQ(vdt("export " + prog + " -o " + temp_path("x.txt"), &log), 2);
  EXPECT_NE(log.find("bad_prog.json: waypoints: the program needs 700 positions"),
            std::string::npos)
      << log;
  // Bad option values.
  EXPECT_EQ(vdt("export " + prog + " -o x --speed 12", &log), 2);
  EXPECT_EQ(vdt("refine " + prog + " -o x --tolerance-mm -1", &log), 2);
  EXPECT_EQ(vdt("export --help", &log), 0);
  EXPECT_NE(log.find("[mm]"), std::string::npos);
}

TEST_F(ExportCli, UnreachableExitsThree) {
  // With the arm stretched out (J3 = 0) the TCP is at the edge of reach; for
  // some shoulder angles the 0.1 mm / 0.1 deg rounding pushes it out.
  Program p = pick_and_place(model);
  p.events.clear();
  p.waypoints.resize(1);
  bool found = false;
  for (double j2 = 0; j2 < 10 && !found; j2 += 0.0137) {
    p.waypoints[0] =
        test::make_waypoint(model, 0, test::joints_deg(0, j2, 0, 0, 0), 30, "", Motion::Joint);
    found = !export_program(p, model, {}).ok();
  }
  ASSERT_TRUE(found);
  const std::string prog = temp_path("edge_prog.json");
  save_program(prog, p);
  std::string log;
  EXPECT_EQ(vdt("export " + prog + " -o " + temp_path("edge.txt"), &log), 3) << log;
  EXPECT_NE(log.find("waypoint 0 rounded to 0.1 mm"), std::string::npos) << log;
}

// What export_program refuses for which arm: URScript for all but six
// revolute joints and for the RV-M1, MOVEMASTER for any arm but the RV-M1.
class ExportAnyArm : public ::testing::Test {
 protected:
  RobotModel ur5 = test::load_test_arm(test::kUr5Urdf, test::kUr5ToolLink);
  Program program = test::program_at_joints(
      ur5,
      {test::joints_at_boundary(ur5, {10, -80, 70, -60, -90, 30}),
       test::joints_at_boundary(ur5, {0, -90, 0, -90, 0, 0})},
      0.03, "test: UR5");

  // Export options of `format`, the rest the defaults.
  static ExportOptions options_for(ExportFormat format) {
    ExportOptions options;
    options.format = format;
    return options;
  }
};

TEST_F(ExportAnyArm, UrscriptIsRefusedForThe7AxisPandaAndTheRvM1) {
  const RobotModel panda = test::load_test_arm(test::kPandaUrdf);
  const Program p = test::panda_program(panda);
  const std::string msg = test::input_error_of(
      [&] { export_program(p, panda, options_for(ExportFormat::Urscript)); }, "(no error)");
  EXPECT_NE(msg.find("format: URScript is for an arm of six revolute joints"), std::string::npos)
      << msg;
  EXPECT_NE(msg.find("has 7 joints"), std::string::npos) << msg;
  // The Panda's csv and json are fine.
  EXPECT_NO_THROW(export_program(p, panda, options_for(ExportFormat::Csv)));

  const RobotModel rv_m1 = load_robot_model("rv-m1");
  const std::string rv = test::input_error_of(
      [&] { export_program(test::pick_and_place(rv_m1), rv_m1, options_for(ExportFormat::Urscript)); },
      "(no error)");
  EXPECT_NE(rv.find("format: URScript is for Universal Robots arms"), std::string::npos) << rv;
}

TEST_F(ExportAnyArm, MovemasterIsRefusedForTheUr5) {
  const std::string msg = test::input_error_of(
      [&] { export_program(program, ur5, options_for(ExportFormat::Movemaster)); }, "(no error)");
  EXPECT_NE(msg.find("format: MOVEMASTER is the RV-M1's language"), std::string::npos) << msg;
}

}  // namespace
}  // namespace vdt
