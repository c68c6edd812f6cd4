// PNG output through stb_image_write. The implementation is compiled here,
// static, so it cannot clash with another module that also embeds stb.

#include <cassert>
#include <stdexcept>
#include <string>

#include "vdt/core/atomic_file.hpp"
#include "vdt/render/renderer.hpp"

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wsign-compare"
#pragma GCC diagnostic ignored "-Wunused-parameter"
#define STB_IMAGE_WRITE_STATIC
#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb_image_write.h>
#pragma GCC diagnostic pop

namespace vdt::render {

const std::uint8_t* Image::pixel(int x, int y) const {
  assert(x >= 0 && x < width && y >= 0 && y < height);
  return rgba.data() + (static_cast<std::size_t>(y) * width + x) * 4;
}

void write_png(const std::string& path, const Image& image) {
  // The image must be non-empty and hold exactly width * height pixels.
  const std::size_t expected = static_cast<std::size_t>(image.width > 0 ? image.width : 0) *
                               static_cast<std::size_t>(image.height > 0 ? image.height : 0) * 4;
  if (image.width <= 0 || image.height <= 0 || image.rgba.size() != expected) {
    throw std::runtime_error("write_png: cannot write " + path + ": image is " +
                             std::to_string(image.width) + " x " + std::to_string(image.height) +
                             " with " + std::to_string(image.rgba.size()) + " bytes");
  }
  // stb encodes into memory; the file is then written atomically (never
  // through a symlink at `path`, never half-written).
  std::string encoded;
  const auto append = [](void* context, void* data, int size) {
    static_cast<std::string*>(context)->append(static_cast<const char*>(data),
                                               static_cast<std::size_t>(size));
  };
  if (stbi_write_png_to_func(append, &encoded, image.width, image.height, 4, image.rgba.data(),
                             image.width * 4) == 0) {
    throw std::runtime_error("write_png: cannot encode " + path);
  }
  write_file_atomically(path, encoded);
}

}  // namespace vdt::render
