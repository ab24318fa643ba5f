#include "core/render/scene.hpp"

#include <sys/wait.h>
#include <unistd.h>
#include <vtkActor.h>
#include <vtkAxis.h>
#include <vtkBrush.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkChartLegend.h>
#include <vtkChartXY.h>
#include <vtkContextScene.h>
#include <vtkContextView.h>
#include <vtkDoubleArray.h>
#include <vtkFloatArray.h>
#include <vtkLookupTable.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkPlot.h>
#include <vtkPlotArea.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkPolyDataNormals.h>
#include <vtkProperty.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkTable.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>
#include <vtkWindowToImageFilter.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "core/base/atomic_file.hpp"
#include "core/base/error.hpp"
#include "core/base/rng.hpp"
#include "core/cells/membrane_population.hpp"
#include "core/render/display.hpp"
#include "core/system/simulation.hpp"

namespace hemo::render {

namespace {

void savePng(vtkRenderWindow* window, const std::string& path) {
  vtkNew<vtkWindowToImageFilter> grab;
  grab->SetInput(window);
  grab->Update();
  writeThroughTemporary(
      path,
      [&](const std::string& tmp) {
        vtkNew<vtkPNGWriter> writer;
        writer->SetFileName(tmp.c_str());
        writer->SetInputConnection(grab->GetOutputPort());
        writer->Write();
      },
      ".png");
}

const double palette[][3] = {{0.80, 0.15, 0.15}, {0.15, 0.35, 0.80}, {0.10, 0.60, 0.25},
                             {0.85, 0.55, 0.10}, {0.50, 0.20, 0.65}, {0.10, 0.60, 0.65}};

}  // namespace

Scene::Scene(std::shared_ptr<const system::Simulation> sim,
             std::vector<std::shared_ptr<const cells::MembranePopulation>> membranes,
             std::vector<int> species, SceneOptions options)
    : sim_(std::move(sim)), membranes_(std::move(membranes)), species_(std::move(species)),
      options_(std::move(options)) {
  if (options_.width < 16 || options_.height < 16 || options_.width > 8192 || options_.height > 8192)
    fail("scene: width and height must be between 16 and 8192, got ", options_.width, " x ", options_.height);
  if (options_.view != "x" && options_.view != "y" && options_.view != "z" && options_.view != "iso")
    fail("scene: view must be 'x', 'y', 'z' or 'iso', got '", options_.view, "'");
  if (!(options_.particleFraction >= 0 && options_.particleFraction <= 1))
    fail("scene: particle_fraction must be in [0, 1]");
}

void Scene::frame(const std::string& path) const {
  ensureDisplay();
  vtkNew<vtkRenderer> renderer;
  renderer->SetBackground(1, 1, 1);
  const auto& p = sim_->particles();
  int colour = 0;
  for (const auto& pop : membranes_) {
    vtkNew<vtkPoints> points;
    vtkNew<vtkCellArray> triangles;
    vtkNew<vtkFloatArray> cellIds;
    cellIds->SetName("cell");
    const int nv = pop->verticesPerCell();
    std::vector<mesh::Vec3> x;
    std::vector<uint32_t> index;
    for (int c = 0; c < pop->cellCount(); ++c) {
      pop->gather(c, sim_->box(), p, x, nullptr, index);
      for (const auto& xi : x) {
        points->InsertNextPoint(xi.data());
        cellIds->InsertNextValue(static_cast<float>(c));
      }
      for (const auto& t : pop->mesh().triangles()) {
        vtkIdType ids[3] = {c * nv + t[0], c * nv + t[1], c * nv + t[2]};
        triangles->InsertNextCell(3, ids);
      }
    }
    vtkNew<vtkPolyData> surface;
    surface->SetPoints(points);
    surface->SetPolys(triangles);
    surface->GetPointData()->SetScalars(cellIds);
    vtkNew<vtkPolyDataNormals> normals;
    normals->SetInputData(surface);
    vtkNew<vtkLookupTable> table;
    const int n = std::max(1, pop->cellCount());
    table->SetNumberOfTableValues(n);
    for (int c = 0; c < n; ++c) {
      const double* rgb = palette[(colour + c) % 6];
      table->SetTableValue(c, rgb[0], rgb[1], rgb[2], 1.0);
    }
    table->Build();
    vtkNew<vtkPolyDataMapper> mapper;
    mapper->SetInputConnection(normals->GetOutputPort());
    mapper->SetLookupTable(table);
    mapper->SetScalarRange(0, n - 1);
    vtkNew<vtkActor> actor;
    actor->SetMapper(mapper);
    actor->GetProperty()->SetSpecular(0.3);
    renderer->AddActor(actor);
    colour += n;
  }
  if (!species_.empty() && options_.particleFraction > 0) {
    vtkNew<vtkPoints> points;
    vtkNew<vtkCellArray> vertices;
    vtkNew<vtkFloatArray> kind;
    for (size_t i = 0; i < p.size(); ++i) {
      if (std::find(species_.begin(), species_.end(), p.species[i]) == species_.end()) continue;
      if (uniform01(mix64(p.id[i])) >= options_.particleFraction) continue;  // the same subset each frame
      double x[3];
      for (int a = 0; a < 3; ++a) {
        x[a] = p.pos[3 * i + a];
        int image = 0;
        sim_->box().wrap(a, x[a], image);
      }
      vtkIdType id = points->InsertNextPoint(x);
      vertices->InsertNextCell(1, &id);
      kind->InsertNextValue(p.species[i]);
    }
    vtkNew<vtkPolyData> cloud;
    cloud->SetPoints(points);
    cloud->SetVerts(vertices);
    vtkNew<vtkPolyDataMapper> mapper;
    mapper->SetInputData(cloud);
    mapper->ScalarVisibilityOff();
    vtkNew<vtkActor> actor;
    actor->SetMapper(mapper);
    actor->GetProperty()->SetColor(0.3, 0.5, 0.9);
    actor->GetProperty()->SetPointSize(2);
    actor->GetProperty()->SetOpacity(0.5);
    renderer->AddActor(actor);
  }
  if (!options_.title.empty()) {
    vtkNew<vtkTextActor> text;
    text->SetInput(options_.title.c_str());
    text->GetTextProperty()->SetColor(0, 0, 0);
    text->GetTextProperty()->SetFontSize(std::max(12, options_.height / 30));
    text->SetDisplayPosition(10, options_.height - options_.height / 20 - 10);
    renderer->AddViewProp(text);
  }
  renderer->ResetCamera();
  vtkCamera* camera = renderer->GetActiveCamera();
  const double* focal = camera->GetFocalPoint();
  const double distance = camera->GetDistance();
  if (options_.view == "x") {
    camera->SetPosition(focal[0] + distance, focal[1], focal[2]);
    camera->SetViewUp(0, 0, 1);
  } else if (options_.view == "y") {
    camera->SetPosition(focal[0], focal[1] - distance, focal[2]);
    camera->SetViewUp(0, 0, 1);
  } else if (options_.view == "z") {
    camera->SetPosition(focal[0], focal[1], focal[2] + distance);
    camera->SetViewUp(0, 1, 0);
  } else {
    camera->SetPosition(focal[0] + distance / 1.7, focal[1] - distance / 1.7, focal[2] + distance / 1.7);
    camera->SetViewUp(0, 0, 1);
  }
  renderer->ResetCameraClippingRange();
  camera->Zoom(options_.zoom);
  vtkNew<vtkRenderWindow> window;
  window->SetOffScreenRendering(1);
  window->AddRenderer(renderer);
  window->SetSize(options_.width, options_.height);
  window->Render();
  savePng(window, path);
}

void plotXY(const std::string& path, const std::vector<PlotSeries>& series, const PlotOptions& o) {
  if (series.empty()) fail("plot: no series to draw");
  for (const auto& s : series) {
    if (s.x.size() != s.y.size() || s.x.empty())
      fail("plot: series '", s.name, "' needs x and y of the same, non-zero length");
    if ((!s.lo.empty() || !s.hi.empty()) && (s.lo.size() != s.x.size() || s.hi.size() != s.x.size()))
      fail("plot: series '", s.name, "': lo and hi must have as many values as x");
  }
  ensureDisplay();
  vtkNew<vtkContextView> view;
  view->GetRenderer()->SetBackground(1, 1, 1);
  view->GetRenderWindow()->SetOffScreenRendering(1);
  view->GetRenderWindow()->SetSize(o.width, o.height);
  vtkNew<vtkChartXY> chart;
  view->GetScene()->AddItem(chart);
  chart->SetShowLegend(true);
  chart->SetTitle(o.title);
  chart->GetAxis(vtkAxis::BOTTOM)->SetTitle(o.xLabel);
  chart->GetAxis(vtkAxis::LEFT)->SetTitle(o.yLabel);
  std::vector<vtkSmartPointer<vtkTable>> tables;
  int k = 0;
  for (const auto& s : series) {
    auto table = vtkSmartPointer<vtkTable>::New();
    for (const char* column : {"x", "y", "lo", "hi"}) {
      vtkNew<vtkDoubleArray> a;
      a->SetName(column == std::string("y") ? s.name.c_str() : column);
      table->AddColumn(a);
    }
    table->SetNumberOfRows(static_cast<vtkIdType>(s.x.size()));
    for (size_t r = 0; r < s.x.size(); ++r) {
      table->SetValue(r, 0, s.x[r]);
      table->SetValue(r, 1, s.y[r]);
      table->SetValue(r, 2, s.lo.empty() ? s.y[r] : s.lo[r]);
      table->SetValue(r, 3, s.hi.empty() ? s.y[r] : s.hi[r]);
    }
    const double* rgb = palette[k++ % 6];
    if (!s.lo.empty()) {
      auto* band = vtkPlotArea::SafeDownCast(chart->AddPlot(vtkChart::AREA));
      band->SetInputData(table);
      band->SetInputArray(0, "x");
      band->SetInputArray(1, "lo");
      band->SetInputArray(2, "hi");
      band->GetBrush()->SetColorF(rgb[0], rgb[1], rgb[2]);
      band->GetBrush()->SetOpacityF(0.25);
      band->SetLabel(s.name + " spread");
    }
    vtkPlot* plot = chart->AddPlot(s.points ? vtkChart::POINTS : vtkChart::LINE);
    plot->SetInputData(table, 0, 1);
    plot->SetColor(rgb[0], rgb[1], rgb[2]);
    plot->SetWidth(2.0);
    tables.push_back(table);
  }
  view->GetRenderWindow()->Render();
  savePng(view->GetRenderWindow(), path);
}

void movie(const std::string& framePattern, const std::string& output, int fps) {
  if (fps < 1 || fps > 240) fail("movie: fps must be between 1 and 240, got ", fps);
  std::string ffmpeg;
  for (const char* dir : {"/usr/bin/", "/usr/local/bin/"})
    if (access((std::string(dir) + "ffmpeg").c_str(), X_OK) == 0) ffmpeg = std::string(dir) + "ffmpeg";
  if (ffmpeg.empty()) fail("movie: ffmpeg is not installed (apt-get install ffmpeg); the frames are kept");
  const std::string rate = std::to_string(fps);
  writeThroughTemporary(
      output,
      [&](const std::string& tmp) {
        pid_t pid = fork();
        if (pid < 0) fail("movie: cannot start ffmpeg");
        if (pid == 0) {
          freopen("/dev/null", "w", stdout);
          freopen("/dev/null", "w", stderr);
          execl(ffmpeg.c_str(), "ffmpeg", "-y", "-loglevel", "error", "-framerate", rate.c_str(),
                "-i", framePattern.c_str(), "-c:v", "libx264", "-pix_fmt", "yuv420p", "-vf",
                "pad=ceil(iw/2)*2:ceil(ih/2)*2", tmp.c_str(), static_cast<char*>(nullptr));
          _exit(127);
        }
        int status = 0;
        waitpid(pid, &status, 0);
        if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
          fail("movie: ffmpeg failed on '", framePattern, "' (exit status ", WEXITSTATUS(status), ")");
      },
      ".mp4");
}

}  // namespace hemo::render
