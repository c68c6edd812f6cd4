#pragma once
// The current window's back buffer as a PNG: what both windows (the teaching
// window and the drive-unit emulator's) write for a screenshot.

#include <string>

namespace vdt::gui {

/// Writes the back buffer as drawn this frame (width x height pixels of the
/// current GL context) to `path`, rows top-first, opaque.
void write_back_buffer_png(const std::string& path, int width, int height);

}  // namespace vdt::gui
