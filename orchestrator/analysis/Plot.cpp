#include "Plot.hpp"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "cfddem/common/Strings.hpp"

namespace cfddem::orch::plot {

namespace {
const Rgb kPalette[] = {{31, 119, 180}, {214, 39, 40}, {44, 160, 44}, {255, 127, 14},
                        {148, 103, 189}, {140, 86, 75}, {227, 119, 194}, {23, 190, 207}};
constexpr const char* kFont = "DejaVu Sans";

void source(cairo_t* cr, Rgb c, double alpha = 1.0) {
  cairo_set_source_rgba(cr, c[0] / 255.0, c[1] / 255.0, c[2] / 255.0, alpha);
}
}  // namespace

struct Canvas::Impl {
  cairo_surface_t* surface = nullptr;
  cairo_t* cr = nullptr;
};

Canvas::Canvas(int w, int h, Rgb bg) : w_(w), h_(h), impl_(new Impl), depth_(static_cast<size_t>(w) * h, -1e300) {
  impl_->surface = cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h);
  impl_->cr = cairo_create(impl_->surface);
  if (cairo_status(impl_->cr) != CAIRO_STATUS_SUCCESS) {
    cairo_destroy(impl_->cr);
    cairo_surface_destroy(impl_->surface);
    delete impl_;
    throw std::runtime_error(std::string("plot canvas: ") + cairo_status_to_string(CAIRO_STATUS_NO_MEMORY));
  }
  source(impl_->cr, bg);
  cairo_paint(impl_->cr);
  cairo_set_line_cap(impl_->cr, CAIRO_LINE_CAP_ROUND);
  cairo_set_line_join(impl_->cr, CAIRO_LINE_JOIN_ROUND);
}

Canvas::~Canvas() {
  cairo_destroy(impl_->cr);
  cairo_surface_destroy(impl_->surface);
  delete impl_;
}

void Canvas::toCairo() {
  if (!direct_) return;
  cairo_surface_mark_dirty(impl_->surface);
  direct_ = false;
}

void Canvas::toPixels() {
  if (direct_) return;
  cairo_surface_flush(impl_->surface);
  direct_ = true;
}

void Canvas::depthSet(int x, int y, double depth, Rgb c) {
  if (x < 0 || y < 0 || x >= w_ || y >= h_) return;
  double& d = depth_[static_cast<size_t>(y) * w_ + x];
  if (depth <= d) return;
  d = depth;
  toPixels();
  unsigned char* row = cairo_image_surface_get_data(impl_->surface) +
                       static_cast<size_t>(y) * static_cast<size_t>(cairo_image_surface_get_stride(impl_->surface));
  const uint32_t px = (uint32_t{0xff} << 24) | (uint32_t{c[0]} << 16) | (uint32_t{c[1]} << 8) | uint32_t{c[2]};
  std::memcpy(row + 4 * static_cast<size_t>(x), &px, 4);
}

void Canvas::line(double x0, double y0, double x1, double y1, Rgb c, double width) {
  toCairo();
  cairo_t* cr = impl_->cr;
  cairo_move_to(cr, x0, y0);
  cairo_line_to(cr, x1, y1);
  source(cr, c);
  cairo_set_line_width(cr, width);
  cairo_stroke(cr);
}

void Canvas::polyline(const std::vector<double>& xy, Rgb c, double width) {
  if (xy.size() < 4) return;
  toCairo();
  cairo_t* cr = impl_->cr;
  cairo_move_to(cr, xy[0], xy[1]);
  for (size_t i = 2; i + 1 < xy.size(); i += 2) cairo_line_to(cr, xy[i], xy[i + 1]);
  source(cr, c);
  cairo_set_line_width(cr, width);
  cairo_stroke(cr);
}

void Canvas::fill(const std::vector<double>& xy, Rgb c, double alpha) {
  if (xy.size() < 6) return;
  toCairo();
  cairo_t* cr = impl_->cr;
  cairo_move_to(cr, xy[0], xy[1]);
  for (size_t i = 2; i + 1 < xy.size(); i += 2) cairo_line_to(cr, xy[i], xy[i + 1]);
  cairo_close_path(cr);
  source(cr, c, alpha);
  cairo_fill(cr);
}

void Canvas::rect(double x0, double y0, double x1, double y1, Rgb c) {
  toCairo();
  cairo_rectangle(impl_->cr, std::min(x0, x1), std::min(y0, y1), std::fabs(x1 - x0), std::fabs(y1 - y0));
  source(impl_->cr, c);
  cairo_fill(impl_->cr);
}

void Canvas::clip(double x0, double y0, double x1, double y1) {
  toCairo();
  cairo_save(impl_->cr);
  cairo_rectangle(impl_->cr, std::min(x0, x1), std::min(y0, y1), std::fabs(x1 - x0), std::fabs(y1 - y0));
  cairo_clip(impl_->cr);
}

void Canvas::unclip() { cairo_restore(impl_->cr); }

void Canvas::disc(double cx, double cy, double r, Rgb c) {
  toCairo();
  cairo_arc(impl_->cr, cx, cy, r, 0, 2 * M_PI);
  source(impl_->cr, c);
  cairo_fill(impl_->cr);
}

double Canvas::textWidth(const std::string& s, double size, bool bold) {
  cairo_t* cr = impl_->cr;
  cairo_select_font_face(cr, kFont, CAIRO_FONT_SLANT_NORMAL, bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
  cairo_text_extents_t e;
  cairo_text_extents(cr, s.c_str(), &e);
  return e.x_advance;
}

double Canvas::text(double x, double y, const std::string& s, Rgb c, double size, Align align, bool vertical,
                    bool bold) {
  toCairo();
  cairo_t* cr = impl_->cr;
  const double w = textWidth(s, size, bold);
  const double shift = align == Align::Left ? 0.0 : (align == Align::Centre ? -0.5 * w : -w);
  cairo_save(cr);
  cairo_translate(cr, x, y);
  if (vertical) cairo_rotate(cr, -M_PI / 2);
  cairo_move_to(cr, shift, 0);
  source(cr, c);
  cairo_show_text(cr, s.c_str());
  cairo_restore(cr);
  return w;
}

void Canvas::save(const std::string& file) {
  toCairo();
  cairo_surface_flush(impl_->surface);
  // Encoded in memory, then written by writeFile (never through a symbolic link).
  std::string png;
  const auto append = [](void* closure, const unsigned char* data, unsigned int length) {
    static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
    return CAIRO_STATUS_SUCCESS;
  };
  const cairo_status_t st = cairo_surface_write_to_png_stream(impl_->surface, append, &png);
  if (st != CAIRO_STATUS_SUCCESS) throw std::runtime_error(file + ": cannot write the PNG (" + cairo_status_to_string(st) + ")");
  writeFile(file, png);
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
    // As many decimals as the step needs (0.025 needs 3: 0.675, not 0.68).
    int dec = std::max(0, static_cast<int>(std::ceil(-std::log10(step) - 1e-9)));
    while (dec < 6 && std::fabs(step * std::pow(10.0, dec) - std::round(step * std::pow(10.0, dec))) >
                          1e-6 * step * std::pow(10.0, dec))
      ++dec;
    std::snprintf(buf, sizeof buf, "%.*f", dec, v);
  }
  return buf;
}

namespace {
struct Frame {
  double left = 100, right = 30, top = 56, bottom = 70, w = 960, h = 600;
  double x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  double px(double x) const { return left + (x - x0) / (x1 - x0) * (w - left - right); }
  double py(double y) const { return h - bottom - (y - y0) / (y1 - y0) * (h - top - bottom); }
};

const Rgb kBlack{0, 0, 0}, kGrid{228, 228, 228}, kGrey{90, 90, 90};

void axes(Canvas& c, Frame& f, const std::string& title, const std::string& xlabel, const std::string& ylabel,
          const std::vector<double>& xt, const std::vector<double>& yt, bool integerX) {
  const double xs = xt.size() > 1 ? xt[1] - xt[0] : 1.0, ys = yt.size() > 1 ? yt[1] - yt[0] : 1.0;
  // The left margin fits the widest tick label and the vertical axis label.
  double widest = 0;
  for (double v : yt) widest = std::max(widest, c.textWidth(tickLabel(v, ys), 14));
  f.left = std::max(70.0, widest + 48);
  for (double v : yt) {
    c.line(f.left, f.py(v), f.w - f.right, f.py(v), kGrid);
    c.line(f.left - 5, f.py(v), f.left, f.py(v), kBlack, 1.2);
    c.text(f.left - 9, f.py(v) + 5, tickLabel(v, ys), kBlack, 14, Canvas::Align::Right);
  }
  for (double v : xt) {
    c.line(f.px(v), f.top, f.px(v), f.h - f.bottom, kGrid);
    c.line(f.px(v), f.h - f.bottom, f.px(v), f.h - f.bottom + 5, kBlack, 1.2);
    const std::string l = integerX ? std::to_string(static_cast<long>(std::lround(v))) : tickLabel(v, xs);
    c.text(f.px(v), f.h - f.bottom + 22, l, kBlack, 14, Canvas::Align::Centre);
  }
  c.line(f.left, f.top, f.left, f.h - f.bottom, kBlack, 1.5);
  c.line(f.left, f.h - f.bottom, f.w - f.right, f.h - f.bottom, kBlack, 1.5);
  c.text(0.5 * (f.left + f.w - f.right), 32, title, kBlack, 19, Canvas::Align::Centre, false, true);
  c.text(0.5 * (f.left + f.w - f.right), f.h - 18, xlabel, kBlack, 16, Canvas::Align::Centre);
  c.text(24, 0.5 * (f.top + f.h - f.bottom), ylabel, kBlack, 16, Canvas::Align::Centre, true);
}

void widen(double v, double& lo, double& hi) {
  if (!std::isfinite(v)) return;
  lo = std::min(lo, v);
  hi = std::max(hi, v);
}
}  // namespace

void linePlot(const std::string& file, const std::string& title, const std::string& xlabel, const std::string& ylabel,
              const std::vector<Series>& series, bool markers) {
  double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
  double bandLo = 1e300, bandHi = -1e300;  // the full range of clipped bands
  for (const auto& s : series) {
    std::vector<double> band;
    for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(s.x[i])) continue;
      if (std::isfinite(s.y[i])) {
        widen(s.x[i], xmin, xmax);
        widen(s.y[i], ymin, ymax);
      }
      if (i < s.low.size() && i < s.high.size() && std::isfinite(s.low[i]) && std::isfinite(s.high[i])) {
        widen(s.x[i], xmin, xmax);
        band.push_back(s.low[i]);
        band.push_back(s.high[i]);
      }
    }
    if (band.empty()) continue;
    std::sort(band.begin(), band.end());
    if (s.clipBand) {  // the axis fits the line; the band is drawn clipped
      widen(band.front(), bandLo, bandHi);
      widen(band.back(), bandLo, bandHi);
    } else {
      widen(band.front(), ymin, ymax);
      widen(band.back(), ymin, ymax);
    }
  }
  if (xmin > xmax) xmin = 0, xmax = 1, ymin = 0, ymax = 1;
  if (ymin == ymax) ymin -= 0.5 * (std::fabs(ymin) + 1e-30), ymax += 0.5 * (std::fabs(ymax) + 1e-30);
  // The axes fit the data: a margin of 4 % of the range (25 % around a line whose band is
  // clipped, so that some of the band shows), ticks inside it.
  bool clipped = false;
  for (const auto& s : series) clipped = clipped || (s.clipBand && !s.low.empty());
  const double pad = (clipped ? 0.25 : 0.04) * (ymax - ymin);
  const double ylo = ymin - pad, yhi = ymax + pad;
  const auto xt = niceTicks(xmin, xmax), yt = niceTicks(ylo, yhi);
  Frame f;
  f.x0 = std::min(xmin, xt.front());
  f.x1 = std::max(xmax, xt.back());
  f.y0 = ylo;
  f.y1 = yhi;
  if (f.x1 == f.x0) f.x1 = f.x0 + 1;
  Canvas c(static_cast<int>(f.w), static_cast<int>(f.h));
  axes(c, f, title, xlabel, ylabel, xt, yt, false);
  // Bands first (clipped at the frame), then the lines on top.
  c.clip(f.left, f.top, f.w - f.right, f.h - f.bottom);
  for (size_t k = 0; k < series.size(); ++k) {
    const auto& s = series[k];
    if (s.low.empty() || s.high.empty()) continue;
    std::vector<double> up, down;
    auto flush = [&] {
      if (up.size() >= 4) {
        std::vector<double> poly = up;
        for (size_t i = down.size(); i >= 2; i -= 2) poly.insert(poly.end(), {down[i - 2], down[i - 1]});
        c.fill(poly, kPalette[k % 8], 0.28);
      }
      up.clear();
      down.clear();
    };
    for (size_t i = 0; i < s.x.size() && i < s.low.size() && i < s.high.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.low[i]) || !std::isfinite(s.high[i])) {
        flush();
        continue;
      }
      up.insert(up.end(), {f.px(s.x[i]), f.py(s.high[i])});
      down.insert(down.end(), {f.px(s.x[i]), f.py(s.low[i])});
    }
    flush();
  }
  c.unclip();
  if (bandHi >= bandLo && (bandLo < f.y0 || bandHi > f.y1)) {
    std::string unit;
    for (const auto& s : series)
      if (s.clipBand) unit = s.bandUnit;
    char buf[160];
    std::snprintf(buf, sizeof buf, "band beyond the axis, clipped: it spans %.4g to %.4g%s%s", bandLo, bandHi,
                  unit.empty() ? "" : " ", unit.c_str());
    c.text(f.left + 12, f.h - f.bottom - 12, buf, kGrey, 13);
  }
  int legend = 0;
  for (size_t k = 0; k < series.size(); ++k) {
    const Rgb col = kPalette[k % 8];
    const auto& s = series[k];
    std::vector<double> run;
    for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) {
        c.polyline(run, col, 2.0);
        run.clear();
        continue;
      }
      run.insert(run.end(), {f.px(s.x[i]), f.py(s.y[i])});
      if (markers) c.disc(f.px(s.x[i]), f.py(s.y[i]), 4.5, col);
    }
    if (run.size() == 2 && !markers) c.disc(run[0], run[1], 2.5, col);
    c.polyline(run, col, 2.0);
    const bool named = series.size() > 1 || !s.name.empty();
    const double lx = f.w - f.right - 300;
    if (named) {
      const double ly = f.top + 18 + 22 * legend++;
      c.line(lx, ly - 5, lx + 26, ly - 5, col, 2.5);
      c.text(lx + 34, ly, s.name, kBlack, 14);
    }
    if (!s.low.empty() && !s.bandName.empty()) {
      const double ly = f.top + 18 + 22 * legend++;
      c.fill({lx, ly - 11, lx + 26, ly - 11, lx + 26, ly + 1, lx, ly + 1}, col, 0.28);
      c.text(lx + 34, ly, s.bandName, kBlack, 14);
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
  Canvas c(static_cast<int>(f.w), static_cast<int>(f.h));
  axes(c, f, title, xlabel, ylabel, xt, yt, true);
  for (size_t i = 0; i < values.size(); ++i) {
    const double x = static_cast<double>(i);
    c.rect(f.px(x - 0.35), f.py(values[i]), f.px(x + 0.35), f.py(0), kPalette[0]);
  }
  c.save(file);
}

void spherePicture(const std::string& file, const std::string& title, const SphereSet& s, int view,
                   const std::array<double, 3>& lo, const std::array<double, 3>& hi, int pixelsPerUnit) {
  const int ha = view == 0 ? 1 : 0, va = view == 2 ? 1 : 2;  // horizontal and vertical axes
  const double W = hi[ha] - lo[ha], H = hi[va] - lo[va];
  const double scale = pixelsPerUnit > 0 ? pixelsPerUnit : 700.0 / std::max(W, H);
  const int pad = 50, top = 70;
  const int w = static_cast<int>(W * scale) + 2 * pad, h = static_cast<int>(H * scale) + pad + top;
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
  // Frame of the box, the title (two lines when it does not fit) and the axis names.
  const double x0 = pad, x1 = w - pad, y0 = top, y1 = h - pad;
  c.line(x0, y0, x1, y0, kBlack);
  c.line(x0, y1, x1, y1, kBlack);
  c.line(x0, y0, x0, y1, kBlack);
  c.line(x1, y0, x1, y1, kBlack);
  if (c.textWidth(title, 17, true) <= w - 20) {
    c.text(10, 30, title, kBlack, 17, Canvas::Align::Left, false, true);
  } else {
    size_t cut = title.find(", ");  // after the first comma, else at a space near the middle
    if (cut != std::string::npos) ++cut;
    else cut = title.find(' ', title.size() / 2);
    c.text(10, 26, title.substr(0, cut), kBlack, 17, Canvas::Align::Left, false, true);
    if (cut != std::string::npos) c.text(10, 50, title.substr(cut + 1), kBlack, 17, Canvas::Align::Left, false, true);
  }
  const char* names = "xyz";
  c.text(x1 - 4, y1 + 22, std::string(1, names[ha]) + " \u2192", kGrey, 15, Canvas::Align::Right);
  c.text(x0 - 14, y0 + 4, std::string(1, names[va]) + " \u2192", kGrey, 15, Canvas::Align::Right, true);
  c.save(file);
}

}  // namespace cfddem::orch::plot
