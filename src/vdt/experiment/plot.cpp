#include "vdt/experiment/plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace vdt::experiment {

namespace {

constexpr int kMarginLeft = 60;    // room for the y tick numbers [pixels]
constexpr int kMarginBottom = 40;  // room for the x tick numbers [pixels]
constexpr int kMarginOther = 20;   // top and right [pixels]
constexpr int kFontScale = 2;      // each font pixel is this many image pixels
constexpr int kDash = 8;           // dash and gap length of dashed lines [pixels]
constexpr Rgb kAxisColour{60, 60, 60};
constexpr Rgb kGridColour{225, 225, 225};

// A 3 x 5 pixel font for the tick numbers: rows top to bottom, 3 bits a row
// (bit 2 the left column).
constexpr std::array<std::array<std::uint8_t, 5>, 12> kGlyphs{{
    {7, 5, 5, 5, 7},  // 0
    {2, 6, 2, 2, 7},  // 1
    {7, 1, 7, 4, 7},  // 2
    {7, 1, 7, 1, 7},  // 3
    {5, 5, 7, 1, 1},  // 4
    {7, 4, 7, 1, 7},  // 5
    {7, 4, 7, 5, 7},  // 6
    {7, 1, 1, 1, 1},  // 7
    {7, 5, 7, 5, 7},  // 8
    {7, 5, 7, 1, 7},  // 9
    {0, 0, 0, 0, 2},  // .
    {0, 0, 7, 0, 0},  // -
}};

class Canvas {
 public:
  Canvas(int w, int h) {
    image_.width = w;
    image_.height = h;
    image_.rgba.assign(static_cast<size_t>(w) * h * 4, 255);
  }
  void put(int x, int y, const Rgb& c) {
    if (x < 0 || y < 0 || x >= image_.width || y >= image_.height)
      return;
    std::uint8_t* p = &image_.rgba[(static_cast<size_t>(y) * image_.width + x) * 4];
    p[0] = c[0];
    p[1] = c[1];
    p[2] = c[2];
  }
  // A line `thickness` pixels wide; dashed: kDash on, kDash off.
  void line(double x0, double y0, double x1, double y1, const Rgb& c, int thickness,
            bool dashed = false) {
    const double length = std::hypot(x1 - x0, y1 - y0);
    const int n = std::max(1, static_cast<int>(std::ceil(length)));
    for (int k = 0; k <= n; ++k) {
      if (dashed && (k / kDash) % 2 == 1)
        continue;
      const double x = x0 + (x1 - x0) * k / n, y = y0 + (y1 - y0) * k / n;
      dot(x, y, c, thickness);
    }
  }
  void dot(double x, double y, const Rgb& c, int size) {
    const int r = size / 2;
    for (int dy = -r; dy <= size - 1 - r; ++dy)
      for (int dx = -r; dx <= size - 1 - r; ++dx)
        put(static_cast<int>(std::lround(x)) + dx, static_cast<int>(std::lround(y)) + dy, c);
  }
  void diamond(double x, double y, const Rgb& c, int radius) {
    for (int dy = -radius; dy <= radius; ++dy)
      for (int dx = -radius; dx <= radius; ++dx)
        if (std::abs(dx) + std::abs(dy) <= radius)
          put(static_cast<int>(std::lround(x)) + dx, static_cast<int>(std::lround(y)) + dy, c);
  }
  // Text of digits, '.' and '-' with its top-left corner at (x, y).
  void text(int x, int y, const std::string& s, const Rgb& c) {
    for (char ch : s) {
      const int g = ch == '.' ? 10 : ch == '-' ? 11 : (ch >= '0' && ch <= '9') ? ch - '0' : -1;
      if (g >= 0)
        for (int row = 0; row < 5; ++row)
          for (int col = 0; col < 3; ++col)
            if (kGlyphs[g][row] & (4 >> col))
              for (int s2 = 0; s2 < kFontScale * kFontScale; ++s2)
                put(x + col * kFontScale + s2 % kFontScale, y + row * kFontScale + s2 / kFontScale,
                    c);
      x += 4 * kFontScale;
    }
  }
  static int text_width(const std::string& s) {
    return static_cast<int>(s.size()) * 4 * kFontScale;
  }
  render::Image take() { return std::move(image_); }

 private:
  render::Image image_;
};

std::string tick_label(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", std::abs(v) < 1e-12 ? 0.0 : v);
  return b;
}

}  // namespace

render::Image plot_lines(const std::vector<PlotLine>& lines,
                         const std::vector<PlotReference>& references, const PlotAxes& a, int width,
                         int height) {
  if (width < 200 || height < 200 || !(a.x_max > a.x_min) || !(a.y_max > a.y_min) ||
      !(a.x_tick > 0) || !(a.y_tick > 0))
    throw std::invalid_argument("plot_lines: bad size or axes");
  Canvas canvas(width, height);
  const double left = kMarginLeft, right = width - kMarginOther;
  const double top = kMarginOther, bottom = height - kMarginBottom;
  const auto px = [&](double x) {
    return left + (x - a.x_min) / (a.x_max - a.x_min) * (right - left);
  };
  const auto py = [&](double y) {
    return bottom - (y - a.y_min) / (a.y_max - a.y_min) * (bottom - top);
  };
  // Grid and tick numbers.
  for (double x = a.x_min; x <= a.x_max + 1e-9; x += a.x_tick) {
    canvas.line(px(x), top, px(x), bottom, kGridColour, 1);
    const std::string t = tick_label(x);
    canvas.text(static_cast<int>(px(x)) - Canvas::text_width(t) / 2, static_cast<int>(bottom) + 10,
                t, kAxisColour);
  }
  for (double y = a.y_min; y <= a.y_max + 1e-9; y += a.y_tick) {
    canvas.line(left, py(y), right, py(y), kGridColour, 1);
    const std::string t = tick_label(y);
    canvas.text(static_cast<int>(left) - 8 - Canvas::text_width(t), static_cast<int>(py(y)) - 5, t,
                kAxisColour);
  }
  canvas.line(left, bottom, right, bottom, kAxisColour, 2);
  canvas.line(left, top, left, bottom, kAxisColour, 2);
  // References, then the lines with their markers.
  for (const PlotReference& r : references) {
    canvas.line(left, py(r.y), right, py(r.y), r.colour, 2, true);
    canvas.diamond(px(r.x), py(r.y), r.colour, 7);
  }
  for (const PlotLine& l : lines)
    for (size_t k = 0; k < l.x.size() && k < l.y.size(); ++k) {
      const double y = std::clamp(l.y[k], a.y_min, a.y_max);
      if (k > 0)
        canvas.line(px(l.x[k - 1]), py(std::clamp(l.y[k - 1], a.y_min, a.y_max)), px(l.x[k]), py(y),
                    l.colour, 3, l.dashed);
      canvas.dot(px(l.x[k]), py(y), l.colour, 7);
    }
  return canvas.take();
}

}  // namespace vdt::experiment
