#pragma once
// Off-screen pictures with VTK: a scene of membranes (shaded surfaces coloured by cell) and
// particles (points, subsampled, coloured by species) written as PNG frames; XY plots (lines,
// points, error bands, legend, axis labels); movies from frames with ffmpeg.
#include <memory>
#include <string>
#include <vector>

namespace hemo::system {
class Simulation;
}
namespace hemo::cells {
class MembranePopulation;
}

namespace hemo::render {

struct SceneOptions {
  int width = 800, height = 600;
  std::string view = "z";  // camera along an axis ("x", "y", "z") or "iso"
  std::string title;
  double particleFraction = 0.2;  // share of the particles drawn
  double zoom = 1.0;
};

class Scene {
 public:
  Scene(std::shared_ptr<const system::Simulation> sim,
        std::vector<std::shared_ptr<const cells::MembranePopulation>> membranes,
        std::vector<int> species, SceneOptions options);
  // Renders the present state to a PNG (temporary name, then renamed).
  void frame(const std::string& path) const;
  SceneOptions& options() { return options_; }

 private:
  std::shared_ptr<const system::Simulation> sim_;
  std::vector<std::shared_ptr<const cells::MembranePopulation>> membranes_;
  std::vector<int> species_;
  SceneOptions options_;
};

struct PlotSeries {
  std::string name;
  std::vector<double> x, y, lo, hi;  // lo/hi: an error band (optional)
  bool points = false;               // markers instead of a line
};

struct PlotOptions {
  int width = 800, height = 600;
  std::string title, xLabel, yLabel;
};

void plotXY(const std::string& path, const std::vector<PlotSeries>& series, const PlotOptions& options);

// frames: a printf pattern such as "frames/frame_%04d.png"
void movie(const std::string& framePattern, const std::string& output, int fps);

}  // namespace hemo::render
