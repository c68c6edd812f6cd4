# vdt_gui: the teaching window (GLFW, OpenGL 3.3 core, Dear ImGui) as a library
# that `vdt gui` runs. A thin client of the libraries: viz builds the draw
# list, render draws it, teach / program / verify do the work.
find_package(glfw3 3.3 REQUIRED)
pkg_check_modules(GUI_EPOXY REQUIRED IMPORTED_TARGET epoxy)
# Dear ImGui 1.86 (libimgui-dev: libimgui.a, which needs libstb's font packer).
pkg_check_modules(GUI_IMGUI REQUIRED IMPORTED_TARGET imgui)
find_path(VDT_IMGUI_INCLUDE_DIR imgui.h PATH_SUFFIXES imgui REQUIRED)
# Debian ships the platform and renderer backends as sources; they are built here.
set(VDT_IMGUI_BACKENDS_DIR "/usr/share/doc/libimgui-dev/examples/backends" CACHE PATH
    "Directory holding imgui_impl_glfw.cpp and imgui_impl_opengl3.cpp")
set(imgui_backends ${VDT_IMGUI_BACKENDS_DIR}/imgui_impl_glfw.cpp ${VDT_IMGUI_BACKENDS_DIR}/imgui_impl_opengl3.cpp)
set_source_files_properties(${imgui_backends} PROPERTIES COMPILE_OPTIONS "-w")
# The OpenGL 3 backend takes its GL functions from libepoxy (as the renderer
# does) instead of 1.86's bundled gl3w loader, which writes one pointer past
# its table (index 53 of GL3WglProc ptr[53]; caught by UBSan).
set_source_files_properties(${VDT_IMGUI_BACKENDS_DIR}/imgui_impl_opengl3.cpp PROPERTIES
  COMPILE_DEFINITIONS IMGUI_IMPL_OPENGL_LOADER_CUSTOM
  COMPILE_OPTIONS "-w;-include;epoxy/gl.h")

add_library(vdt_gui
  operator_input.cpp
  orbit_camera.cpp
  script.cpp
  teach_controller.cpp
  live_input.cpp
  program_replay.cpp
  gui_app.cpp
  panels.cpp
  emulator_view.cpp
  program_panel.cpp
  back_buffer.cpp
  commands.cpp
  ${imgui_backends})
add_library(vdt::gui ALIAS vdt_gui)
target_include_directories(vdt_gui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(vdt_gui SYSTEM PRIVATE ${VDT_IMGUI_INCLUDE_DIR} ${VDT_IMGUI_INCLUDE_DIR}/backends)
target_link_libraries(vdt_gui
  PUBLIC vdt::viz vdt::workflow vdt::program vdt::movemaster vdt::physics
  PRIVATE PkgConfig::GUI_IMGUI glfw PkgConfig::GUI_EPOXY ${CMAKE_DL_LIBS})
# Where a relative scene path is looked up when it is not found from the working directory.
target_compile_definitions(vdt_gui PRIVATE VDT_GUI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
