#include "teach_controller.hpp"

#include "vdt/core/atomic_file.hpp"
#include "vdt/core/error.hpp"
#include "vdt/program/program_io.hpp"

namespace vdt::gui {

Isometry3d palm_on_robot_hand(const TeachSession& session) {
  const Isometry3d X_WF = session.frames().X_WT * session.robot().X_FT().inverse();
  return X_WF * make_pose(Vector3d(0.03, 0, 0));
}

TeachOptions TeachController::default_options() {
  TeachOptions options;
  options.filter = true;
  return options;
}

TeachController::TeachController(const std::string& scene_path, TeachOptions options)
    : scene_path_(scene_path),
      scene_(load_scene(scene_path)),
      robot_(load_scene_robot(scene_)),
      options_(options) {
  restart();
}

void TeachController::restart() {
  session_ = std::make_unique<TeachSession>(robot_, scene_, options_);
  history_.clear();
  binding_starts_.clear();
  frozen_.reset();
}

void TeachController::feed(const hand::HandSample& sample) {
  // A segment starts where the robot's hand becomes bound.
  const bool was_bound = session_->state().bound;
  session_->step(sample);
  history_.push_back(sample);
  if (!was_bound && session_->state().bound)
    binding_starts_.push_back(history_.size() - 1);
}

void TeachController::step(const hand::HandSample& sample) {
  feed(sample);
  if (trace_writer_)
    trace_writer_->write(sample);
}

std::optional<hand::HandSample> TeachController::undo_last_segment() {
  if (binding_starts_.empty())
    return std::nullopt;
  // Replay everything before the last binding into a fresh session.
  const size_t keep = binding_starts_.back();
  std::vector<hand::HandSample> replay(history_.begin(), history_.begin() + keep);
  restart();
  for (const hand::HandSample& s : replay)
    feed(s);
  if (replay.empty())
    return hand::HandSample{};
  return replay.back();
}

void TeachController::start_trace(const std::string& path) {
  stop_trace();
  auto file = std::make_unique<std::ofstream>(path, std::ios::binary | std::ios::trunc);
  if (!*file)
    throw InputError({path}, "cannot open the trace file for writing");
  trace_file_ = std::move(file);
  trace_writer_ = std::make_unique<hand::TraceWriter>(*trace_file_, true);
  trace_writer_->write_header({"vdt gui (mouse and keyboard)", scene_path_});
  trace_path_ = path;
}

void TeachController::stop_trace() {
  trace_writer_.reset();
  trace_file_.reset();
}

void TeachController::play_trace(const std::string& path) {
  std::vector<hand::HandSample> samples = hand::read_trace_file(path);
  stop_trace();
  restart();
  trace_ = std::move(samples);
  trace_next_ = 0;
}

std::optional<hand::HandSample> TeachController::advance_trace(double t) {
  std::optional<hand::HandSample> last;
  for (; trace_next_ < trace_.size() && trace_[trace_next_].t <= t; ++trace_next_) {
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
    return scene_;
  return parse_scene(p.scene, "program (embedded scene)");
}

RobotModel TeachController::program_robot() const {
  const Program& p = program();
  if (p.robot_name == robot_.name && p.tool_length == robot_.dims.tool_length)
    return robot_;
  return load_program_robot(p);
}

RefineResult TeachController::refine(const RefineOptions& options) {
  const Program p = program();
  const Scene scene = program_scene();
  RefineResult result =
      refine_program(p, options, replay_shortcut_check(p, scene, program_robot()));
  frozen_ = result.program;
  return result;
}

VerifyReport TeachController::verify() const {
  return verify_program(program(), program_scene(), program_robot());
}

ExportResult TeachController::export_to(const std::string& path, ExportFormat format) const {
  ExportOptions options;
  options.format = format;
  ExportResult result = export_program(program(), program_robot(), options);
  if (!result.ok())
    return result;
  if (result.meta.empty())
    write_file_atomically(path, result.text);
  else
    write_files_atomically({{path, result.text}, {path + ".meta.json", result.meta}});
  return result;
}

void TeachController::save_program(const std::string& path) const {
  vdt::save_program(path, program());
}

void TeachController::load_program(const std::string& path) {
  Program p = vdt::load_program(path);
  if (p.robot_name != robot_.name)
    throw InputError({path, 0, "robot"}, "program is for robot \"" + p.robot_name +
                                             "\", the scene's is \"" + robot_.name + "\"");
  frozen_ = std::move(p);
}

void TeachController::open_scene(const std::string& path) {
  Scene scene = load_scene(path);
  RobotModel robot = load_scene_robot(scene);
  stop_trace();
  trace_.clear();
  trace_next_ = 0;
  scene_path_ = path;
  scene_ = std::move(scene);
  robot_ = std::move(robot);
  restart();
}

void TeachController::save_scene(const std::string& path) const {
  write_file_atomically(path, scene_.json.dump(2) + "\n");
}

}  // namespace vdt::gui
