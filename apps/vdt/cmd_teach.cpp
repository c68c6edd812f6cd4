// vdt teach: a direct-teaching session run headless from a hand-sensor trace
// or live from a device (--live), and the recovery of a killed session's journal.

#include <atomic>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <vector>

#include "cli_util.hpp"
#include "commands.hpp"
#include "vdt/core/error.hpp"
#include "vdt/core/file_rules.hpp"
#include "vdt/core/units.hpp"
#include "vdt/hand/sample_source.hpp"
#include "vdt/program/journal.hpp"
#include "vdt/program/program_io.hpp"
#include "vdt/viz/page_messages.hpp"
#include "vdt/workflow/teach_run.hpp"
#include "vdt/world/scene.hpp"

namespace vdt::cli {

namespace {

struct TeachCliOptions {
  std::string scene, input, out, recover, journal;
  std::string live, save_trace;
  std::vector<std::string> tls;  // certificate and key (PEM) for --live browser
  std::string replay_dir;
  bool filter = false, skip_bad_lines = false, no_contacts = false, no_aux = false;
  bool quiet = false, allow_remote = false;
  double duration_s = 0, idle_timeout_s = 0;
  double grip_speed_mm_s = 0;  // 0: the robot's
  double dropout_hold_s = 0.5;
  std::string grip = "10,6,3";  // GP s, r, t
};

// "S,R,T" of --grip as the drive unit's GP takes them: starting and retained
// force levels 0..15 and the starting time 0..99 in 0.1 s.
GripForce parse_grip_option(const std::string& text) {
  const InputLocation at{"", 0, "--grip"};
  int v[3] = {0, 0, 0};
  const int limits[3] = {kMaxGripLevel, kMaxGripLevel, 99};
  size_t pos = 0;
  for (int k = 0; k < 3; ++k) {
    const size_t end = k < 2 ? text.find(',', pos) : text.size();
    const std::string part = end == std::string::npos ? "" : text.substr(pos, end - pos);
    if (part.empty() || part.size() > 2 ||
        part.find_first_not_of("0123456789") != std::string::npos || std::stoi(part) > limits[k])
      throw InputError(at, "\"" + text + "\" is not GP's S,R,T (force levels 0..15, time 0..99 " +
                               "in 0.1 s), e.g. 10,6,3");
    v[k] = std::stoi(part);
    pos = end + 1;
  }
  return {v[0], v[1], v[2] / 10.0};  // GP's t in tenths of a second
}

int run_recover(const TeachCliOptions& o) {
  const JournalRecovery rec = recover_journal(o.recover);
  // The embedded scene must be one a program may carry (scene.hpp's checks).
  if (rec.program.scene.is_object())
    parse_scene(rec.program.scene, o.recover);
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

// The scene, its robot and the teaching options of the command line.
struct SessionSetup {
  Scene scene;
  RobotModel robot;
  TeachOptions options;
};

SessionSetup session_setup(const TeachCliOptions& o) {
  Scene scene = load_scene(o.scene);
  RobotModel robot = load_scene_robot(scene);
  TeachOptions options;
  options.filter = o.filter;
  options.contacts = !o.no_contacts;
  options.aux.enabled = !o.no_aux;
  options.grip_speed = mm_to_m(o.grip_speed_mm_s);  // 0: the robot's
  options.dropout_hold = o.dropout_hold_s;
  options.grip = parse_grip_option(o.grip);
  for (const std::string& w : aux_line_warnings(scene, options.aux))
    std::fprintf(stderr, "warning: %s\n", w.c_str());
  return {std::move(scene), std::move(robot), options};
}

std::string journal_path(const TeachCliOptions& o) {
  return o.journal.empty() ? o.out + ".journal" : o.journal;
}

// Writes the program atomically, then removes the default journal (it has
// served its purpose), prints the summary; exit 1 when the program has problems.
int finish_teaching(const TeachCliOptions& o, const workflow::TeachRun& taught,
                    const nlohmann::ordered_json& summary) {
  save_program(o.out, taught.program);
  if (o.journal.empty())
    std::remove(journal_path(o).c_str());
  print_json(summary);
  // One line in words, always with the goals met and the problems.
  std::fprintf(stderr, "teach: %s\n", workflow::teach_summary_line(*taught.session).c_str());
  if (const std::string failure = workflow::teach_failure(*taught.session); !failure.empty())
    std::fprintf(stderr, "error: %s\n", failure.c_str());
  const bool failed = summary.contains("failure") || !summary["problems"].empty();
  return failed ? kExitFailed : kExitOk;
}

int run_teach(const TeachCliOptions& o) {
  if (o.duration_s > 0 || o.idle_timeout_s > 0 || !o.save_trace.empty() || o.allow_remote ||
      !o.tls.empty() || !o.replay_dir.empty())
    throw InputError({"", 0, "--live"},
                     "--duration, --idle-timeout, --save-trace, --allow-remote, --tls and "
                     "--replay-dir need --live");
  if (o.scene.empty() || o.input.empty())
    throw InputError({"", 0, "--scene/--input"},
                     "vdt teach needs --scene and --input (or --live, or --recover)");
  SessionSetup setup = session_setup(o);
  InputFileStream in(o.input);
  workflow::TeachRunOptions run;
  run.trace_name = o.input;
  run.skip_bad_lines = o.skip_bad_lines;
  run.journal_path = journal_path(o);
  run.remove_journal = o.journal.empty();
  run.warn = [](const std::string& w) { std::fprintf(stderr, "warning: %s\n", w.c_str()); };
  if (!o.quiet)
    run.progress = [](const TeachSession& s) {
      std::fprintf(stderr, "teach: %d samples, t = %.1f s, %d waypoints\n", s.counters().samples,
                   s.state().t, s.counters().waypoints);
    };
  const workflow::TeachRun taught = workflow::teach_from_trace(
      std::move(setup.robot), std::move(setup.scene), in, setup.options, run);
  return finish_teaching(o, taught,
                         workflow::teach_summary_json(*taught.session, taught.skipped_lines));
}

int run_teach_live(const TeachCliOptions& o) {
  if (o.scene.empty() || !o.input.empty())
    throw InputError({"", 0, "--live"}, "vdt teach --live needs --scene and no --input");
  SessionSetup setup = session_setup(o);
  // A workspace keeps the history, so that the page's undo can take back a step.
  auto workspace = std::make_unique<workflow::TeachWorkspace>(
      std::move(setup.scene), std::move(setup.robot), setup.options);

  // The source; a remote listener gets a fresh token, shown on stderr only.
  hand::SourceOptions source_options;
  source_options.allow_remote = o.allow_remote;
  if (o.allow_remote)
    source_options.token = hand::make_session_token();
  source_options.X_WP_start = palm_on_robot_hand(workspace->session());
  if (!o.tls.empty()) {
    source_options.tls_cert = o.tls[0];
    source_options.tls_key = o.tls[1];
  }
  source_options.replay_dir = o.replay_dir;
  std::unique_ptr<hand::SampleSource> source = hand::open_sample_source(o.live, source_options);
  std::optional<hand::TraceRecorder> recorder;
  if (!o.save_trace.empty())
    recorder.emplace(o.save_trace, hand::TraceHeader{source->describe(), o.scene});
  if (!source_options.token.empty())
    std::fprintf(stderr, "teach: token %s\n", source_options.token.c_str());
  std::fprintf(stderr, "teach: live from %s\n", source->describe().c_str());
  std::fflush(stderr);

  // The same step per sample as from a file, until a signal or a limit.
  LiveTeachOptions live;
  live.duration = o.duration_s;
  live.idle_timeout = o.idle_timeout_s;
  const std::atomic<bool>& stop = stop_on_signals();
  LiveTeachResult result;
  // A page (the browser) is shown the cell from vdt's own draw lists.
  std::optional<viz::PagePublisher> publisher;
  if (hand::PageLink* page = source->page())
    publisher.emplace(*page, workspace->session());
  const workflow::TeachRun taught = workflow::teach_live(
      std::move(workspace), *source, "vdt teach --live " + o.live,
      {journal_path(o), o.journal.empty()}, live, stop,
      [&](const hand::LiveSample& s, hand::LiveClock::time_point) {
        if (recorder)
          recorder->record(s);
      },
      result, [&](const TeachSession& shown, bool recording) {
        if (publisher)
          publisher->publish(shown, recording);
      });
  if (recorder)
    recorder->finish();
  if (!taught.journal_failure.empty())
    std::fprintf(stderr, "warning: %s; the session ended there, its program is kept\n",
                 taught.journal_failure.c_str());
  if (!o.quiet)
    std::fprintf(stderr, "teach: ended (%s) after %.1f s\n", live_end_name(result.end),
                 result.wall_time);
  return finish_teaching(o, taught, workflow::live_summary_json(*taught.session, result));
}

// The options of teaching live from a device (--live and what goes with it).
void add_live_options(CLI::App& cmd, TeachCliOptions& o) {
  cmd.add_option("--live", o.live,
                  "Teach live from a device instead of --input: udp://HOST:PORT (listen for\n"
                  "vdt-hand-stream datagrams), trace:FILE[?rate=R] (a trace paced in real time),\n"
                  "spacemouse[?translation=MM_S&rotation=DEG_S] or\n"
                  "browser[:[HOST:]PORT][?scale=S&offset=X,Y,Z&distance=MM] (serve the webcam /\n"
                  "headset hand-tracking page, default 127.0.0.1:8765; its URL with the token is\n"
                  "printed on stderr as {\"url\": ...}; refused requests count as \"token\" drops;\n"
                  "the page draws the cell and its save button ends the session, \"ended\": \"saved\")\n"
                  "(docs/hand.md). SIGINT or\n"
                  "SIGTERM, --duration or --idle-timeout end it and write the program; the\n"
                  "summary adds \"received\", \"dropped\" (by reason) and \"ended\"");
  cmd.add_option("--duration", o.duration_s, "With --live: end after this many seconds")
      ->check(CLI::NonNegativeNumber);
  cmd.add_option("--idle-timeout", o.idle_timeout_s,
                  "With --live: end when no sample (nor, from the browser page, any message) came "
                  "for this many seconds (counted from the start while none has come)")
      ->check(CLI::NonNegativeNumber);
  cmd.add_option("--save-trace", o.save_trace,
                  "With --live: record the samples used as a trace file (teach it again with "
                  "--input for the same program); it grows as FILE.partial, and a FILE.partial "
                  "left by a killed session is kept (the run refuses)");
  cmd.add_flag("--allow-remote", o.allow_remote,
                "With --live udp:// or browser: allow a non-loopback address; only samples (or "
                "page requests) carrying the token printed on stderr are then used");
  cmd.add_option("--tls", o.tls,
                  "With --live browser: serve the page over https (and its WebSocket over wss) "
                  "with this certificate and key (PEM files), for a headset on the same "
                  "network; docs/hand.md shows how to make a self-signed pair with openssl")
      ->expected(2)
      ->type_name("CERT KEY");
  cmd.add_option("--replay-dir", o.replay_dir,
                  "With --live browser: the folder of recorded landmark files the page may play "
                  "(URL option &replay=NAME)");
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
      "releases and drops, \"goals\" met or not and \"problems\": what `vdt verify` of the\n"
      "program would report, unmet goals included) and one line in words on stderr (the goals\n"
      "met and the number of problems). Contacts while the hand is still and the robot stays\n"
      "(a held part resting on its support) are rests, not rejections. Teaching refuses what "
      "verification refuses: a motion that\n"
      "would collide as replayed, and opening the gripper where a finger would strike\n"
      "something. Exits 1 when the program has problems or the operator's hand never\n"
      "grasped the robot's hand, 2 on bad input. While it runs, a journal OUT.journal (a\n"
      "new file: an existing one is an error) is flushed per waypoint; `vdt teach --recover "
      "JOURNAL --out PROGRAM.json` turns the\n"
      "journal of a killed session back into a program. With --live URI the samples come\n"
      "from a device instead (a UDP stream, a paced trace or a SpaceMouse) through the same\n"
      "teaching step, until SIGINT / SIGTERM, --duration or --idle-timeout.");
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
                  "Speed the fingers are shown moving at [mm/s] (GC and GO act at once;\n"
                  "default: the robot description's gripper speed)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--grip", o->grip,
                  "The hand's force as the drive unit's GP S,R,T: starting force S for T x 0.1 s,\n"
                  "then retained force R (levels 0..15, 0.78 N a jaw each), recorded on each close")
      ->capture_default_str();
  cmd->add_option("--dropout-hold", o->dropout_hold_s,
                  "Keep the binding through a sensor dropout this long [s]")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--quiet,-q", o->quiet, "No progress on stderr");
  add_live_options(*cmd, *o);
  set_action(cmd, [o]() {
    if (!o->recover.empty())
      return run_recover(*o);
    return o->live.empty() ? run_teach(*o) : run_teach_live(*o);
  });
}

}  // namespace vdt::cli
