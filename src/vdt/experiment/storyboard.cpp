#include "vdt/experiment/storyboard.hpp"

#include <algorithm>
#include <cstdio>

#include "vdt/render/camera.hpp"
#include "vdt/render/renderer.hpp"
#include "vdt/robot/kinematics.hpp"
#include "vdt/viz/scene_draw.hpp"

namespace vdt::experiment::internal {

namespace {

constexpr double kFrameMargin = 0.025;  // room around the parts of interest [m]
constexpr double kFill = 0.85;          // they fill this share of the frame
constexpr double kAboveTool = 0.060;    // with the tool: this much of the hand above it [m]
constexpr int kAfterGrasp = 90;         // "being moved": samples after the grasp (0.75 s)
constexpr int kBeforeRelease = 15;      // "being placed": samples before the release
constexpr int kAfterRelease = 40;       // "placed": samples after it

// One picture: when, what it says, which objects it frames (empty: the whole
// scene with the arm), whether it frames the tool too and looks from above.
struct Key {
  int sample = 0;
  std::string caption;
  std::vector<int> objects;
  bool with_tool = false;
  bool top = false;
};

// The objects a goal involves.
std::vector<int> goal_objects(const Scene& scene, const Goal& g) {
  std::vector<int> out{scene.find(g.object)};
  for (const std::string& name : {g.support, g.hole})
    if (!name.empty())
      out.push_back(scene.find(name));
  for (const std::string& name : g.with)
    out.push_back(scene.find(name));
  return out;
}

std::vector<Key> key_states(const Scene& scene, const Taught& taught, int n, bool top_at_goal) {
  std::vector<Key> keys{{0, "initial state", {}, false, false}};
  for (size_t k = 0; k < taught.grasp_samples.size(); ++k) {
    const std::vector<int> parts =
        k < scene.goals.size() ? goal_objects(scene, scene.goals[k]) : std::vector<int>{};
    const std::string part = "part " + std::to_string(k + 1);
    const int g = taught.grasp_samples[k];
    keys.push_back({std::min(n - 1, g + kAfterGrasp),
                    part + " picked up, being moved",
                    {parts.empty() ? -1 : parts.front()},
                    true,
                    false});
    if (k < taught.release_samples.size()) {
      const int r = taught.release_samples[k];
      keys.push_back({std::max(0, r - kBeforeRelease), part + " being placed", parts, true, false});
      keys.push_back({std::min(n - 1, r + kAfterRelease), part + " placed, gripper opened", parts,
                      false, false});
    }
  }
  std::vector<int> all_goals;
  for (const Goal& g : scene.goals)
    for (int i : goal_objects(scene, g))
      all_goals.push_back(i);
  for (int c : taught.capture_samples) {
    keys.push_back(
        {std::max(0, c - 3), "auxiliary lines crossing, before alignment", all_goals, true, false});
    keys.push_back({std::min(n - 1, c + 20), "auxiliary lines aligned", all_goals, true, false});
  }
  keys.push_back(
      {n - 1,
       top_at_goal ? "goal state, from above (the arm over the parts cut away)" : "goal state",
       all_goals, false, top_at_goal});
  for (Key& k : keys)
    k.objects.erase(std::remove(k.objects.begin(), k.objects.end(), -1), k.objects.end());
  std::stable_sort(keys.begin(), keys.end(),
                   [](const Key& a, const Key& b) { return a.sample < b.sample; });
  return keys;
}

// The corners of object i's bounding box at its current pose.
void extend_by_object(Eigen::AlignedBox3d& box, const SceneObject& o, const Isometry3d& X_WO) {
  const Vector3d half = o.shape == ObjectShape::Cylinder
                            ? Vector3d(o.radius, o.radius, 0)
                            : Vector3d(0.5 * o.size.x(), 0.5 * o.size.y(), 0);
  for (int c = 0; c < 8; ++c) {
    const Vector3d p((c & 1 ? 1 : -1) * half.x(), (c & 2 ? 1 : -1) * half.y(),
                     c & 4 ? o.height() : 0.0);
    box.extend(X_WO * p);
  }
}

// From above for the goal when asked (Fig. 9(f)); while the hand holds the
// part, level and across the arm, so the part under the fingers is not hidden
// by the hand above it; otherwise from above the front-right.
render::CameraView key_view(const Key& key, const Isometry3d& X_WT) {
  if (key.top)
    return render::CameraView::kTop;
  if (!key.with_tool)
    return render::CameraView::kIso;
  const Vector3d p = X_WT.translation();
  return std::abs(p.x()) > std::abs(p.y()) ? render::CameraView::kFront : render::CameraView::kSide;
}

render::Camera key_camera(const Key& key, const RobotModel& robot, const TeachSession& session,
                          double aspect) {
  const Scene& scene = session.scene();
  Eigen::AlignedBox3d box;
  if (key.objects.empty()) {
    // The whole scene with the arm: the objects, the base, the height the arm works at.
    for (size_t i = 0; i < scene.objects.size(); ++i)
      extend_by_object(box, scene.objects[i], session.object_pose(static_cast<int>(i)));
    box.extend(Vector3d(0, 0, 0));
    box.extend(Vector3d(0, 0, 0.35));
  } else {
    for (int i : key.objects)
      extend_by_object(box, scene.objects[i], session.object_pose(i));
    if (key.with_tool) {
      // The fingertips and some of the fingers and hand above them.
      const Vector3d p_WT = tool_pose(robot, session.state().q).translation();
      box.extend(p_WT);
      box.extend(p_WT + Vector3d(0, 0, kAboveTool));
    }
  }
  box.min().array() -= kFrameMargin;
  box.max().array() += kFrameMargin;
  render::Camera camera =
      render::camera_preset(key_view(key, tool_pose(robot, session.state().q)), box, aspect, kFill);
  // From above, whatever is higher than the parts (the arm over them) is cut
  // away by the near plane, so the bird's-eye view shows the parts.
  if (key.top && camera.eye.z() - box.max().z() > camera.near)
    camera.near = camera.eye.z() - box.max().z();
  return camera;
}

}  // namespace

std::vector<std::string> storyboard(const RobotModel& robot, const Scene& scene,
                                    const std::vector<hand::HandSample>& trace,
                                    const TeachOptions& options, const Taught& taught,
                                    const StoryOptions& story, const std::filesystem::path& dir) {
  const int n = static_cast<int>(trace.size());
  const std::vector<Key> keys = key_states(scene, taught, n, story.top_at_goal);
  render::HeadlessContext context;
  render::Renderer renderer(render::RenderOptions{});
  TeachSession session(robot, scene, options);
  viz::VizOptions vopt;
  vopt.show_hand = story.show_hand;
  render::DrawList list;
  std::vector<std::string> files;
  size_t next = 0;
  for (int i = 0; i < n && next < keys.size(); ++i) {
    session.step(trace[i]);
    for (; next < keys.size() && keys[next].sample == i; ++next) {
      viz::build_draw_list(session, vopt, list);
      const render::Camera camera =
          key_camera(keys[next], robot, session, double(story.width) / story.height);
      char name[64];
      std::snprintf(name, sizeof name, "story_%c.png", static_cast<char>('a' + next));
      render::write_png((dir / name).string(),
                        renderer.render_to_image(list, camera, story.width, story.height));
      files.push_back(std::string(name) + ": " + keys[next].caption);
    }
  }
  return files;
}

}  // namespace vdt::experiment::internal
