#pragma once
// Image velocities for a frozen-particle wall (the no-slip condition of section 2.2 of the
// seed, made exact for the dissipative stress). A plain frozen layer is at rest: a fluid
// particle at height z above the surface and a wall particle at depth d below it then differ
// in velocity by v(z) - u, where the fluid continued through the surface would give
// v(z) - v(-d) = v(z) + v(d) - 2u for a flow that meets u at the surface. The near-wall layer
// of fluid so takes less shear stress per shear rate than the bulk, and the bulk profile
// extrapolates to the wall velocity beyond the surface (an apparent slip: 0.2 rc for the blood
// model's solvent, 0.13 rc for the Groot-Warren fluid).
//
// Here each wall particle within reach of the fluid takes, for the pair forces of each step,
// the image velocity 2u - vbar(s, d): vbar is the running mean of the fluid's velocity at the
// wall particle's mirror point, i.e. at the same depth d on the fluid side of the surface, near
// the same surface point s. The wall particles move as the continued flow would; between the
// force evaluations they are back at the wall velocity, so they never move off the wall.
//
// The means are kept per (surface cell, depth band): surface cells are cubes of side
// 2 x reach on a grid over the box (the foot point on the surface decides), depth bands are a
// tenth of the reach. Each mean is a running average over about `memory` steps (a plain average
// until that many samples are in), so that a few particles per cell and step suffice.
#include <array>
#include <cstddef>
#include <cstdint>
#include <unordered_map>
#include <utility>
#include <vector>

namespace hemo::system {
class Simulation;
}

namespace hemo::walls {

class Wall;

class ImageVelocities {
 public:
  struct Setup {
    int fluid = 0;      // the species whose flow is mirrored
    double reach = 1;   // the largest cutoff of the fluid's interactions with the wall
    long memory = 100;  // steps of the running means
    std::array<double, 3> velocity{0, 0, 0};  // of the wall
    int bands = 10;                           // depth bands over the reach
  };
  ImageVelocities(const system::Simulation& sim, Setup setup);

  // At each neighbour-list rebuild: which (cell, band) mean each wall particle mirrors
  // (`frozen` are the wall's particles), and where the fluid particles near the surface are
  // (`fluid`: index and signed distance of those within the reach plus the rebuild margin).
  void rebuild(const system::Simulation& sim, const Wall& wall, const std::vector<uint32_t>& frozen,
               const std::vector<std::pair<uint32_t, double>>& fluid);
  // Before the forces of a step: sample the fluid near the surface, give the wall particles
  // their image velocities. After the forces: back to the wall velocity.
  void apply(system::Simulation& sim, const std::vector<uint32_t>& frozen);
  void restore(system::Simulation& sim, const std::vector<uint32_t>& frozen);
  // A step that fails part-way: the means and sample counts as they were before it (entries
  // made during the step stay, empty).
  void beginStep();
  void undoStep();
  // At the drift of a step: if the last step ended between apply and restore (an error thrown
  // by a force or a callback and caught), the wall particles drifted with their image velocities:
  // they are put back where the wall velocity takes them.
  void recover(system::Simulation& sim, const std::vector<uint32_t>& frozen, double dt,
               double* velocityHalf);

  // The running mean of the fluid velocity at depth d near the surface point closest to x (for
  // tests and diagnostics); false where nothing has been sampled there.
  bool meanAt(const Wall& wall, const double* x, double depth, std::array<double, 3>& out) const;

  // The running means for a checkpoint, appended: integers (entries E, cells K, K pairs of
  // key and first entry, E sample counts) and reals (3 E means).
  void save(std::vector<int64_t>& integers, std::vector<double>& reals) const;
  struct Table {
    std::unordered_map<uint64_t, uint32_t> cellBase;
    std::vector<long> samples;
    std::vector<double> mean;
  };
  // Reads what save wrote from integers[at] and reals[realAt] on, advancing both; throws for
  // a malformed state (and changes nothing).
  Table parse(const std::vector<int64_t>& integers, size_t& at, const std::vector<double>& reals,
              size_t& realAt) const;
  // Takes a parsed table; the next rebuild finds the wall particles' entries in it.
  void take(Table table);

 private:
  uint64_t cellKey(const Wall& wall, const double* x, double signedDistance,
                   std::array<double, 3>* normal = nullptr) const;
  int band(double depth) const;
  uint32_t entry(uint64_t key);  // the first band's entry of a cell, created if new

  Setup setup_;
  double cell_ = 2;  // side of the surface cells
  std::array<double, 3> length_{};
  std::array<bool, 3> periodic_{};
  std::array<int64_t, 3> cellsPerAxis_{};
  std::unordered_map<uint64_t, uint32_t> cellBase_;
  std::vector<double> mean_;   // 3 per (cell, band) entry
  std::vector<long> samples_;  // steps with particles in the entry
  std::vector<double> meanBeforeStep_;  // mean_ and samples_ at the start of the step
  std::vector<long> samplesBeforeStep_;
  std::vector<double> sum_;    // scratch of a step: 3 per entry
  std::vector<uint32_t> count_;
  std::vector<double> reduced_;       // over several ranks: sums and counts, added over ranks
  std::vector<uint32_t> near_;        // fluid particles near the surface (since the last rebuild)
  std::vector<uint32_t> nearBase_;    // and their cells' first entries
  std::vector<double> nearPlane_;     // and the surface's tangent plane at them (4 each)
  std::vector<int64_t> frozenEntry_;  // per wall particle: its mirror's entry, or -1
  static constexpr int64_t kUnknown = -2;
  uint32_t firstId_ = UINT32_MAX;   // the smallest id of the wall's particles
  std::vector<int64_t> entryById_;  // a resting wall's particles' entries by id - firstId_
  bool applied_ = false;            // image velocities set and not yet restored
};

}  // namespace hemo::walls
