#include "back_buffer.hpp"

#include <epoxy/gl.h>

#include <algorithm>
#include <cstdint>
#include <vector>

#include "vdt/render/renderer.hpp"

namespace vdt::gui {

void write_back_buffer_png(const std::string& path, int width, int height) {
  // GL reads rows bottom-first; the PNG is top-first.
  render::Image image;
  image.width = width;
  image.height = height;
  image.rgba.resize(static_cast<size_t>(width) * height * 4);
  std::vector<std::uint8_t> rows(image.rgba.size());
  glReadBuffer(GL_BACK);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, rows.data());
  const size_t stride = static_cast<size_t>(width) * 4;
  for (int y = 0; y < height; ++y)
    std::copy_n(rows.data() + (height - 1 - y) * stride, stride, image.rgba.data() + y * stride);
  for (size_t i = 3; i < image.rgba.size(); i += 4)
    image.rgba[i] = 255;
  render::write_png(path, image);
}

}  // namespace vdt::gui
