#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>

#include "support/cli_runner.hpp"
#include "support/program_builder.hpp"
#include "support/scene_builder.hpp"
#include "support/temp_dir.hpp"

namespace vdt::test {

namespace fs = std::filesystem;

TempDir::TempDir(const std::string& tag) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = "vdt_test_" + std::to_string(::getpid());
  if (info)
    name += std::string("_") + info->test_suite_name() + "_" + info->name();
  if (!tag.empty())
    name += "_" + tag;
  for (char& c : name)
    if (c == '/')
      c = '_';
  path_ = fs::temp_directory_path() / name;
  fs::remove_all(path_);
  fs::create_directories(path_);
}

TempDir::~TempDir() {
  std::error_code ec;
  fs::remove_all(path_, ec);
}

CliRun run_vdt(const std::string& args, const fs::path& dir) {
  const std::string out = (dir / "stdout.txt").string(), err = (dir / "stderr.txt").string();
  const std::string cmd = std::string(VDT_CLI_PATH) + " " + args + " >" + out + " 2>" + err;
  const int status = std::system(cmd.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, read_text_file(out), read_text_file(err)};
}

Json box_json(const std::string& name, const Vector3d& size_mm, const Vector3d& position_mm,
              bool movable, double yaw_deg) {
  return {{"name", name},
          {"shape", "box"},
          {"size", {size_mm.x(), size_mm.y(), size_mm.z()}},
          {"position", {position_mm.x(), position_mm.y(), position_mm.z()}},
          {"rpy", {0, 0, yaw_deg}},
          {"movable", movable}};
}

Json scene_json(const Joints& q0, const Json& objects, const Json& goals) {
  Json joints = Json::array();
  for (double q : q0)
    joints.push_back(q * 180.0 / 3.14159265358979323846);
  return {{"format", "vdt-scene"},
          {"version", kSceneFormatVersion},
          {"units", {{"length", "mm"}, {"angle", "deg"}}},
          {"robot", {{"model", "rv-m1"}, {"tool_length", 110}, {"joints", joints}}},
          {"objects", objects},
          {"goals", goals}};
}

Json on_top_of_json(const std::string& object, const std::string& support, double tolerance_mm) {
  return {
      {"type", "on_top_of"}, {"object", object}, {"support", support}, {"tolerance", tolerance_mm}};
}

Json open_box_json(const Vector3d& c, double inner, double wall, double height) {
  constexpr double kFloorMm = 4;
  const double outer = inner + 2 * wall, off = 0.5 * (inner + wall);
  Json objects = Json::array();
  objects.push_back(box_json("box_floor", {outer, outer, kFloorMm}, {c.x(), c.y(), 0}, false));
  objects.push_back(
      box_json("box_wall_w", {wall, outer, height}, {c.x() - off, c.y(), kFloorMm}, false));
  objects.push_back(
      box_json("box_wall_e", {wall, outer, height}, {c.x() + off, c.y(), kFloorMm}, false));
  objects.push_back(
      box_json("box_wall_s", {inner, wall, height}, {c.x(), c.y() - off, kFloorMm}, false));
  objects.push_back(
      box_json("box_wall_n", {inner, wall, height}, {c.x(), c.y() + off, kFloorMm}, false));
  return objects;
}

std::vector<Triangle_mm> cube_triangles(double side) {
  const double h = 0.5 * side;
  std::array<Vector3d, 8> v;
  for (int i = 0; i < 8; ++i)
    v[i] = Vector3d((i & 1) ? h : -h, (i & 2) ? h : -h, (i & 4) ? side : 0.0);
  // Each face's corners counter-clockwise seen from outside.
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  std::vector<Triangle_mm> out;
  for (const auto& q : quads) {
    out.push_back({v[q[0]], v[q[1]], v[q[2]]});
    out.push_back({v[q[0]], v[q[2]], v[q[3]]});
  }
  return out;
}

void write_stl(const std::string& path, const std::vector<Triangle_mm>& triangles) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  ASSERT_NE(f, nullptr) << path;
  std::fprintf(f, "solid test\n");
  for (const Triangle_mm& t : triangles) {
    const Vector3d n = (t[1] - t[0]).cross(t[2] - t[0]).normalized();
    std::fprintf(f, " facet normal %.9g %.9g %.9g\n  outer loop\n", n.x(), n.y(), n.z());
    for (const Vector3d& p : t)
      std::fprintf(f, "   vertex %.9g %.9g %.9g\n", p.x(), p.y(), p.z());
    std::fprintf(f, "  endloop\n endfacet\n");
  }
  std::fprintf(f, "endsolid test\n");
  std::fclose(f);
}

Json mesh_json(const std::string& name, const std::string& file, const Vector3d& p,
               bool movable) {
  return {{"name", name},
          {"shape", "mesh"},
          {"file", file},
          {"position", {p.x(), p.y(), p.z()}},
          {"movable", movable}};
}

Scene build_scene(const Json& json, const std::string& name) {
  return parse_scene(json, name);
}

ProgramBuilder::ProgramBuilder(const RobotModel& robot, const Json& scene_json) : robot_(robot) {
  program_.robot_name = robot.name;
  program_.robot_hash = robot.content_hash;
  program_.tool_length = robot.dims.tool_length;
  program_.scene = scene_json;
  program_.source = "tests/support ProgramBuilder";
}

ProgramBuilder& ProgramBuilder::to(const Vector3d& p_WT, double pitch, double roll, Motion motion) {
  const Joints from = program_.waypoints.empty() ? Joints{} : program_.waypoints.back().q;
  const IkResult ik = solve_ik(robot_, Pose5{p_WT, pitch, roll}, from);
  EXPECT_TRUE(ik.ok()) << ik.message(robot_);
  Waypoint w;
  w.t = program_.waypoints.empty() ? 1.0 : program_.waypoints.back().t + 1.0;
  w.q = ik.q;
  w.pose = tool_pose5(robot_, w.q);
  w.opening = robot_.max_opening;
  w.motion = motion;
  program_.waypoints.push_back(w);
  return *this;
}

ProgramBuilder& ProgramBuilder::close(const std::string& object) {
  const int i = static_cast<int>(program_.waypoints.size()) - 1;
  program_.events.push_back({program_.waypoints[i].t, i, GripperAction::Close, object});
  return *this;
}

ProgramBuilder& ProgramBuilder::open(const std::string& object) {
  const int i = static_cast<int>(program_.waypoints.size()) - 1;
  program_.events.push_back({program_.waypoints[i].t, i, GripperAction::Open, object});
  return *this;
}

}  // namespace vdt::test
