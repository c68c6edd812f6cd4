// vdt operator: the virtual operator writes the hand-sensor trace of a
// person teaching the scene's task (docs/experiments.md).

#include <memory>
#include <sstream>

#include "cli_util.hpp"
#include "commands.hpp"
#include "vdt/core/atomic_file.hpp"
#include "vdt/core/error.hpp"
#include "vdt/core/units.hpp"
#include "vdt/experiment/operator.hpp"
#include "vdt/hand/trace.hpp"

namespace vdt::cli {

namespace {

struct OperatorCliOptions {
  std::string scene, out;
  experiment::OperatorOptions o;
  bool no_aim_past = false;
};

int run_operator(const OperatorCliOptions& c) {
  Scene scene = load_scene(c.scene);
  const RobotModel robot = load_scene_robot(scene);
  experiment::OperatorOptions options = c.o;
  options.aim_past_contacts = !c.no_aim_past;
  const experiment::OperatorPlan plan = experiment::plan_operator(scene, robot, options);

  // The trace, written whole and atomically.
  std::ostringstream text;
  hand::TraceWriter writer(text);
  writer.write_header({experiment::operator_source(options), c.scene});
  for (const hand::HandSample& s : plan.trace)
    writer.write(s);
  write_file_atomically(c.out, text.str());

  nlohmann::ordered_json offsets = nlohmann::ordered_json::array();
  for (const Eigen::Vector2d& e : plan.judgement_offsets)
    offsets.push_back({tidy(m_to_mm(e.x())), tidy(m_to_mm(e.y()))});
  nlohmann::ordered_json pitches = nlohmann::ordered_json::array();
  for (double p : plan.pitches)
    pitches.push_back(tidy(rad_to_deg(p)));
  nlohmann::ordered_json grips = nlohmann::ordered_json::array();
  for (double g : plan.grip_heights)
    grips.push_back(tidy(m_to_mm(g)));
  // Say where a grip was raised or tilted because the hand opens only fully.
  nlohmann::ordered_json notes = nlohmann::ordered_json::array();
  for (size_t k = 0; k < plan.opening_blocked_by.size(); ++k)
    if (!plan.opening_blocked_by[k].empty())
      notes.push_back("pick " + std::to_string(k + 1) +
                      ": gripped higher or tilted, since the hand opens only fully (GO) and "
                      "with a lower grip the open fingers would strike \"" +
                      plan.opening_blocked_by[k] + "\" at the release");
  print_json({{"task", plan.task},
              {"samples", plan.trace.size()},
              {"duration_s", plan.trace.empty() ? 0.0 : tidy(plan.trace.back().t)},
              {"seed", options.seed},
              {"pick_pitch_deg", pitches},
              {"pick_grip_height_mm", grips},
              {"insert_attempts", plan.insert_attempts},
              {"insert_time_s", tidy(plan.insert_time_s)},
              {"judgement_offsets_mm", offsets},
              {"notes", notes}});
  return kExitOk;
}

}  // namespace

void add_operator_commands(CLI::App& app) {
  auto c = std::make_shared<OperatorCliOptions>();
  CLI::App* cmd = app.add_subcommand(
      "operator",
      "Write the hand-sensor trace of a virtual operator teaching the scene's task\n"
      "(goals of any mix: on_top_of, touching, inside, at, in an order that keeps the later\n"
      "ones possible): minimum-jerk reaches\n"
      "at 120 Hz with seeded tracker noise, tremor and visual-judgement errors. It grips a\n"
      "part as high as needed for the fully opened fingers to clear what surrounds its goal\n"
      "(the RV-M1's hand opens only fully, on GO, and the summary's notes say where that\n"
      "raised a grip; a container is entered from above), carries it the shortest free way\n"
      "(straight, round an obstacle through a via point, or over everything), and inserts a shaft\n"
      "watching the teaching display until it goes in or the time limit is up. The same\n"
      "seed gives the same bytes. Feed it to `vdt teach --filter`. Prints a JSON summary.\n"
      "A scene's URDF arm grips at its robot.tool_link; without one, at tool0 when the URDF\n"
      "has it (REP 199's flange frame, z out of the flange), else at the leaf link with the\n"
      "most movable joints above it that is not behind a finger (docs/robots.md).");
  cmd->add_option("--scene", c->scene, "Scene file (JSON, format vdt-scene)")->required();
  cmd->add_option("--seed", c->o.seed, "Seed of every random draw")->required();
  cmd->add_option("--out,-o", c->out, "Trace to write (JSON Lines, format vdt-hand-trace)")
      ->required();
  cmd->add_option("--rate-hz", c->o.rate_hz, "Sample rate [Hz]")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--tracker-noise-mm", c->o.tracker_noise_mm,
                  "Tracker position noise, RMS per axis [mm]")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--tracker-noise-deg", c->o.tracker_noise_deg,
                  "Tracker orientation noise, RMS per axis [deg]")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--tremor-mm", c->o.tremor_mm, "Hand tremor (8-12 Hz), RMS per axis [mm]")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--judgement-mm", c->o.judgement_mm,
                  "Visual judgement error, RMS of the horizontal offset per placement [mm]")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--stop-short-mm", c->o.stop_short_mm,
                  "Stopping short: a part aimed by eye at faces stops this far before them [mm]")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--insert-time-limit", c->o.insert_time_limit_s,
                  "Gives up inserting a shaft after this long over the hole [s]")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--aim-past-mm", c->o.aim_past_mm,
                  "How far past faces a part is pushed that must touch them [mm]")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--no-aim-past", c->no_aim_past,
                "Aim a part that must touch faces at the faces themselves (by eye), not past them");
  cmd->add_option("--grip-speed", c->o.grip_speed_mm_s,
                  "Gripper speed the operator waits for [mm/s] (default: the robot's, 40 for the "
                  "RV-M1)")
      ->check(CLI::PositiveNumber);
  set_action(cmd, [c]() { return run_operator(*c); });
}

}  // namespace vdt::cli
