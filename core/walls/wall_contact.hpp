#pragma once
// A short-range repulsion between the particles of one species (membrane vertices) and a wall's
// surface, by each particle's distance d from the surface along its normal: the purely
// repulsive Lennard-Jones (Weeks-Chandler-Andersen) form of the contact force between cells,
//   U(d) = 4 eps [(sigma / d)^12 - (sigma / d)^6] + eps   for d < 2^(1/6) sigma, 0 beyond,
// pushing along the surface's normal into the fluid. The chapter's cells meet a wall only through
// the DPD forces with its particles and bounce-back; a contact with the wall's frozen particles
// (the "contact" pair force) keeps a membrane off only where one of them happens to lie within
// its reach (about 0.07 of them within 2^(1/6) sigma of a point of the surface for sigma = 0.2 at
// the density 3 of a frozen fluid), so a membrane pulled onto the wall (by adhesion bonds) rests
// on the bounce-back and meets a wall particle at short range now and then. This one sees the
// surface itself. Closer than sigma / 2 (only a particle that crossed the surface and was bounced
// back), the force stays that at sigma / 2: the reflection, not an unbounded force, puts it back.
// The wall takes the opposite of the force (wall:force(), added after its own sum).
#include <memory>
#include <string>

#include "core/forces/force.hpp"
#include "core/forces/pair/contact.hpp"
#include "core/system/component.hpp"

namespace hemo::walls {

class Wall;

class WallContact : public system::Component {
 public:
  // Throws for a species out of range, a frozen (wall) species, or eps, sigma not positive.
  static std::shared_ptr<WallContact> add(system::Simulation& sim, std::shared_ptr<Wall> wall,
                                          int species, double epsilon, double sigma);

  WallContact(std::shared_ptr<Wall> wall, int species, std::string speciesName, double epsilon,
              double sigma);
  // The force on one particle at signed distance `distance` from the surface (negative in the
  // fluid, the Wall's sign) along the outward normal (into the wall): returns the magnitude
  // pushing into the fluid and adds the energy.
  double magnitude(double distance, double& energy) const;
  double epsilon() const { return law_.epsilon; }
  double sigma() const { return law_.sigma; }
  double reach() const { return law_.rc; }
  int species() const { return species_; }

  // the force pass (through a force that the simulation owns)
  void compute(forces::ForceContext& ctx);
  // Component: named "wall_contact <species>"; the wall takes the reaction, after its own sum
  std::string name() const override;
  std::vector<Slot> slots() const override;
  void act(system::Stage stage, system::Simulation& sim) override;

 private:
  std::shared_ptr<Wall> wall_;
  int species_;
  std::string speciesName_;
  forces::ContactCoefficients law_;  // the contact force's formula, in d instead of r
  double reaction_[3] = {0, 0, 0};  // the force on the wall in the last evaluation
};

}  // namespace hemo::walls
