#include "teach_controller.hpp"

#include "vdt/core/atomic_file.hpp"
#include "vdt/core/error.hpp"
#include "vdt/program/program_io.hpp"
#include "vdt/workflow/pipeline.hpp"
#include "vdt/workflow/session_file.hpp"

namespace vdt::gui {

TeachOptions TeachController::default_options() {
  TeachOptions options;
  options.filter = true;
  return options;
}

TeachController::TeachController(const std::string& scene_path, TeachOptions options)
    : scene_path_(scene_path), options_(options) {
  Scene scene = load_scene(scene_path);
  RobotModel robot = load_scene_robot(scene);
  workspace_ =
      std::make_unique<workflow::TeachWorkspace>(std::move(scene), std::move(robot), options_);
}

void TeachController::restart() {
  workspace_->reset();
}

void TeachController::feed(const hand::HandSample& sample) {
  workspace_->step(sample);
}

void TeachController::step(const hand::HandSample& sample) {
  step(sample, std::string());
}

void TeachController::step(const hand::HandSample& sample, const std::string& line) {
  feed(sample);
  if (recorder_)
    recorder_->record(hand::LiveSample{sample, line, {}});
}

void TeachController::save_session(const std::string& path) const {
  workflow::save_session(path, *workspace_, scene_path_);
}

void TeachController::open_session(const std::string& path) {
  const workflow::SessionFile file = workflow::load_session(path);
  std::unique_ptr<workflow::TeachWorkspace> opened = workflow::open_session(file, options_, path);
  stop_trace();
  trace_.clear();
  trace_next_ = 0;
  workspace_ = std::move(opened);
  scene_path_ = file.scene_path;
}

void TeachController::start_trace(const std::string& path, const std::string& source) {
  stop_trace();
  // The recorder of `vdt teach --save-trace`: PATH.partial created new, then
  // renamed over PATH, by the output rules of core/file_rules.hpp.
  recorder_ = std::make_unique<hand::TraceRecorder>(path, hand::TraceHeader{source, scene_path_});
  trace_path_ = path;
}

void TeachController::stop_trace() {
  // Closed even when its rename fails (the error then names PATH.partial).
  const std::unique_ptr<hand::TraceRecorder> recorder = std::move(recorder_);
  if (recorder)
    recorder->finish();
}

void TeachController::play_trace(const std::string& path) {
  std::vector<hand::HandSample> samples = hand::read_trace_file(path);
  stop_trace();
  restart();
  trace_ = std::move(samples);
  trace_next_ = 0;
}

std::optional<hand::HandSample> TeachController::advance_trace(
    double t, const std::function<void(const hand::HandSample&)>& divert) {
  std::optional<hand::HandSample> last;
  for (; trace_next_ < trace_.size() && trace_[trace_next_].t <= t; ++trace_next_) {
    if (divert)
      divert(trace_[trace_next_]);
    else
      feed(trace_[trace_next_]);
    last = trace_[trace_next_];
  }
  if (trace_next_ >= trace_.size()) {
    trace_.clear();
    trace_next_ = 0;
  }
  return last;
}

Scene TeachController::program_scene() const {
  const Program& p = program();
  if (p.scene.is_null() || p.scene.empty())
    return scene();
  return parse_scene(p.scene, "program (embedded scene)");
}

RobotModel TeachController::program_robot() const {
  const Program& p = program();
  if (p.robot_name == robot().name && p.tool_length == robot().dims.tool_length)
    return robot();
  return load_program_robot(p);
}

RefineResult TeachController::refine(const RefineOptions& options) {
  const Program p = program();
  const Scene scene = program_scene();
  const RobotModel robot = program_robot();
  RefineResult result =
      refine_program(p, options, workflow::shortcut_check_for(p, &scene, robot, nullptr));
  workspace_->freeze(result.program);
  return result;
}

workflow::TaskVerdict TeachController::verify(std::optional<int> physics_unit_speed) const {
  const Task task{program(), program_scene(), program_robot(), {}};
  workflow::VerifyTaskOptions options;
  options.physics = physics_unit_speed.has_value();
  options.physical.unit_speed = physics_unit_speed.value_or(options.physical.unit_speed);
  return workflow::verify_task(task, options);
}

ExportResult TeachController::export_to(const std::string& path, ExportFormat format) const {
  ExportOptions options;
  options.format = format;
  options.edits = workflow::edits_since_teaching(workspace_->edits());
  ExportResult result = export_program(program(), program_robot(), options);
  if (!result.ok())
    return result;
  // The program and its metadata change together or not at all.
  workflow::write_export(path, result);
  return result;
}

void TeachController::save_program(const std::string& path) const {
  vdt::save_program(path, program());
}

void TeachController::load_program(const std::string& path) {
  Program p = vdt::load_program(path);
  if (p.robot_name != robot().name)
    throw InputError({path, 0, "robot"}, "program is for robot \"" + p.robot_name +
                                             "\", the scene's is \"" + robot().name + "\"");
  workspace_->freeze(std::move(p));
}

void TeachController::open_scene(const std::string& path) {
  Scene scene = load_scene(path);
  RobotModel robot = load_scene_robot(scene);
  stop_trace();
  trace_.clear();
  trace_next_ = 0;
  scene_path_ = path;
  workspace_ =
      std::make_unique<workflow::TeachWorkspace>(std::move(scene), std::move(robot), options_);
}

void TeachController::save_scene(const std::string& path) const {
  write_file_atomically(path, scene().json.dump(2) + "\n");
}

}  // namespace vdt::gui
