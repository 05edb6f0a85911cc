#pragma once
// PNG plots without a plotting library: an RGB canvas with lines, rectangles, discs and a
// 5x7 bitmap font, written through libpng; line plots with axes and legends, bar charts,
// and orthographic pictures of spheres (particles and grains) with depth shading.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace cfddem::orch::plot {

using Rgb = std::array<uint8_t, 3>;

class Canvas {
 public:
  Canvas(int w, int h, Rgb background = {255, 255, 255});
  int width() const { return w_; }
  int height() const { return h_; }
  void set(int x, int y, Rgb c);
  void line(double x0, double y0, double x1, double y1, Rgb c, int thickness = 1);
  void rect(int x0, int y0, int x1, int y1, Rgb c);  // filled
  void disc(double cx, double cy, double r, Rgb c);
  /// Text with its top-left corner at (x, y); scale multiplies the 5x7 glyphs. Vertical text
  /// runs bottom to top. Returns the width in pixels.
  int text(int x, int y, const std::string& s, Rgb c, int scale = 2, bool vertical = false);
  static int textWidth(const std::string& s, int scale = 2) { return static_cast<int>(s.size()) * 6 * scale; }
  /// depth-tested pixel (larger depth = nearer)
  void depthSet(int x, int y, double depth, Rgb c);
  void save(const std::string& file) const;  // throws std::runtime_error naming the file

 private:
  int w_, h_;
  std::vector<uint8_t> px_;
  std::vector<double> depth_;
};

struct Series {
  std::string name;
  std::vector<double> x, y;
};

/// Line plot of one or more series with nice ticks; NaN points break the line.
void linePlot(const std::string& file, const std::string& title, const std::string& xlabel, const std::string& ylabel,
              const std::vector<Series>& series, bool markers = false);
/// Bar chart with integer categories 0..n-1.
void barPlot(const std::string& file, const std::string& title, const std::string& xlabel, const std::string& ylabel,
             const std::vector<double>& values);

struct SphereSet {
  std::vector<std::array<double, 3>> centre;
  std::vector<double> radius;
  std::vector<Rgb> colour;
};
/// Orthographic picture looking along axis `view` (0 = x, 1 = y, 2 = z), the other two axes
/// horizontal and vertical, over the box [lo, hi]; nearer spheres hide farther ones.
void spherePicture(const std::string& file, const std::string& title, const SphereSet& spheres, int view,
                   const std::array<double, 3>& lo, const std::array<double, 3>& hi, int pixelsPerUnit = 0);

/// Nice tick values covering [lo, hi] (about `target` of them).
std::vector<double> niceTicks(double lo, double hi, int target = 5);
std::string tickLabel(double v, double step);

}  // namespace cfddem::orch::plot
