// vdt verify: replay a taught program as the real robot would move and check
// it (joint ranges, collisions, dropped or floating parts, the scene's goals);
// with --physics also simulate it with weight and friction (physics/).

#include <cstdio>
#include <iostream>
#include <memory>

#include "cli_util.hpp"
#include "commands.hpp"
#include "vdt/core/atomic_file.hpp"
#include "vdt/core/units.hpp"
#include "vdt/program/program_io.hpp"
#include "vdt/program/timing.hpp"
#include "vdt/sim/task.hpp"
#include "vdt/workflow/verify_task.hpp"

namespace vdt::cli {

namespace {

struct VerifyCliOptions {
  std::string program, scene, report, mjcf;
  bool physics = false;
  double max_step_mm = 1.0, max_joint_step_deg = 0.5, tolerance_mm = 0.01;
  int speed = 5;
};

int run_verify(const VerifyCliOptions& o) {
  // The program, its scene (given, or the one embedded) and robot, hash-checked.
  const Task task = load_task(o.program, o.scene);
  for (const std::string& w : task.warnings)
    std::fprintf(stderr, "warning: %s\n", w.c_str());
  const Scene& scene = task_scene(task, o.program);
  workflow::VerifyTaskOptions options;
  options.verify.max_step = mm_to_m(o.max_step_mm);
  options.verify.max_joint_step = deg_to_rad(o.max_joint_step_deg);
  options.verify.penetration_tolerance = mm_to_m(o.tolerance_mm);
  // With --physics the same program simulated with weight and friction at SP --speed.
  options.physics = o.physics;
  options.physical.unit_speed = o.speed;
  if (!o.mjcf.empty())
    write_file_atomically(o.mjcf, physics::build_mjcf(scene, task.robot, options.physical));
  const workflow::TaskVerdict verdict = workflow::verify_task(task, options, o.program);
  const bool ok = verdict.ok();
  nlohmann::ordered_json json = verdict.to_json(scene);
  // How long the drive unit takes for it at SP --speed (docs/movemaster.md).
  json["unit_speed"] = o.speed;
  json["unit_duration_s"] = tidy(unit_program_duration(task.program, o.speed));
  print_json(json);
  if (!o.report.empty())
    write_file_atomically(o.report, json.dump(2) + "\n");
  return ok ? kExitOk : kExitFailed;
}

}  // namespace

void add_verify_commands(CLI::App& app) {
  auto o = std::make_shared<VerifyCliOptions>();
  CLI::App* cmd = app.add_subcommand(
      "verify",
      "Verify a taught program by replay: the arm moves between its points as the real\n"
      "robot does (joint interpolation, straight lines for MS segments) in steps of at most\n"
      "1 mm of TCP travel and 0.5 deg of any joint; gripper events grasp and release by the\n"
      "teaching rules. Checks joint ranges, collisions of links, fingers and held parts,\n"
      "parts dropped or left floating, and the scene's goals. Prints a JSON report (mm, deg)\n"
      "with unit_duration_s, the time the drive unit takes at SP --speed;\n"
      "--physics also simulates the program on MuJoCo with weight and friction (the arm\n"
      "at SP --speed, the coupled jaws at each close's GP force) and adds the problems\n"
      "slipped, tipped, unstable, jammed and displaced, goals judged on the physical end\n"
      "state and \"physics\".\n"
      "Exits 0 when everything passes, 1 when anything fails, 2 on bad input.");
  cmd->add_option("program", o->program, "Program file (vdt-program)")->required();
  cmd->add_option("--scene", o->scene,
                  "Scene to verify in (default: the one embedded in the program)");
  cmd->add_option("--report", o->report, "Also write the report to this file");
  cmd->add_option("--max-step-mm", o->max_step_mm, "Largest TCP travel between checks [mm]")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--max-joint-step-deg", o->max_joint_step_deg,
                  "Largest joint change between checks [deg]")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--tolerance-mm", o->tolerance_mm,
                  "Overlaps deeper than this are collisions; shallower ones are contact [mm]")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  CLI::Option* physics_flag = cmd->add_flag(
      "--physics", o->physics,
      "Also simulate with weight and friction (MuJoCo; docs/physics.md); slower than the replay");
  cmd->add_option("--write-mjcf", o->mjcf, "With --physics: write the MuJoCo model built (MJCF)")
      ->needs(physics_flag);
  cmd->add_option("--speed", o->speed,
                  "SP level 0..9 for unit_duration_s (as vdt export --speed) and --physics' arm")
      ->capture_default_str()
      ->check(CLI::Range(0, 9));
  set_action(cmd, [o]() { return run_verify(*o); });
}

}  // namespace vdt::cli
