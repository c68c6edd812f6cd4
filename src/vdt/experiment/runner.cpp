#include "vdt/experiment/runner.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <optional>
#include <sstream>

#include "vdt/core/atomic_file.hpp"
#include "vdt/core/data_path.hpp"
#include "vdt/core/units.hpp"
#include "vdt/experiment/storyboard.hpp"
#include "vdt/experiment/sweep.hpp"
#include "vdt/experiment/trial.hpp"
#include "vdt/movemaster/export.hpp"
#include "vdt/physics/physics.hpp"
#include "vdt/program/program_io.hpp"
#include "vdt/robot/kinematics.hpp"
#include "vdt/workflow/pipeline.hpp"
#include "vdt/workflow/verify_task.hpp"

namespace vdt::experiment {

namespace fs = std::filesystem;
using J = nlohmann::ordered_json;
using namespace internal;

namespace {

// The paper's figures (section 4.2): mean gaps by eye to object4 and object5.
constexpr double kPaperGapObject4Mm = 3.2;
constexpr double kPaperGapObject5Mm = 2.1;
// An insertion counts when the physical replay puts the cylinder's bottom
// this close to the hole's bottom (issue 16) [m].
constexpr double kInsertedDepth = 0.001;
// A part let go with its base above the hole's mouth that then falls further
// than this was dropped in, not inserted [m]: 5 mm, verification's rule for
// a dropped part (docs/scene.md, issue 29).
constexpr double kDroppedFall = 0.005;

// Experiment 3's outcomes of a condition, in summary.json's order (issue 29).
constexpr std::array<const char*, 5> kOutcomeKinds{"inserted", "gave_up", "dropped_in", "slipped",
                                                   "not_planned"};

// What every trial of a run needs.
struct Run {
  explicit Run(const ExperimentOptions& o) : opt(o) {}
  const ExperimentOptions& opt;
  int experiment = 1;  // 1..3, resolved from the scene when 0
  int paper = 0;       // the paper's experiment whose scene this is, or 0
  std::string scene_path;
  Scene scene;
  RobotModel robot;
  fs::path out;
  void say(const std::string& s) const {
    if (opt.progress)
      opt.progress(s);
  }
};

// The figures gathered over the trials.
struct Tally {
  int success = 0;
  int physical_success = 0;  // refined programs that also pass vdt verify --physics
  int not_planned = 0;       // trials the operator could not plan
  J results = J::array();
  std::vector<std::vector<double>> placement_errors;
  std::vector<double> gap_a_contact, gap_b_contact, gap_a_eye, gap_b_eye;  // [m], signed
  // The same from the physical replays of the programs [m], signed.
  std::vector<double> physical_gap_a_contact, physical_gap_b_contact, physical_gap_a_eye,
      physical_gap_b_eye;
  int inserted_aux = 0, inserted_no_aux = 0;
  std::map<std::string, int> outcomes_aux, outcomes_no_aux;  // kind -> trials
  std::vector<double> time_aux, time_no_aux, attempts_aux, attempts_no_aux;
  std::vector<std::string> pictures;
};

// A variant's run (experiment 2 by eye, experiment 3 without lines), kept
// for the storyboard of the first trial.
struct Variant {
  bool ran = false;
  OperatorPlan plan;
  Taught taught;
  TeachOptions options;
  std::vector<std::pair<int, double>> gaps;  // experiment 2: {plate, signed gap [m]}, replay
};

int experiment_from_goals(const Scene& scene) {
  for (const Goal& g : scene.goals) {
    if (g.type == GoalType::Touching)
      return 2;
    if (g.type == GoalType::Inside)
      return 3;
  }
  return 1;
}

J counters_json(const TeachCounters& c) {
  return {
      {"samples", c.samples},
      {"waypoints", c.waypoints},
      {"grasps", c.grasps},
      {"rejected",
       {{"out_of_reach", c.out_of_reach}, {"joint_limit", c.joint_limit}, {"contact", c.contact}}},
      {"aux_captures", c.aux_captures}};
}

// Whether the replayed poses put the "inside" goal's cylinder with its bottom
// within kInsertedDepth of the hole's bottom, inside the hole.
bool inserted_by_depth(const Scene& scene, const std::vector<Isometry3d>& poses) {
  for (const Goal& g : scene.goals)
    if (g.type == GoalType::Inside) {
      const int c = scene.find(g.object), h = scene.find(g.hole);
      const SceneObject& block = scene.objects[h];
      const Vector3d bottom = poses[h] * Vector3d(0, 0, block.height() - block.hole_depth);
      const Vector3d d = poses[c].translation() - bottom;
      return std::abs(d.z()) <= kInsertedDepth && d.head<2>().norm() <= block.hole_radius;
    }
  return false;
}

// The physical replay (MuJoCo, weight and friction, the unit's timing at
// SP 5: vdt verify --physics) of the program saved at `path`: read back from
// the file, so that `vdt verify --physics` of that file gives the same end
// (contacts amplify the file's rounding of the in-memory program).
physics::PhysicsResult simulate_saved(const fs::path& path, const Scene& scene,
                                      const RobotModel& robot) {
  return physics::simulate(load_program(path.string()), scene, robot);
}

// The objects' poses at the end of a physical run, in the scene's order.
std::vector<Isometry3d> end_poses(const physics::PhysicsResult& r) {
  std::vector<Isometry3d> poses;
  for (const physics::ObjectEnd& e : r.objects)
    poses.push_back(e.X_WO);
  return poses;
}

// A trial's physical verdict on its refined program (every experiment), as
// `vdt verify --physics` of the saved file gives it (workflow::verify_task:
// the replay, then the physical run): the report, saved as
// verify_physics.json, and its verdict, problems and goals in the trial's
// result. Returns the physical run.
physics::PhysicsResult physical_verdict(const Run& run, const fs::path& path, const fs::path& dir,
                                        Tally& tally, J& result) {
  const Task task{load_program(path.string()), run.scene, run.robot, {}};
  workflow::VerifyTaskOptions options;
  options.physics = true;
  const workflow::TaskVerdict verdict = workflow::verify_task(task, options, path.string());
  const J report = verdict.to_json(run.scene);
  write_file_atomically((dir / "verify_physics.json").string(), report.dump(2) + "\n");
  const bool ok = verdict.ok();
  tally.physical_success += ok;
  result["physics"] = {{"ok", ok}, {"problems", report["problems"]}, {"goals", report["goals"]}};
  return *verdict.physical;
}

// Signed gaps [m] from the pole to plates a and b at the given end poses.
std::pair<double, double> pole_gaps(const Run& run, const std::vector<Isometry3d>& poses) {
  const PolePlates pp = pole_plates(run.scene);
  return {signed_gap(run.robot, run.scene, poses, pp.pole, pp.plate_a),
          signed_gap(run.robot, run.scene, poses, pp.pole, pp.plate_b)};
}

// Experiment 2's variant: the operator aims by eye (stopping short by its
// bias) and the trace is taught without contact constraints; refined as the
// main trial's program is, so both conditions are judged on their refined
// programs, each by the geometric replay and by the physical one, where
// contacts push a pole out of the plates it was replayed into.
void vision_only_variant(const Run& run, const OperatorOptions& oo, const TeachOptions& to,
                         const VerifyReport& report, const physics::PhysicsResult& physical,
                         const fs::path& dir, Tally& tally, J& result, Variant& variant) {
  const auto [contact_a, contact_b] = pole_gaps(run, report.final_object_poses);
  const auto [contact_pa, contact_pb] = pole_gaps(run, end_poses(physical));
  OperatorOptions eye = oo;
  eye.aim_past_contacts = false;
  const PlanOutcome planned = try_plan_operator(run.scene, run.robot, eye);
  if (!planned.plan) {
    result["vision_only_not_planned"] = planned.not_planned;
    return;
  }
  write_trace((dir / "trace_vision_only.jsonl").string(), planned.plan->trace,
              operator_source(eye) + ", aiming by eye", run.scene_path);
  TeachOptions no_contacts = to;
  no_contacts.contacts = false;
  const Taught t_eye = teach(run.robot, run.scene, planned.plan->trace, no_contacts);
  save_program((dir / "program_vision_only.json").string(), t_eye.program);
  const workflow::PipelineResult p =
      workflow::refine_verify_export(t_eye.program, run.scene, run.robot);
  const fs::path refined = dir / "refined_vision_only.json";
  save_program(refined.string(), p.refined.program);
  const auto [eye_a, eye_b] = pole_gaps(run, p.report.final_object_poses);
  const auto [eye_pa, eye_pb] =
      pole_gaps(run, end_poses(simulate_saved(refined, run.scene, run.robot)));
  tally.gap_a_contact.push_back(contact_a);
  tally.gap_b_contact.push_back(contact_b);
  tally.gap_a_eye.push_back(eye_a);
  tally.gap_b_eye.push_back(eye_b);
  tally.physical_gap_a_contact.push_back(contact_pa);
  tally.physical_gap_b_contact.push_back(contact_pb);
  tally.physical_gap_a_eye.push_back(eye_pa);
  tally.physical_gap_b_eye.push_back(eye_pb);
  const auto mm2 = [](double a, double b) { return J{r3(m_to_mm(a)), r3(m_to_mm(b))}; };
  result["gap_mm"] = {{"contact", mm2(contact_a, contact_b)}, {"vision_only", mm2(eye_a, eye_b)}};
  result["physical_gap_mm"] = {{"contact", mm2(contact_pa, contact_pb)},
                               {"vision_only", mm2(eye_pa, eye_pb)}};
  const PolePlates pp = pole_plates(run.scene);
  variant = {true, *planned.plan, t_eye, no_contacts, {{pp.plate_a, eye_a}, {pp.plate_b, eye_b}}};
}

// Height [m] of the base of `object` where `program` lets it go: its pose in
// the tool at its first grasp (from where the scene puts it) carried to the
// tool at its last release; nothing when the program never lets it go.
std::optional<double> release_base_height(const Program& program, const Scene& scene,
                                          const RobotModel& robot, const std::string& object) {
  const GripperEvent* close = nullptr;
  const GripperEvent* open = nullptr;
  for (const GripperEvent& e : program.events)
    if (e.object == object) {
      if (e.action == GripperAction::Close && !close)
        close = &e;
      if (e.action == GripperAction::Open)
        open = &e;
    }
  if (!close || !open)
    return std::nullopt;
  const Isometry3d X_TO = tool_pose(robot, program.waypoints[close->waypoint].q).inverse() *
                          scene.objects[scene.find(object)].X_WO;
  return (tool_pose(robot, program.waypoints[open->waypoint].q) * X_TO).translation().z();
}

// One condition of experiment 3, strictly: not planned; dropped in (let go
// with its base above the hole's mouth and then falling more than
// kDroppedFall); given up (the operator never saw it go in); slipped (the
// physical replay finds it slipping in the jaws, or does not hold it at the
// hole's bottom); else inserted.
std::string insertion_outcome(const Run& run, const OperatorPlan& plan, const Program& refined,
                              const physics::PhysicsResult& physical) {
  for (const Goal& g : run.scene.goals) {
    if (g.type != GoalType::Inside)
      continue;
    const int c = run.scene.find(g.object), h = run.scene.find(g.hole);
    const SceneObject& block = run.scene.objects[h];
    const double mouth = (run.scene.objects[h].X_WO * Vector3d(0, 0, block.height())).z();
    const std::optional<double> let_go =
        release_base_height(refined, run.scene, run.robot, g.object);
    const double end = physical.objects[c].X_WO.translation().z();
    if (let_go && *let_go > mouth && *let_go - end > kDroppedFall)
      return "dropped_in";
    if (!plan.insert_seen_in)
      return "gave_up";
    const bool slipped =
        std::any_of(physical.problems.begin(), physical.problems.end(), [&](const Problem& p) {
          return p.kind == ProblemKind::Slipped &&
                 std::find(p.parts.begin(), p.parts.end(), g.object) != p.parts.end();
        });
    if (slipped || !inserted_by_depth(run.scene, end_poses(physical)))
      return "slipped";
    return "inserted";
  }
  return "not_planned";
}

// Experiment 3's condition without auxiliary lines: the operator watches a
// display without lines and keeps correcting (its own trace); the trace is
// taught without lines and goes through the same pipeline as the main
// trial's, so both conditions are judged on their refined programs.
std::string no_aux_condition(const Run& run, const OperatorOptions& oo, const TeachOptions& to,
                             const fs::path& dir, Variant& variant) {
  OperatorOptions blind = oo;
  blind.display.aux.enabled = false;
  PlanOutcome planned = try_plan_operator(run.scene, run.robot, blind);
  if (!planned.plan)
    return "not_planned";
  OperatorPlan& plan_no = variant.plan;
  plan_no = std::move(*planned.plan);
  write_trace((dir / "trace_no_aux_lines.jsonl").string(), plan_no.trace,
              operator_source(blind) + ", no auxiliary lines", run.scene_path);
  TeachOptions no_aux = to;
  no_aux.aux.enabled = false;
  const Taught t_no = teach(run.robot, run.scene, plan_no.trace, no_aux);
  save_program((dir / "program_no_aux_lines.json").string(), t_no.program);
  variant.ran = true;
  variant.taught = t_no;
  variant.options = no_aux;
  const workflow::PipelineResult p =
      workflow::refine_verify_export(t_no.program, run.scene, run.robot);
  const fs::path refined = dir / "refined_no_aux_lines.json";
  save_program(refined.string(), p.refined.program);
  return insertion_outcome(run, plan_no, load_program(refined.string()),
                           simulate_saved(refined, run.scene, run.robot));
}

// Experiment 3's conditions, with auxiliary lines (the main trial, its
// refined program; `plan` empty when it was not planned) and without; each
// judged strictly (insertion_outcome) on its refined program's physical
// replay (issue 29).
void insertion_variants(const Run& run, const OperatorOptions& oo, const OperatorPlan* plan,
                        const TeachOptions& to, const physics::PhysicsResult* refined_physical,
                        const fs::path& dir, Tally& tally, J& result, Variant& variant) {
  const std::string aux =
      plan ? insertion_outcome(run, *plan, load_program((dir / "refined.json").string()),
                               *refined_physical)
           : "not_planned";
  const std::string no_aux = no_aux_condition(run, oo, to, dir, variant);
  const OperatorPlan& plan_no = variant.plan;
  const bool in_aux = aux == "inserted", in_no = no_aux == "inserted";
  tally.inserted_aux += in_aux;
  tally.inserted_no_aux += in_no;
  ++tally.outcomes_aux[aux];
  ++tally.outcomes_no_aux[no_aux];
  const double time_aux = plan ? plan->insert_time_s : 0.0;
  const int attempts_aux = plan ? plan->insert_attempts : 0;
  tally.time_aux.push_back(time_aux);
  tally.time_no_aux.push_back(plan_no.insert_time_s);
  tally.attempts_aux.push_back(attempts_aux);
  tally.attempts_no_aux.push_back(plan_no.insert_attempts);
  result["inserted"] = {{"aux_lines", in_aux}, {"no_aux_lines", in_no}};
  result["outcome"] = {{"aux_lines", aux}, {"no_aux_lines", no_aux}};
  result["time_s"] = {{"aux_lines", r3(time_aux)}, {"no_aux_lines", r3(plan_no.insert_time_s)}};
  result["attempts"] = {{"aux_lines", attempts_aux}, {"no_aux_lines", plan_no.insert_attempts}};
}

// The storyboard of the first trial: its run; experiment 2 also the goal
// by eye from above with its gaps written on it, experiment 3 also the run
// without auxiliary lines. A picture that cannot be made (no OpenGL) is a
// warning, not a failed run.
std::vector<std::string> pictures(const Run& run, const OperatorPlan& plan, const TeachOptions& to,
                                  const Taught& taught, const Variant& variant) {
  StoryOptions story;
  story.width = run.opt.picture_width;
  story.height = run.opt.picture_height;
  story.show_hand = run.opt.show_hand;
  story.top_at_goal = run.experiment == 2;
  story.cut_away_goal = run.experiment == 3;
  std::vector<std::string> files;
  try {
    files = storyboard(run.robot, run.scene, plan, to, taught, story, run.out);
    if (run.experiment == 2 && variant.ran) {
      StoryOptions eye = story;
      eye.condition = "aiming by eye, no contact constraints";
      files.push_back(gap_picture(
          run.robot, run.scene, variant.plan.trace, variant.options, pole_plates(run.scene).pole,
          variant.gaps, eye, run.out, "story_by_eye_goal.png",
          "goal state by eye, from above, the gaps (replay) written on it"));
    }
    if (run.experiment == 3 && variant.ran) {
      StoryOptions blind = story;
      blind.prefix = "story_no_aux_lines_";
      blind.condition = "without auxiliary lines";
      for (const std::string& f : storyboard(run.robot, run.scene, variant.plan, variant.options,
                                             variant.taught, blind, run.out))
        files.push_back(f);
    }
  } catch (const std::exception& e) {
    run.say(std::string("warning: no pictures: ") + e.what());
  }
  return files;
}

// A trial the operator could not plan: counted, with the reason, and for
// experiment 3 the condition without lines still run.
void not_planned_trial(const Run& run, int k, uint64_t seed, const std::string& why,
                       const OperatorOptions& oo, const fs::path& dir, Tally& tally) {
  run.say("experiment " + std::to_string(run.experiment) + ": trial " + std::to_string(k + 1) +
          " not planned: " + why);
  ++tally.not_planned;
  J result = {{"trial", k + 1}, {"seed", seed}, {"success", false}, {"not_planned", why}};
  if (run.experiment == 3) {
    TeachOptions to;
    to.filter = true;
    Variant no_aux;
    insertion_variants(run, oo, nullptr, to, nullptr, dir, tally, result, no_aux);
  }
  tally.results.push_back(result);
}

// One trial: the operator's trace, teaching with the One Euro filter, the
// pipeline every client runs (refinement with shortcuts replayed in the
// scene, verification of the refined program, the MOVEMASTER export:
// workflow/pipeline.hpp), the files, and the experiment's variants.
void run_trial(const Run& run, int k, Tally& tally) {
  const uint64_t seed = run.opt.seed + static_cast<uint64_t>(k);
  const fs::path dir = run.out / ("trial" + std::to_string(k + 1));
  fs::create_directories(dir);
  run.say("experiment " + std::to_string(run.experiment) + ": trial " + std::to_string(k + 1) +
          "/" + std::to_string(run.opt.trials) + " (seed " + std::to_string(seed) + ")");
  OperatorOptions oo = run.opt.operator_options;
  oo.seed = seed;
  const PlanOutcome planned = try_plan_operator(run.scene, run.robot, oo);
  if (!planned.plan) {
    not_planned_trial(run, k, seed, planned.not_planned, oo, dir, tally);
    return;
  }
  const OperatorPlan& plan = *planned.plan;
  write_trace((dir / "trace.jsonl").string(), plan.trace, operator_source(oo), run.scene_path);
  TeachOptions to;
  to.filter = true;
  Taught taught = teach(run.robot, run.scene, plan.trace, to);
  taught.program.source =
      "vdt experiment " + std::to_string(run.experiment) + " trial " + std::to_string(k + 1);
  save_program((dir / "program.json").string(), taught.program);
  const workflow::PipelineResult pipeline =
      workflow::refine_verify_export(taught.program, run.scene, run.robot);
  save_program((dir / "refined.json").string(), pipeline.refined.program);
  const J report_json = report_to_json(pipeline.report, run.scene);
  write_file_atomically((dir / "verify.json").string(), report_json.dump(2) + "\n");
  const bool ok = pipeline.report.ok();
  tally.success += ok;
  if (pipeline.exported.ok())
    workflow::write_export((dir / "program.txt").string(), pipeline.exported);
  J result = {
      {"trial", k + 1},
      {"seed", seed},
      {"success", ok},
      {"teach", counters_json(taught.counters)},
      {"refine",
       {{"points_before", pipeline.refined.points_before},
        {"points_after", pipeline.refined.points_after}}},
      {"verify",
       {{"ok", ok}, {"problems", report_json["problems"]}, {"goals", report_json["goals"]}}},
      {"exported", pipeline.exported.ok() ? J("program.txt") : J(pipeline.exported.failure)}};
  for (size_t g = 0; g < pipeline.report.goals.size(); ++g)
    tally.placement_errors[g].push_back(pipeline.report.goals[g].error);
  const physics::PhysicsResult physical =
      physical_verdict(run, dir / "refined.json", dir, tally, result);
  Variant variant;
  if (run.experiment == 2)
    vision_only_variant(run, oo, to, pipeline.report, physical, dir, tally, result, variant);
  if (run.experiment == 3)
    insertion_variants(run, oo, &plan, to, &physical, dir, tally, result, variant);
  tally.results.push_back(result);
  if (k == 0 && run.opt.pictures)
    tally.pictures = pictures(run, plan, to, taught, variant);
}

// {"inserted", "gave_up", "dropped_in", "slipped", "not_planned"}: trials of each kind.
J outcomes_json(const std::map<std::string, int>& counts) {
  J out;
  for (const char* kind : kOutcomeKinds) {
    const auto it = counts.find(kind);
    out[kind] = it == counts.end() ? 0 : it->second;
  }
  return out;
}

// summary.json's figures of experiment 2 (plates a, b) and 3.
void add_variant_figures(const Run& run, const Tally& t, J& summary) {
  if (run.experiment == 2) {
    const PolePlates pp = pole_plates(run.scene);
    summary["gap_mm"] = {
        {"contact",
         {{pp.name_a, stats_json(t.gap_a_contact)}, {pp.name_b, stats_json(t.gap_b_contact)}}},
        {"vision_only",
         {{pp.name_a, stats_json(t.gap_a_eye)}, {pp.name_b, stats_json(t.gap_b_eye)}}}};
    if (run.paper == 2)
      summary["gap_mm"]["paper"] = {{pp.name_a, kPaperGapObject4Mm},
                                    {pp.name_b, kPaperGapObject5Mm}};
    summary["signed_gap_mm"] = {{"contact",
                                 {{pp.name_a, signed_stats_json(t.gap_a_contact)},
                                  {pp.name_b, signed_stats_json(t.gap_b_contact)}}},
                                {"vision_only",
                                 {{pp.name_a, signed_stats_json(t.gap_a_eye)},
                                  {pp.name_b, signed_stats_json(t.gap_b_eye)}}}};
    summary["physical_signed_gap_mm"] = {
        {"contact",
         {{pp.name_a, signed_stats_json(t.physical_gap_a_contact)},
          {pp.name_b, signed_stats_json(t.physical_gap_b_contact)}}},
        {"vision_only",
         {{pp.name_a, signed_stats_json(t.physical_gap_a_eye)},
          {pp.name_b, signed_stats_json(t.physical_gap_b_eye)}}}};
    summary["operator"] = {{"judgement_mm", run.opt.operator_options.judgement_mm},
                           {"stop_short_mm", run.opt.operator_options.stop_short_mm}};
  }
  if (run.experiment == 3) {
    summary["inserted"] = {{"aux_lines", t.inserted_aux}, {"no_aux_lines", t.inserted_no_aux}};
    summary["outcomes"] = {{"aux_lines", outcomes_json(t.outcomes_aux)},
                           {"no_aux_lines", outcomes_json(t.outcomes_no_aux)}};
    summary["time_s"] = {{"aux_lines", mean_max_json(t.time_aux)},
                         {"no_aux_lines", mean_max_json(t.time_no_aux)}};
    summary["attempts"] = {{"aux_lines", mean_max_json(t.attempts_aux)},
                           {"no_aux_lines", mean_max_json(t.attempts_no_aux)}};
    summary["insert_time_limit_s"] = run.opt.operator_options.insert_time_limit_s;
  }
}

std::string title(const Run& run) {
  if (run.paper)
    return "Experiment " + std::to_string(run.paper);
  return "Scene " + fs::path(run.scene_path).stem().string();
}

void experiment1_markdown(const Run& run, const J& goals, std::ostringstream& md) {
  md << "| goal | mean error (mm) | largest (mm) |\n|---|---|---|\n";
  for (const auto& g : goals)
    md << "| " << g["object"].get<std::string>() << " | " << g["mean"] << " | " << g["max"]
       << " |\n";
  if (run.paper == 1)
    md << "\nThe paper reports the task done (Fig. 8) without placement errors.\n";
}

void experiment2_markdown(const Run& run, const J& summary, std::ostringstream& md) {
  const PolePlates pp = pole_plates(run.scene);
  const auto& gm = summary["gap_mm"];
  const auto& sg = summary["signed_gap_mm"];
  const auto& pg = summary["physical_signed_gap_mm"];
  md << "| gap to |" << (run.paper ? " paper (by eye) |" : "")
     << " by eye, no contacts: mean / largest magnitude (replay) | signed mean, min, max "
        "(overlaps), replay | the same, physical | contact constraints: mean / largest "
        "(replay) | signed (overlaps), replay | the same, physical |\n|---|"
     << (run.paper ? "---|" : "") << "---|---|---|---|---|---|\n";
  const auto cell = [](const J& s) {
    std::ostringstream c;
    c << s["mean"] << ", " << s["min"] << ", " << s["max"] << " mm (" << s["overlaps"] << ")";
    return c.str();
  };
  for (const std::string& name : {pp.name_a, pp.name_b}) {
    md << "| " << name << " | ";
    if (run.paper)
      md << gm["paper"][name] << " mm | ";
    md << gm["vision_only"][name]["mean"] << " / " << gm["vision_only"][name]["max"] << " mm | "
       << cell(sg["vision_only"][name]) << " | " << cell(pg["vision_only"][name]) << " | "
       << gm["contact"][name]["mean"] << " / " << gm["contact"][name]["max"] << " mm | "
       << cell(sg["contact"][name]) << " | " << cell(pg["contact"][name]) << " |\n";
    if (name == pp.name_b)
      break;
  }
  md << "\nGaps are between the pole and each plate at the end of each condition's refined "
        "program (`refined.json`, `refined_vision_only.json`): by the geometric replay (`vdt "
        "verify`), which leaves a pole taught without contacts inside the plates, and by the "
        "physical replay (MuJoCo, as `vdt verify --physics`), whose contacts push it out. "
        "Signed: positive apart, negative overlapping (a penetration, the pole inside a "
        "plate), the overlapping trials in brackets; magnitudes in `gap_mm`. The operator "
        "aims by eye with a judgement error of "
     << run.opt.operator_options.judgement_mm << " mm RMS and stops short by "
     << run.opt.operator_options.stop_short_mm
     << " mm (model assumptions, see the sweep). Goal: at most "
     << r3(m_to_mm(run.scene.goals.front().tolerance)) << " mm with contact constraints.\n";
}

void experiment3_markdown(const Run& run, const J& s, std::ostringstream& md) {
  const auto row = [&](const char* name, const char* key) {
    md << "| " << name << " | ";
    for (const char* kind : kOutcomeKinds)
      md << s["outcomes"][key][kind] << " | ";
    md << s["time_s"][key]["mean"] << " / " << s["time_s"][key]["max"] << " s | "
       << s["attempts"][key]["mean"] << " / " << s["attempts"][key]["max"] << " |\n";
  };
  md << "| of " << run.opt.trials
     << " trials | inserted | gave up | dropped in | slipped | not planned | time to insert: "
        "mean / largest | attempts: mean / largest |\n"
        "|---|---|---|---|---|---|---|---|\n";
  row("with auxiliary lines", "aux_lines");
  row("without", "no_aux_lines");
  md << "\nEach condition is judged on its refined program (`refined.json`, "
        "`refined_no_aux_lines.json`) and that program's physical replay (MuJoCo, weight and "
        "friction, as `vdt verify --physics`), strictly: *dropped in* when the program lets the "
        "cylinder go with its base above the hole's mouth and it then falls more than 5 mm; "
        "*gave up* when the operator never saw it go in; *slipped* when the replay finds it "
        "slipping in the jaws or does not end it within 1 mm of the hole's bottom; *not "
        "planned* when the operator could not plan the trial; else *inserted*. The operator "
        "lowers the shaft, "
        "looks at the display whether it "
        "went in, and if not lifts it, looks where it is beside the hole (its estimate off by "
        "the judgement error) and corrects, every "
     << run.opt.operator_options.look_s << " s of looking, until in or "
     << run.opt.operator_options.insert_time_limit_s
     << " s are up; it does not know the auxiliary lines' capture rule. Time: from first "
        "arriving over the hole to letting go.";
  if (run.paper == 3)
    md << " The paper shows the insertion succeeding with auxiliary lines (Fig. 10).";
  md << "\n";
}

// summary.md, for a person: the figures (beside the paper's for its scenes).
std::string summary_markdown(const Run& run, const J& summary, const J& goals) {
  const ExperimentOptions& opt = run.opt;
  std::ostringstream md;
  md << "# " << title(run) << "\n\n";
  md << "Scene `" << run.scene_path << "`, " << opt.trials << " trials, seeds " << opt.seed << ".."
     << opt.seed + opt.trials - 1
     << ". Each trial: virtual operator trace, teaching with the One Euro filter, refinement, "
        "verification of the refined program, MOVEMASTER export (files in trialN/).\n\n";
  md << "Goals met (verification of the refined program) in **" << summary["success"] << " of "
     << opt.trials
     << "** trials; physically (the same program on MuJoCo with weight and "
        "friction, as `vdt verify --physics`, trialN/verify_physics.json) in **"
     << summary["physical_success"] << " of " << opt.trials << "**.";
  if (summary["not_planned"].get<int>() > 0)
    md << " The operator could not plan " << summary["not_planned"]
       << " (their results say why: `not_planned`); they count as not met.";
  md << "\n\n";
  if (run.experiment == 1)
    experiment1_markdown(run, goals, md);
  if (run.experiment == 2)
    experiment2_markdown(run, summary, md);
  if (run.experiment == 3)
    experiment3_markdown(run, summary, md);
  if (summary.contains("sweep")) {
    const double pa = run.paper == 2 ? kPaperGapObject4Mm : -1;
    const double pb = run.paper == 2 ? kPaperGapObject5Mm : -1;
    md << sweep_markdown(summary["sweep"], pole_plates(run.scene), pa, pb, opt.sweep_trials);
  }
  if (!summary["pictures"].empty()) {
    md << "\n## Storyboard (trial 1)\n\n";
    for (const auto& j : summary["pictures"]) {
      const std::string p = j.get<std::string>();
      const std::string file = p.substr(0, p.find(':'));
      md << "- " << p.substr(p.find(':') + 2) << ": ![](" << file << ")\n";
    }
  }
  return md.str();
}

Run prepare(const ExperimentOptions& opt) {
  if (opt.experiment < 0 || opt.experiment > 3)
    throw InputError({"", 0, "experiment"},
                     "expected 1, 2 or 3, got " + std::to_string(opt.experiment));
  if (opt.experiment == 0 && opt.scene_path.empty())
    throw InputError({"", 0, "experiment"}, "give 1, 2 or 3, or a scene");
  if (opt.trials < 1)
    throw InputError({"", 0, "--trials"}, "expected at least 1, got " + std::to_string(opt.trials));
  if (opt.sweep_trials < 1)
    throw InputError({"", 0, "--sweep-trials"},
                     "expected at least 1, got " + std::to_string(opt.sweep_trials));
  Run run(opt);
  run.scene_path = opt.scene_path.empty() ? experiment_scene_path(opt.experiment) : opt.scene_path;
  run.scene = load_scene(run.scene_path);
  run.robot = load_scene_robot(run.scene);
  run.experiment = opt.experiment ? opt.experiment : experiment_from_goals(run.scene);
  run.paper = paper_experiment_of(run.scene_path);
  if (run.paper != run.experiment)
    run.paper = 0;
  if (opt.sweep && run.experiment != 2)
    throw InputError({"", 0, "--sweep"}, "the sweep is experiment 2's (a \"touching\" goal)");
  run.out = opt.out_dir;
  fs::create_directories(run.out);
  return run;
}

}  // namespace

std::string experiment_scene_path(int n) {
  // Scenes live beside the data directory in the source tree.
  const fs::path data = data_dir();
  return (data.parent_path() / "scenes" / ("experiment" + std::to_string(n) + ".json")).string();
}

int paper_experiment_of(const std::string& path) {
  std::error_code ec;
  for (int n = 1; n <= 3; ++n)
    if (fs::equivalent(path, experiment_scene_path(n), ec))
      return n;
  return 0;
}

nlohmann::ordered_json run_experiment(const ExperimentOptions& opt) {
  const Run run = prepare(opt);
  Tally tally;
  tally.placement_errors.resize(run.scene.goals.size());
  for (int k = 0; k < opt.trials; ++k)
    run_trial(run, k, tally);
  J summary = {{"experiment", run.experiment},     {"trials", opt.trials},
               {"success", tally.success},         {"physical_success", tally.physical_success},
               {"not_planned", tally.not_planned}, {"seed", opt.seed},
               {"scene", run.scene_path},          {"paper_scene", run.paper != 0},
               {"results", tally.results}};
  // Per goal: the measured errors over the trials.
  J goals = J::array();
  for (size_t g = 0; g < run.scene.goals.size(); ++g) {
    J s = stats_json(tally.placement_errors[g]);
    s["object"] = run.scene.goals[g].object;
    goals.push_back(s);
  }
  summary["goal_error_mm"] = goals;
  add_variant_figures(run, tally, summary);
  if (opt.sweep) {
    SweepOptions so;
    so.trials = opt.sweep_trials;
    so.judgement_mm = opt.sweep_judgement_mm;
    so.bias_mm = opt.sweep_bias_mm;
    so.seed = opt.seed;
    summary["sweep"] = run_sweep(run.scene, run.robot, opt.operator_options, so, opt.progress);
    write_sweep_plot((run.out / "sweep.png").string(), summary["sweep"],
                     run.paper == 2 ? kPaperGapObject4Mm : -1,
                     run.paper == 2 ? kPaperGapObject5Mm : -1);
  }
  summary["pictures"] = tally.pictures;
  write_file_atomically((run.out / "summary.json").string(), summary.dump(2) + "\n");
  write_file_atomically((run.out / "summary.md").string(), summary_markdown(run, summary, goals));
  return summary;
}

}  // namespace vdt::experiment
