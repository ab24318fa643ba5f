// Off-screen pictures: a frame has the asked size and the cell's pixels differ from the
// background where the cell is; a plot shows its data where its axes put them; a movie of the
// frames is made when ffmpeg exists.
// Without DISPLAY this starts its own Xvfb (part of what is tested).
#include <doctest/doctest.h>
#include <unistd.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGReader.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <tuple>
#include <utility>

#include "core/base/error.hpp"
#include "core/cells/cell_assembly.hpp"
#include "core/cells/membrane_population.hpp"
#include "core/mesh/generators.hpp"
#include "core/render/scene.hpp"
#include "core/system/simulation.hpp"
#include "core/walls/shape.hpp"

using namespace hemo;

namespace {
std::string dir() {
  auto d = std::filesystem::temp_directory_path() / "hemodpd_test_render";
  std::filesystem::create_directories(d);
  return d.string();
}

render::PlotSeries series(std::string name, std::vector<double> x, std::vector<double> y,
                          std::vector<double> lo = {}, std::vector<double> hi = {},
                          bool points = false) {
  render::PlotSeries s;
  s.name = std::move(name);
  s.x = std::move(x), s.y = std::move(y), s.lo = std::move(lo), s.hi = std::move(hi);
  s.points = points;
  return s;
}

// A one-thread simulation in `box` with cells of `mesh` (species "membrane", no membrane terms)
// whose centroids are offset by each of `offsets`.
struct CellsInBox {
  std::shared_ptr<system::Simulation> sim;
  int species;
  std::shared_ptr<cells::MembranePopulation> pop;
};
CellsInBox cellsInBox(std::vector<double> box, const mesh::TriangleMesh& mesh,
                      const std::vector<cells::Vec3>& offsets) {
  Params p;
  p.set("box", std::move(box));
  p.set("threads", 1.0);
  auto sim = std::make_shared<system::Simulation>(p);
  const int m = sim->addSpecies("membrane", 1);
  cells::CellSetup setup;
  setup.name = "rbc";
  setup.mesh = mesh;
  setup.species = m;
  setup.terms = {};
  for (const auto& offset : offsets) setup.centers.push_back(mesh.centroid() + offset);
  auto pop = cells::addCells(*sim, setup);
  return {sim, m, pop};
}
}  // namespace

TEST_CASE("a frame of a cell, a plot and a movie") {
  auto cell = mesh::biconcave(300, mesh::BiconcaveShape{}, 30);
  auto [sim, m, pop] = cellsInBox({20, 20, 20}, cell, {cells::Vec3(10, 10, 10)});
  render::SceneOptions o;
  o.width = 320;
  o.height = 200;
  o.view = "z";
  render::Scene scene(sim, {pop}, {}, o);
  const std::string frame = dir() + "/cell.png";
  scene.frame(frame);
  vtkNew<vtkPNGReader> reader;
  reader->SetFileName(frame.c_str());
  reader->Update();
  int* size = reader->GetOutput()->GetDimensions();
  CHECK(size[0] == 320);
  CHECK(size[1] == 200);
  auto pixel = [&](int i, int j, int c) {
    return static_cast<unsigned char*>(reader->GetOutput()->GetScalarPointer(i, j, 0))[c];
  };
  // the corner is background (white), the centre is the cell (red, not white)
  CHECK(pixel(2, 2, 0) == 255);
  CHECK(pixel(2, 2, 2) == 255);
  CHECK(pixel(160, 100, 2) < 200);

  render::PlotSeries s = series("y = (3 - x)^2", {0, 1, 2, 3}, {9, 4, 1, 0});
  render::PlotSeries band =
      series("band", {0, 1, 2, 3}, {1, 2, 3, 4}, {0.5, 1.5, 2.5, 3.5}, {1.5, 2.5, 3.5, 4.5}, true);
  render::PlotOptions po;
  po.title = "test";
  const render::PlotLayout layout = render::plotXY(dir() + "/plot.png", {s, band}, po);
  {
    // the picture shows the data: the red line (the first series' colour) passes through
    // y = (3 - x)^2's points, interpolated linearly, where the axes put them, and the band is as
    // wide as lo..hi. The line's own extent gives the axes' pixels: x 0..3 and y 0..9 (the band
    // lies inside both; the legend, placed clear of the data, is left out: its red symbol is not
    // data). VTK images count rows from the bottom.
    vtkNew<vtkPNGReader> plot;
    plot->SetFileName((dir() + "/plot.png").c_str());
    plot->Update();
    int* dims = plot->GetOutput()->GetDimensions();
    REQUIRE(dims[0] == po.width);
    REQUIRE(dims[1] == po.height);
    auto rgb = [&](int i, int j, int c) {
      return static_cast<int>(
          static_cast<unsigned char*>(plot->GetOutput()->GetScalarPointer(i, j, 0))[c]);
    };
    auto red = [&](int i, int j) {
      return rgb(i, j, 0) > 150 && rgb(i, j, 1) < 110 && rgb(i, j, 2) < 110;
    };
    // the band: the second colour (0.15, 0.35, 0.80) at opacity 0.25 over white
    auto banded = [&](int i, int j) {
      return std::abs(rgb(i, j, 0) - 201) < 14 && std::abs(rgb(i, j, 1) - 213) < 14 &&
             std::abs(rgb(i, j, 2) - 242) < 14;
    };
    int c0 = po.width, c1 = -1, r0 = po.height, r1 = -1, redPixels = 0;
    for (int i = 0; i < po.width; ++i)
      for (int j = 0; j < po.height; ++j)
        if (red(i, j) && !(i >= layout.legendBox[0] - 1 && i <= layout.legendBox[2] + 1 &&
                           j >= layout.legendBox[1] - 1 && j <= layout.legendBox[3] + 1)) {
          ++redPixels;
          c0 = std::min(c0, i), c1 = std::max(c1, i), r0 = std::min(r0, j), r1 = std::max(r1, j);
        }
    REQUIRE(redPixels > 500);
    REQUIRE(c1 - c0 > po.width / 2);
    REQUIRE(r1 - r0 > po.height / 2);
    auto column = [&](double x) { return static_cast<int>(std::lround(c0 + x / 3 * (c1 - c0))); };
    auto row = [&](double y) { return r0 + y / 9 * (r1 - r0); };
    for (auto [x, y] : {std::pair{0.5, 6.5}, {1.5, 2.5}, {2.5, 0.5}}) {
      double sum = 0;
      int n = 0;
      for (int j = 0; j < po.height; ++j)
        if (red(column(x), j)) sum += j, ++n;
      REQUIRE(n > 0);
      MESSAGE("line at x = ", x, ": row ", sum / n, " for ", row(y));
      CHECK(std::abs(sum / n - row(y)) < 4);
    }
    // at x = 0.5 the band spans lo..hi = 1..2 (less the line of width 2 drawn over it)
    int bandRows = 0;
    for (int j = 0; j < po.height; ++j) bandRows += banded(column(0.5), j);
    MESSAGE("band at x = 0.5: ", bandRows, " rows for ", row(2) - row(1));
    CHECK(std::abs(bandRows - (row(2) - row(1))) < 6);
  }
  CHECK_THROWS_WITH_AS(render::plotXY(dir() + "/bad.png", {series("a", {1, 2}, {1})}, po),
                       doctest::Contains("same, non-zero length"), Error);
  render::SceneOptions tiny;
  tiny.width = 10;
  CHECK_THROWS_WITH_AS(render::Scene(sim, {pop}, {}, tiny), doctest::Contains("width"), Error);

  if (access("/usr/bin/ffmpeg", X_OK) == 0) {
    for (int k = 0; k < 4; ++k) scene.frame(dir() + "/frame_" + std::to_string(k) + ".png");
    render::movie(dir() + "/frame_%d.png", dir() + "/movie.mp4", 4);
    // the movie holds the four frames at the frames' size (ffprobe comes with ffmpeg)
    const std::string probe =
        "ffprobe -v error -count_frames -select_streams v:0 -show_entries "
        "stream=width,height,nb_read_frames -of csv=p=0 " +
        dir() + "/movie.mp4";
    FILE* pipe = popen(probe.c_str(), "r");
    REQUIRE(pipe != nullptr);
    char line[128] = {};
    const bool read = fgets(line, sizeof line, pipe) != nullptr;
    pclose(pipe);
    REQUIRE(read);
    CHECK(std::string(line).substr(0, std::string(line).find_last_not_of("\r\n") + 1) ==
          "320,200,4");
  }
  CHECK_THROWS_WITH_AS(render::movie(dir() + "/none_%d.png", dir() + "/none.mp4", 4), doctest::Contains("ffmpeg"), Error);
}

namespace {
struct Picture {
  vtkNew<vtkPNGReader> reader;
  explicit Picture(const std::string& path) {
    reader->SetFileName(path.c_str());
    reader->Update();
  }
  int at(int i, int j, int c) {
    return static_cast<unsigned char*>(reader->GetOutput()->GetScalarPointer(i, j, 0))[c];
  }
};
}  // namespace

TEST_CASE("walls drawn translucent, a constant colour, a field colour, a camera following a cell") {
  auto cell = mesh::biconcave(300, mesh::BiconcaveShape{}, 30);
  auto [sim, m, pop] =
      cellsInBox({40, 16, 16}, cell, {cells::Vec3(8, 8, 8), cells::Vec3(30, 8, 8)});
  std::vector<double> v;
  for (double cx : {8.0, 30.0})
    for (size_t k = 0; k < cell.vertices().size(); ++k)
      v.insert(v.end(), {cx > 10 ? 1.0 : 0.0, 0, 0});  // the second cell moves
  sim->setVelocities(m, v);
  auto tube = std::make_shared<walls::Cylinder>(0, walls::Point{0, 8, 8}, 6.5, true);
  render::SceneOptions o;
  o.width = 400;
  o.height = 200;
  o.view = "z";
  o.colorBy = "constant";
  o.color = {0.1, 0.8, 0.1};
  render::Scene withWall(sim, {pop}, {}, o, {tube});
  withWall.frame(dir() + "/wall.png");
  Picture wall(dir() + "/wall.png");
  // the tube is grey where there is no cell (between the cells, off the axis), white outside it
  const int wx = 200, wy = 100 + 15;
  CHECK(wall.at(wx, wy, 0) < 250);
  CHECK(std::abs(wall.at(wx, wy, 0) - wall.at(wx, wy, 2)) < 40);
  CHECK(wall.at(2, 2, 0) == 255);
  render::Scene noWall(sim, {pop}, {}, o);
  noWall.frame(dir() + "/nowall.png");
  Picture bare(dir() + "/nowall.png");
  CHECK(bare.at(wx, wy, 0) == 255);
  // the constant colour: green, not red, where a cell is (the first cell, left of centre)
  int greenest = 0;
  for (int i = 0; i < 400; i += 4)
    greenest = std::max(greenest, bare.at(i, 100, 1) - bare.at(i, 100, 0));
  CHECK(greenest > 80);

  // a field: by speed, the moving cell red and the resting one blue
  render::SceneOptions f = o;
  f.colorBy = "speed";
  render::Scene speed(sim, {pop}, {}, f);
  speed.frame(dir() + "/speed.png");
  Picture sp(dir() + "/speed.png");
  int redRight = 0, blueLeft = 0;
  for (int i = 0; i < 200; i += 2)
    blueLeft = std::max(blueLeft, sp.at(i, 100, 2) - sp.at(i, 100, 0));
  for (int i = 200; i < 400; i += 2)
    redRight = std::max(redRight, sp.at(i, 100, 0) - sp.at(i, 100, 2));
  CHECK(blueLeft > 80);
  CHECK(redRight > 80);

  // following cell 2 (index 1): it fills the centre of the picture
  render::SceneOptions g = o;
  g.followCell = 1;
  render::Scene follow(sim, {pop}, {}, g);
  follow.frame(dir() + "/follow.png");
  Picture fp(dir() + "/follow.png");
  CHECK(fp.at(200, 100, 1) - fp.at(200, 100, 0) > 80);
  render::SceneOptions bad = o;
  bad.followCell = 5;
  CHECK_THROWS_WITH_AS(render::Scene(sim, {pop}, {}, bad), doctest::Contains("follow names cell 6"),
                       Error);
  bad = o;
  bad.colorBy = "pressure";
  CHECK_THROWS_WITH_AS(render::Scene(sim, {pop}, {}, bad), doctest::Contains("color_by"), Error);
}

namespace {
// Pixels of a picture: its size, colour tests, runs.
struct Image : Picture {
  int width, height;
  explicit Image(const std::string& path) : Picture(path) {
    int* d = reader->GetOutput()->GetDimensions();
    width = d[0], height = d[1];
  }
  bool white(int i, int j) {
    return at(i, j, 0) == 255 && at(i, j, 1) == 255 && at(i, j, 2) == 255;
  }
  // drawn: darker than the grid's light grey in some channel
  bool ink(int i, int j) { return at(i, j, 0) < 200 || at(i, j, 1) < 200 || at(i, j, 2) < 200; }
  bool dark(int i, int j) { return at(i, j, 0) < 80 && at(i, j, 1) < 80 && at(i, j, 2) < 80; }
  bool same(Image& o, int i, int j) {
    return at(i, j, 0) == o.at(i, j, 0) && at(i, j, 1) == o.at(i, j, 1) &&
           at(i, j, 2) == o.at(i, j, 2);
  }
};

// A tag-by-tag check that an SVG file is well formed (every element closed, in order) and the
// text of the element that holds `marker`.
bool wellFormed(const std::string& xml) {
  std::vector<std::string> open;
  for (size_t at = xml.find('<'); at != std::string::npos; at = xml.find('<', at + 1)) {
    const size_t end = xml.find('>', at);
    if (end == std::string::npos) return false;
    const std::string tag = xml.substr(at + 1, end - at - 1);
    if (tag.empty() || tag[0] == '?' || tag[0] == '!') continue;
    if (tag[0] == '/') {
      if (open.empty() || open.back() != tag.substr(1)) return false;
      open.pop_back();
    } else if (tag.back() != '/') {
      open.push_back(tag.substr(0, tag.find_first_of(" \n\t")));
    }
  }
  return open.empty() && xml.find("<svg") != std::string::npos;
}
}  // namespace

TEST_CASE(
    "a plot: round axis ranges, given ranges, error bars, reference lines, the legend clear of the "
    "data, the SVG copy") {
  // automatic ranges end on round ticks, so data from 0 start the axis at 0
  CHECK(render::roundRange(0, 193) == std::array<double, 2>{0, 200});
  CHECK(render::roundRange(3.4, 17.2) == std::array<double, 2>{2, 18});
  CHECK(render::roundRange(0.2, 3.7) == std::array<double, 2>{0, 4});
  CHECK(render::roundRange(0, 0.287)[0] == 0);

  // a red line from corner to corner of the given ranges (lower left and upper right), blue
  // points with +-err bars, a green point with err_lo..err_hi in the upper left, a dashed
  // reference line at x = 7: only the lower right corner is free for the legend
  std::vector<double> x, y;
  for (int k = 0; k <= 10; ++k) x.push_back(k), y.push_back(k);
  render::PlotSeries line = series("line", x, y);
  render::PlotSeries bars = series("bars", {2, 5, 8}, {6, 3, 3}, {}, {}, true);
  bars.err = {1.5, 1, 0.5};
  render::PlotSeries high = series("high", {1}, {9}, {}, {}, true);
  high.errLo = {8.5};
  high.errHi = {9.6};
  render::PlotOptions po;
  po.width = 640;
  po.height = 480;
  po.title = "legend clear of the data";
  po.xRange = {0, 10};
  po.yRange = {0, 10};
  po.vLines = {render::PlotLine{7, "transition", true, {0.3, 0.3, 0.3}}};
  const auto layout = render::plotXY(dir() + "/auto.png", {line, bars, high}, po);
  CHECK(layout.legend == "lower right");
  CHECK(layout.xRange == std::array<double, 2>{0, 10});
  po.legend = "none";
  po.vector = false;
  const auto bare = render::plotXY(dir() + "/bare.png", {line, bars, high}, po);
  CHECK(bare.svgPath.empty());
  CHECK(bare.legendBox == std::array<double, 4>{0, 0, 0, 0});
  po.legend = "upper right";
  const auto forced = render::plotXY(dir() + "/forced.png", {line, bars, high}, po);
  Image a(dir() + "/auto.png"), n(dir() + "/bare.png"), f(dir() + "/forced.png");
  REQUIRE(a.width == po.width);
  REQUIRE(a.height == po.height);
  auto inkInside = [&](Image& image, const std::array<double, 4>& box) {
    int count = 0;
    for (int i = int(box[0]) + 2; i <= int(box[2]) - 2; ++i)
      for (int j = int(box[1]) + 2; j <= int(box[3]) - 2; ++j) count += image.ink(i, j);
    return count;
  };
  // the legend is drawn inside the box it reports (the pictures with and without it differ
  // there and nowhere else), and without the legend nothing is drawn under that box; the
  // corner the default would take has data under it
  const auto box = layout.legendBox;
  REQUIRE(box[2] - box[0] > 40);
  REQUIRE(box[3] - box[1] > 30);
  int differInside = 0, differOutside = 0;
  for (int i = 0; i < po.width; ++i)
    for (int j = 0; j < po.height; ++j) {
      const bool inside = i >= box[0] - 2 && i <= box[2] + 2 && j >= box[1] - 2 && j <= box[3] + 2;
      (inside ? differInside : differOutside) += !a.same(n, i, j);
    }
  MESSAGE("legend box ", box[0], " ", box[1], " ", box[2], " ", box[3], ": ", differInside,
          " pixels differ inside, ", differOutside, " outside");
  CHECK(differInside > 200);
  CHECK(differOutside == 0);
  CHECK(inkInside(n, box) == 0);
  CHECK(inkInside(n, forced.legendBox) > 50);

  // the axes: the bottom axis is the row with the most dark pixels, the left one the column;
  // the line from (0, 0) to (10, 10) starts at their crossing (the ranges start at 0 as given)
  // and ends at the axes' other ends
  int axisRow = 0, axisColumn = 0, most = 0;
  for (int j = 0; j < po.height / 2; ++j) {
    int count = 0;
    for (int i = 0; i < po.width; ++i) count += n.dark(i, j);
    if (count > most) most = count, axisRow = j;
  }
  most = 0;
  for (int i = 0; i < po.width / 2; ++i) {
    int count = 0;
    for (int j = 0; j < po.height; ++j) count += n.dark(i, j);
    if (count > most) most = count, axisColumn = i;
  }
  auto red = [&](Image& im, int i, int j) {
    return im.at(i, j, 0) > 150 && im.at(i, j, 1) < 110 && im.at(i, j, 2) < 110;
  };
  auto blue = [&](Image& im, int i, int j) {
    return im.at(i, j, 2) > 150 && im.at(i, j, 0) < 110 && im.at(i, j, 1) < 150;
  };
  auto green = [&](Image& im, int i, int j) {
    return im.at(i, j, 1) > 120 && im.at(i, j, 0) < 90 && im.at(i, j, 2) < 120;
  };
  int c0 = po.width, c1 = -1, r0 = po.height, r1 = -1;
  for (int i = 0; i < po.width; ++i)
    for (int j = 0; j < po.height; ++j)
      if (red(n, i, j))
        c0 = std::min(c0, i), c1 = std::max(c1, i), r0 = std::min(r0, j), r1 = std::max(r1, j);
  MESSAGE("axes at column ", axisColumn, ", row ", axisRow, "; the line from ", c0, ", ", r0,
          " to ", c1, ", ", r1, "; the plot area reported ", layout.plotArea[0], ", ",
          layout.plotArea[1], " to ", layout.plotArea[2], ", ", layout.plotArea[3]);
  CHECK(std::abs(c0 - axisColumn) <= 2);
  CHECK(std::abs(r0 - axisRow) <= 2);
  CHECK(std::abs(layout.plotArea[0] - axisColumn) <= 2);
  CHECK(std::abs(layout.plotArea[1] - axisRow) <= 2);
  CHECK(std::abs(c1 - layout.plotArea[2]) <= 2);
  CHECK(std::abs(r1 - layout.plotArea[3]) <= 2);
  auto column = [&](double v) { return static_cast<int>(std::lround(c0 + v / 10 * (c1 - c0))); };
  auto row = [&](double v) { return r0 + v / 10 * (r1 - r0); };

  // error bars: at each point's column the series' colour spans y - err .. y + err (and
  // err_lo .. err_hi), a thin bar, not a band
  auto span = [&](auto colour, double at, double& lo, double& hi) {
    lo = po.height, hi = -1;
    for (int j = 0; j < po.height; ++j)
      if (colour(n, column(at), j)) lo = std::min(lo, double(j)), hi = std::max(hi, double(j));
  };
  for (auto [px, py, e] : {std::tuple{2.0, 6.0, 1.5}, {5.0, 3.0, 1.0}, {8.0, 3.0, 0.5}}) {
    double lo, hi;
    span(blue, px, lo, hi);
    MESSAGE("bar at x = ", px, ": rows ", lo, "..", hi, " for ", row(py - e), "..", row(py + e));
    CHECK(std::abs(lo - row(py - e)) <= 2.5);
    CHECK(std::abs(hi - row(py + e)) <= 2.5);
    int wide = 0;
    for (int i = column(px) - 12; i <= column(px) + 12; ++i)
      wide += blue(n, i, static_cast<int>(row(py + e * 0.6)));
    CHECK(wide <= 4);
  }
  double lo, hi;
  span(green, 1, lo, hi);
  CHECK(std::abs(lo - row(8.5)) <= 2.5);
  CHECK(std::abs(hi - row(9.6)) <= 2.5);
  // the reference line: dashed grey at x = 7 over the whole height (drawn and blank rows)
  int drawn = 0, rows = 0;
  for (int j = static_cast<int>(row(0.5)); j < row(8); ++j, ++rows) {
    const int r = n.at(column(7), j, 0), g = n.at(column(7), j, 1);
    drawn += std::abs(r - g) < 12 && r < 160;
  }
  MESSAGE("reference line drawn on ", drawn, " of ", rows, " rows");
  CHECK(drawn > rows / 4);
  CHECK(drawn < rows * 9 / 10);

  // the SVG copy: well formed, the line a polyline of its 11 points from the axes' origin (SVG
  // rows from the top), the bars series 3 markers and 9 strokes (a bar and two caps each)
  REQUIRE(layout.svgPath == dir() + "/auto.svg");
  std::ifstream file(layout.svgPath);
  REQUIRE(file.good());
  const std::string svg((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  CHECK(wellFormed(svg));
  auto group = [&](const std::string& name) {
    const size_t at = svg.find("<title>" + name + "</title>");
    REQUIRE(at != std::string::npos);
    return svg.substr(at, svg.find("</g>\n", svg.find("</title>", at)) - at);
  };
  const std::string lineGroup = group("line");
  const size_t pointsAt = lineGroup.find("points=\"");
  REQUIRE(pointsAt != std::string::npos);
  std::istringstream points(
      lineGroup.substr(pointsAt + 8, lineGroup.find('"', pointsAt + 8) - pointsAt - 8));
  std::vector<std::pair<double, double>> xy;
  for (std::string pair; points >> pair;)
    xy.push_back(
        {std::stod(pair.substr(0, pair.find(','))), std::stod(pair.substr(pair.find(',') + 1))});
  REQUIRE(xy.size() == 11);
  CHECK(std::abs(xy.front().first - c0) <= 2);
  CHECK(std::abs(po.height - xy.front().second - r0) <= 2);
  CHECK(std::abs(xy.back().first - c1) <= 2);
  const std::string barGroup = group("bars");
  CHECK(std::count(barGroup.begin(), barGroup.end(), 'M') == 9);
  size_t circles = 0;
  for (size_t at = barGroup.find("<circle"); at != std::string::npos;
       at = barGroup.find("<circle", at + 1))
    ++circles;
  CHECK(circles == 3);
  CHECK(svg.find(">transition</text>") != std::string::npos);

  // every corner has data: the legend goes outside, right of the plot
  po.legend = "auto";
  const auto crowded =
      render::plotXY(dir() + "/outside.png",
                     {series("low", {0, 10}, {0.3, 0.3}), series("top", {0, 10}, {9.7, 9.7})}, po);
  CHECK(crowded.legend == "outside");
  CHECK(crowded.legendBox[0] > crowded.plotArea[2]);
  CHECK(crowded.legendBox[2] <= po.width);

  po.legend = "middle";
  CHECK_THROWS_WITH_AS(render::plotXY(dir() + "/bad.png", {line}, po),
                       doctest::Contains("legend must be"), Error);
  po.legend = "auto";
  po.yRange = {5, 1};
  CHECK_THROWS_WITH_AS(render::plotXY(dir() + "/bad.png", {line}, po), doctest::Contains("yrange"),
                       Error);
  po.yRange = {};
  bars.err = {1};
  CHECK_THROWS_WITH_AS(render::plotXY(dir() + "/bad.png", {bars}, po),
                       doctest::Contains("err must have"), Error);
}

TEST_CASE(
    "a frame fits the cells with a margin, a scale bar in micrometres, a following camera draws "
    "the tube over its view") {
  // a cell stretched along x to about 2.6 times its diameter
  auto disc = mesh::biconcave(300, mesh::BiconcaveShape{}, 30);
  std::vector<mesh::Vec3> v = disc.vertices();
  for (auto& q : v) q.x() *= 2.6;
  auto cell = disc.withVertices(v);
  double xLo = HUGE_VAL, xHi = -HUGE_VAL;
  for (const auto& q : v) xLo = std::min(xLo, q.x()), xHi = std::max(xHi, q.x());
  auto [sim, m, pop] = cellsInBox({60, 40, 40}, cell, {cells::Vec3(30, 20, 20)});
  render::SceneOptions o;
  o.width = 400;
  o.height = 300;
  o.lengthUnitUm = 0.5;  // micrometres per model length
  render::Scene scene(sim, {pop}, {}, o);
  const render::FrameInfo info = scene.frame(dir() + "/fit.png");
  Image im(dir() + "/fit.png");
  // the cell's pixels (red, shaded): its bounds inside the frame less the margin, and filling
  // the width less the margin (the fit is tight along the cell's long axis)
  int c0 = o.width, c1 = -1, r0 = o.height, r1 = -1;
  for (int i = 0; i < o.width; ++i)
    for (int j = 0; j < o.height; ++j)
      if (im.at(i, j, 0) > im.at(i, j, 1) + 30)
        c0 = std::min(c0, i), c1 = std::max(c1, i), r0 = std::min(r0, j), r1 = std::max(r1, j);
  const double mx = o.margin * o.width, my = o.margin * o.height;
  MESSAGE("cell pixels ", c0, "..", c1, " x ", r0, "..", r1, " in ", o.width, " x ", o.height);
  CHECK(c0 >= mx - 2);
  CHECK(c1 <= o.width - 1 - mx + 2);
  CHECK(r0 >= my - 2);
  CHECK(r1 <= o.height - 1 - my + 2);
  CHECK(c1 - c0 + 1 >= o.width - 2 * mx - 8);

  // the scale bar: a dark run in the lower right corner, below the cell, as long as the frame
  // says, and that length in pixels is its micrometres at the cell's own scale (its width in
  // pixels over its length in model units, 0.5 um each)
  REQUIRE(info.scaleBarUm > 0);
  int longest = 0, barRight = 0, barRow = -1;
  for (int j = 0; j < r0; ++j) {
    int run = 0;
    for (int i = 0; i < o.width; ++i) {
      run = im.dark(i, j) ? run + 1 : 0;
      if (run > longest) longest = run, barRight = i, barRow = j;
    }
  }
  const double pixelsPerModel = (c1 - c0 + 1) / (xHi - xLo);
  MESSAGE("scale bar ", info.scaleBarUm, " um: ", longest, " px (frame says ", info.scaleBarPixels,
          ", the cell's scale ", info.scaleBarUm / o.lengthUnitUm * pixelsPerModel,
          ") ending at column ", barRight, ", row ", barRow);
  const double lead = std::log10(info.scaleBarUm) - std::floor(std::log10(info.scaleBarUm));
  CHECK((std::abs(lead) < 1e-9 || std::abs(lead - std::log10(2)) < 1e-9 ||
         std::abs(lead - std::log10(5)) < 1e-9));
  CHECK(std::abs(longest - info.scaleBarPixels) <= 2);
  CHECK(std::abs(longest - info.scaleBarUm / o.lengthUnitUm * pixelsPerModel) < 0.05 * longest);
  CHECK(barRight > o.width * 3 / 4);
  CHECK(barRow < o.height / 8);
  // its label above it: dark pixels a few rows up over the bar's middle
  int label = 0;
  for (int j = barRow + 4; j < barRow + 30; ++j)
    for (int i = barRight - longest; i <= barRight; ++i) label += im.dark(i, j);
  CHECK(label > 10);
  // without a length unit there is no bar
  o.lengthUnitUm = 0;
  render::Scene plain(sim, {pop}, {}, o);
  CHECK(plain.frame(dir() + "/nobar.png").scaleBarUm == 0);
  Image nb(dir() + "/nobar.png");
  int dark = 0;
  for (int j = 0; j < r0; ++j)
    for (int i = o.width / 2; i < o.width; ++i) dark += nb.dark(i, j);
  CHECK(dark == 0);
  o.scaleBar = "middle";
  CHECK_THROWS_WITH_AS(render::Scene(sim, {pop}, {}, o), doctest::Contains("scale_bar"), Error);
}

TEST_CASE("a following camera draws the tube's periodic images beyond the box") {
  auto cell = mesh::biconcave(300, mesh::BiconcaveShape{}, 30);
  // at the box's lower end in x
  auto [sim, m, pop] = cellsInBox({40, 16, 16}, cell, {cells::Vec3(1.5, 8, 8)});
  auto tube = std::make_shared<walls::Cylinder>(0, walls::Point{0, 8, 8}, 6.5, true);
  render::SceneOptions o;
  o.width = 400;
  o.height = 200;
  o.colorBy = "constant";
  o.color = {0.1, 0.8, 0.1};
  o.followCell = 0;
  render::Scene follow(sim, {pop}, {}, o, {tube});
  follow.frame(dir() + "/follow_tube.png");
  Image im(dir() + "/follow_tube.png");
  // grey tube off the axis on both sides of the cell, left of it too (x < 0: an image)
  for (int i : {15, 385}) {
    MESSAGE("column ", i, ": ", im.at(i, 100 + 20, 0), " ", im.at(i, 100 + 20, 1), " ",
            im.at(i, 100 + 20, 2));
    CHECK(im.at(i, 100 + 20, 0) < 250);
    CHECK(std::abs(im.at(i, 100 + 20, 0) - im.at(i, 100 + 20, 2)) < 40);
  }
}
