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
#include "vdt/hand/trace.hpp"
#include "vdt/program/journal.hpp"
#include "vdt/program/program_io.hpp"
#include "vdt/teach/session.hpp"

namespace vdt::cli {

namespace {

struct TeachCliOptions {
  std::string scene, input, out, recover, journal;
  bool filter = false, skip_bad_lines = false, no_contacts = false, no_aux = false;
  bool quiet = false;
  double grip_speed_mm_s = 40;
  double dropout_hold_s = 0.5;
};

nlohmann::ordered_json vec_json(const Vector3d& v, double scale) {
  return {tidy(v.x() * scale), tidy(v.y() * scale), tidy(v.z() * scale)};
}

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
  TeachSession session(std::move(robot), std::move(scene), options);

  // The journal: flushed per waypoint, so a killed session can be recovered.
  Program header = session.program();
  header.source = "vdt teach --input " + o.input;
  const std::string journal_path = o.journal.empty() ? o.out + ".journal" : o.journal;
  JournalWriter journal;
  journal.open(journal_path, header);
  journal.remove_when_done(o.journal.empty());
  session.on_waypoint = [&](const Waypoint& w) { journal.append_waypoint(w); };
  session.on_event = [&](const GripperEvent& e) { journal.append_event(e); };

  // Steps, sample by sample, with progress on stderr for long traces.
  std::ifstream in(o.input, std::ios::binary);
  if (!in)
    throw InputError({o.input}, "cannot open file");
  hand::TraceReader reader(in, o.input, o.skip_bad_lines);
  size_t reported_skips = 0;
  while (auto sample = reader.next()) {
    session.step(*sample);
    for (; reported_skips < reader.skipped().size(); ++reported_skips)
      std::fprintf(stderr, "warning: skipped %s\n", reader.skipped()[reported_skips].what());
    if (!o.quiet && session.counters().samples % 20000 == 0)
      std::fprintf(stderr, "teach: %d samples, t = %.1f s, %d waypoints\n",
                   session.counters().samples, sample->t, session.counters().waypoints);
  }
  for (; reported_skips < reader.skipped().size(); ++reported_skips)
    std::fprintf(stderr, "warning: skipped %s\n", reader.skipped()[reported_skips].what());

  // The program, written atomically; the journal has served its purpose.
  Program program = session.program();
  program.source = header.source;
  save_program(o.out, program);
  journal.close();

  const TeachCounters& c = session.counters();
  nlohmann::ordered_json objects = nlohmann::ordered_json::object();
  for (size_t i = 0; i < session.scene().objects.size(); ++i) {
    const ObjectPlacement p = placement(session.object_pose(static_cast<int>(i)));
    objects[session.scene().objects[i].name] = {{"position", vec_json(p.position, kMmPerM)},
                                                {"rpy", vec_json(p.rpy, 180.0 / kPi)}};
  }
  print_json(
      {{"samples", c.samples},
       {"waypoints", c.waypoints},
       {"grasps", c.grasps},
       {"rejected",
        {{"out_of_reach", c.out_of_reach}, {"joint_limit", c.joint_limit}, {"contact", c.contact}}},
       {"objects", objects},
       {"aux_captures", c.aux_captures},
       {"dropouts", c.dropouts},
       {"skipped_lines", reader.skipped().size()}});
  return kExitOk;
}

}  // namespace

void add_teach_commands(CLI::App& app) {
  auto o = std::make_shared<TeachCliOptions>();
  CLI::App* cmd = app.add_subcommand(
      "teach",
      "Run a direct-teaching session headless: feed a hand-sensor trace (JSON Lines,\n"
      "format vdt-hand-trace) through the teaching loop in a scene and write the taught\n"
      "program. Prints one JSON summary on stdout (samples, waypoints, grasps, rejected\n"
      "goals, final object poses in mm and deg). While it runs, a journal OUT.journal (a new\n"
      "file: an existing one is an error) is flushed per waypoint; `vdt teach --recover\n"
      "JOURNAL --out PROGRAM.json` turns the journal of a killed session back into a program.");
  cmd->add_option("--scene", o->scene, "Scene file (JSON, format vdt-scene)");
  cmd->add_option("--input", o->input, "Hand-sensor trace (JSON Lines, format vdt-hand-trace)");
  cmd->add_option("--out,-o", o->out, "Program file to write (JSON, format vdt-program)")
      ->required();
  cmd->add_option("--recover", o->recover,
                  "Recover the program from this journal instead of teaching");
  cmd->add_option("--journal", o->journal,
                  "Journal path (default: OUT.journal, removed when the run ends, kept only "
                  "when the process is killed); the file must not exist yet");
  cmd->add_flag("--filter", o->filter,
                "Apply the One Euro filter to the palm pose (off by default so recorded traces "
                "replay exactly)");
  cmd->add_flag("--skip-bad-lines", o->skip_bad_lines,
                "Report malformed trace lines on stderr and skip them (default: stop, exit 2)");
  cmd->add_flag("--no-contacts", o->no_contacts,
                "Turn contact constraints off: the arm and held parts may pass through objects");
  cmd->add_flag("--no-aux-lines", o->no_aux, "Turn the auxiliary-line constraints off");
  cmd->add_option("--grip-speed", o->grip_speed_mm_s, "Gripper closing speed [mm/s]")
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
