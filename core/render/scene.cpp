#include "core/render/scene.hpp"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>
#include <vtkActor.h>
#include <vtkActor2D.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkContourFilter.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkLookupTable.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkPolyDataMapper2D.h>
#include <vtkPolyDataNormals.h>
#include <vtkProperty.h>
#include <vtkProperty2D.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "core/base/atomic_file.hpp"
#include "core/base/error.hpp"
#include "core/base/rng.hpp"
#include "core/cells/membrane_population.hpp"
#include "core/parallel/communicator.hpp"
#include "core/render/display.hpp"
#include "core/render/picture_files.hpp"
#include "core/system/simulation.hpp"
#include "core/walls/shape.hpp"

namespace hemo::render {

Scene::Scene(std::shared_ptr<const system::Simulation> sim,
             std::vector<std::shared_ptr<const cells::MembranePopulation>> membranes,
             std::vector<int> species, SceneOptions options,
             std::vector<std::shared_ptr<const walls::Shape>> walls)
    : sim_(std::move(sim)), membranes_(std::move(membranes)), species_(std::move(species)),
      options_(std::move(options)) {
  if (options_.colorBy != "cell" && options_.colorBy != "speed" && options_.colorBy != "force" &&
      options_.colorBy != "constant")
    fail("scene: color_by must be 'cell', 'speed', 'force' or 'constant', got '", options_.colorBy, "'");
  for (double c : options_.color)
    if (!(c >= 0 && c <= 1)) fail("scene: color components must be in [0, 1]");
  if (options_.followCell >= 0 &&
      (membranes_.empty() || options_.followCell >= membranes_.front()->cellCount()))
    fail("scene: follow names cell ", options_.followCell + 1, " but the first population has ",
         membranes_.empty() ? 0 : membranes_.front()->cellCount(), " cells");
  if (!(options_.wallOpacity >= 0 && options_.wallOpacity <= 1)) fail("scene: wall_opacity must be in [0, 1]");
  // a wall does not change shape (a moving wall moves along itself): its surface is found once,
  // as the zero level of its distance sampled over the box
  const system::Box& box = sim_->box();
  for (const auto& shape : walls) {
    const double spacing = std::max({box.length(0), box.length(1), box.length(2)}) / 96;
    int n[3];
    for (int a = 0; a < 3; ++a) n[a] = std::max(2, static_cast<int>(std::ceil(box.length(a) / spacing)) + 1);
    vtkNew<vtkImageData> grid;
    grid->SetDimensions(n[0], n[1], n[2]);
    grid->SetSpacing(box.length(0) / (n[0] - 1), box.length(1) / (n[1] - 1), box.length(2) / (n[2] - 1));
    vtkNew<vtkFloatArray> values;
    values->SetNumberOfValues(vtkIdType(n[0]) * n[1] * n[2]);
    vtkIdType k = 0;
    for (int iz = 0; iz < n[2]; ++iz)
      for (int iy = 0; iy < n[1]; ++iy)
        for (int ix = 0; ix < n[0]; ++ix)
          values->SetValue(k++, static_cast<float>(shape->distance(
                                    {ix * box.length(0) / (n[0] - 1), iy * box.length(1) / (n[1] - 1),
                                     iz * box.length(2) / (n[2] - 1)})));
    grid->GetPointData()->SetScalars(values);
    vtkNew<vtkContourFilter> contour;
    contour->SetInputData(grid);
    contour->SetValue(0, 0.0);
    contour->Update();
    vtkPolyData* out = contour->GetOutput();
    std::vector<float> triangles;
    vtkCellArray* polys = out->GetPolys();
    polys->InitTraversal();
    vtkIdType count;
    const vtkIdType* ids;
    while (polys->GetNextCell(count, ids))
      if (count == 3)
        for (int c = 0; c < 3; ++c) {
          double x[3];
          out->GetPoint(ids[c], x);
          triangles.insert(triangles.end(), {float(x[0]), float(x[1]), float(x[2])});
        }
    std::array<bool, 3> spans{};
    for (int a = 0; a < 3; ++a) {
      float lo = HUGE_VALF, hi = -HUGE_VALF;
      for (size_t c = a; c < triangles.size(); c += 3)
        lo = std::min(lo, triangles[c]), hi = std::max(hi, triangles[c]);
      spans[a] = !triangles.empty() && lo <= 0.5 * spacing && hi >= box.length(a) - 0.5 * spacing;
    }
    wallSpans_.push_back(spans);
    wallSurfaces_.push_back(std::move(triangles));
  }
  if (options_.width < 16 || options_.height < 16 || options_.width > 8192 || options_.height > 8192)
    fail("scene: width and height must be between 16 and 8192, got ", options_.width, " x ", options_.height);
  if (options_.view != "x" && options_.view != "y" && options_.view != "z" && options_.view != "iso")
    fail("scene: view must be 'x', 'y', 'z' or 'iso', got '", options_.view, "'");
  if (!(options_.particleFraction >= 0 && options_.particleFraction <= 1))
    fail("scene: particle_fraction must be in [0, 1]");
  if (!(options_.margin >= 0 && options_.margin < 0.45)) fail("scene: margin must be in [0, 0.45)");
  if (!(options_.lengthUnitUm >= 0) || !std::isfinite(options_.lengthUnitUm))
    fail("scene: length_unit_um must be a length in micrometres > 0");
  if (options_.scaleBar != "lower right" && options_.scaleBar != "lower left" &&
      options_.scaleBar != "upper right" && options_.scaleBar != "upper left")
    fail("scene: scale_bar must be 'lower right', 'lower left', 'upper right' or 'upper left'",
         ", got '", options_.scaleBar, "'");
}

FrameInfo Scene::frame(const std::string& path) const {
  if (!sim_->domain()) return draw(path, sim_->particles());
  const system::Particles all = sim_->gatheredOnRoot();
  FrameInfo info;
  parallel::onRoot([&] { info = draw(path, all); });
  double shared[2] = {info.scaleBarUm, info.scaleBarPixels};  // (zero but on rank 0)
  parallel::sum(shared, 2);
  return {shared[0], shared[1]};
}

FrameInfo Scene::draw(const std::string& path, const system::Particles& particles) const {
  struct Drawing {  // the particles of this frame, until it is done (or fails)
    const system::Particles*& at;
    ~Drawing() { at = nullptr; }
  } drawing{drawn_};
  drawn_ = &particles;
  ensureDisplay();
  vtkNew<vtkRenderer> renderer;
  renderer->SetBackground(1, 1, 1);
  addCellActors(renderer);
  addWallActors(renderer);
  addParticleActors(renderer);
  if (!options_.title.empty()) {
    vtkNew<vtkTextActor> text;
    text->SetInput(options_.title.c_str());
    text->GetTextProperty()->SetColor(0, 0, 0);
    text->GetTextProperty()->SetFontSize(std::max(12, options_.height / 30));
    text->SetDisplayPosition(10, options_.height - options_.height / 20 - 10);
    renderer->AddViewProp(text);
  }
  placeCamera(renderer);
  const FrameInfo info = addScaleBar(renderer);
  vtkNew<vtkRenderWindow> window;
  window->SetDisplayId(sharedDisplay());  // the process's one X connection
  window->SetOffScreenRendering(1);
  window->AddRenderer(renderer);
  window->SetSize(options_.width, options_.height);
  window->Render();
  savePng(window, path);
  return info;
}

// A bar of a round length in micrometres (the largest 1, 2 or 5 times a power of ten within a
// fifth of the frame's width, at the depth of the camera's focal point) with its label.
FrameInfo Scene::addScaleBar(vtkRenderer* renderer) const {
  FrameInfo info;
  if (!(options_.lengthUnitUm > 0)) return info;
  vtkCamera* camera = renderer->GetActiveCamera();
  const double modelPerPixel = 2 * camera->GetDistance() *
                               std::tan(0.5 * camera->GetViewAngle() * M_PI / 180) /
                               options_.height;
  const double umPerPixel = modelPerPixel * options_.lengthUnitUm;
  const double most = 0.2 * options_.width * umPerPixel;
  const double decade = std::pow(10, std::floor(std::log10(most)));
  double length = decade;
  for (double f : {2.0, 5.0})
    if (f * decade <= most) length = f * decade;
  const double pixels = length / umPerPixel;
  const int pad = std::max(10, options_.height / 30), thick = std::max(3, options_.height / 120);
  const int font = std::max(12, options_.height / 30);
  const bool right = options_.scaleBar.find("right") != std::string::npos;
  const bool lower = options_.scaleBar.find("lower") != std::string::npos;
  const double x0 = right ? options_.width - pad - pixels : pad;
  const double y0 = lower ? pad : options_.height - pad - thick - font - 4;
  vtkNew<vtkPoints> corners;
  for (auto [x, y] :
       {std::pair{x0, y0}, {x0 + pixels, y0}, {x0 + pixels, y0 + thick}, {x0, y0 + thick}})
    corners->InsertNextPoint(x, y, 0);
  vtkNew<vtkCellArray> quad;
  const vtkIdType ids[4] = {0, 1, 2, 3};
  quad->InsertNextCell(4, ids);
  vtkNew<vtkPolyData> bar;
  bar->SetPoints(corners);
  bar->SetPolys(quad);
  vtkNew<vtkPolyDataMapper2D> mapper;
  mapper->SetInputData(bar);
  vtkNew<vtkActor2D> actor;
  actor->SetMapper(mapper);
  actor->GetProperty()->SetColor(0, 0, 0);
  renderer->AddViewProp(actor);
  vtkNew<vtkTextActor> text;
  text->SetInput(message(length, " \u00b5m").c_str());
  text->GetTextProperty()->SetColor(0, 0, 0);
  text->GetTextProperty()->SetFontSize(font);
  text->GetTextProperty()->SetJustificationToCentered();
  text->SetDisplayPosition(static_cast<int>(x0 + pixels / 2), static_cast<int>(y0 + thick + 3));
  renderer->AddViewProp(text);
  info.scaleBarUm = length;
  info.scaleBarPixels = pixels;
  return info;
}

// The cells as shaded surfaces, coloured by cell, by a field or in one colour.
void Scene::addCellActors(vtkRenderer* renderer) const {
  const auto& p = particles();
  int colour = 0;
  for (const auto& pop : membranes_) {
    vtkNew<vtkPoints> points;
    vtkNew<vtkCellArray> triangles;
    vtkNew<vtkFloatArray> scalars;
    scalars->SetName(options_.colorBy.c_str());
    const int nv = pop->verticesPerCell();
    std::vector<mesh::Vec3> x;
    std::vector<uint32_t> index;
    double lo = HUGE_VAL, hi = -HUGE_VAL;
    for (int c = 0; c < pop->cellCount(); ++c) {
      pop->gather(c, sim_->box(), p, x, nullptr, index);
      for (size_t k = 0; k < x.size(); ++k) {
        points->InsertNextPoint(x[k].data());
        double value = c;
        if (options_.colorBy == "speed" || options_.colorBy == "force") {
          const double* v = options_.colorBy == "speed" ? &p.vel[3 * size_t(index[k])] : &p.force[3 * size_t(index[k])];
          value = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
        }
        lo = std::min(lo, value);
        hi = std::max(hi, value);
        scalars->InsertNextValue(static_cast<float>(value));
      }
      for (const auto& t : pop->mesh().triangles()) {
        vtkIdType ids[3] = {c * nv + t[0], c * nv + t[1], c * nv + t[2]};
        triangles->InsertNextCell(3, ids);
      }
    }
    vtkNew<vtkPolyData> surface;
    surface->SetPoints(points);
    surface->SetPolys(triangles);
    surface->GetPointData()->SetScalars(scalars);
    vtkNew<vtkPolyDataNormals> normals;
    normals->SetInputData(surface);
    vtkNew<vtkLookupTable> table;
    vtkNew<vtkPolyDataMapper> mapper;
    mapper->SetInputConnection(normals->GetOutputPort());
    const int n = std::max(1, pop->cellCount());
    if (options_.colorBy == "cell") {
      table->SetNumberOfTableValues(n);
      for (int c = 0; c < n; ++c) {
        const double* rgb = palette[(colour + c) % 6];
        table->SetTableValue(c, rgb[0], rgb[1], rgb[2], 1.0);
      }
      table->Build();
      mapper->SetLookupTable(table);
      mapper->SetScalarRange(0, n - 1);
    } else if (options_.colorBy == "constant") {
      mapper->ScalarVisibilityOff();
    } else {
      // a field: blue (low) to red (high) over the given or the frame's range
      if (options_.colorRange[1] > options_.colorRange[0]) {
        lo = options_.colorRange[0];
        hi = options_.colorRange[1];
      }
      if (!(hi > lo)) hi = lo + 1;
      table->SetHueRange(0.667, 0.0);
      table->Build();
      mapper->SetLookupTable(table);
      mapper->SetScalarRange(lo, hi);
    }
    vtkNew<vtkActor> actor;
    actor->SetMapper(mapper);
    actor->GetProperty()->SetSpecular(0.3);
    if (options_.colorBy == "constant")
      actor->GetProperty()->SetColor(options_.color[0], options_.color[1], options_.color[2]);
    renderer->AddActor(actor);
    colour += n;
  }
}

// The walls as translucent grey surfaces; for a following camera with their periodic images
// beside the box (along the axes the surface spans, across the view), so a cell near the box's
// end is not drawn half outside its tube.
void Scene::addWallActors(vtkRenderer* renderer) const {
  const int viewAxis = options_.view == "x"   ? 0
                       : options_.view == "y" ? 1
                       : options_.view == "z" ? 2
                                              : -1;
  for (size_t w = 0; w < wallSurfaces_.size(); ++w) {
    const auto& triangles = wallSurfaces_[w];
    std::vector<std::array<double, 3>> shifts{{0, 0, 0}};
    if (options_.followCell >= 0)
      for (int a = 0; a < 3; ++a)
        if (wallSpans_[w][a] && a != viewAxis) {
          const size_t n = shifts.size();
          for (size_t k = 0; k < n; ++k)
            for (double side : {-1.0, 1.0}) {
              auto shifted = shifts[k];
              shifted[a] += side * sim_->box().length(a);
              shifts.push_back(shifted);
            }
        }
    vtkNew<vtkPoints> points;
    vtkNew<vtkCellArray> cells;
    for (const auto& d : shifts)
      for (size_t k = 0; k + 9 <= triangles.size(); k += 9) {
        vtkIdType ids[3];
        for (int c = 0; c < 3; ++c)
          ids[c] =
              points->InsertNextPoint(triangles[k + 3 * c] + d[0], triangles[k + 3 * c + 1] + d[1],
                                      triangles[k + 3 * c + 2] + d[2]);
        cells->InsertNextCell(3, ids);
      }
    vtkNew<vtkPolyData> surface;
    surface->SetPoints(points);
    surface->SetPolys(cells);
    vtkNew<vtkPolyDataNormals> normals;
    normals->SetInputData(surface);
    vtkNew<vtkPolyDataMapper> mapper;
    mapper->SetInputConnection(normals->GetOutputPort());
    mapper->ScalarVisibilityOff();
    vtkNew<vtkActor> actor;
    actor->SetMapper(mapper);
    actor->GetProperty()->SetColor(0.55, 0.55, 0.6);
    actor->GetProperty()->SetOpacity(options_.wallOpacity);
    renderer->AddActor(actor);
  }
}

// A fixed random subset of the chosen species' particles as points.
void Scene::addParticleActors(vtkRenderer* renderer) const {
  const auto& p = particles();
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
}

// The camera along the chosen view, or following a cell.
void Scene::placeCamera(vtkRenderer* renderer) const {
  const auto& p = particles();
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
  if (options_.followCell >= 0) {
    // follow a cell: look at its centre from a distance that fits about three of its sizes
    const auto& pop = *membranes_.front();
    std::vector<mesh::Vec3> x;
    std::vector<uint32_t> index;
    pop.gather(options_.followCell, sim_->box(), p, x, nullptr, index);
    mesh::Vec3 centre = mesh::Vec3::Zero();
    for (const auto& xi : x) centre += xi;
    centre /= double(x.size());
    double extent = 0;
    for (const auto& xi : x) extent = std::max(extent, (xi - centre).norm());
    const double* position = camera->GetPosition();
    const double* oldFocal = camera->GetFocalPoint();
    mesh::Vec3 direction(position[0] - oldFocal[0], position[1] - oldFocal[1], position[2] - oldFocal[2]);
    direction.normalize();
    const double fit = 3 * extent / std::tan(0.5 * camera->GetViewAngle() * M_PI / 180);
    camera->SetFocalPoint(centre.x(), centre.y(), centre.z());
    camera->SetPosition(centre.x() + fit * direction.x(), centre.y() + fit * direction.y(),
                        centre.z() + fit * direction.z());
  }
  bool anyCell = false;
  for (const auto& pop : membranes_) anyCell |= pop->cellCount() > 0;
  if (options_.followCell < 0 && options_.fit && anyCell) {
    // fit the cells: from the centre of their bounds across the view, the nearest distance at
    // which every vertex lies inside the frame less the margin on each side
    const double* position = camera->GetPosition();
    const double* oldFocal = camera->GetFocalPoint();
    const double* viewUp = camera->GetViewUp();
    mesh::Vec3 toward(position[0] - oldFocal[0], position[1] - oldFocal[1],
                      position[2] - oldFocal[2]);
    toward.normalize();
    mesh::Vec3 up(viewUp[0], viewUp[1], viewUp[2]);
    up = (up - up.dot(toward) * toward).normalized();
    const mesh::Vec3 right = up.cross(toward);
    std::vector<mesh::Vec3> all, x;
    std::vector<uint32_t> index;
    for (const auto& pop : membranes_)
      for (int c = 0; c < pop->cellCount(); ++c) {
        pop->gather(c, sim_->box(), p, x, nullptr, index);
        all.insert(all.end(), x.begin(), x.end());
      }
    mesh::Vec3 lo = mesh::Vec3::Constant(HUGE_VAL), hi = -lo;
    for (const auto& v : all) {
      const mesh::Vec3 q(v.dot(right), v.dot(up), v.dot(toward));
      lo = lo.cwiseMin(q), hi = hi.cwiseMax(q);
    }
    const mesh::Vec3 mid = 0.5 * (lo + hi);
    const mesh::Vec3 centre = mid.x() * right + mid.y() * up + mid.z() * toward;
    const double t =
        std::tan(0.5 * camera->GetViewAngle() * M_PI / 180) * (1 - 2 * options_.margin);
    const double aspect = double(options_.width) / options_.height;
    double distance = 0;
    for (const auto& v : all) {
      const mesh::Vec3 q(v.dot(right) - mid.x(), v.dot(up) - mid.y(), v.dot(toward) - mid.z());
      distance =
          std::max(distance, q.z() + std::max(std::abs(q.x()) / (t * aspect), std::abs(q.y()) / t));
    }
    camera->SetFocalPoint(centre.x(), centre.y(), centre.z());
    camera->SetPosition(centre.x() + distance * toward.x(), centre.y() + distance * toward.y(),
                        centre.z() + distance * toward.z());
    renderer->ResetCameraClippingRange();
    return;
  }
  renderer->ResetCameraClippingRange();
  camera->Zoom(options_.zoom);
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
        std::fflush(nullptr);  // the child must not write out a copy of this process's buffers
        pid_t pid = fork();
        if (pid < 0) fail("movie: cannot start ffmpeg");
        if (pid == 0) {
          const int quiet = open("/dev/null", O_WRONLY);
          if (quiet >= 0) {
            dup2(quiet, STDOUT_FILENO);
            dup2(quiet, STDERR_FILENO);
          }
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
