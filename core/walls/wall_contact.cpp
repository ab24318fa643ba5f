#include "core/walls/wall_contact.hpp"

#include <cmath>

#include "core/base/error.hpp"
#include "core/system/particles.hpp"
#include "core/system/simulation.hpp"
#include "core/walls/wall.hpp"

namespace hemo::walls {

std::shared_ptr<WallContact> WallContact::add(system::Simulation& sim, std::shared_ptr<Wall> wall,
                                              int species, double epsilon, double sigma) {
  if (!wall) fail("wall contact: no wall");
  if (species < 0 || species >= sim.speciesCount())
    fail("wall contact: no species number ", species, " (", sim.speciesCount(), " species)");
  if (sim.species(species).frozen)
    fail("wall contact: species '", sim.species(species).name,
         "' is a wall's: the contact acts on moving particles");
  if (!(epsilon > 0) || !std::isfinite(epsilon))
    fail("wall contact: epsilon must be a positive number, got ", epsilon);
  if (!(sigma > 0) || !std::isfinite(sigma))
    fail("wall contact: sigma must be a positive number, got ", sigma);
  auto contact = std::make_shared<WallContact>(std::move(wall), species, sim.species(species).name,
                                               epsilon, sigma);
  sim.addComponent(contact);
  // the force pass holds it through a forwarding force, as the simulation owns its forces
  struct Forward : forces::Force {
    std::shared_ptr<WallContact> contact;
    explicit Forward(std::shared_ptr<WallContact> c) : contact(std::move(c)) {}
    std::string name() const override { return contact->name(); }
    void compute(forces::ForceContext& ctx) override { contact->compute(ctx); }
  };
  sim.addForce(std::make_unique<Forward>(contact));
  return contact;
}

WallContact::WallContact(std::shared_ptr<Wall> wall, int species, std::string speciesName,
                         double epsilon, double sigma)
    : wall_(std::move(wall)),
      species_(species),
      speciesName_(std::move(speciesName)),
      law_(forces::ContactCoefficients::make(epsilon, sigma)) {}

std::string WallContact::name() const {
  return "wall_contact " + speciesName_;
}

double WallContact::magnitude(double distance, double& energy) const {
  const double s = -distance;  // from the surface into the fluid
  if (s >= law_.rc) return 0;
  // U(d) = 4 eps [(sigma/d)^12 - (sigma/d)^6] + eps, F = -dU/dd; held at sigma / 2 below it
  return law_.forceAt(1 / std::max(s, 0.5 * law_.sigma), energy);
}

void WallContact::compute(forces::ForceContext& ctx) {
  system::Particles& p = ctx.particles;
  const size_t n = p.size();
  const uint8_t* species = p.species.data();
  const uint8_t* ghost = p.ghost.empty() ? nullptr : p.ghost.data();
  double* f = p.force.data();
  const Shape& shape = wall_->shape();
  double energy = 0, rx = 0, ry = 0, rz = 0;
#pragma omp parallel for schedule(static) num_threads(ctx.threads) reduction(+ : energy, rx, ry, rz)
  for (size_t i = 0; i < n; ++i) {
    if (species[i] != species_ || (ghost && ghost[i])) continue;
    const Point x = wall_->wrapped(&p.pos[3 * i]);
    const double d = shape.distance(x);
    if (-d >= law_.rc) continue;
    const double F = magnitude(d, energy);
    const Point normal = shape.gradient(x);  // into the wall: the force points against it
    f[3 * i] -= F * normal[0];
    f[3 * i + 1] -= F * normal[1];
    f[3 * i + 2] -= F * normal[2];
    rx += F * normal[0];
    ry += F * normal[1];
    rz += F * normal[2];
  }
  ctx.energy += energy;
  reaction_[0] = rx;
  reaction_[1] = ry;
  reaction_[2] = rz;
}

std::vector<system::Component::Slot> WallContact::slots() const {
  return {{system::Stage::AfterForces, system::order::kKinetics}};
}

void WallContact::act(system::Stage stage, system::Simulation&) {
  if (stage == system::Stage::AfterForces)
    wall_->addForce({reaction_[0], reaction_[1], reaction_[2]});
}

}  // namespace hemo::walls
