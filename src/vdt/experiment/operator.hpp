#pragma once
/// The virtual operator: writes the hand-sensor trace a person would produce
/// while teaching a scene's task by direct teaching (paper section 4). It
/// works out the palm poses from the task, moves between them with
/// minimum-jerk reaches (Flash & Hogan 1985) timed by a Fitts-like law, works
/// the glove (grasp the robot's hand, keep it closed) and the gripper keys,
/// and adds a seeded noise model: tracker noise, hand tremor and an error of
/// visual judgement per placement. docs/experiments.md describes the model.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "vdt/hand/trace.hpp"
#include "vdt/teach/session.hpp"
#include "vdt/world/scene.hpp"

namespace vdt::experiment {

/// Settings of the virtual operator. Lengths in the names' units at this
/// boundary (mm, deg), since they are the CLI's options one for one.
struct OperatorOptions {
  uint64_t seed = 1;                ///< seeds every random draw (same seed: same trace)
  double rate_hz = 120;             ///< sample rate of the trace [Hz]
  double tracker_noise_mm = 0.8;    ///< white tracker noise, RMS per axis, per sample [mm]
  double tracker_noise_deg = 0.15;  ///< white tracker noise of the orientation, RMS per axis [deg]
  double tremor_mm = 0.3;           ///< physiological tremor (8-12 Hz), RMS per axis [mm]
  double tremor_low_hz = 8;         ///< tremor band, lower edge [Hz]
  double tremor_high_hz = 12;       ///< tremor band, upper edge [Hz]
  double judgement_mm = 2.0;  ///< visual judgement: RMS of the horizontal offset per placement [mm]
  /// Stopping short: a part pushed towards faces it must touch is aimed this
  /// far before them, along each face's normal (a person stopping short of a
  /// collision; an assumption, docs/experiments.md) [mm].
  double stop_short_mm = 0.0;
  bool aim_past_contacts = true;  ///< push a part this far past faces it must touch (experiment 2)
  double aim_past_mm = 5.0;       ///< how far past the faces [mm]
  /// A shaft over a hole: the operator looks at the display this long between
  /// corrections (visual feedback at a human rate) [s].
  double look_s = 0.25;
  double insert_time_limit_s = 30;  ///< gives up inserting after this long over the hole [s]
  double grip_speed_mm_s = 0;  ///< the gripper's speed the operator waits for [mm/s]; 0: the robot's
  double fitts_a_s = 0.30;          ///< Fitts' law intercept [s]
  double fitts_b_s = 0.20;          ///< Fitts' law slope [s per bit]
  /// The teaching session whose display the operator watches while it inserts
  /// a shaft (fed the trace as it is written): what it sees, the auxiliary
  /// lines included, is what this session shows.
  TeachOptions display = watched_display();

  /// The display's default: teaching with the One Euro filter, as the experiments teach.
  static TeachOptions watched_display() {
    TeachOptions t;
    t.filter = true;
    return t;
  }
};

/// Minimum-jerk position profile s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5 for
/// tau in [0, 1] (clamped): s(0) = 0, s(1) = 1, zero velocity and acceleration
/// at both ends (Flash & Hogan 1985).
double minimum_jerk(double tau);

/// Duration [s] of a reach over `distance` [m] to a target of width `width`
/// [m] by Fitts' law: a + b log2(1 + distance / width).
double reach_duration(double distance, double width, const OperatorOptions& options);

/// One sample of the operator's noiseless plan (what the hand is meant to do).
struct PlannedSample {
  double t = 0;                              ///< [s]
  Isometry3d X_WP = Isometry3d::Identity();  ///< intended palm pose [m]
  double flex = 0;                           ///< intended bend of every finger [0, 1]
  bool grip_close = false;
  bool grip_open = false;
};

/// What the operator did, besides the trace.
struct OperatorPlan {
  std::string task;  ///< the goals' type ("on_top_of", "touching", "inside", "at"), or "cell"
  std::vector<PlannedSample> plan;           ///< the noiseless plan, one per trace sample
  std::vector<hand::HandSample> trace;       ///< the plan plus tracker noise and tremor
  Isometry3d X_PT = Isometry3d::Identity();  ///< tool in palm the operator assumes
  /// The judgement offsets drawn, one per grasp or placement, in order [m] (x, y in W).
  std::vector<Eigen::Vector2d> judgement_offsets;
  std::vector<double> pitches;       ///< tool pitch chosen for each pick [rad]
  std::vector<double> grip_heights;  ///< TCP above the part's bottom at each pick [m]
  /// Per pick: what the fingers, opened fully at the release (the RV-M1's
  /// hand has only GO, which opens fully), would have struck with a grip
  /// tried before the chosen one (lower or steeper); empty when the first
  /// grip tried was free. The grip is raised or tilted instead of the
  /// gripper opening part-way.
  std::vector<std::string> opening_blocked_by;
  /// An "inside" task: lowering attempts, the time from first arriving over
  /// the hole to letting go [s], and whether the display showed the shaft in.
  int insert_attempts = 0;
  double insert_time_s = 0;
  bool insert_seen_in = false;
  /// Trace samples half way through each push of a part against the faces
  /// it must touch ("touching": the part being adjusted), for the storyboard.
  std::vector<int> adjust_samples;
};

/// Plans the scene's task, any number of goals of any type, done in an
/// order that keeps the later ones possible (a part's support, hole or
/// walls put in place before it; a part not put down over the place another
/// part goes into), and acts it out. Throws InputError naming the scene
/// when it has no goals, goals it cannot plan, or a task out of the arm's
/// reach.
OperatorPlan plan_operator(const Scene& scene, const RobotModel& robot,
                           const OperatorOptions& options);

/// A trial's plan, or why the operator could not plan it.
struct PlanOutcome {
  std::optional<OperatorPlan> plan;  ///< empty when the trial could not be planned
  std::string not_planned;           ///< then why not: plan_operator's message
};

/// plan_operator for one trial of many: a task the operator cannot plan at
/// this seed (its judgement offsets put a part out of reach, no free way)
/// is the returned outcome `not_planned`, so a run of trials goes on and
/// counts it. Bad options still throw InputError.
PlanOutcome try_plan_operator(const Scene& scene, const RobotModel& robot,
                              const OperatorOptions& options);

/// The trace only: plan_operator(...).trace.
std::vector<hand::HandSample> operate(const Scene& scene, const RobotModel& robot,
                                      const OperatorOptions& options);

/// The header "source" naming the operator and its settings, e.g.
/// "vdt operator seed 7 (tracker 0.8 mm 0.15 deg, tremor 0.3 mm, judgement 2 mm)".
std::string operator_source(const OperatorOptions& options);

}  // namespace vdt::experiment
