// vdt teach: a direct-teaching session run headless from a hand-sensor trace,
// and the recovery of a killed session's journal.

#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>

#include "cli_util.hpp"
#include "commands.hpp"
#include "vdt/core/error.hpp"
#include "vdt/core/units.hpp"
#include "vdt/program/journal.hpp"
#include "vdt/program/program_io.hpp"
#include "vdt/workflow/teach_run.hpp"

namespace vdt::cli {

namespace {

struct TeachCliOptions {
  std::string scene, input, out, recover, journal;
  bool filter = false, skip_bad_lines = false, no_contacts = false, no_aux = false;
  bool quiet = false;
  double grip_speed_mm_s = 40;
  double dropout_hold_s = 0.5;
};

int run_recover(const TeachCliOptions& o) {
  const JournalRecovery rec = recover_journal(o.recover);
  save_program(o.out, rec.program);
  std::fprintf(stderr,
               "recovered %zu waypoints and %zu gripper events up to t = %.4f s from %s%s\n",
               rec.program.waypoints.size(), rec.program.events.size(), rec.last_time,
               o.recover.c_str(), rec.truncated_last_line ? " (a torn last line was dropped)" : "");
  print_json({{"waypoints", rec.program.waypoints.size()},
              {"events", rec.program.events.size()},
              {"last_time", rec.last_time},
              {"lines_read", rec.lines_read},
              {"truncated_last_line", rec.truncated_last_line}});
  return kExitOk;
}

int run_teach(const TeachCliOptions& o) {
  if (o.scene.empty() || o.input.empty())
    throw InputError({"", 0, "--scene/--input"},
                     "vdt teach needs --scene and --input (or --recover)");
  Scene scene = load_scene(o.scene);
  RobotModel robot = load_scene_robot(scene);
  TeachOptions options;
  options.filter = o.filter;
  options.contacts = !o.no_contacts;
  options.aux.enabled = !o.no_aux;
  options.grip_speed = mm_to_m(o.grip_speed_mm_s);
  options.dropout_hold = o.dropout_hold_s;
  for (const std::string& w : aux_line_warnings(scene, options.aux))
    std::fprintf(stderr, "warning: %s\n", w.c_str());

  std::ifstream in(o.input, std::ios::binary);
  if (!in)
    throw InputError({o.input}, "cannot open file");
  workflow::TeachRunOptions run;
  run.trace_name = o.input;
  run.skip_bad_lines = o.skip_bad_lines;
  run.journal_path = o.journal.empty() ? o.out + ".journal" : o.journal;
  run.warn = [](const std::string& w) { std::fprintf(stderr, "warning: %s\n", w.c_str()); };
  if (!o.quiet)
    run.progress = [](const TeachSession& s) {
      std::fprintf(stderr, "teach: %d samples, t = %.1f s, %d waypoints\n", s.counters().samples,
                   s.state().t, s.counters().waypoints);
    };
  const workflow::TeachRun taught =
      workflow::teach_from_trace(std::move(robot), std::move(scene), in, options, run);

  // The program, written atomically; the journal has served its purpose.
  save_program(o.out, taught.program);
  if (o.journal.empty())
    std::remove(run.journal_path.c_str());

  const nlohmann::ordered_json summary =
      workflow::teach_summary_json(*taught.session, taught.skipped_lines);
  print_json(summary);
  if (const std::string failure = workflow::teach_failure(*taught.session); !failure.empty())
    std::fprintf(stderr, "error: %s\n", failure.c_str());
  const bool failed = summary.contains("failure") || !summary["problems"].empty();
  return failed ? kExitFailed : kExitOk;
}

}  // namespace

void add_teach_commands(CLI::App& app) {
  auto o = std::make_shared<TeachCliOptions>();
  CLI::App* cmd = app.add_subcommand(
      "teach",
      "Run a direct-teaching session headless: feed a hand-sensor trace (JSON Lines,\n"
      "format vdt-hand-trace) through the teaching loop in a scene and write the taught\n"
      "program. Prints one JSON summary on stdout (samples, waypoints, grasps, rejected\n"
      "goals, final object poses in mm and deg, \"events\": rejections, contacts, grasps,\n"
      "releases and drops, and \"problems\": what `vdt verify` of the program would report,\n"
      "unmet goals included). Teaching refuses what verification refuses: a motion that\n"
      "would collide as replayed, and opening the gripper where a finger would strike\n"
      "something. Exits 1 when the program has problems or the operator's hand never\n"
      "grasped the robot's hand, 2 on bad input. While it runs, a journal OUT.journal is\n"
      "flushed per waypoint; `vdt teach --recover JOURNAL --out PROGRAM.json` turns the\n"
      "journal of a killed session back into a program.");
  cmd->add_option("--scene", o->scene, "Scene file (JSON, format vdt-scene)");
  cmd->add_option("--input", o->input, "Hand-sensor trace (JSON Lines, format vdt-hand-trace)");
  cmd->add_option("--out,-o", o->out, "Program file to write (JSON, format vdt-program)")
      ->required();
  cmd->add_option("--recover", o->recover,
                  "Recover the program from this journal instead of teaching");
  cmd->add_option("--journal", o->journal,
                  "Journal path (default: OUT.journal, removed after a successful run)");
  cmd->add_flag("--filter", o->filter,
                "Apply the One Euro filter to the palm pose (off by default so recorded traces "
                "replay exactly)");
  cmd->add_flag("--skip-bad-lines", o->skip_bad_lines,
                "Report malformed trace lines on stderr and skip them (default: stop, exit 2)");
  cmd->add_flag("--no-contacts", o->no_contacts,
                "Turn contact constraints off: the arm and held parts may pass through objects");
  cmd->add_flag("--no-aux-lines", o->no_aux, "Turn the auxiliary-line constraints off");
  cmd->add_option("--grip-speed", o->grip_speed_mm_s,
                  "Speed the fingers are shown moving at [mm/s] (GC and GO act at once)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--dropout-hold", o->dropout_hold_s,
                  "Keep the binding through a sensor dropout this long [s]")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--quiet,-q", o->quiet, "No progress on stderr");
  set_action(cmd, [o]() { return o->recover.empty() ? run_teach(*o) : run_recover(*o); });
}

}  // namespace vdt::cli
