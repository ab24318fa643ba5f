#pragma once
// Off-screen pictures with VTK: a scene of membranes (shaded surfaces coloured by cell) and
// particles (points, subsampled, coloured by species) written as PNG frames; movies from frames
// with ffmpeg. XY plots are in plot.hpp.
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "core/render/plot.hpp"

class vtkRenderer;

namespace hemo::system {
class Particles;
class Simulation;
}
namespace hemo::cells {
class MembranePopulation;
}
namespace hemo::walls {
class Shape;
}

namespace hemo::render {

struct SceneOptions {
  int width = 800, height = 600;
  std::string view = "z";  // camera along an axis ("x", "y", "z") or "iso"
  std::string title;
  double particleFraction = 0.2;  // share of the particles drawn
  double zoom = 1.0;
  // the camera fitted to the cells' bounds with `margin` (a share of the frame's width or height
  // on each side); false, or a scene without cells: VTK's view of everything, times zoom
  bool fit = true;
  double margin = 0.08;
  // membranes: "cell" (a colour per cell), "speed" or "force" (a field, blue to red), or
  // "constant" (colour below)
  std::string colorBy = "cell";
  std::array<double, 3> color{0.80, 0.15, 0.15};
  std::array<double, 2> colorRange{0, 0};  // of the field; {0, 0}: the frame's own range
  int followCell = -1;  // >= 0: the camera looks at this cell of the first population
  double wallOpacity = 0.25;
  // > 0: micrometres per model length, and a scale bar of a round length (1, 2, 5, 10 um, ...)
  // with its label in a corner: "lower right", "lower left", "upper right" or "upper left"
  double lengthUnitUm = 0;
  std::string scaleBar = "lower right";
};

// What a frame drew that a caller may want to know.
struct FrameInfo {
  double scaleBarUm = 0;      // the scale bar's length (0: none)
  double scaleBarPixels = 0;  // and its length in pixels
};

class Scene {
 public:
  Scene(std::shared_ptr<const system::Simulation> sim,
        std::vector<std::shared_ptr<const cells::MembranePopulation>> membranes,
        std::vector<int> species, SceneOptions options,
        std::vector<std::shared_ptr<const walls::Shape>> walls = {});
  // Renders the present state to a PNG (temporary name, then renamed). Over several MPI ranks
  // the particles are gathered and rank 0 draws (collective).
  FrameInfo frame(const std::string& path) const;
  SceneOptions& options() { return options_; }

 private:
  FrameInfo draw(const std::string& path, const system::Particles& particles) const;
  // the particles drawn: the simulation's, or every rank's gathered on rank 0
  const system::Particles& particles() const { return *drawn_; }
  mutable const system::Particles* drawn_ = nullptr;
  void addCellActors(vtkRenderer* renderer) const;
  void addWallActors(vtkRenderer* renderer) const;
  FrameInfo addScaleBar(vtkRenderer* renderer) const;
  void addParticleActors(vtkRenderer* renderer) const;
  void placeCamera(vtkRenderer* renderer) const;
  std::shared_ptr<const system::Simulation> sim_;
  std::vector<std::shared_ptr<const cells::MembranePopulation>> membranes_;
  std::vector<int> species_;
  SceneOptions options_;
  // each wall's surface (the zero level of its distance over the box), as triangles
  std::vector<std::vector<float>> wallSurfaces_;
  // whether each wall's surface reaches both faces of the box along x, y, z (a tube along x
  // does along x): a following camera draws its periodic images there, so the wall fills the view
  std::vector<std::array<bool, 3>> wallSpans_;
};

// frames: a printf pattern such as "frames/frame_%04d.png"
void movie(const std::string& framePattern, const std::string& output, int fps);

}  // namespace hemo::render
