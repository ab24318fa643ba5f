#pragma once
// XY plots with VTK's charts: lines, markers, error bands and error bars, reference lines,
// axes over the data (or a given range), a legend placed clear of the data; a PNG and, beside
// it, an SVG copy of the same drawing.
#include <array>
#include <string>
#include <vector>

namespace hemo::render {

struct PlotSeries {
  std::string name;
  std::vector<double> x, y, lo, hi;  // lo/hi: an error band (optional)
  bool points = false;               // markers instead of a line
  // error bars on the points: +-err, or from errLo to errHi (values, like lo/hi)
  std::vector<double> err, errLo, errHi;
  bool markers = false;                     // markers on the line as well
  bool dashed = false;                      // a dashed line
  std::array<double, 3> color{-1, -1, -1};  // components in [0, 1]; < 0: the palette's
};

// A reference line across the plot: vertical at x = at (vlines) or horizontal at y = at (hlines).
struct PlotLine {
  double at = 0;
  std::string label;
  bool dashed = true;
  std::array<double, 3> color{0.3, 0.3, 0.3};
};

struct PlotOptions {
  int width = 800, height = 600;
  std::string title, xLabel, yLabel;
  // "auto" (the corner of the plot with the least data under it, outside the plot where every
  // corner has some), "upper right", "upper left", "lower right", "lower left", "outside", "none"
  std::string legend = "auto";
  // axis ranges {min, max}; empty: from the data, widened to round ticks
  std::vector<double> xRange, yRange;
  std::vector<PlotLine> vLines, hLines;
  bool vector = true;  // an SVG copy beside the PNG (<path less .png>.svg)
};

// Where things went, in pixels of the PNG counted from its lower left corner (VTK's rows).
struct PlotLayout {
  std::array<double, 4> plotArea{};  // x0, y0, x1, y1: the axes' ends
  std::array<double, 2> xRange{}, yRange{};
  std::array<double, 4> legendBox{};  // x0, y0, x1, y1 (all 0 without a legend)
  std::string legend;                 // the placement used
  std::string svgPath;                // empty without a vector copy
};

PlotLayout plotXY(const std::string& path, const std::vector<PlotSeries>& series,
                  const PlotOptions& options);

// The range an axis gets from data in [lo, hi]: widened to multiples of a round tick step
// (1, 2, 2.5 or 5 times a power of ten, about eight ticks), so data from 0 start the axis at 0.
std::array<double, 2> roundRange(double lo, double hi);

}  // namespace hemo::render
