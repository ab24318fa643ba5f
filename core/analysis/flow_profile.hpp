#pragma once
// Time-averaged profiles of number density and velocity of one species, binned along an axis
// (planar flows) or by the distance from an axis (tube flow).
#include <array>
#include <vector>

namespace hemo::system {
class Simulation;
}

namespace hemo::analysis {

class FlowProfile {
 public:
  struct Setup {
    int species = 0;
    int axis = 2;  // planar: the coordinate binned; radial: the tube's axis
    bool radial = false;
    std::array<double, 3> center{0, 0, 0};  // radial: a point on the axis
    double lower = 0, upper = 0;            // range of the coordinate (planar) or of r (radial)
    int bins = 50;
  };
  struct Result {
    std::vector<double> position;                 // bin centres (coordinate or r)
    std::vector<double> density;                  // number density
    std::array<std::vector<double>, 3> velocity;  // mean velocity components
    std::vector<double> count;                    // particles counted per sample
    long samples = 0;
  };

  // The running sums behind result(): what a restarted run sets back to go on exactly where an
  // earlier one stopped (its samples so far).
  struct Sums {
    long samples = 0;
    std::vector<double> count;                       // particles per bin, summed over the samples
    std::array<std::vector<double>, 3> velocitySum;  // their velocities, summed
  };

  FlowProfile(const system::Simulation& sim, Setup setup);
  void sample(const system::Simulation& sim);
  Result result() const;
  void reset();
  // This rank's sums (one rank only: over several, each holds its own particles' sums).
  Sums sums() const;
  // Replaces the sums; they must have this profile's bins, a sample count >= 0 and no negative
  // count (an Error says which part is wrong).
  void setSums(const Sums& sums);
  long samples() const { return samples_; }
  const Setup& setup() const { return setup_; }

 private:
  Setup setup_;
  std::array<double, 3> length_;
  std::vector<double> binVolume_;
  std::vector<double> count_;
  std::array<std::vector<double>, 3> velocitySum_;
  long samples_ = 0;
  bool decomposed_ = false;  // the simulation is cut over MPI ranks: result() sums over them
};

}  // namespace hemo::analysis
