#pragma once
// A no-slip wall (section 2.2 of the seed): a shape, a layer of frozen particles of the same
// fluid (equilibrated, at the fluid's density, at least one cutoff thick) that acts on the
// fluid through the DPD interaction, and bounce-back at the surface. A wall may move along
// itself (Couette flow): its particles then move with its velocity.
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "core/system/boundary.hpp"
#include "core/walls/image_velocity.hpp"
#include "core/walls/shape.hpp"

namespace hemo::system {
class Simulation;
}

namespace hemo::walls {

struct WallSetup {
  ShapePtr shape;
  int fluid = -1;       // the species whose density and interactions the layer copies
  double density = 0;   // of the frozen layer (the fluid's number density)
  std::string species;  // name of the frozen species (empty: "wall", "wall2", ...)
  std::array<double, 3> velocity{0, 0, 0};
  double thickness = 0;     // 0: the largest cutoff of the fluid's interactions
  long equilibrate = 1000;  // steps of the periodic sample the layer is cut from
  double gammaFactor = 1;   // the wall-fluid dissipation as a multiple of the fluid's
  // > 0: the fluid's shear viscosity, and gammaFactor = viscosity / the fluid's dissipative
  // viscosity (DpdCoefficients::dissipativeViscosity), so that the image velocities' dissipative
  // stress alone carries the fluid's whole viscous stress into the wall
  double viscosity = 0;
  std::vector<int> bounce;  // species reflected at the surface (empty: every unfrozen one)
  // wall particles mirror the flow in the pair forces (image_velocity.hpp), with running means
  // over about imageMemory steps
  bool imageVelocities = true;
  long imageMemory = 100;
};

class Wall : public system::Boundary {
 public:
  // Adds a wall to the simulation: creates and freezes its species, gives it the fluid's
  // interactions, builds the layer, removes unfrozen particles inside the wall and registers
  // the bounce-back. Throws for a shape that leaves no fluid or no wall in the box.
  static std::shared_ptr<Wall> add(system::Simulation& sim, WallSetup setup);

  const Shape& shape() const { return *setup_.shape; }
  const ShapePtr& sharedShape() const { return setup_.shape; }
  int species() const { return species_; }
  size_t particleCount() const { return frozenCount_; }
  double thickness() const { return setup_.thickness; }
  // The wall-fluid dissipation as a multiple of the fluid's (given, or from the viscosity).
  double gammaFactor() const { return setup_.gammaFactor; }
  const std::array<double, 3>& velocity() const { return setup_.velocity; }
  // Signed distance at a point of the box (periodic axes wrapped first).
  double distance(const double* x) const;
  // The point wrapped into the box along its periodic axes.
  Point wrapped(const double* x) const {
    Point p;
    wrap(x, p);
    return p;
  }
  // The image velocities, or null for a plain frozen layer.
  const ImageVelocities* images() const { return images_.get(); }

  // The mean force the fluid exerted on the wall per step since the last reset (pair forces on
  // the frozen particles plus the momentum of the bounced particles per time step).
  std::array<double, 3> meanForce() const;
  long forceSamples() const { return samples_; }
  void resetForce();
  // Adds a force on the wall that no wall particle carries (the ligand ends of adhesion bonds)
  // to this step's sum; call it after the wall's own sum (Stage::AfterForces, a later order).
  void addForce(const std::array<double, 3>& f) {
    for (int a = 0; a < 3; ++a) forceSum_[a] += f[a];
  }
  // Particles reflected since the last reset.
  long long bounces() const { return bounces_; }

  // Component: named by its species; image velocities before the forces, force sums after
  std::string name() const override;
  std::vector<Slot> slots() const override;
  void act(system::Stage stage, system::Simulation& sim) override;
  // Boundary
  void afterDrift(system::Simulation& sim, Drift& drift) override;
  void afterRebuild(system::Simulation& sim) override;
  void beginStep() override;
  void undoStep(system::Simulation& sim, bool resorted) override;
  bool excludes(int species, const double* x) const override;
  // the force sums, the bounce count and the image velocities' running means
  SavedState checkpointState() const override;
  std::string checkpointSignature() const override;
  // its particles come from the file: a wall rebuilt for a restart may hold another count
  bool acceptsSignature(const std::string& stored) const override;
  void checkCheckpointState(const SavedState& state) const override;
  void restoreCheckpointState(system::Simulation& sim, const SavedState& state) override;

 private:
  explicit Wall(WallSetup setup) : setup_(std::move(setup)) {}
  void wrap(const double* x, Point& out) const;
  // The image table of a saved state, after checking the whole state (throws if malformed).
  ImageVelocities::Table parseCheckpointState(const SavedState& s) const;
  void accumulate(const system::Simulation& sim);

  WallSetup setup_;
  int species_ = -1;
  std::string speciesName_;
  size_t frozenCount_ = 0;
  std::array<double, 3> boxLength_{};
  std::array<bool, 3> periodic_{};
  std::vector<uint8_t> bounced_;      // by species
  std::vector<uint32_t> candidates_;  // particles near enough to reach the wall before a rebuild
  std::vector<uint32_t> frozen_;      // this wall's particles (indices since the last rebuild)
  double margin_ = 0;
  std::unique_ptr<ImageVelocities> images_;
  double reach_ = 0;  // the largest cutoff of the fluid's interactions
  std::array<double, 3> forceSum_{0, 0, 0}, impulse_{0, 0, 0};
  long samples_ = 0;
  long long bounces_ = 0;
  // over several ranks: this rank's bounces of the step, until the sum over ranks
  std::array<double, 3> pendingImpulse_{0, 0, 0};
  long long pendingBounces_ = 0;
  struct Sums {  // at the start of the step
    std::array<double, 3> force, impulse;
    long samples;
    long long bounces;
  } beforeStep_{};
};

}  // namespace hemo::walls
