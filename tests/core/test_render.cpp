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
}  // namespace

TEST_CASE("a frame of a cell, a plot and a movie") {
  Params p;
  p.set("box", std::vector<double>{20, 20, 20});
  p.set("threads", 1.0);
  auto sim = std::make_shared<system::Simulation>(p);
  int m = sim->addSpecies("membrane", 1);
  auto cell = mesh::biconcave(300, mesh::BiconcaveShape{}, 30);
  cells::CellSetup setup;
  setup.name = "rbc";
  setup.mesh = cell;
  setup.species = m;
  setup.terms = {};
  setup.centers = {cell.centroid() + cells::Vec3(10, 10, 10)};
  auto pop = cells::addCells(*sim, setup);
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

  render::PlotSeries s{"y = (3 - x)^2", {0, 1, 2, 3}, {9, 4, 1, 0}, {}, {}, false};
  render::PlotSeries band{"band", {0, 1, 2, 3}, {1, 2, 3, 4}, {0.5, 1.5, 2.5, 3.5}, {1.5, 2.5, 3.5, 4.5}, true};
  render::PlotOptions po;
  po.title = "test";
  render::plotXY(dir() + "/plot.png", {s, band}, po);
  {
    // the picture shows the data: the red line (the first series' colour) passes through
    // y = (3 - x)^2's points, interpolated linearly, where the axes put them, and the band is as
    // wide as lo..hi. The line's own extent gives the axes' pixels: x 0..3 and y 0..9 (the band
    // lies inside both; the legend, top right, covers no data here). VTK images count rows from
    // the bottom.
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
        if (red(i, j)) {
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
  CHECK_THROWS_WITH_AS(render::plotXY(dir() + "/bad.png", {render::PlotSeries{"a", {1, 2}, {1}, {}, {}, false}}, po),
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
  Params p;
  p.set("box", std::vector<double>{40, 16, 16});
  p.set("threads", 1.0);
  auto sim = std::make_shared<system::Simulation>(p);
  int m = sim->addSpecies("membrane", 1);
  auto cell = mesh::biconcave(300, mesh::BiconcaveShape{}, 30);
  cells::CellSetup setup;
  setup.name = "rbc";
  setup.mesh = cell;
  setup.species = m;
  setup.terms = {};
  std::vector<double> v;
  for (double cx : {8.0, 30.0}) {
    setup.centers.push_back(cell.centroid() + cells::Vec3(cx, 8, 8));
    for (size_t k = 0; k < cell.vertices().size(); ++k)
      v.insert(v.end(), {cx > 10 ? 1.0 : 0.0, 0, 0});  // the second cell moves
  }
  auto pop = cells::addCells(*sim, setup);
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
