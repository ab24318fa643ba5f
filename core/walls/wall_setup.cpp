#include "core/walls/wall_setup.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include "core/base/error.hpp"
#include "core/base/rng.hpp"
#include "core/forces/pair/shardlow_sweep.hpp"
#include "core/system/simulation.hpp"

namespace hemo::walls::detail {

namespace {
const char* kAxis = "xyz";

// Per-axis size of the periodic sample the frozen layer is cut from: a whole fraction of the
// box (so the tiles meet without a seam across periodic boundaries) of at least 10 cutoffs, or
// the whole axis. A larger sample gives a wall with a longer period of its texture.
std::array<double, 3> sampleSides(const system::Box& box, double rc, std::array<int, 3>& tiles) {
  std::array<double, 3> side{};
  for (int a = 0; a < 3; ++a) {
    tiles[a] = std::max(1, static_cast<int>(std::floor(box.length(a) / (10 * rc))));
    side[a] = box.length(a) / tiles[a];
    if (side[a] < 2 * rc) {  // a short bounded axis: one sample, larger than the box
      side[a] = 2 * rc;
      tiles[a] = 1;
    }
  }
  return side;
}

// Shape-specific checks that give the clearest message for the common mistakes.
void checkFits(const Shape& shape, const system::Box& box, double thickness) {
  if (auto* c = dynamic_cast<const Cylinder*>(&shape); c && c->fluidInside()) {
    for (int k = 1; k <= 2; ++k) {
      const int b = (c->axis() + k) % 3;
      const double need = 2 * (c->radius() + thickness);
      if (box.length(b) < need)
        fail("wall: the tube of radius ", c->radius(), " with a wall ", thickness,
             " thick needs the box to be at least ", need, " across along ", kAxis[b], ", it is ",
             box.length(b));
      const double lo = c->center()[b] - c->radius() - thickness,
                   hi = c->center()[b] + c->radius() + thickness;
      if (!box.periodic(b) && (lo < 0 || hi > box.length(b)))
        fail("wall: the tube with its wall reaches outside the box along ", kAxis[b], " (from ", lo,
             " to ", hi, "; the box is 0 to ", box.length(b), ")");
    }
  }
  if (auto* c = dynamic_cast<const Channel*>(&shape)) {
    const int a = c->axis();
    if (box.periodic(a) && c->upper() - c->lower() > box.length(a) - thickness)
      fail("wall: the channel from ", c->lower(), " to ", c->upper(), " along ", kAxis[a],
           " leaves less than the wall thickness ", thickness, " of wall in a periodic box ",
           box.length(a), " long");
  }
}
}  // namespace

// The checks of a wall's set-up, before anything changes: returns the fluid's own DPD pair (the
// layer is a sample of that fluid) and the reach of its interactions; sets the gamma factor
// from the viscosity, the thickness from the reach.
CheckedSetup checkSetup(system::Simulation& sim, WallSetup& setup) {
  if (!setup.shape) fail("wall: a shape is required");
  if (setup.fluid < 0 || setup.fluid >= sim.speciesCount())
    fail("wall: 'fluid' must name a species");
  const system::Species fluid = sim.species(setup.fluid);
  if (fluid.frozen) fail("wall: the fluid '", fluid.name, "' is itself a wall species");
  if (!(setup.density > 0) || !std::isfinite(setup.density))
    fail("wall: density must be > 0 (the fluid's number density), got ", setup.density);
  if (setup.equilibrate < 0)
    fail("wall: equilibrate must not be negative, got ", setup.equilibrate);
  if (setup.imageMemory < 1)
    fail("wall: image_memory must be a positive number of steps, got ", setup.imageMemory);
  for (double u : setup.velocity)
    if (!std::isfinite(u)) fail("wall: velocity components must be finite");
  forces::DpdForce& dpd = sim.dpd();
  const forces::DpdCoefficients self = dpd.get(setup.fluid, setup.fluid);
  if (!self.active)
    fail("wall: the fluid '", fluid.name, "' has no dpd interaction with itself yet; add the ",
         "fluid's interactions before the wall (the wall copies them)");
  if (!(setup.gammaFactor > 0) || !std::isfinite(setup.gammaFactor))
    fail("wall: gamma_factor must be > 0, got ", setup.gammaFactor);
  if (setup.viscosity != 0) {
    if (setup.gammaFactor != 1)
      fail("wall: give gamma_factor or viscosity, not both (viscosity sets the gamma factor)");
    if (!(setup.viscosity > 0) || !std::isfinite(setup.viscosity))
      fail("wall: viscosity must be > 0 (the fluid's shear viscosity), got ", setup.viscosity);
    if (!(self.givenGamma() > 0))
      fail("wall: viscosity needs a dissipative fluid, but '", fluid.name, "' has gamma = 0");
    // the images carry only dissipative stress: raise the wall-fluid gamma so that it matches
    // the fluid's whole viscosity (kinetic and conservative parts included)
    setup.gammaFactor = setup.viscosity / self.dissipativeViscosity(setup.density);
  }
  double reach = 0;
  for (int s = 0; s < sim.speciesCount(); ++s)
    for (const forces::PairForce* pair : sim.pairForces())
      reach = std::max(reach, pair->pairCutoff(setup.fluid, s));
  if (setup.thickness == 0) setup.thickness = reach;
  if (!(setup.thickness > 0) || !std::isfinite(setup.thickness))
    fail("wall: thickness must be > 0, got ", setup.thickness);
  if (setup.thickness < self.rc * (1 - 1e-12))
    fail("wall: thickness ", setup.thickness, " is less than the fluid's cutoff ", self.rc,
         ": the fluid near the wall would miss part of the layer");
  const system::Box& box = sim.box();
  for (int a = 0; a < 3; ++a)
    if (setup.velocity[a] != 0 && !box.periodic(a))
      fail("wall: a wall may move only along periodic axes (velocity along ", kAxis[a], ")");
  checkFits(*setup.shape, box, setup.thickness);
  for (int s : setup.bounce)
    if (s < 0 || s >= sim.speciesCount() || sim.species(s).frozen)
      fail("wall: bounce lists an unknown or frozen species");

  return {fluid, self, reach};
}

// A scan of the box: is there fluid, is there wall, does a moving wall move along itself;
// returns the volume the layer takes.
double scanBox(const system::Box& box, const WallSetup& setup, double rc) {
  const Shape& shape = *setup.shape;
  // a scan of the box: is there fluid, is there wall, does a moving wall move along itself, and
  // what volume does the layer take?
  double layerVolume = 0;
  {
    const double spacing = std::max(0.25 * rc, std::cbrt(box.volume() / 2.0e6));
    std::array<int, 3> n{};
    for (int a = 0; a < 3; ++a)
      n[a] = std::max(2, static_cast<int>(std::ceil(box.length(a) / spacing)));
    const double speed =
        std::sqrt(setup.velocity[0] * setup.velocity[0] + setup.velocity[1] * setup.velocity[1] +
                  setup.velocity[2] * setup.velocity[2]);
    long long fluidPoints = 0, wallPoints = 0, layerPoints = 0;
    double worstDrift = 0;
    for (int k = 0; k < n[2]; ++k)
      for (int j = 0; j < n[1]; ++j)
        for (int i = 0; i < n[0]; ++i) {
          const Point p{(i + 0.5) * box.length(0) / n[0], (j + 0.5) * box.length(1) / n[1],
                        (k + 0.5) * box.length(2) / n[2]};
          const double d = shape.distance(p);
          (d < 0 ? fluidPoints : wallPoints) += 1;
          layerPoints += d > 0 && d <= setup.thickness;
          if (speed > 0 && std::fabs(d) < 2 * setup.thickness) {
            Point q = p;
            for (int a = 0; a < 3; ++a) q[a] += setup.velocity[a] / speed;
            worstDrift = std::max(worstDrift, std::fabs(shape.distance(q) - d));
          }
        }
    layerVolume = box.volume() * double(layerPoints) / (double(n[0]) * n[1] * n[2]);
    if (fluidPoints == 0) fail("wall: the ", shape.describe(), " leaves no fluid in the box");
    if (wallPoints == 0) fail("wall: the ", shape.describe(), " does not reach into the box");
    if (worstDrift > 1e-6)
      fail("wall: the ", shape.describe(), " would change shape moving with velocity (",
           setup.velocity[0], ", ", setup.velocity[1], ", ", setup.velocity[2],
           "): a wall may move only along its own surface");
  }

  return layerVolume;
}

// The wall's frozen species, with the fluid's pair forces (frozen pairs are never listed);
// `name` receives its name.
int addWallSpecies(system::Simulation& sim, const WallSetup& setup, double mass,
                   std::string& name) {
  name = setup.species;
  if (name.empty()) {
    name = "wall";
    for (int k = 2; sim.findSpecies(name) >= 0; ++k) name = "wall" + std::to_string(k);
  }
  if (sim.findSpecies(name) >= 0) fail("wall: a species named '", name, "' exists already");
  const int ws = sim.addSpecies(name, mass);
  sim.freezeSpecies(ws);
  for (int s = 0; s < sim.speciesCount(); ++s) {
    if (s == ws || sim.species(s).frozen) continue;
    for (forces::PairForce* pair : sim.pairForces())
      pair->copyPair(setup.fluid, s, ws, s, setup.gammaFactor);
  }

  return ws;
}

// An equilibrated periodic sample of the fluid, tiled over the box, kept in the layer: the
// positions of the wall particles.
std::vector<double> sampleLayer(const system::Simulation& sim, const WallSetup& setup,
                                const forces::DpdCoefficients& self, double mass, int ws,
                                double layerVolume) {
  const system::Box& box = sim.box();
  const Shape& shape = *setup.shape;
  std::array<int, 3> tiles{};
  const std::array<double, 3> side = sampleSides(box, self.rc, tiles);
  Params sp("wall sample");
  sp.set("box", std::vector<double>{side[0], side[1], side[2]});
  sp.set("dt", sim.dt());
  sp.set("seed", static_cast<double>(mix64(sim.seed() * 0x9e3779b97f4a7c15ULL + ws) >> 12));
  sp.set("threads", static_cast<double>(sim.threads()));
  sp.set("decompose", std::string("none"));  // over several ranks, each cuts the same layer
  system::Simulation sample(sp);
  sample.addSpecies("fluid", mass);
  sample.dpd().set(0, 0, self);
  forces::ShardlowSweep::attachIfNeeded(sample);  // a fluid thermostatted by the sweep
  Params fill("wall sample fill");
  fill.set("density", setup.density);
  fill.set("kBT", self.kBT);
  sample.fill(0, fill);
  sample.run(setup.equilibrate);
  const std::vector<double> xs = sample.positions(0);
  // The tiling may be shifted by any vector (the sample is periodic): of a few shifts, the one
  // whose layer holds the number of particles closest to density x layer volume is kept, so
  // that the layer's density is the fluid's even though the tiles repeat one sample.
  auto cut = [&](const Point& shift, std::vector<double>* keep) {
    size_t count = 0;
    for (int tk = 0; tk < tiles[2]; ++tk)
      for (int tj = 0; tj < tiles[1]; ++tj)
        for (int ti = 0; ti < tiles[0]; ++ti)
          for (size_t q = 0; q < xs.size() / 3; ++q) {
            Point p{};
            bool inBox = true;
            const int t[3] = {ti, tj, tk};
            for (int a = 0; a < 3; ++a) {
              double u = xs[3 * q + a] + shift[a];
              u -= side[a] * std::floor(u / side[a]);
              p[a] = u + t[a] * side[a];
              inBox = inBox && p[a] >= 0 && p[a] < box.length(a);
            }
            if (!inBox) continue;
            const double d = shape.distance(p);
            if (d > 0 && d <= setup.thickness) {
              ++count;
              if (keep) keep->insert(keep->end(), p.begin(), p.end());
            }
          }
    return count;
  };
  const double target = setup.density * layerVolume;
  std::mt19937_64 shifts(mix64(sim.seed() + 0x5a11ULL * (ws + 1)));
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Point best{0, 0, 0};
  double bestError = std::fabs(double(cut(best, nullptr)) - target);
  for (int attempt = 0; attempt < 24 && bestError > 0.005 * target; ++attempt) {
    const Point shift{unit(shifts) * side[0], unit(shifts) * side[1], unit(shifts) * side[2]};
    const double error = std::fabs(double(cut(shift, nullptr)) - target);
    if (error < bestError) {
      bestError = error;
      best = shift;
    }
  }
  std::vector<double> positions;
  cut(best, &positions);
  if (positions.empty())
    fail("wall: the ", shape.describe(), " leaves no room for wall particles in the box");
  return positions;
}

}  // namespace hemo::walls::detail
