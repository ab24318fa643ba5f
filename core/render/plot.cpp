#include "core/render/plot.hpp"

#include <vtkAxis.h>
#include <vtkBrush.h>
#include <vtkChartLegend.h>
#include <vtkChartXY.h>
#include <vtkContext2D.h>
#include <vtkContextItem.h>
#include <vtkContextScene.h>
#include <vtkContextView.h>
#include <vtkDoubleArray.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkPen.h>
#include <vtkPlotArea.h>
#include <vtkPlotLine.h>
#include <vtkPlotPoints.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkStringArray.h>
#include <vtkTable.h>
#include <vtkTextProperty.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "core/base/atomic_file.hpp"
#include "core/base/error.hpp"
#include "core/render/display.hpp"
#include "core/render/picture_files.hpp"

namespace hemo::render {

namespace {

// Pixel position of data coordinates: the axes' ends and ranges.
struct Mapping {
  std::array<double, 4> area;  // x0, y0, x1, y1
  std::array<double, 2> xr, yr;
  double px(double x) const {
    return area[0] + (x - xr[0]) / (xr[1] - xr[0]) * (area[2] - area[0]);
  }
  double py(double y) const {
    return area[1] + (y - yr[0]) / (yr[1] - yr[0]) * (area[3] - area[1]);
  }
};

Mapping mappingOf(vtkChartXY* chart) {
  vtkAxis* bottom = chart->GetAxis(vtkAxis::BOTTOM);
  vtkAxis* left = chart->GetAxis(vtkAxis::LEFT);
  return {
      {bottom->GetPoint1()[0], left->GetPoint1()[1], bottom->GetPoint2()[0], left->GetPoint2()[1]},
      {bottom->GetMinimum(), bottom->GetMaximum()},
      {left->GetMinimum(), left->GetMaximum()}};
}

// The labels of the reference lines, drawn over the chart where its axes put them: a vertical
// line's label beside its top end (one row lower where it would touch the previous label), a
// horizontal line's label above its right end. The boxes they take are kept for the legend.
class LineLabels : public vtkContextItem {
 public:
  static LineLabels* New();
  vtkTypeMacro(LineLabels, vtkContextItem);
  bool Paint(vtkContext2D* painter) override {
    boxes.clear();
    texts.clear();
    verticals.clear();
    colors.clear();
    const Mapping m = mappingOf(chart);
    painter->GetTextProp()->SetFontSize(fontSize);
    painter->GetTextProp()->SetJustificationToLeft();
    painter->GetTextProp()->SetVerticalJustificationToBottom();
    std::vector<std::array<double, 4>> placed;
    for (const auto& [line, vertical] : lines) {
      if (line.label.empty()) continue;
      float bounds[4];
      painter->ComputeStringBounds(line.label, bounds);
      const double w = bounds[2], h = bounds[3];
      double x, y;
      if (vertical) {
        x = m.px(line.at) + 4;
        y = m.area[3] - h - 4;
        for (bool moved = true; moved;) {
          moved = false;
          for (const auto& b : placed)
            if (x < b[2] && x + w > b[0] && y < b[3] && y + h > b[1])
              y = b[1] - h - 2, moved = true;
        }
      } else {
        x = m.area[2] - w - 4;
        y = m.py(line.at) + 3;
      }
      placed.push_back({x, y, x + w, y + h});
      texts.push_back(line.label);
      verticals.push_back(vertical);
      colors.push_back(line.color);
      painter->GetTextProp()->SetColor(line.color[0], line.color[1], line.color[2]);
      painter->DrawString(static_cast<float>(x), static_cast<float>(y), line.label);
    }
    boxes = placed;
    return true;
  }
  vtkChartXY* chart = nullptr;
  std::vector<std::pair<PlotLine, bool>> lines;  // (line, vertical)
  int fontSize = 12;
  std::vector<std::array<double, 4>> boxes;
  std::vector<std::string> texts;
  std::vector<bool> verticals;
  std::vector<std::array<double, 3>> colors;
};
vtkStandardNewMacro(LineLabels);

vtkSmartPointer<vtkTable> tableOf(
    const std::vector<std::pair<const char*, std::vector<double>>>& columns) {
  auto table = vtkSmartPointer<vtkTable>::New();
  for (const auto& [name, values] : columns) {
    vtkNew<vtkDoubleArray> a;
    a->SetName(name);
    table->AddColumn(a);
  }
  table->SetNumberOfRows(static_cast<vtkIdType>(columns.front().second.size()));
  for (size_t c = 0; c < columns.size(); ++c)
    for (size_t r = 0; r < columns[c].second.size(); ++r)
      table->SetValue(static_cast<vtkIdType>(r), static_cast<vtkIdType>(c), columns[c].second[r]);
  return table;
}

// The ends of each point's error bar (empty: none).
void barEnds(const PlotSeries& s, size_t r, double& lo, double& hi) {
  if (!s.err.empty())
    lo = s.y[r] - s.err[r], hi = s.y[r] + s.err[r];
  else
    lo = s.errLo[r], hi = s.errHi[r];
}

bool hasBars(const PlotSeries& s) {
  return !s.err.empty() || !s.errLo.empty();
}

// Sample pixels of what the plot draws (lines every 2 px, markers, bars, reference lines and
// their labels; bands on a 4 px grid with a quarter of the weight), for the legend to avoid.
struct Ink {
  std::vector<std::array<double, 3>> samples;  // x, y, weight
  void segment(double x0, double y0, double x1, double y1, double weight = 1) {
    const int n = 1 + static_cast<int>(std::hypot(x1 - x0, y1 - y0) / 2);
    for (int k = 0; k <= n; ++k)
      samples.push_back({x0 + (x1 - x0) * k / n, y0 + (y1 - y0) * k / n, weight});
  }
  double under(const std::array<double, 4>& box, double pad) const {
    double sum = 0;
    for (const auto& s : samples)
      if (s[0] >= box[0] - pad && s[0] <= box[2] + pad && s[1] >= box[1] - pad &&
          s[1] <= box[3] + pad)
        sum += s[2];
    return sum;
  }
};

Ink inkOf(const std::vector<PlotSeries>& series, const PlotOptions& o, const Mapping& m,
          const std::vector<std::array<double, 4>>& labelBoxes) {
  Ink ink;
  for (const auto& s : series) {
    const size_t n = s.x.size();
    if (!s.points)
      for (size_t r = 1; r < n; ++r)
        ink.segment(m.px(s.x[r - 1]), m.py(s.y[r - 1]), m.px(s.x[r]), m.py(s.y[r]));
    if (s.points || s.markers)
      for (size_t r = 0; r < n; ++r)
        ink.segment(m.px(s.x[r]) - 4, m.py(s.y[r]), m.px(s.x[r]) + 4, m.py(s.y[r]));
    if (hasBars(s))
      for (size_t r = 0; r < n; ++r) {
        double lo, hi;
        barEnds(s, r, lo, hi);
        ink.segment(m.px(s.x[r]), m.py(lo), m.px(s.x[r]), m.py(hi));
      }
    if (!s.lo.empty())
      for (size_t r = 1; r < n; ++r) {
        const double x0 = m.px(s.x[r - 1]), x1 = m.px(s.x[r]);
        for (double x = x0; x <= x1; x += 4) {
          const double t = x1 > x0 ? (x - x0) / (x1 - x0) : 0;
          const double lo = m.py(s.lo[r - 1] + t * (s.lo[r] - s.lo[r - 1]));
          const double hi = m.py(s.hi[r - 1] + t * (s.hi[r] - s.hi[r - 1]));
          for (double y = std::min(lo, hi); y <= std::max(lo, hi); y += 4)
            ink.samples.push_back({x, y, 0.25});
        }
      }
  }
  for (const auto& l : o.vLines) ink.segment(m.px(l.at), m.area[1], m.px(l.at), m.area[3]);
  for (const auto& l : o.hLines) ink.segment(m.area[0], m.py(l.at), m.area[2], m.py(l.at));
  for (const auto& b : labelBoxes)
    for (double y = b[1]; y <= b[3]; y += 2) ink.segment(b[0], y, b[2], y);
  return ink;
}

void checkColor(const std::array<double, 3>& c, const std::string& what) {
  for (double v : c)
    if (!(v >= 0 && v <= 1)) fail("plot: ", what, ": color components must be in [0, 1]");
}

struct LegendEntry {
  std::string label;
  std::array<double, 3> color;
  char kind;  // 'b' band, 'l' line, 'p' points, 'm' line with markers
  bool dashed;
};

std::string escaped(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '&')
      out += "&amp;";
    else if (c == '<')
      out += "&lt;";
    else if (c == '>')
      out += "&gt;";
    else if (c == '"')
      out += "&quot;";
    else
      out += c;
  }
  return out;
}

std::string rgbOf(const std::array<double, 3>& c) {
  char s[8];
  std::snprintf(s, sizeof s, "#%02x%02x%02x", int(std::lround(255 * c[0])),
                int(std::lround(255 * c[1])), int(std::lround(255 * c[2])));
  return s;
}

// The SVG copy: the same drawing from the same data, at the pixels the PNG's layout gave (SVG
// counts rows from the top). Each series is a group with its name as title: its band (a
// path), its line (a polyline with one point per data point), its markers (circles) and bars.
struct SvgPicture {
  std::ostringstream out;
  double height;
  double Y(double y) const { return height - y; }
  void text(double x, double y, const std::string& t, const char* anchor,
            const std::string& extra = "", const std::string& color = "#000000") {
    out << "<text x=\"" << x << "\" y=\"" << Y(y) << "\" text-anchor=\"" << anchor << "\" fill=\""
        << color << "\"" << extra << ">" << escaped(t) << "</text>\n";
  }
  void line(double x0, double y0, double x1, double y1, const std::string& color, double width,
            bool dashed = false) {
    out << "<polyline fill=\"none\" stroke=\"" << color << "\" stroke-width=\"" << width << "\""
        << (dashed ? " stroke-dasharray=\"8,4\"" : "") << " points=\"" << x0 << "," << Y(y0) << " "
        << x1 << "," << Y(y1) << "\"/>\n";
  }
};

struct Ticks {
  std::vector<double> at;
  std::vector<std::string> labels;
};

Ticks ticksOf(vtkAxis* axis) {
  Ticks t;
  vtkDoubleArray* at = axis->GetTickPositions();
  vtkStringArray* labels = axis->GetTickLabels();
  for (vtkIdType k = 0; at && k < at->GetNumberOfTuples(); ++k) {
    t.at.push_back(at->GetValue(k));
    t.labels.push_back(labels && k < labels->GetNumberOfValues() ? labels->GetValue(k) : "");
  }
  return t;
}

struct PlacedLabel {
  double x, y, right;  // lower left corner and right end
  std::string text;
  std::array<double, 3> color;
  bool alignRight;  // a horizontal line's label, ending at the plot's right side
};

void writeSvg(const std::string& path, const std::vector<PlotSeries>& series,
              const std::vector<std::array<double, 3>>& colors, const PlotOptions& o,
              const Mapping& m, const Ticks& xt, const Ticks& yt,
              const std::vector<PlacedLabel>& lineLabels, const std::vector<LegendEntry>& entries,
              const std::array<double, 4>& legendBox, int fontSize) {
  SvgPicture svg;
  svg.height = o.height;
  auto& out = svg.out;
  const double x0 = m.area[0], y0 = m.area[1], x1 = m.area[2], y1 = m.area[3];
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"" << o.width
      << "\" height=\"" << o.height << "\" viewBox=\"0 0 " << o.width << " " << o.height
      << "\" font-family=\"sans-serif\" font-size=\"" << fontSize << "\">\n"
      << "<title>" << escaped(o.title) << "</title>\n"
      << "<defs><clipPath id=\"plot-area\"><rect x=\"" << x0 << "\" y=\"" << svg.Y(y1)
      << "\" width=\"" << x1 - x0 << "\" height=\"" << y1 - y0 << "\"/></clipPath></defs>\n"
      << "<rect width=\"100%\" height=\"100%\" fill=\"#ffffff\"/>\n";
  out << "<g id=\"grid\">\n";
  for (double x : xt.at) svg.line(m.px(x), y0, m.px(x), y1, "#f2f2f2", 1);
  for (double y : yt.at) svg.line(x0, m.py(y), x1, m.py(y), "#f2f2f2", 1);
  out << "</g>\n<g id=\"data\" clip-path=\"url(#plot-area)\">\n";
  for (size_t k = 0; k < series.size(); ++k) {
    const auto& s = series[k];
    const std::string c = rgbOf(colors[k]);
    out << "<g class=\"series\"><title>" << escaped(s.name) << "</title>\n";
    if (!s.lo.empty()) {
      out << "<path class=\"band\" fill=\"" << c << "\" fill-opacity=\"0.25\" stroke=\"none\" d=\"";
      for (size_t r = 0; r < s.x.size(); ++r)
        out << (r ? " L" : "M") << m.px(s.x[r]) << "," << svg.Y(m.py(s.lo[r]));
      for (size_t r = s.x.size(); r-- > 0;)
        out << " L" << m.px(s.x[r]) << "," << svg.Y(m.py(s.hi[r]));
      out << " Z\"/>\n";
    }
    if (hasBars(s)) {
      const double cap = 4;
      out << "<path class=\"bars\" fill=\"none\" stroke=\"" << c << "\" stroke-width=\"1.5\" d=\"";
      for (size_t r = 0; r < s.x.size(); ++r) {
        double lo, hi;
        barEnds(s, r, lo, hi);
        const double x = m.px(s.x[r]), a = svg.Y(m.py(lo)), b = svg.Y(m.py(hi));
        out << " M" << x << "," << a << " L" << x << "," << b << " M" << x - cap << "," << a << " L"
            << x + cap << "," << a << " M" << x - cap << "," << b << " L" << x + cap << "," << b;
      }
      out << "\"/>\n";
    }
    if (!s.points) {
      out << "<polyline class=\"line\" fill=\"none\" stroke=\"" << c << "\" stroke-width=\"2\""
          << (s.dashed ? " stroke-dasharray=\"8,4\"" : "") << " points=\"";
      for (size_t r = 0; r < s.x.size(); ++r)
        out << (r ? " " : "") << m.px(s.x[r]) << "," << svg.Y(m.py(s.y[r]));
      out << "\"/>\n";
    }
    if (s.points || s.markers) {
      out << "<g class=\"markers\" fill=\"" << c << "\">";
      for (size_t r = 0; r < s.x.size(); ++r)
        out << "<circle cx=\"" << m.px(s.x[r]) << "\" cy=\"" << svg.Y(m.py(s.y[r]))
            << "\" r=\"4\"/>";
      out << "</g>\n";
    }
    out << "</g>\n";
  }
  out << "<g class=\"reference-lines\">\n";
  for (const auto& l : o.vLines)
    svg.line(m.px(l.at), y0, m.px(l.at), y1, rgbOf(l.color), 1.5, l.dashed);
  for (const auto& l : o.hLines)
    svg.line(x0, m.py(l.at), x1, m.py(l.at), rgbOf(l.color), 1.5, l.dashed);
  out << "</g>\n</g>\n<g id=\"axes\">\n";
  svg.line(x0, y0, x1, y0, "#000000", 1);
  svg.line(x0, y0, x0, y1, "#000000", 1);
  for (size_t k = 0; k < xt.at.size(); ++k) {
    svg.line(m.px(xt.at[k]), y0, m.px(xt.at[k]), y0 - 5, "#000000", 1);
    svg.text(m.px(xt.at[k]), y0 - 7 - fontSize, xt.labels[k], "middle");
  }
  for (size_t k = 0; k < yt.at.size(); ++k) {
    svg.line(x0, m.py(yt.at[k]), x0 - 5, m.py(yt.at[k]), "#000000", 1);
    svg.text(x0 - 7, m.py(yt.at[k]) - fontSize / 3.0, yt.labels[k], "end");
  }
  svg.text((x0 + x1) / 2, 4, o.xLabel, "middle", " font-weight=\"bold\"");
  out << "<text transform=\"translate(" << fontSize + 2 << "," << svg.Y((y0 + y1) / 2)
      << ") rotate(-90)\" text-anchor=\"middle\" font-weight=\"bold\">" << escaped(o.yLabel)
      << "</text>\n";
  svg.text(o.width / 2.0, o.height - fontSize - 4, o.title, "middle");
  out << "</g>\n";
  for (const auto& l : lineLabels)
    svg.text(l.alignRight ? l.right : l.x, l.y + 2, l.text, l.alignRight ? "end" : "start", "",
             rgbOf(l.color));
  if (legendBox[2] > legendBox[0] && !entries.empty()) {
    const double lx = legendBox[0], ly = legendBox[1], w = legendBox[2] - lx, h = legendBox[3] - ly;
    out << "<g id=\"legend\">\n<rect x=\"" << lx << "\" y=\"" << svg.Y(ly + h) << "\" width=\"" << w
        << "\" height=\"" << h << "\" fill=\"#ffffff\" stroke=\"#000000\"/>\n";
    const double row = (h - 5) / entries.size();
    for (size_t k = 0; k < entries.size(); ++k) {
      const auto& e = entries[k];
      const std::string c = rgbOf(e.color);
      const double yc = ly + h - 5 - (k + 0.5) * row;
      if (e.kind == 'b')
        out << "<rect x=\"" << lx + 5 << "\" y=\"" << svg.Y(yc + 5)
            << "\" width=\"15\" height=\"10\" fill=\"" << c
            << "\" fill-opacity=\"0.25\" stroke=\"#000000\"/>\n";
      if (e.kind == 'l' || e.kind == 'm') svg.line(lx + 5, yc, lx + 20, yc, c, 2, e.dashed);
      if (e.kind == 'p' || e.kind == 'm')
        out << "<circle cx=\"" << lx + 12.5 << "\" cy=\"" << svg.Y(yc) << "\" r=\"4\" fill=\"" << c
            << "\"/>\n";
      svg.text(lx + 25, yc - fontSize / 3.0, e.label, "start");
    }
    out << "</g>\n";
  }
  out << "</svg>\n";
  writeThroughTemporary(
      path,
      [&](const std::string& tmp) {
        std::ofstream file(tmp);
        file << out.str();
        if (!file.flush()) fail("plot: cannot write '", path, "'");
      },
      ".svg");
}

}  // namespace

std::array<double, 2> roundRange(double lo, double hi) {
  if (!(hi > lo)) {
    const double pad = lo != 0 ? std::abs(lo) * 0.1 : 1;
    lo -= pad, hi += pad;
  }
  const double raw = (hi - lo) / 8;
  const double magnitude = std::pow(10, std::floor(std::log10(raw)));
  double step = 10 * magnitude;
  for (double f : {1.0, 2.0, 2.5, 5.0})
    if (raw <= f * magnitude * (1 + 1e-9)) {
      step = f * magnitude;
      break;
    }
  // a hair of tolerance so a value on a tick stays the end
  return {std::floor(lo / step + 1e-9) * step, std::ceil(hi / step - 1e-9) * step};
}

PlotLayout plotXY(const std::string& path, const std::vector<PlotSeries>& series,
                  const PlotOptions& o) {
  if (series.empty()) fail("plot: no series to draw");
  double xLo = HUGE_VAL, xHi = -HUGE_VAL, yLo = HUGE_VAL, yHi = -HUGE_VAL;
  auto seeY = [&](double y) { yLo = std::min(yLo, y), yHi = std::max(yHi, y); };
  for (const auto& s : series) {
    const size_t n = s.x.size();
    if (s.y.size() != n || s.x.empty())
      fail("plot: series '", s.name, "' needs x and y of the same, non-zero length");
    if ((!s.lo.empty() || !s.hi.empty()) && (s.lo.size() != n || s.hi.size() != n))
      fail("plot: series '", s.name, "': lo and hi must have as many values as x");
    if (!s.err.empty() && (s.err.size() != n || !s.errLo.empty() || !s.errHi.empty()))
      fail("plot: series '", s.name,
           "': err must have as many values as x (and no err_lo, err_hi with it)");
    if ((!s.errLo.empty() || !s.errHi.empty()) && (s.errLo.size() != n || s.errHi.size() != n))
      fail("plot: series '", s.name, "': err_lo and err_hi must have as many values as x");
    if (s.color[0] >= 0 || s.color[1] >= 0 || s.color[2] >= 0)
      checkColor(s.color, "series '" + s.name + "'");
    for (size_t r = 0; r < n; ++r) {
      if (!std::isfinite(s.x[r]) || !std::isfinite(s.y[r]))
        fail("plot: series '", s.name, "': x and y must be finite (point ", r + 1, ")");
      xLo = std::min(xLo, s.x[r]), xHi = std::max(xHi, s.x[r]);
      seeY(s.y[r]);
      if (!s.lo.empty()) seeY(s.lo[r]), seeY(s.hi[r]);
      if (hasBars(s)) {
        double lo, hi;
        barEnds(s, r, lo, hi);
        seeY(lo), seeY(hi);
      }
    }
  }
  for (const auto& l : o.vLines)
    xLo = std::min(xLo, l.at), xHi = std::max(xHi, l.at), checkColor(l.color, "vlines");
  for (const auto& l : o.hLines) seeY(l.at), checkColor(l.color, "hlines");
  const char* placements[] = {"auto",       "upper right", "upper left", "lower right",
                              "lower left", "outside",     "none"};
  if (std::find(std::begin(placements), std::end(placements), o.legend) == std::end(placements))
    fail(
        "plot: legend must be 'auto', 'upper right', 'upper left', 'lower right', 'lower left', "
        "'outside' or 'none', got '",
        o.legend, "'");
  for (const auto* range : {&o.xRange, &o.yRange})
    if (!range->empty() && (range->size() != 2 || !((*range)[1] > (*range)[0])))
      fail("plot: ", range == &o.xRange ? "xrange" : "yrange",
           " must be {min, max} with min < max");
  if (o.width < 16 || o.height < 16 || o.width > 8192 || o.height > 8192)
    fail("plot: width and height must be between 16 and 8192, got ", o.width, " x ", o.height);
  const auto xr =
      o.xRange.empty() ? roundRange(xLo, xHi) : std::array<double, 2>{o.xRange[0], o.xRange[1]};
  const auto yr =
      o.yRange.empty() ? roundRange(yLo, yHi) : std::array<double, 2>{o.yRange[0], o.yRange[1]};

  ensureDisplay();
  vtkNew<vtkContextView> view;
  // no interactor: an off-screen plot needs none, and VTK 9.1's X interactor, initialized at the
  // first Render, syncs on a display that an earlier picture's window may have closed when the
  // Lua garbage collector released it (a crash in XSync, depending on when the GC ran)
  view->SetInteractor(nullptr);
  view->GetRenderWindow()->SetInteractor(nullptr);
  view->GetRenderWindow()->SetDisplayId(sharedDisplay());  // the process's one X connection
  view->GetRenderer()->SetBackground(1, 1, 1);
  view->GetRenderWindow()->SetOffScreenRendering(1);
  view->GetRenderWindow()->SetSize(o.width, o.height);
  vtkNew<vtkChartXY> chart;
  view->GetScene()->AddItem(chart);
  chart->SetTitle(o.title);
  chart->GetAxis(vtkAxis::BOTTOM)->SetTitle(o.xLabel);
  chart->GetAxis(vtkAxis::LEFT)->SetTitle(o.yLabel);
  chart->GetAxis(vtkAxis::BOTTOM)->SetBehavior(vtkAxis::FIXED);
  chart->GetAxis(vtkAxis::BOTTOM)->SetRange(xr[0], xr[1]);
  chart->GetAxis(vtkAxis::LEFT)->SetBehavior(vtkAxis::FIXED);
  chart->GetAxis(vtkAxis::LEFT)->SetRange(yr[0], yr[1]);
  // bar caps 4 px each side, in data units of the plot's present width
  const double capHalf = 4.0 / std::max(1, o.width - 80) * (xr[1] - xr[0]);
  std::vector<std::array<double, 3>> colors;
  std::vector<LegendEntry> entries;
  for (const auto& s : series) {
    const double* rgb = palette[colors.size() % 6];
    colors.push_back(s.color[0] >= 0 ? s.color : std::array<double, 3>{rgb[0], rgb[1], rgb[2]});
    const auto& c = colors.back();
    const std::vector<double>& lo = s.lo.empty() ? s.y : s.lo;
    const std::vector<double>& hi = s.hi.empty() ? s.y : s.hi;
    auto table = tableOf({{"x", s.x}, {s.name.c_str(), s.y}, {"lo", lo}, {"hi", hi}});
    if (!s.lo.empty()) {
      auto* band = vtkPlotArea::SafeDownCast(chart->AddPlot(vtkChart::AREA));
      band->SetInputData(table);
      band->SetInputArray(0, "x");
      band->SetInputArray(1, "lo");
      band->SetInputArray(2, "hi");
      band->GetBrush()->SetColorF(c[0], c[1], c[2]);
      band->GetBrush()->SetOpacityF(0.25);
      band->SetLabel(s.name + " spread");
      entries.push_back({s.name + " spread", c, 'b', false});
    }
    if (hasBars(s)) {
      // one segment per pair of rows: the bar and its two caps
      std::vector<double> bx, by;
      for (size_t r = 0; r < s.x.size(); ++r) {
        double l, h;
        barEnds(s, r, l, h);
        const double x = s.x[r];
        bx.insert(bx.end(), {x, x, x - capHalf, x + capHalf, x - capHalf, x + capHalf});
        by.insert(by.end(), {l, h, l, l, h, h});
      }
      auto* bars = vtkPlotLine::SafeDownCast(chart->AddPlot(vtkChart::LINE));
      bars->SetInputData(tableOf({{"x", bx}, {"bar", by}}), 0, 1);
      bars->SetPolyLine(false);
      bars->SetColor(c[0], c[1], c[2]);
      bars->SetWidth(1.5);
      bars->SetLegendVisibility(false);
    }
    vtkPlot* plot = chart->AddPlot(s.points ? vtkChart::POINTS : vtkChart::LINE);
    plot->SetInputData(table, 0, 1);
    plot->SetColor(c[0], c[1], c[2]);
    plot->SetWidth(2.0);
    if (s.dashed) plot->GetPen()->SetLineType(vtkPen::DASH_LINE);
    if (auto* marks = vtkPlotPoints::SafeDownCast(plot); marks && (s.points || s.markers)) {
      marks->SetMarkerStyle(vtkPlotPoints::CIRCLE);
      marks->SetMarkerSize(8);
    }
    entries.push_back({s.name, c, s.points ? 'p' : s.markers ? 'm' : 'l', s.dashed});
  }
  vtkNew<LineLabels> labels;
  labels->chart = chart;
  labels->fontSize = std::max(10, o.height / 50);
  for (bool vertical : {true, false})
    for (const auto& l : vertical ? o.vLines : o.hLines) {
      const std::vector<double> x =
          vertical ? std::vector<double>{l.at, l.at} : std::vector<double>{xr[0], xr[1]};
      const std::vector<double> y =
          vertical ? std::vector<double>{yr[0], yr[1]} : std::vector<double>{l.at, l.at};
      vtkPlot* line = chart->AddPlot(vtkChart::LINE);
      line->SetInputData(tableOf({{"x", x}, {"line", y}}), 0, 1);
      line->SetColor(l.color[0], l.color[1], l.color[2]);
      line->SetWidth(1.5);
      if (l.dashed) line->GetPen()->SetLineType(vtkPen::DASH_LINE);
      line->SetLegendVisibility(false);
      labels->lines.push_back({l, vertical});
    }
  view->GetScene()->AddItem(labels);

  // a first drawing lays out the axes and the legend; the legend then goes where it was asked
  // or, for "auto", to the corner with the least under it (outside where each corner has some)
  const bool legend = o.legend != "none";
  chart->SetShowLegend(legend);
  vtkChartLegend* box = chart->GetLegend();
  box->SetHorizontalAlignment(vtkChartLegend::RIGHT);
  box->SetVerticalAlignment(vtkChartLegend::TOP);
  view->GetRenderWindow()->Render();
  PlotLayout layout;
  Mapping m = mappingOf(chart);
  std::string where = o.legend;
  if (legend) {
    const vtkRectf size = box->GetBoundingRect(view->GetContext());
    const double w = size.GetWidth(), h = size.GetHeight(), pad = 0;
    auto corner = [&](const std::string& name) -> std::array<double, 4> {
      const double x0 =
          name.find("left") != std::string::npos ? m.area[0] + pad : m.area[2] - pad - w;
      const double y0 =
          name.find("lower") != std::string::npos ? m.area[1] + pad : m.area[3] - pad - h;
      return {x0, y0, x0 + w, y0 + h};
    };
    if (where == "auto") {
      const Ink ink = inkOf(series, o, m, labels->boxes);
      double least = HUGE_VAL;
      for (const char* name : {"upper right", "upper left", "lower right", "lower left"}) {
        const double under = ink.under(corner(name), 6);
        if (under < least) least = under, where = name;
      }
      if (least > 0) where = "outside";
    }
    if (where == "outside") {
      // not inline: the chart gives up a column on its right for the legend
      box->SetInline(false);
    }
    box->SetHorizontalAlignment(where.find("left") != std::string::npos ? vtkChartLegend::LEFT
                                                                        : vtkChartLegend::RIGHT);
    box->SetVerticalAlignment(where.find("lower") != std::string::npos ? vtkChartLegend::BOTTOM
                                                                       : vtkChartLegend::TOP);
    view->GetRenderWindow()->Render();
    m = mappingOf(chart);
    const vtkRectf placed = box->GetBoundingRect(view->GetContext());
    layout.legendBox = {placed.GetX(), placed.GetY(), placed.GetX() + placed.GetWidth(),
                        placed.GetY() + placed.GetHeight()};
  }
  layout.legend = where;
  view->GetRenderWindow()->Render();
  layout.plotArea = m.area;
  layout.xRange = m.xr;
  layout.yRange = m.yr;
  savePng(view->GetRenderWindow(), path);
  if (o.vector) {
    const bool png = path.size() > 4 && path.compare(path.size() - 4, 4, ".png") == 0;
    layout.svgPath = (png ? path.substr(0, path.size() - 4) : path) + ".svg";
    std::vector<PlacedLabel> placed;
    for (size_t k = 0; k < labels->boxes.size(); ++k)
      placed.push_back({labels->boxes[k][0], labels->boxes[k][1], labels->boxes[k][2],
                        labels->texts[k], labels->colors[k], !labels->verticals[k]});
    writeSvg(layout.svgPath, series, colors, o, m, ticksOf(chart->GetAxis(vtkAxis::BOTTOM)),
             ticksOf(chart->GetAxis(vtkAxis::LEFT)), placed,
             legend ? entries : std::vector<LegendEntry>{}, layout.legendBox, 12);
  }
  return layout;
}

}  // namespace hemo::render
