#pragma once
/// Teaching from a hand-sensor trace, as `vdt teach`, the experiments and the
/// window's scripted runs do it: every sample through a TeachSession, the
/// journal appended per waypoint and event, and the summary with its events
/// and problems.

#include <functional>
#include <istream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "vdt/hand/trace.hpp"
#include "vdt/teach/live.hpp"
#include "vdt/teach/session.hpp"
#include "vdt/workflow/workspace.hpp"

namespace vdt::workflow {

/// Where a teaching run writes and what it reports.
struct TeachRunOptions {
  std::string trace_name;       ///< the trace's file name, for messages and the program's source
  bool skip_bad_lines = false;  ///< skip malformed trace lines (reported) instead of stopping
  std::string journal_path;     ///< append the journal here; empty: no journal
  bool remove_journal = false;  ///< remove the journal when the run fails (an exception);
                                ///< after a run the caller removes it once the program is saved
  std::function<void(const std::string&)> warn;       ///< a skipped line, ...; may be empty
  std::function<void(const TeachSession&)> progress;  ///< every kProgressSamples samples
};

/// Samples between two progress calls.
inline constexpr int kProgressSamples = 20000;

/// A finished teaching run.
struct TeachRun {
  std::unique_ptr<TeachSession> session;  ///< the session after the last sample
  Program program;                        ///< its program, with its source set
  size_t skipped_lines = 0;               ///< malformed lines skipped
  /// Why the journal stopped being written (a full disk, a file-size limit),
  /// or empty. The program is whole all the same: a live run ends at once
  /// (no sample is taught without its journal line), a run from a trace goes
  /// on without a journal (the trace is its record).
  std::string journal_failure;
};

/// Teaches from the trace read from `in` (format vdt-hand-trace). Throws
/// InputError for a malformed line (unless skipped) or a journal that cannot
/// be created; one that cannot be written further is run.warn'ed and left
/// (TeachRun::journal_failure).
TeachRun teach_from_trace(RobotModel robot, Scene scene, std::istream& in,
                          const TeachOptions& options, const TeachRunOptions& run);

/// Called after each sample with its index and the session.
using AfterStep = std::function<void(size_t, const TeachSession&)>;

/// Teaches from samples in memory (the virtual operator's).
TeachRun teach_from_samples(RobotModel robot, Scene scene,
                            const std::vector<hand::HandSample>& samples,
                            const TeachOptions& options, const AfterStep& after_step = {});

/// Where a run keeps its journal (program/journal.hpp).
struct JournalOptions {
  std::string path;               ///< empty: no journal
  bool remove_when_done = false;  ///< remove it when the run fails; else the caller does
};

/// Teaches live: every sample of `source` through `workspace` (built by the
/// caller from the scene and options, so that the source can start the palm on
/// the robot's hand) until `stop` or a limit of `live` (teach/live.hpp), with
/// the journal appended per waypoint and event. The page's "undo" is the
/// workspace's (TeachWorkspace::undo: the last taught segment taken back);
/// the journal is then written anew. The program's source is `source_name`.
/// `live_result` receives how it ended. `show` draws the session on the
/// source's page (run_live_teaching).
TeachRun teach_live(std::unique_ptr<TeachWorkspace> workspace, hand::SampleSource& source,
                    const std::string& source_name, const JournalOptions& journal,
                    const LiveTeachOptions& live, const std::atomic<bool>& stop,
                    const LiveStepCallback& after_step, LiveTeachResult& live_result,
                    const LiveShowCallback& show = {});

/// `vdt teach --live`'s summary: teach_summary_json's fields, then "received",
/// "dropped" (malformed, late, duplicate, oversize, token) and "ended".
nlohmann::ordered_json live_summary_json(const TeachSession& session,
                                         const LiveTeachResult& result);

/// Why the run failed as a teaching, or empty: "the operator's hand never
/// grasped the robot's hand (nearest approach N mm)" when it never bound.
std::string teach_failure(const TeachSession& session);

/// `vdt teach`'s summary: samples, waypoints, grasps, rejected goals, final
/// object poses (mm, deg), aux captures, dropouts, skipped lines, then
/// "events" (at most the session's cap, "events_not_listed" the rest; a
/// streak with its "samples", "until" and "duration" [s]), "goals" and
/// "problems" in `vdt verify`'s schema.
nlohmann::ordered_json teach_summary_json(const TeachSession& session, size_t skipped_lines);

/// `vdt teach`'s line on stderr, in words: what was taught, the refusals
/// (one per streak, with their time), and always the goals met and the
/// problems: "... 2 of 2 goals met, 0 problems" / "... 1 of 2 goals met, 1
/// problem: goal not met: ...".
std::string teach_summary_line(const TeachSession& session);

}  // namespace vdt::workflow
