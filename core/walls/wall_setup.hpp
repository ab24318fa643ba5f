#pragma once
// The set-up of a wall (wall.cpp's Wall::add): the checks of its keys, the scan of the box, its
// frozen species and the frozen layer cut from an equilibrated periodic sample of the fluid.
#include <array>
#include <string>
#include <vector>

#include "core/forces/pair/dpd.hpp"
#include "core/system/particles.hpp"
#include "core/walls/wall.hpp"

namespace hemo::walls::detail {

struct CheckedSetup {
  system::Species fluid;  // a copy: species are added later
  forces::DpdCoefficients self;
  double reach;
};

// The checks of a wall's set-up, before anything changes: returns the fluid's own DPD pair (the
// layer is a sample of that fluid) and the reach of its interactions; sets the gamma factor
// from the viscosity, the thickness from the reach.
CheckedSetup checkSetup(system::Simulation& sim, WallSetup& setup);

// A scan of the box: is there fluid, is there wall, does a moving wall move along itself;
// returns the volume the layer takes.
double scanBox(const system::Box& box, const WallSetup& setup, double rc);

// The wall's frozen species, with the fluid's pair forces (frozen pairs are never listed);
// `name` receives its name.
int addWallSpecies(system::Simulation& sim, const WallSetup& setup, double mass, std::string& name);

// An equilibrated periodic sample of the fluid, tiled over the box, kept in the layer: the
// positions of the wall particles. Over several MPI ranks every rank cuts the same layer.
std::vector<double> sampleLayer(const system::Simulation& sim, const WallSetup& setup,
                                const forces::DpdCoefficients& self, double mass, int ws,
                                double layerVolume);

}  // namespace hemo::walls::detail
