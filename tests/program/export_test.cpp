#include "vdt/program/export.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>

#include "test_programs.hpp"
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
  EXPECT_EQ(t.rfind("NT\nTL 110\nSP 5\nPD 1, ", 0), 0u) << t;
  EXPECT_EQ(t.find('\r'), std::string::npos);
  EXPECT_EQ(t.find(';'), std::string::npos);  // no comments
  // Hand closed between the GC and the GO.
  EXPECT_NE(t.find("MS 2, "), std::string::npos);
  EXPECT_NE(t.find(", O\nGC\nMS 3, "), std::string::npos) << t;
  EXPECT_NE(t.find("MO 4, C\n"), std::string::npos) << t;
  EXPECT_NE(t.find(", C\nGO\nMS 6, "), std::string::npos) << t;
  EXPECT_NE(t.find("MO 7, O\n"), std::string::npos) << t;

  ExportOptions o;
  o.speed = 9;
  o.crlf = true;
  const ExportResult crlf = export_program(pick_and_place(model), model, o);
  EXPECT_EQ(crlf.text.rfind("NT\r\nTL 110\r\nSP 9\r\n", 0), 0u);
}

TEST_F(Export, PositionLimit) {
  Program p = pick_and_place(model);
  p.events.clear();
  const Waypoint w = p.waypoints[0];
  p.waypoints.assign(kMaxDrivePositions, w);
  EXPECT_TRUE(run(ExportFormat::Movemaster, p).ok());
  p.waypoints.push_back(w);
  try {
    run(ExportFormat::Movemaster, p);
    FAIL() << "630 positions accepted";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("630 waypoints"), std::string::npos) << msg;
    EXPECT_NE(msg.find("at most 629"), std::string::npos) << msg;
    EXPECT_NE(msg.find("vdt refine"), std::string::npos) << msg;
  }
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
  // Runs vdt with `args`; returns the exit code and fills `output` (stdout and stderr).
  static int vdt(const std::string& args, std::string* output = nullptr) {
    const std::string log = temp_path("cli.log");
    const int status =
        std::system((std::string(VDT_CLI_PATH) + " " + args + " > " + log + " 2>&1").c_str());
    if (output)
      *output = read_text(log);
    return WEXITSTATUS(status);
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
  // Too many positions.
  Program p = pick_and_place(model);
  p.events.clear();
  p.waypoints.assign(700, p.waypoints[0]);
  save_program(prog, p);
  EXPECT_EQ(vdt("export " + prog + " -o " + temp_path("x.txt"), &log), 2);
  EXPECT_NE(log.find("bad_prog.json: waypoints: the program has 700"), std::string::npos) << log;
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
  EXPECT_NE(log.find("waypoint 0 (position 1)"), std::string::npos) << log;
}

}  // namespace
}  // namespace vdt
