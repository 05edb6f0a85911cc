#include "Plot.hpp"

#include <png.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <stdexcept>

namespace cfddem::orch::plot {

namespace {
// 5x7 glyphs, one byte per row, bit 4 = leftmost column. Lower case is drawn as upper case.
const std::map<char, std::array<uint8_t, 7>>& font() {
  static const std::map<char, std::array<uint8_t, 7>> f = {
    {'%', {0x18, 0x19, 0x02, 0x04, 0x08, 0x13, 0x03}},
    {'(', {0x02, 0x04, 0x08, 0x08, 0x08, 0x04, 0x02}},
    {')', {0x08, 0x04, 0x02, 0x02, 0x02, 0x04, 0x08}},
    {'*', {0x00, 0x15, 0x0e, 0x1f, 0x0e, 0x15, 0x00}},
    {'+', {0x00, 0x04, 0x04, 0x1f, 0x04, 0x04, 0x00}},
    {',', {0x00, 0x00, 0x00, 0x00, 0x0c, 0x04, 0x08}},
    {'-', {0x00, 0x00, 0x00, 0x1f, 0x00, 0x00, 0x00}},
    {'.', {0x00, 0x00, 0x00, 0x00, 0x00, 0x0c, 0x0c}},
    {'/', {0x01, 0x01, 0x02, 0x04, 0x08, 0x10, 0x10}},
    {'0', {0x0e, 0x11, 0x13, 0x15, 0x19, 0x11, 0x0e}},
    {'1', {0x04, 0x0c, 0x04, 0x04, 0x04, 0x04, 0x0e}},
    {'2', {0x0e, 0x11, 0x01, 0x02, 0x04, 0x08, 0x1f}},
    {'3', {0x1f, 0x02, 0x04, 0x02, 0x01, 0x11, 0x0e}},
    {'4', {0x02, 0x06, 0x0a, 0x12, 0x1f, 0x02, 0x02}},
    {'5', {0x1f, 0x10, 0x1e, 0x01, 0x01, 0x11, 0x0e}},
    {'6', {0x06, 0x08, 0x10, 0x1e, 0x11, 0x11, 0x0e}},
    {'7', {0x1f, 0x01, 0x02, 0x04, 0x08, 0x08, 0x08}},
    {'8', {0x0e, 0x11, 0x11, 0x0e, 0x11, 0x11, 0x0e}},
    {'9', {0x0e, 0x11, 0x11, 0x0f, 0x01, 0x02, 0x0c}},
    {':', {0x00, 0x0c, 0x0c, 0x00, 0x0c, 0x0c, 0x00}},
    {'<', {0x02, 0x04, 0x08, 0x10, 0x08, 0x04, 0x02}},
    {'=', {0x00, 0x00, 0x1f, 0x00, 0x1f, 0x00, 0x00}},
    {'>', {0x08, 0x04, 0x02, 0x01, 0x02, 0x04, 0x08}},
    {'A', {0x0e, 0x11, 0x11, 0x1f, 0x11, 0x11, 0x11}},
    {'B', {0x1e, 0x11, 0x11, 0x1e, 0x11, 0x11, 0x1e}},
    {'C', {0x0e, 0x11, 0x10, 0x10, 0x10, 0x11, 0x0e}},
    {'D', {0x1e, 0x11, 0x11, 0x11, 0x11, 0x11, 0x1e}},
    {'E', {0x1f, 0x10, 0x10, 0x1e, 0x10, 0x10, 0x1f}},
    {'F', {0x1f, 0x10, 0x10, 0x1e, 0x10, 0x10, 0x10}},
    {'G', {0x0e, 0x11, 0x10, 0x17, 0x11, 0x11, 0x0f}},
    {'H', {0x11, 0x11, 0x11, 0x1f, 0x11, 0x11, 0x11}},
    {'I', {0x0e, 0x04, 0x04, 0x04, 0x04, 0x04, 0x0e}},
    {'J', {0x07, 0x02, 0x02, 0x02, 0x02, 0x12, 0x0c}},
    {'K', {0x11, 0x12, 0x14, 0x18, 0x14, 0x12, 0x11}},
    {'L', {0x10, 0x10, 0x10, 0x10, 0x10, 0x10, 0x1f}},
    {'M', {0x11, 0x1b, 0x15, 0x15, 0x11, 0x11, 0x11}},
    {'N', {0x11, 0x11, 0x19, 0x15, 0x13, 0x11, 0x11}},
    {'O', {0x0e, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0e}},
    {'P', {0x1e, 0x11, 0x11, 0x1e, 0x10, 0x10, 0x10}},
    {'Q', {0x0e, 0x11, 0x11, 0x11, 0x15, 0x12, 0x0d}},
    {'R', {0x1e, 0x11, 0x11, 0x1e, 0x14, 0x12, 0x11}},
    {'S', {0x0f, 0x10, 0x10, 0x0e, 0x01, 0x01, 0x1e}},
    {'T', {0x1f, 0x04, 0x04, 0x04, 0x04, 0x04, 0x04}},
    {'U', {0x11, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0e}},
    {'V', {0x11, 0x11, 0x11, 0x11, 0x11, 0x0a, 0x04}},
    {'W', {0x11, 0x11, 0x11, 0x15, 0x15, 0x15, 0x0a}},
    {'X', {0x11, 0x11, 0x0a, 0x04, 0x0a, 0x11, 0x11}},
    {'Y', {0x11, 0x11, 0x0a, 0x04, 0x04, 0x04, 0x04}},
    {'Z', {0x1f, 0x01, 0x02, 0x04, 0x08, 0x10, 0x1f}},
    {'[', {0x0e, 0x08, 0x08, 0x08, 0x08, 0x08, 0x0e}},
    {']', {0x0e, 0x02, 0x02, 0x02, 0x02, 0x02, 0x0e}},
    {'^', {0x04, 0x0a, 0x11, 0x00, 0x00, 0x00, 0x00}},
    {'_', {0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x1f}},

  };
  return f;
}

const Rgb kPalette[] = {{31, 119, 180}, {214, 39, 40}, {44, 160, 44}, {255, 127, 14},
                        {148, 103, 189}, {140, 86, 75}, {227, 119, 194}, {23, 190, 207}};
}  // namespace

Canvas::Canvas(int w, int h, Rgb bg) : w_(w), h_(h), px_(static_cast<size_t>(w) * h * 3), depth_(static_cast<size_t>(w) * h, -1e300) {
  for (size_t i = 0; i < static_cast<size_t>(w) * h; ++i)
    for (int c = 0; c < 3; ++c) px_[3 * i + c] = bg[c];
}

void Canvas::set(int x, int y, Rgb c) {
  if (x < 0 || y < 0 || x >= w_ || y >= h_) return;
  const size_t i = (static_cast<size_t>(y) * w_ + x) * 3;
  px_[i] = c[0];
  px_[i + 1] = c[1];
  px_[i + 2] = c[2];
}

void Canvas::depthSet(int x, int y, double depth, Rgb c) {
  if (x < 0 || y < 0 || x >= w_ || y >= h_) return;
  double& d = depth_[static_cast<size_t>(y) * w_ + x];
  if (depth <= d) return;
  d = depth;
  set(x, y, c);
}

void Canvas::line(double x0, double y0, double x1, double y1, Rgb c, int thickness) {
  const double len = std::max(std::fabs(x1 - x0), std::fabs(y1 - y0));
  const int n = std::max(1, static_cast<int>(std::ceil(len)));
  const int h = thickness / 2;
  for (int s = 0; s <= n; ++s) {
    const double t = static_cast<double>(s) / n;
    const int x = static_cast<int>(std::lround(x0 + t * (x1 - x0))), y = static_cast<int>(std::lround(y0 + t * (y1 - y0)));
    for (int dy = -h; dy <= thickness - 1 - h; ++dy)
      for (int dx = -h; dx <= thickness - 1 - h; ++dx) set(x + dx, y + dy, c);
  }
}

void Canvas::rect(int x0, int y0, int x1, int y1, Rgb c) {
  for (int y = std::min(y0, y1); y <= std::max(y0, y1); ++y)
    for (int x = std::min(x0, x1); x <= std::max(x0, x1); ++x) set(x, y, c);
}

void Canvas::disc(double cx, double cy, double r, Rgb c) {
  for (int y = static_cast<int>(std::floor(cy - r)); y <= static_cast<int>(std::ceil(cy + r)); ++y)
    for (int x = static_cast<int>(std::floor(cx - r)); x <= static_cast<int>(std::ceil(cx + r)); ++x)
      if ((x - cx) * (x - cx) + (y - cy) * (y - cy) <= r * r) set(x, y, c);
}

int Canvas::text(int x, int y, const std::string& s, Rgb c, int scale, bool vertical) {
  int pos = 0;
  for (char ch : s) {
    const char up = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
    auto it = font().find(up);
    if (it != font().end()) {
      for (int row = 0; row < 7; ++row)
        for (int col = 0; col < 5; ++col) {
          if (!(it->second[row] & (1 << (4 - col)))) continue;
          for (int sy = 0; sy < scale; ++sy)
            for (int sx = 0; sx < scale; ++sx) {
              const int gx = pos + col * scale + sx, gy = row * scale + sy;
              if (vertical) set(x + gy, y - gx, c);
              else set(x + gx, y + gy, c);
            }
        }
    }
    pos += 6 * scale;
  }
  return pos;
}

void Canvas::save(const std::string& file) const {
  std::unique_ptr<FILE, int (*)(FILE*)> fp(std::fopen(file.c_str(), "wb"), &std::fclose);
  if (!fp) throw std::runtime_error(file + ": cannot open for writing");
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) {
    png_destroy_write_struct(&png, &info);
    throw std::runtime_error(file + ": libpng initialisation failed");
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw std::runtime_error(file + ": PNG write failed");
  }
  png_init_io(png, fp.get());
  png_set_IHDR(png, info, static_cast<png_uint_32>(w_), static_cast<png_uint_32>(h_), 8, PNG_COLOR_TYPE_RGB,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int y = 0; y < h_; ++y) png_write_row(png, const_cast<png_bytep>(&px_[static_cast<size_t>(y) * w_ * 3]));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
}

std::vector<double> niceTicks(double lo, double hi, int target) {
  if (!(hi > lo)) hi = lo + (lo == 0 ? 1.0 : std::fabs(lo) * 0.1);
  const double raw = (hi - lo) / std::max(1, target);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (m * mag >= raw) {
      step = m * mag;
      break;
    }
  std::vector<double> t;
  for (double v = std::ceil(lo / step - 1e-9) * step; v <= hi + 1e-9 * step; v += step)
    t.push_back(std::fabs(v) < 1e-12 * step ? 0.0 : v);
  return t;
}

std::string tickLabel(double v, double step) {
  char buf[32];
  const double a = std::max(std::fabs(v), step);
  if (a >= 1e5 || a < 1e-3) std::snprintf(buf, sizeof buf, "%.3g", v);
  else {
    const int dec = std::max(0, static_cast<int>(std::ceil(-std::log10(step) + 1e-9)));
    std::snprintf(buf, sizeof buf, "%.*f", std::min(dec, 6), v);
  }
  return buf;
}

namespace {
struct Frame {
  int left = 110, right = 30, top = 50, bottom = 80, w = 900, h = 600;
  double x0, x1, y0, y1;
  double px(double x) const { return left + (x - x0) / (x1 - x0) * (w - left - right); }
  double py(double y) const { return h - bottom - (y - y0) / (y1 - y0) * (h - top - bottom); }
};

void axes(Canvas& c, const Frame& f, const std::string& title, const std::string& xlabel, const std::string& ylabel,
          const std::vector<double>& xt, const std::vector<double>& yt, bool integerX) {
  const Rgb black{0, 0, 0}, grid{225, 225, 225};
  const double xs = xt.size() > 1 ? xt[1] - xt[0] : 1.0, ys = yt.size() > 1 ? yt[1] - yt[0] : 1.0;
  for (double v : yt) {
    c.line(f.left, f.py(v), f.w - f.right, f.py(v), grid);
    const std::string l = tickLabel(v, ys);
    c.text(f.left - 8 - Canvas::textWidth(l), static_cast<int>(f.py(v)) - 7, l, black);
  }
  for (double v : xt) {
    c.line(f.px(v), f.top, f.px(v), f.h - f.bottom, grid);
    const std::string l = integerX ? std::to_string(static_cast<long>(std::lround(v))) : tickLabel(v, xs);
    c.text(static_cast<int>(f.px(v)) - Canvas::textWidth(l) / 2, f.h - f.bottom + 8, l, black);
  }
  c.line(f.left, f.top, f.left, f.h - f.bottom, black, 2);
  c.line(f.left, f.h - f.bottom, f.w - f.right, f.h - f.bottom, black, 2);
  c.text((f.w - Canvas::textWidth(title, 3)) / 2, 10, title, black, 3);
  c.text((f.left + f.w - f.right - Canvas::textWidth(xlabel)) / 2, f.h - 35, xlabel, black);
  c.text(12, (f.top + f.h - f.bottom + Canvas::textWidth(ylabel)) / 2, ylabel, black, 2, true);
}
}  // namespace

void linePlot(const std::string& file, const std::string& title, const std::string& xlabel, const std::string& ylabel,
              const std::vector<Series>& series, bool markers) {
  double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
  for (const auto& s : series)
    for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      xmin = std::min(xmin, s.x[i]);
      xmax = std::max(xmax, s.x[i]);
      ymin = std::min(ymin, s.y[i]);
      ymax = std::max(ymax, s.y[i]);
    }
  if (xmin > xmax) xmin = 0, xmax = 1, ymin = 0, ymax = 1;
  if (ymin == ymax) ymin -= 0.5 * (std::fabs(ymin) + 1e-30), ymax += 0.5 * (std::fabs(ymax) + 1e-30);
  const auto xt = niceTicks(xmin, xmax), yt = niceTicks(ymin, ymax);
  Frame f;
  f.x0 = std::min(xmin, xt.front());
  f.x1 = std::max(xmax, xt.back());
  f.y0 = std::min(ymin, yt.front());
  f.y1 = std::max(ymax, yt.back());
  if (f.x1 == f.x0) f.x1 = f.x0 + 1;
  if (f.y1 == f.y0) f.y1 = f.y0 + 1;
  Canvas c(f.w, f.h);
  axes(c, f, title, xlabel, ylabel, xt, yt, false);
  for (size_t k = 0; k < series.size(); ++k) {
    const Rgb col = kPalette[k % 8];
    const auto& s = series[k];
    for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      if (markers) c.disc(f.px(s.x[i]), f.py(s.y[i]), 5, col);
      if (i + 1 < s.x.size() && std::isfinite(s.x[i + 1]) && std::isfinite(s.y[i + 1]))
        c.line(f.px(s.x[i]), f.py(s.y[i]), f.px(s.x[i + 1]), f.py(s.y[i + 1]), col, 3);
    }
    if (series.size() > 1 || !s.name.empty()) {
      const int ly = f.top + 10 + static_cast<int>(k) * 22;
      c.rect(f.w - f.right - 260, ly + 4, f.w - f.right - 236, ly + 9, col);
      c.text(f.w - f.right - 228, ly, s.name, {0, 0, 0});
    }
  }
  c.save(file);
}

void barPlot(const std::string& file, const std::string& title, const std::string& xlabel, const std::string& ylabel,
             const std::vector<double>& values) {
  double ymax = 0;
  for (double v : values) ymax = std::max(ymax, v);
  if (ymax <= 0) ymax = 1;
  const auto yt = niceTicks(0, ymax);
  const size_t n = std::max<size_t>(1, values.size());
  std::vector<double> xt;
  const size_t every = n > 16 ? (n + 15) / 16 : 1;
  for (size_t i = 0; i < n; i += every) xt.push_back(static_cast<double>(i));
  Frame f;
  f.x0 = -0.6;
  f.x1 = static_cast<double>(n) - 0.4;
  f.y0 = 0;
  f.y1 = std::max(ymax, yt.back());
  Canvas c(f.w, f.h);
  axes(c, f, title, xlabel, ylabel, xt, yt, true);
  for (size_t i = 0; i < values.size(); ++i) {
    const double x = static_cast<double>(i);
    c.rect(static_cast<int>(f.px(x - 0.35)), static_cast<int>(f.py(values[i])), static_cast<int>(f.px(x + 0.35)),
           static_cast<int>(f.py(0)) - 1, kPalette[0]);
  }
  c.save(file);
}

void spherePicture(const std::string& file, const std::string& title, const SphereSet& s, int view,
                   const std::array<double, 3>& lo, const std::array<double, 3>& hi, int pixelsPerUnit) {
  const int ha = view == 0 ? 1 : 0, va = view == 2 ? 1 : 2;  // horizontal and vertical axes
  const double W = hi[ha] - lo[ha], H = hi[va] - lo[va];
  const double scale = pixelsPerUnit > 0 ? pixelsPerUnit : 700.0 / std::max(W, H);
  const int pad = 50;
  const int w = static_cast<int>(W * scale) + 2 * pad, h = static_cast<int>(H * scale) + 2 * pad;
  Canvas c(w, h, {250, 250, 250});
  const double lx = -0.4, ly = -0.5, lz = 0.77;  // light direction (towards the viewer)
  for (size_t i = 0; i < s.radius.size(); ++i) {
    const double cx = pad + (s.centre[i][ha] - lo[ha]) * scale;
    const double cy = h - pad - (s.centre[i][va] - lo[va]) * scale;
    const double r = s.radius[i] * scale;
    const double depthC = -s.centre[i][view];  // looking along +axis: smaller coordinate is nearer
    for (int y = static_cast<int>(std::floor(cy - r)); y <= static_cast<int>(std::ceil(cy + r)); ++y)
      for (int x = static_cast<int>(std::floor(cx - r)); x <= static_cast<int>(std::ceil(cx + r)); ++x) {
        const double dx = (x - cx) / r, dy = (y - cy) / r;
        const double q = 1 - dx * dx - dy * dy;
        if (q < 0) continue;
        const double dz = std::sqrt(q);
        const double shade = std::clamp(0.25 + 0.75 * (dx * lx + dy * ly + dz * lz), 0.15, 1.0);
        Rgb col = s.colour[i];
        for (auto& ch : col) ch = static_cast<uint8_t>(std::min(255.0, ch * shade));
        c.depthSet(x, y, depthC + dz * s.radius[i], col);
      }
  }
  // frame of the box
  const Rgb k{0, 0, 0};
  c.line(pad, pad, w - pad, pad, k);
  c.line(pad, h - pad, w - pad, h - pad, k);
  c.line(pad, pad, pad, h - pad, k);
  c.line(w - pad, pad, w - pad, h - pad, k);
  // Title on two lines when it does not fit: "VIEW" then the rest after the first comma.
  if (Canvas::textWidth(title) <= w - 20) {
    c.text(10, 14, title, k, 2);
  } else {
    const size_t cut = title.find(' ', title.size() / 2);
    c.text(10, 6, title.substr(0, cut), k, 2);
    if (cut != std::string::npos) c.text(10, 24, title.substr(cut + 1), k, 2);
  }
  const char* names = "xyz";
  c.text(w - pad - 12, h - pad + 10, std::string(1, names[ha]), k, 2);
  c.text(pad - 20, pad, std::string(1, names[va]), k, 2);
  c.save(file);
}

}  // namespace cfddem::orch::plot
