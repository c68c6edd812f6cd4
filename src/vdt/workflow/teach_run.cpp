#include "vdt/workflow/teach_run.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "vdt/core/units.hpp"
#include "vdt/program/journal.hpp"

namespace vdt::workflow {

namespace {

using J = nlohmann::ordered_json;

double tidy(double v) {
  return std::round(v * 1e6) / 1e6;
}

J vec_json(const Vector3d& v, double scale) {
  return {tidy(v.x() * scale), tidy(v.y() * scale), tidy(v.z() * scale)};
}

J events_json(const TeachSession& session) {
  J events = J::array();
  for (const TeachEvent& e : session.events()) {
    J je = {{"t", tidy(e.t)}, {"kind", e.kind}, {"objects", e.objects}, {"reason", e.reason}};
    if (!e.cause.empty())
      je["cause"] = e.cause;
    if (e.samples > 1) {
      je["samples"] = e.samples;
      je["until"] = tidy(e.t_end);
      je["duration"] = tidy(e.t_end - e.t);
    }
    events.push_back(je);
  }
  return events;
}

// The journal of a run, following its program: after each step the
// waypoints and events recorded since are appended, one flushed line each,
// so a killed session can be recovered (program/journal.hpp). When the
// program has shrunk (a live undo), the journal is written anew beside the
// old one and renamed over it (a crash leaves the one or the other whole).
// No journal when the path is empty.
class ProgramJournal {
 public:
  ProgramJournal(const Program& start, const std::string& source, const JournalOptions& options)
      : path_(options.path), remove_on_failure_(options.remove_when_done) {
    if (path_.empty())
      return;
    header_ = start;
    header_.source = source;
    header_.waypoints.clear();
    header_.events.clear();
    journal_.open(path_, header_);
    follow(start);
  }
  // A run ended by an exception removes its journal when asked to
  // (remove_when_done), so that it does not block the next run's exclusive
  // create; one closed by close() stays until the caller has saved the program.
  ~ProgramJournal() {
    if (remove_on_failure_ && !closed_ && !path_.empty())
      std::remove(path_.c_str());
  }
  ProgramJournal(const ProgramJournal&) = delete;
  ProgramJournal& operator=(const ProgramJournal&) = delete;

  // Writes what `program` has beyond the journal (or all of it, anew, when
  // it has less than the journal holds).
  void follow(const Program& program) {
    if (path_.empty() || !failure_.empty())
      return;
    guarded([&] {
      if (program.waypoints.size() < waypoints_ || program.events.size() < events_)
        rewrite(program);
      append_new(program);
    });
  }
  void close() {
    closed_ = true;
    journal_.close();
  }
  // Why a write failed (then the journal is closed as written), or empty.
  const std::string& failure() const { return failure_; }

 private:
  // Waypoints first: an event may only name a waypoint already written.
  void append_new(const Program& program) {
    for (; waypoints_ < program.waypoints.size(); ++waypoints_)
      journal_.append_waypoint(program.waypoints[waypoints_]);
    for (; events_ < program.events.size(); ++events_)
      journal_.append_event(program.events[events_]);
  }
  void rewrite(const Program& program) {
    const std::string next = path_ + ".undo";
    JournalWriter fresh;
    fresh.open(next, header_);
    fresh.remove_when_done(true);  // until it is complete and renamed
    journal_.close();
    journal_ = std::move(fresh);
    waypoints_ = events_ = 0;
    append_new(program);
    if (std::rename(next.c_str(), path_.c_str()) != 0)
      throw InputError({path_}, std::string("cannot replace the journal: ") + std::strerror(errno));
    journal_.remove_when_done(false);
  }
  // One write; a failure (a full disk) closes the journal, as written so
  // far, instead of ending the session in the middle of a step.
  template <typename Write>
  void guarded(const Write& write) {
    try {
      write();
    } catch (const InputError& e) {
      failure_ = std::string("the journal could not be written further: ") + e.what();
      remove_on_failure_ = false;  // kept as written
      journal_.remove_when_done(false);
      journal_.close();
    }
  }

  std::string path_;
  bool remove_on_failure_ = false;
  bool closed_ = false;
  Program header_;  // the journal's first line (no waypoints or events)
  JournalWriter journal_;
  size_t waypoints_ = 0, events_ = 0;  // written so far
  std::string failure_;
};

// A live run's teacher: the workspace's session, its undo (a taught segment
// taken back by replaying the history before it), the journal following
// the workspace's program.
class WorkspaceTeacher final : public LiveTeacher {
 public:
  WorkspaceTeacher(TeachWorkspace& workspace, ProgramJournal& journal)
      : workspace_(workspace), journal_(journal) {}
  void step(const hand::HandSample& sample) override {
    workspace_.step(sample);
    journal_.follow(workspace_.program());
  }
  const TeachSession& session() const override { return workspace_.session(); }
  LiveUndo undo() override {
    const EditStep* step = workspace_.undo();
    journal_.follow(workspace_.program());
    if (step == nullptr)
      return {false, "nothing to undo"};
    return {true, "undone: " + step->description};
  }

 private:
  TeachWorkspace& workspace_;
  ProgramJournal& journal_;
};

}  // namespace

TeachRun teach_from_trace(RobotModel robot, Scene scene, std::istream& in,
                          const TeachOptions& options, const TeachRunOptions& run) {
  TeachRun out;
  out.session = std::make_unique<TeachSession>(std::move(robot), std::move(scene), options);
  TeachSession& session = *out.session;
  const std::string source = "vdt teach --input " + run.trace_name;
  ProgramJournal journal(session.program(), source, {run.journal_path, run.remove_journal});
  // Steps, sample by sample.
  hand::TraceReader reader(in, run.trace_name, run.skip_bad_lines);
  size_t reported = 0;
  const auto report_skips = [&] {
    for (; reported < reader.skipped().size(); ++reported)
      if (run.warn)
        run.warn(std::string("skipped ") + reader.skipped()[reported].what());
  };
  bool failure_reported = false;
  while (auto sample = reader.next()) {
    session.step(*sample);
    journal.follow(session.program());
    report_skips();
    if (!journal.failure().empty() && !failure_reported && run.warn)
      run.warn(journal.failure() + "; teaching goes on without it");
    failure_reported = !journal.failure().empty();
    if (run.progress && session.counters().samples % kProgressSamples == 0)
      run.progress(session);
  }
  report_skips();
  if (run.warn && reader.skipped_count() > reader.skipped().size())
    run.warn("skipped " + std::to_string(reader.skipped_count() - reader.skipped().size()) +
             " more bad lines (only the first " + std::to_string(reader.skipped().size()) +
             " are shown)");
  journal.close();
  out.program = session.program();
  out.program.source = source;
  out.skipped_lines = reader.skipped_count();
  out.journal_failure = journal.failure();
  return out;
}

TeachRun teach_from_samples(RobotModel robot, Scene scene,
                            const std::vector<hand::HandSample>& samples,
                            const TeachOptions& options, const AfterStep& after_step) {
  TeachRun out;
  out.session = std::make_unique<TeachSession>(std::move(robot), std::move(scene), options);
  for (size_t i = 0; i < samples.size(); ++i) {
    out.session->step(samples[i]);
    if (after_step)
      after_step(i, *out.session);
  }
  out.program = out.session->program();
  return out;
}

TeachRun teach_live(std::unique_ptr<TeachWorkspace> workspace, hand::SampleSource& source,
                    const std::string& source_name, const JournalOptions& journal_options,
                    const LiveTeachOptions& live, const std::atomic<bool>& stop,
                    const LiveStepCallback& after_step, LiveTeachResult& live_result,
                    const LiveShowCallback& show) {
  ProgramJournal journal(workspace->program(), source_name, journal_options);
  // A journal that fails ends the session: what is taught after is unsafe.
  LiveTeachOptions options = live;
  options.should_end = [&] {
    return !journal.failure().empty() || (live.should_end && live.should_end());
  };
  WorkspaceTeacher teacher(*workspace, journal);
  live_result = run_live_teaching(teacher, source, options, stop, after_step, show);
  journal.close();
  TeachRun out;
  out.journal_failure = journal.failure();
  out.program = workspace->program();
  out.program.source = source_name;
  out.session = workspace->release_session();
  return out;
}

J live_summary_json(const TeachSession& session, const LiveTeachResult& result) {
  J summary = teach_summary_json(session, 0);
  summary["received"] = result.counts.received;
  J dropped = J::object();
  for (hand::DropReason r :
       {hand::DropReason::Malformed, hand::DropReason::Late, hand::DropReason::Duplicate,
        hand::DropReason::Oversize, hand::DropReason::Token})
    dropped[hand::drop_reason_name(r)] = result.counts.drops[r];
  summary["dropped"] = dropped;
  summary["ended"] = live_end_name(result.end);
  return summary;
}

std::string teach_failure(const TeachSession& session) {
  if (session.counters().bindings > 0)
    return "";
  char buf[160];
  const double d = session.nearest_hand_approach();
  if (std::isfinite(d))
    std::snprintf(buf, sizeof buf,
                  "the operator's hand never grasped the robot's hand (nearest approach %.1f mm)",
                  m_to_mm(d));
  else
    std::snprintf(buf, sizeof buf,
                  "the operator's hand never grasped the robot's hand (no valid sample)");
  return buf;
}

J teach_summary_json(const TeachSession& session, size_t skipped_lines) {
  const TeachCounters& c = session.counters();
  J objects = J::object();
  for (size_t i = 0; i < session.scene().objects.size(); ++i) {
    const ObjectPlacement p = placement(session.object_pose(static_cast<int>(i)));
    objects[session.scene().objects[i].name] = {{"position", vec_json(p.position, kMmPerM)},
                                                {"rpy", vec_json(p.rpy, 180.0 / kPi)}};
  }
  J problems = J::array();
  for (const Problem& p : session.problems())
    problems.push_back(problem_to_json(p));
  J goals = J::array();
  for (const GoalResult& g : session.goals())
    goals.push_back(goal_to_json(g));
  J summary = {{"samples", c.samples},
               {"waypoints", c.waypoints},
               {"grasps", c.grasps},
               {"rejected",
                {{"out_of_reach", c.out_of_reach},
                 {"joint_limit", c.joint_limit},
                 {"contact", c.contact},
                 {"gripper_blocked", c.gripper_blocked}}},
               {"objects", objects},
               {"aux_captures", c.aux_captures},
               {"dropouts", c.dropouts},
               {"skipped_lines", skipped_lines},
               {"bindings", c.bindings},
               {"events", events_json(session)},
               {"events_not_listed", session.events_dropped()},
               {"goals", goals},
               {"problems", problems}};
  if (const std::string failure = teach_failure(session); !failure.empty())
    summary["failure"] = failure;
  return summary;
}

namespace {

// "1 grasp", "2 grasps".
std::string count_of(long n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

// The refusals in words, one clause per cause: "joint limit 2 times for
// 1.50 s in all", from the events (one per streak).
std::string refusals_text(const TeachSession& session) {
  struct Tally {
    long streaks = 0;
    double seconds = 0;
  };
  std::vector<std::pair<std::string, Tally>> tallies;
  for (const TeachEvent& e : session.events()) {
    if (e.kind != "rejected" && e.kind != "contact")
      continue;
    auto it = std::find_if(tallies.begin(), tallies.end(),
                           [&](const auto& entry) { return entry.first == e.cause; });
    if (it == tallies.end()) {
      tallies.emplace_back(e.cause, Tally{});
      it = tallies.end() - 1;
    }
    ++it->second.streaks;
    it->second.seconds += e.t_end - e.t;
  }
  std::string text;
  for (auto& [cause, tally] : tallies) {
    std::string name = cause;
    std::replace(name.begin(), name.end(), '_', ' ');
    char buf[160];
    std::snprintf(buf, sizeof buf, "%s%s %s for %.2f s", text.empty() ? "" : ", ", name.c_str(),
                  count_of(tally.streaks, "time", "times").c_str(), tally.seconds);
    text += buf;
  }
  return text.empty() ? "nothing refused" : "refused: " + text;
}

}  // namespace

std::string teach_summary_line(const TeachSession& session) {
  const TeachCounters& c = session.counters();
  // What was taught.
  char head[200];
  std::snprintf(head, sizeof head, "taught %s from %s (%.2f s)",
                count_of(c.waypoints, "waypoint", "waypoints").c_str(),
                count_of(c.samples, "sample", "samples").c_str(),
                session.state().t - session.start_time());
  long releases = 0;
  for (const TeachEvent& e : session.events())
    releases += e.kind == "release";
  std::string line = std::string(head) + ", " + count_of(c.grasps, "grasp", "grasps") + ", " +
                     count_of(releases, "release", "releases") + "; " + refusals_text(session);
  if (c.rests > 0)
    line += " (" + count_of(c.rests, "sample", "samples") + " resting in contact, not refused)";
  // Always the goals met and the problems.
  const std::vector<GoalResult> goals = session.goals();
  const long met = std::count_if(goals.begin(), goals.end(), [](const auto& g) { return g.met; });
  line += "; " + (goals.empty() ? std::string("the scene has no goals")
                                : std::to_string(met) + " of " + std::to_string(goals.size()) +
                                      (goals.size() == 1 ? " goal met" : " goals met"));
  const std::vector<Problem> problems = session.problems();
  line += ", " + count_of(static_cast<long>(problems.size()), "problem", "problems");
  if (!problems.empty())
    line += ": " + problems.front().message +
            (problems.size() > 1 ? " (and " + std::to_string(problems.size() - 1) + " more)" : "");
  return line;
}

}  // namespace vdt::workflow
