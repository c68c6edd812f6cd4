#include "vdt/experiment/runner.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "vdt/core/atomic_file.hpp"
#include "vdt/core/data_path.hpp"
#include "vdt/core/units.hpp"
#include "vdt/program/export.hpp"
#include "vdt/program/program_io.hpp"
#include "vdt/program/refine.hpp"
#include "vdt/render/camera.hpp"
#include "vdt/render/renderer.hpp"
#include "vdt/teach/session.hpp"
#include "vdt/verify/verify.hpp"
#include "vdt/viz/scene_draw.hpp"

namespace vdt::experiment {

namespace fs = std::filesystem;
using J = nlohmann::ordered_json;

namespace {

double r3(double v) {
  return std::round(v * 1000.0) / 1000.0;
}

// The paper's figures (section 4).
constexpr double kPaperGapObject4Mm = 3.2;
constexpr double kPaperGapObject5Mm = 2.1;

// One teaching run over a trace, with the sample indices of its key moments.
struct Taught {
  Program program;
  TeachCounters counters;
  std::vector<Isometry3d> final_poses;
  std::vector<int> grasp_samples, release_samples, capture_samples;
};

Taught teach(const RobotModel& robot, const Scene& scene,
             const std::vector<hand::HandSample>& trace, const TeachOptions& options) {
  TeachSession session(robot, scene, options);
  Taught out;
  int grasps = 0, captures = 0;
  size_t events = 0;
  for (size_t i = 0; i < trace.size(); ++i) {
    session.step(trace[i]);
    if (session.counters().grasps > grasps)
      out.grasp_samples.push_back(static_cast<int>(i));
    if (session.counters().aux_captures > captures)
      out.capture_samples.push_back(static_cast<int>(i));
    for (; events < session.program().events.size(); ++events)
      if (session.program().events[events].action == GripperAction::Open &&
          !session.program().events[events].object.empty())
        out.release_samples.push_back(static_cast<int>(i));
    grasps = session.counters().grasps;
    captures = session.counters().aux_captures;
  }
  out.program = session.program();
  out.counters = session.counters();
  for (size_t i = 0; i < scene.objects.size(); ++i)
    out.final_poses.push_back(session.object_pose(static_cast<int>(i)));
  return out;
}

// Signed gap [m] between two objects at the given poses: distance, or minus
// the penetration when they overlap.
double signed_gap(const RobotModel& robot, const Scene& scene, const std::vector<Isometry3d>& poses,
                  int a, int b) {
  CollisionWorld world(robot, scene.objects);
  for (size_t i = 0; i < poses.size(); ++i)
    world.set_pose(world.object_body(static_cast<int>(i)), poses[i]);
  const int ba = world.object_body(a), bb = world.object_body(b);
  if (world.collide(ba, bb))
    return -world.penetration(ba, bb);
  return world.distance(ba, bb);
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

J stats_json(const std::vector<double>& values_m) {
  double sum = 0, mx = 0, sum_signed = 0;
  for (double v : values_m) {
    sum += std::abs(v);
    sum_signed += v;
    mx = std::max(mx, std::abs(v));
  }
  const double n = values_m.empty() ? 1.0 : static_cast<double>(values_m.size());
  J raw = J::array();
  for (double v : values_m)
    raw.push_back(r3(m_to_mm(v)));
  return {{"mean", r3(m_to_mm(sum / n))},
          {"max", r3(m_to_mm(mx))},
          {"mean_signed", r3(m_to_mm(sum_signed / n))},
          {"values", raw}};
}

void write_trace(const std::string& path, const std::vector<hand::HandSample>& trace,
                 const std::string& source, const std::string& scene) {
  std::ostringstream ss;
  hand::TraceWriter w(ss);
  w.write_header({source, scene});
  for (const auto& s : trace)
    w.write(s);
  write_file_atomically(path, ss.str());
}

// The storyboard: pictures of the key states of one teaching run, rendered
// from a second, identical (deterministic) run over the same trace.
std::vector<std::string> storyboard(const RobotModel& robot, const Scene& scene,
                                    const std::vector<hand::HandSample>& trace,
                                    const TeachOptions& options, const Taught& taught,
                                    const ExperimentOptions& opt, const fs::path& dir) {
  // Key samples and captions, in time order.
  std::vector<std::pair<int, std::string>> keys;
  keys.push_back({0, "initial state"});
  const int n = static_cast<int>(trace.size());
  for (size_t k = 0; k < taught.grasp_samples.size(); ++k) {
    const int g = taught.grasp_samples[k];
    keys.push_back(
        {std::min(n - 1, g + 90), "part " + std::to_string(k + 1) + " picked up, being moved"});
    if (k < taught.release_samples.size()) {
      const int r = taught.release_samples[k];
      keys.push_back({std::max(0, r - 15), "part " + std::to_string(k + 1) + " being placed"});
      keys.push_back(
          {std::min(n - 1, r + 40), "part " + std::to_string(k + 1) + " placed, gripper opened"});
    }
  }
  for (int c : taught.capture_samples) {
    keys.push_back({std::max(0, c - 3), "auxiliary lines crossing, before alignment"});
    keys.push_back({std::min(n - 1, c + 20), "auxiliary lines aligned"});
  }
  keys.push_back({n - 1, "goal state"});
  std::sort(keys.begin(), keys.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });

  render::HeadlessContext context;
  render::RenderOptions ropt;
  render::Renderer renderer(ropt);
  // Frame the objects and the robot's working area.
  Eigen::AlignedBox3d box;
  for (const SceneObject& o : scene.objects) {
    box.extend(o.X_WO.translation());
    box.extend(o.X_WO * Vector3d(0, 0, o.height()));
  }
  // The robot's base and the height the arm works at, so the whole arm shows.
  box.extend(Vector3d(0, 0, 0.0));
  box.extend(Vector3d(0, 0, 0.35));
  box.min().array() -= 0.05;
  box.max().array() += 0.05;
  const render::Camera camera = render::camera_preset(
      render::CameraView::kIso, box, double(opt.picture_width) / opt.picture_height, 0.95);

  TeachSession session(robot, scene, options);
  viz::VizOptions vopt;
  vopt.show_hand =
      false;  // the operator's hand is erasable (paper section 4.1); here it would hide the parts
  render::DrawList list;
  std::vector<std::string> files;
  size_t next = 0;
  for (int i = 0; i < n && next < keys.size(); ++i) {
    session.step(trace[i]);
    while (next < keys.size() && keys[next].first == i) {
      viz::build_draw_list(session, vopt, list);
      const render::Image image =
          renderer.render_to_image(list, camera, opt.picture_width, opt.picture_height);
      char name[64];
      std::snprintf(name, sizeof name, "story_%c.png", static_cast<char>('a' + next));
      render::write_png((dir / name).string(), image);
      files.push_back(std::string(name) + ": " + keys[next].second);
      ++next;
    }
  }
  return files;
}

}  // namespace

std::string experiment_scene_path(int n) {
  // Scenes live beside the data directory in the source tree.
  const fs::path data = data_dir();
  return (data.parent_path() / "scenes" / ("experiment" + std::to_string(n) + ".json")).string();
}

nlohmann::ordered_json run_experiment(const ExperimentOptions& opt) {
  if (opt.experiment < 1 || opt.experiment > 3)
    throw InputError({"", 0, "experiment"},
                     "expected 1, 2 or 3, got " + std::to_string(opt.experiment));
  if (opt.trials < 1)
    throw InputError({"", 0, "--trials"}, "expected at least 1, got " + std::to_string(opt.trials));
  const auto say = [&](const std::string& s) {
    if (opt.progress)
      opt.progress(s);
  };
  const std::string scene_path =
      opt.scene_path.empty() ? experiment_scene_path(opt.experiment) : opt.scene_path;
  const Scene scene = load_scene(scene_path);
  const RobotModel robot = load_scene_robot(scene);
  const fs::path out(opt.out_dir);
  fs::create_directories(out);

  J results = J::array();
  int success = 0;
  std::vector<double> gap4_contact, gap5_contact, gap4_eye, gap5_eye;
  int inserted_aux = 0, inserted_no_aux = 0;
  std::vector<std::vector<double>> placement_errors(scene.goals.size());
  std::vector<std::string> pictures;

  for (int k = 0; k < opt.trials; ++k) {
    const uint64_t seed = opt.seed + static_cast<uint64_t>(k);
    const fs::path dir = out / ("trial" + std::to_string(k + 1));
    fs::create_directories(dir);
    say("experiment " + std::to_string(opt.experiment) + ": trial " + std::to_string(k + 1) + "/" +
        std::to_string(opt.trials) + " (seed " + std::to_string(seed) + ")");

    // 1. The operator's trace.
    OperatorOptions oo = opt.operator_options;
    oo.seed = seed;
    const std::vector<hand::HandSample> trace = operate(scene, robot, oo);
    write_trace((dir / "trace.jsonl").string(), trace, operator_source(oo), scene_path);

    // 2. Teaching, with the One Euro filter, as live input would be.
    TeachOptions to;
    to.filter = true;
    Taught taught = teach(robot, scene, trace, to);
    taught.program.source =
        "vdt experiment " + std::to_string(opt.experiment) + " trial " + std::to_string(k + 1);
    save_program((dir / "program.json").string(), taught.program);

    // 3. Refinement, shortcuts replayed against the scene.
    const RefineResult refined = refine_program(
        taught.program, RefineOptions{}, replay_shortcut_check(taught.program, scene, robot));
    save_program((dir / "refined.json").string(), refined.program);

    // 4. Verification of the refined program.
    const VerifyReport report = verify_program(refined.program, scene, robot);
    const J report_json = report_to_json(report, scene);
    write_file_atomically((dir / "verify.json").string(), report_json.dump(2) + "\n");
    const bool ok = report.ok();
    success += ok;

    // 5. The program for the real robot.
    ExportOptions eo;
    const ExportResult ex = export_program(refined.program, robot, eo);
    if (ex.ok()) {
      write_files_atomically({{(dir / "program.txt").string(), ex.text},
                              {(dir / "program.txt.meta.json").string(), ex.meta}});
    }

    J result = {
        {"trial", k + 1},
        {"seed", seed},
        {"success", ok},
        {"teach", counters_json(taught.counters)},
        {"refine",
         {{"points_before", refined.points_before}, {"points_after", refined.points_after}}},
        {"verify",
         {{"ok", ok}, {"problems", report_json["problems"]}, {"goals", report_json["goals"]}}},
        {"exported", ex.ok() ? J("program.txt") : J(ex.failure)}};
    for (size_t g = 0; g < report.goals.size(); ++g)
      placement_errors[g].push_back(report.goals[g].error);

    // Variants the experiments compare.
    if (opt.experiment == 2) {
      const int pole = scene.find(scene.goals.front().object);
      const int p4 = scene.find(scene.goals.front().with.at(0));
      const int p5 =
          scene.goals.front().with.size() > 1 ? scene.find(scene.goals.front().with[1]) : p4;
      gap4_contact.push_back(signed_gap(robot, scene, report.final_object_poses, pole, p4));
      gap5_contact.push_back(signed_gap(robot, scene, report.final_object_poses, pole, p5));
      // Vision only: the operator aims by eye at the corner, no contact constraints.
      OperatorOptions eye = oo;
      eye.aim_past_contacts = false;
      const std::vector<hand::HandSample> eye_trace = operate(scene, robot, eye);
      write_trace((dir / "trace_vision_only.jsonl").string(), eye_trace,
                  operator_source(eye) + ", aiming by eye", scene_path);
      TeachOptions no_contacts = to;
      no_contacts.contacts = false;
      const Taught t_eye = teach(robot, scene, eye_trace, no_contacts);
      save_program((dir / "program_vision_only.json").string(), t_eye.program);
      gap4_eye.push_back(signed_gap(robot, scene, t_eye.final_poses, pole, p4));
      gap5_eye.push_back(signed_gap(robot, scene, t_eye.final_poses, pole, p5));
      result["gap_mm"] = {
          {"contact", {r3(m_to_mm(gap4_contact.back())), r3(m_to_mm(gap5_contact.back()))}},
          {"vision_only", {r3(m_to_mm(gap4_eye.back())), r3(m_to_mm(gap5_eye.back()))}}};
    }
    if (opt.experiment == 3) {
      inserted_aux += ok;
      TeachOptions no_aux = to;
      no_aux.aux.enabled = false;
      const Taught t_no = teach(robot, scene, trace, no_aux);
      save_program((dir / "program_no_aux_lines.json").string(), t_no.program);
      const VerifyReport r_no = verify_program(t_no.program, scene, robot);
      const bool in = !r_no.goals.empty() && r_no.goals.front().met;
      inserted_no_aux += in;
      result["inserted"] = {{"aux_lines", ok}, {"no_aux_lines", in}};
    }
    results.push_back(result);

    // 6. The storyboard of the first trial.
    if (k == 0 && opt.pictures) {
      try {
        pictures = storyboard(robot, scene, trace, to, taught, opt, out);
      } catch (const std::exception& e) {
        say(std::string("warning: no pictures: ") + e.what());
      }
    }
  }

  J summary = {{"experiment", opt.experiment}, {"trials", opt.trials},
               {"success", success},           {"seed", opt.seed},
               {"scene", scene_path},          {"results", results}};
  // Per goal: the measured errors over the trials.
  J goals = J::array();
  for (size_t g = 0; g < scene.goals.size(); ++g) {
    J s = stats_json(placement_errors[g]);
    s["object"] = scene.goals[g].object;
    goals.push_back(s);
  }
  summary["goal_error_mm"] = goals;
  if (opt.experiment == 2) {
    const std::string n4 = scene.goals.front().with.at(0);
    const std::string n5 = scene.goals.front().with.size() > 1 ? scene.goals.front().with[1] : n4;
    summary["gap_mm"] = {
        {"contact", {{n4, stats_json(gap4_contact)}, {n5, stats_json(gap5_contact)}}},
        {"vision_only", {{n4, stats_json(gap4_eye)}, {n5, stats_json(gap5_eye)}}},
        {"paper", {{n4, kPaperGapObject4Mm}, {n5, kPaperGapObject5Mm}}}};
  }
  if (opt.experiment == 3)
    summary["inserted"] = {{"aux_lines", inserted_aux}, {"no_aux_lines", inserted_no_aux}};
  summary["pictures"] = pictures;
  write_file_atomically((out / "summary.json").string(), summary.dump(2) + "\n");

  // summary.md, for a person.
  std::ostringstream md;
  md << "# Experiment " << opt.experiment << "\n\n";
  md << "Scene `" << scene_path << "`, " << opt.trials << " trials, seeds " << opt.seed << ".."
     << opt.seed + opt.trials - 1
     << ". Each trial: virtual operator trace, teaching with the One Euro "
     << "filter, refinement, verification of the refined program, MOVEMASTER export (files in "
        "trialN/).\n\n";
  md << "Goals met (verification of the refined program) in **" << success << " of " << opt.trials
     << "** trials.\n\n";
  if (opt.experiment == 1) {
    md << "| goal | mean error (mm) | largest (mm) |\n|---|---|---|\n";
    for (const auto& g : goals)
      md << "| " << g["object"].get<std::string>() << " on its support, off centre | " << g["mean"]
         << " | " << g["max"] << " |\n";
    md << "\nThe paper reports the task done (Fig. 8) without placement errors.\n";
  }
  if (opt.experiment == 2) {
    const auto& gm = summary["gap_mm"];
    md << "| gap to | paper (by eye) | ours, by eye (no contacts): mean / largest | ours, contact "
          "constraints: "
          "mean / largest |\n|---|---|---|---|\n";
    for (const auto& [name, paper] : gm["paper"].items())
      md << "| " << name << " | " << paper << " mm | " << gm["vision_only"][name]["mean"] << " / "
         << gm["vision_only"][name]["max"] << " mm | " << gm["contact"][name]["mean"] << " / "
         << gm["contact"][name]["max"] << " mm |\n";
    md << "\nGaps are the distance between the pole and each plate at the end (magnitudes; an "
          "overlap counts "
          "by its depth). Goal: mean of at most 0.1 mm with contact constraints.\n";
  }
  if (opt.experiment == 3) {
    md << "| | inserted |\n|---|---|\n| with auxiliary lines | " << inserted_aux << " of "
       << opt.trials << " |\n| without (same traces) | " << inserted_no_aux << " of " << opt.trials
       << " |\n";
    md << "\nThe paper shows the insertion succeeding with auxiliary lines (Fig. 10).\n";
  }
  if (!pictures.empty()) {
    md << "\n## Storyboard (trial 1)\n\n";
    for (const std::string& p : pictures) {
      const std::string file = p.substr(0, p.find(':'));
      md << "- " << p.substr(p.find(':') + 2) << ": ![](" << file << ")\n";
    }
  }
  write_file_atomically((out / "summary.md").string(), md.str());
  return summary;
}

}  // namespace vdt::experiment
