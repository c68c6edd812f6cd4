// vdt teach: a direct-teaching session run headless from a hand-sensor trace
// or live from a device (--live), and the recovery of a killed session's journal.

#include <signal.h>

#include <atomic>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>

#include "cli_util.hpp"
#include "commands.hpp"
#include "vdt/core/error.hpp"
#include "vdt/core/units.hpp"
#include "vdt/hand/sample_source.hpp"
#include "vdt/hand/trace.hpp"
#include "vdt/program/journal.hpp"
#include "vdt/program/program_io.hpp"
#include "vdt/teach/live.hpp"
#include "vdt/teach/session.hpp"

namespace vdt::cli {

namespace {

struct TeachCliOptions {
  std::string scene, input, out, recover, journal;
  std::string live, save_trace;
  bool filter = false, skip_bad_lines = false, no_contacts = false, no_aux = false;
  bool quiet = false, allow_remote = false;
  double duration_s = 0, idle_timeout_s = 0;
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

// The session from the scene and the teaching options.
std::unique_ptr<TeachSession> make_session(const TeachCliOptions& o) {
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
  return std::make_unique<TeachSession>(std::move(robot), std::move(scene), options);
}

// The journal: flushed per waypoint, so a killed session can be recovered.
class SessionJournal {
 public:
  SessionJournal(TeachSession& session, const TeachCliOptions& o, std::string source)
      : source_(std::move(source)),
        path_(o.journal.empty() ? o.out + ".journal" : o.journal),
        remove_(o.journal.empty()) {
    Program header = session.program();
    header.source = source_;
    journal_.open(path_, header);
    session.on_waypoint = [this](const Waypoint& w) { journal_.append_waypoint(w); };
    session.on_event = [this](const GripperEvent& e) { journal_.append_event(e); };
  }
  // The program, written atomically; the journal has served its purpose.
  void finish(const TeachSession& session, const std::string& out) {
    Program program = session.program();
    program.source = source_;
    save_program(out, program);
    journal_.close();
    if (remove_)
      std::remove(path_.c_str());
  }

 private:
  std::string source_, path_;
  bool remove_;
  JournalWriter journal_;
};

// `vdt teach`'s summary of a finished session.
nlohmann::ordered_json teach_summary(const TeachSession& session, size_t skipped_lines) {
  const TeachCounters& c = session.counters();
  nlohmann::ordered_json objects = nlohmann::ordered_json::object();
  for (size_t i = 0; i < session.scene().objects.size(); ++i) {
    const ObjectPlacement p = placement(session.object_pose(static_cast<int>(i)));
    objects[session.scene().objects[i].name] = {{"position", vec_json(p.position, kMmPerM)},
                                                {"rpy", vec_json(p.rpy, 180.0 / kPi)}};
  }
  return {
      {"samples", c.samples},
      {"waypoints", c.waypoints},
      {"grasps", c.grasps},
      {"rejected",
       {{"out_of_reach", c.out_of_reach}, {"joint_limit", c.joint_limit}, {"contact", c.contact}}},
      {"objects", objects},
      {"aux_captures", c.aux_captures},
      {"dropouts", c.dropouts},
      {"skipped_lines", skipped_lines}};
}

int run_teach(const TeachCliOptions& o) {
  if (o.duration_s > 0 || o.idle_timeout_s > 0 || !o.save_trace.empty() || o.allow_remote)
    throw InputError({"", 0, "--live"},
                     "--duration, --idle-timeout, --save-trace and --allow-remote need --live");
  if (o.scene.empty() || o.input.empty())
    throw InputError({"", 0, "--scene/--input"},
                     "vdt teach needs --scene and --input (or --live, or --recover)");
  std::unique_ptr<TeachSession> session = make_session(o);
  SessionJournal journal(*session, o, "vdt teach --input " + o.input);

  // Steps, sample by sample, with progress on stderr for long traces.
  std::ifstream in(o.input, std::ios::binary);
  if (!in)
    throw InputError({o.input}, "cannot open file");
  hand::TraceReader reader(in, o.input, o.skip_bad_lines);
  size_t reported_skips = 0;
  while (auto sample = reader.next()) {
    session->step(*sample);
    for (; reported_skips < reader.skipped().size(); ++reported_skips)
      std::fprintf(stderr, "warning: skipped %s\n", reader.skipped()[reported_skips].what());
    if (!o.quiet && session->counters().samples % 20000 == 0)
      std::fprintf(stderr, "teach: %d samples, t = %.1f s, %d waypoints\n",
                   session->counters().samples, sample->t, session->counters().waypoints);
  }
  for (; reported_skips < reader.skipped().size(); ++reported_skips)
    std::fprintf(stderr, "warning: skipped %s\n", reader.skipped()[reported_skips].what());

  journal.finish(*session, o.out);
  print_json(teach_summary(*session, reader.skipped().size()));
  return kExitOk;
}

// Set by SIGINT / SIGTERM during a live session.
std::atomic<bool> g_stop_live{false};
extern "C" void on_stop_signal(int) {
  g_stop_live.store(true);
}

// SIGINT and SIGTERM end the live loop instead of the process, while alive.
class StopSignals {
 public:
  StopSignals() {
    struct sigaction action {};
    action.sa_handler = on_stop_signal;
    sigemptyset(&action.sa_mask);
    ::sigaction(SIGINT, &action, &old_int_);
    ::sigaction(SIGTERM, &action, &old_term_);
  }
  ~StopSignals() {
    ::sigaction(SIGINT, &old_int_, nullptr);
    ::sigaction(SIGTERM, &old_term_, nullptr);
  }

 private:
  struct sigaction old_int_ {
  }, old_term_{};
};

int run_teach_live(const TeachCliOptions& o) {
  if (o.scene.empty() || !o.input.empty())
    throw InputError({"", 0, "--live"}, "vdt teach --live needs --scene and no --input");
  std::unique_ptr<TeachSession> session = make_session(o);

  // The source; a remote listener gets a fresh token, shown on stderr only.
  hand::SourceOptions source_options;
  source_options.allow_remote = o.allow_remote;
  if (o.allow_remote)
    source_options.token = hand::make_session_token();
  source_options.X_WP_start = palm_on_robot_hand(*session);
  std::unique_ptr<hand::SampleSource> source = hand::open_sample_source(o.live, source_options);
  std::optional<hand::TraceRecorder> recorder;
  if (!o.save_trace.empty())
    recorder.emplace(o.save_trace, hand::TraceHeader{source->describe(), o.scene});
  SessionJournal journal(*session, o, "vdt teach --live " + o.live);
  if (!source_options.token.empty())
    std::fprintf(stderr, "teach: token %s\n", source_options.token.c_str());
  std::fprintf(stderr, "teach: live from %s\n", source->describe().c_str());
  std::fflush(stderr);

  // The same step per sample as from a file, until a signal or a limit.
  LiveTeachOptions live;
  live.duration = o.duration_s;
  live.idle_timeout = o.idle_timeout_s;
  g_stop_live.store(false);
  const StopSignals signals;
  const LiveTeachResult result =
      run_live_teaching(*session, *source, live, g_stop_live,
                        [&](const hand::LiveSample& s, hand::LiveClock::time_point) {
                          if (recorder)
                            recorder->record(s);
                        });

  journal.finish(*session, o.out);
  if (recorder)
    recorder->finish();
  if (!o.quiet)
    std::fprintf(stderr, "teach: ended (%s) after %.1f s\n", live_end_name(result.end),
                 result.wall_time);
  nlohmann::ordered_json summary = teach_summary(*session, 0);
  summary["received"] = result.counts.received;
  nlohmann::ordered_json dropped = nlohmann::ordered_json::object();
  for (hand::DropReason r :
       {hand::DropReason::Malformed, hand::DropReason::Late, hand::DropReason::Duplicate,
        hand::DropReason::Oversize, hand::DropReason::Token})
    dropped[hand::drop_reason_name(r)] = result.counts.drops[r];
  summary["dropped"] = dropped;
  summary["ended"] = live_end_name(result.end);
  print_json(summary);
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
      "goals, final object poses in mm and deg). While it runs, a journal OUT.journal is\n"
      "flushed per waypoint; `vdt teach --recover JOURNAL --out PROGRAM.json` turns the\n"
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
  cmd->add_option("--grip-speed", o->grip_speed_mm_s, "Gripper closing speed [mm/s]")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--dropout-hold", o->dropout_hold_s,
                  "Keep the binding through a sensor dropout this long [s]")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--quiet,-q", o->quiet, "No progress on stderr");
  cmd->add_option("--live", o->live,
                  "Teach live from a device instead of --input: udp://HOST:PORT (listen for\n"
                  "vdt-hand-stream datagrams), trace:FILE[?rate=R] (a trace paced in real time)\n"
                  "or spacemouse[?translation=MM_S&rotation=DEG_S] (docs/hand.md). SIGINT or\n"
                  "SIGTERM, --duration or --idle-timeout end it and write the program; the\n"
                  "summary adds \"received\", \"dropped\" (by reason) and \"ended\"");
  cmd->add_option("--duration", o->duration_s, "With --live: end after this many seconds")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--idle-timeout", o->idle_timeout_s,
                  "With --live: end when no sample came for this many seconds (counted from the "
                  "start while none has come)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--save-trace", o->save_trace,
                  "With --live: record the samples used as a trace file (teach it again with "
                  "--input for the same program)");
  cmd->add_flag("--allow-remote", o->allow_remote,
                "With --live udp://: allow a non-loopback address; only samples carrying the "
                "token printed on stderr are then used");
  set_action(cmd, [o]() {
    if (!o->recover.empty())
      return run_recover(*o);
    return o->live.empty() ? run_teach(*o) : run_teach_live(*o);
  });
}

}  // namespace vdt::cli
