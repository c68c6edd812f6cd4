#include "emulator_view.hpp"

#include "back_buffer.hpp"

#include <dlfcn.h>
#include <epoxy/gl.h>
#include <link.h>

#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

#include <algorithm>
#include <cstdint>
#include <string_view>
#include <vector>

#include "vdt/core/environment_error.hpp"
#include "vdt/core/units.hpp"
#include "vdt/render/camera.hpp"
#include "vdt/render/renderer.hpp"
#include "vdt/viz/scene_draw.hpp"

namespace vdt::gui {

namespace {

// The last GLFW error, for the message when the window cannot open.
std::string g_glfw_error;
void on_glfw_error(int code, const char* text) {
  g_glfw_error = "GLFW error " + std::to_string(code) + ": " + (text ? text : "");
}

// Mesa's DRI drivers leave allocations behind when glfwTerminate unloads them
// (LeakSanitizer then reports leaks from an unknown module): keep the loaded
// GL libraries mapped until the process ends. (gui_app.cpp does the same for
// the teaching window.)
void keep_gl_drivers_mapped() {
  dl_iterate_phdr(
      [](dl_phdr_info* info, size_t, void*) {
        const std::string_view name = info->dlpi_name ? info->dlpi_name : "";
        if (name.find("_dri.so") != std::string_view::npos ||
            name.find("libGL") != std::string_view::npos ||
            name.find("libgallium") != std::string_view::npos)
          dlopen(info->dlpi_name, RTLD_LAZY | RTLD_NOLOAD | RTLD_NODELETE);
        return 0;
      },
      nullptr);
}

// Width of the status panel [pixels].
constexpr float kPanelWidth = 260.0f;

}  // namespace

/// What lives in the window's GL context.
struct EmulatorView::Gl {
  std::unique_ptr<render::Renderer> renderer;
  render::DrawList list;
  viz::VizOptions viz;
  RobotFrames frames;
  std::vector<Isometry3d> X_WO;  // the objects' poses, refilled each frame
  render::Camera camera;
  bool framed = false;
};

EmulatorView::EmulatorView(const Cell& cell, const EmulatorViewOptions& options)
    : cell_(cell), options_(options), gl_(std::make_unique<Gl>()) {
  const render::CameraView view = render::parse_camera_view(options_.camera);
  glfwSetErrorCallback(on_glfw_error);
  if (!glfwInit())
    throw EnvironmentError("cannot initialise GLFW (no display?): " + g_glfw_error);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  window_ = glfwCreateWindow(options_.width, options_.height, "vdt drive-unit", nullptr, nullptr);
  if (!window_) {
    glfwTerminate();
    throw EnvironmentError("cannot open an OpenGL 3.3 core window: " + g_glfw_error);
  }
  glfwMakeContextCurrent(window_);
  keep_gl_drivers_mapped();
  glfwSwapInterval(0);  // the emulator paces itself

  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;
  ImGui::StyleColorsDark();
  ImGui_ImplGlfw_InitForOpenGL(window_, true);
  ImGui_ImplOpenGL3_Init("#version 330 core");

  render::RenderOptions render_options;
  render_options.msaa_samples = 1;
  render_options.shadow_map_size = options_.shadow_map_size;
  render_options.soft_shadows = false;
  gl_->renderer = std::make_unique<render::Renderer>(render_options);
  gl_->viz.show_hand = false;
  // Framed once on the scene at its start, so the view holds still while the arm moves.
  viz::StaticState state;
  state.q = cell_.q;
  viz::build_draw_list(cell_.robot(), cell_.scene(), state, gl_->viz, gl_->frames, gl_->list);
  gl_->camera = render::camera_preset(view, gl_->list.bounds(),
                                      static_cast<double>(options_.width) / options_.height);
}

EmulatorView::~EmulatorView() {
  glfwMakeContextCurrent(window_);
  gl_->renderer.reset();
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  glfwDestroyWindow(window_);
  glfwTerminate();
}

namespace {

// The status panel: the port, the arm's joints, the hand and the unit's state.
void draw_status_panel(const Cell& cell, const EmulatorStatus& status) {
  ImGui::SetNextWindowPos(ImVec2(8, 8), ImGuiCond_Always);
  ImGui::SetNextWindowSize(ImVec2(kPanelWidth, 0), ImGuiCond_Always);
  ImGui::Begin("drive unit", nullptr, ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoMove);
  ImGui::Text("port %s", status.port.c_str());
  ImGui::Text("commands %ld, t = %.2f s", status.commands, status.time_s);
  ImGui::Text("last: %s", status.last_command.c_str());
  ImGui::Text("ER %d%s", status.error, status.error ? " (error mode)" : "");
  for (int j = 0; j < kNumJoints; ++j)
    ImGui::Text("%s %8.2f deg", cell.robot().joint_names[j].c_str(), rad_to_deg(cell.q[j]));
  const int held = cell.gripper.held;
  ImGui::Text("hand %.1f mm, holds %s", m_to_mm(cell.gripper.opening()),
              held >= 0 ? cell.scene().objects[held].name.c_str() : "nothing");
  ImGui::End();
}

}  // namespace

bool EmulatorView::draw(const EmulatorStatus& status, const std::string& screenshot) {
  glfwMakeContextCurrent(window_);
  glfwPollEvents();
  if (glfwWindowShouldClose(window_))
    return false;
  // The cell as it is now: joints, fingers, parts.
  gl_->X_WO.clear();
  for (size_t i = 0; i < cell_.scene().objects.size(); ++i)
    gl_->X_WO.push_back(cell_.object_pose(static_cast<int>(i)));
  viz::StaticState state;
  state.q = cell_.q;
  state.finger_travel = cell_.gripper.travel;
  state.X_WO = gl_->X_WO;
  state.held = cell_.gripper.held;
  viz::build_draw_list(cell_.robot(), cell_.scene(), state, gl_->viz, gl_->frames, gl_->list);

  int width = 0, height = 0;
  glfwGetFramebufferSize(window_, &width, &height);
  ImGui_ImplOpenGL3_NewFrame();
  ImGui_ImplGlfw_NewFrame();
  ImGui::NewFrame();
  draw_status_panel(cell_, status);
  ImGui::Render();
  if (width > 0 && height > 0) {
    gl_->renderer->render(gl_->list, gl_->camera, width, height);
    glViewport(0, 0, width, height);
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
    if (!screenshot.empty())
      write_back_buffer(screenshot, width, height);
  }
  glfwSwapBuffers(window_);
  return true;
}

void EmulatorView::write_back_buffer(const std::string& path, int width, int height) {
  write_back_buffer_png(path, width, height);
}

}  // namespace vdt::gui
