#pragma once
// The red-cell parameter model of section 2.2: macroscopic properties in, every model
// parameter out (eq. 7 and the relations after it), so that no script sets a spring by hand.
#include <string>

#include "core/base/units.hpp"
#include "core/mesh/triangle_mesh.hpp"

namespace hemo::cells {

// Physical properties (SI) of a healthy cell, the seed's values by default.
struct RbcProperties {
  double temperatureK = 310;
  double shearModulus = 6.3e-6;        // mu0, N/m
  double bendingRigidity = 2.4e-19;    // k_c, J
  // eta_m, Pa s as the chapter gives it. The membrane's viscosity is a 2D one (N s/m, the
  // dimension of gamma^T and gamma^C): the published set reads eta_m times its model length, so
  // it is taken as eta_m x 1 um, whatever length unit the simulation uses.
  double membraneViscosity = 0.022;
  // A0tot and V0tot targets in m^2 and m^3; 0 (the default) takes the mesh's own, so that the
  // reference shape is stress-free (a triangulated eq. (1) is slightly below 135 um^2, 94 um^3)
  double area = 0;
  double volume = 0;
  // The coefficients of eq. (6) as published: numbers in the published model units (1 model
  // length = 1 um, kBT = 0.0945 at 310 K). They are moduli (k_a, k_d: energy per area; k_v:
  // energy per volume), converted to the simulation's units, so that any length unit gives the
  // same physical cell: with the published units they are these numbers unchanged.
  double ka = 4900, kd = 100, kv = 5000;
  double x0 = 1 / 2.2;  // l0 / lm, the convention of eq. (7)
  double n = 2;         // power of the POW spring
  double gammaCRatio = 1.0 / 3.0;  // gamma^C = gamma^T / 3
  // How eta_m = sqrt(3) (gamma^T + gamma^C / 4) is split between eq. (3)'s two parameters.
  // Chapter (the default): gamma^C = gammaCRatio gamma^T. Central, a departure: gamma^T = 0 and
  // gamma^C = 4 eta_m / sqrt(3), the same shear viscosity of a hexagonal network from dashpots
  // along the edges alone. Eq. (3)'s gamma^T acts on the whole relative velocity of an edge's
  // vertices, so its pair forces are not central: they brake a cell's rigid rotation, which no
  // membrane viscosity resists; central forces conserve angular momentum.
  enum class ViscosityForm { chapter, central };
  ViscosityForm viscosityForm = ViscosityForm::chapter;
};

// Model parameters, all in model units.
struct RbcParameters {
  double kBT, mu0, kc, etaM;
  double kb;               // k_b = 2 k_c / sqrt(3)
  double gammaT, gammaC;   // eta_m = sqrt(3) (gamma^T + gamma^C / 4)
  double ka, kd, kv, x0, n;
  double area0, volume0;   // targets
  double meanL0, meanLm, meanP, meanKp;  // spring constants at the mean edge length
  double areaModulus;      // K = 2 mu0 + ka + kd
  double youngModulus;     // Y = 4 K mu0 / (K + mu0)
  double foppl;            // Foppl-von Karman number Y R0^2 / k_c, R0 = sqrt(A0tot / 4 pi)
};

// The model units the published coefficients (k_a, k_d, k_v and the membrane viscosity's
// length) are given in: 1 model length = 1 um, kBT = 0.0945 at 310 K.
Units publishedRbcUnits();

// `mesh` is the cell in model units (its edges give the mean spring length).
RbcParameters rbcParameters(const RbcProperties& props, const Units& units,
                            const mesh::TriangleMesh& mesh);

// Both unit systems, one parameter a line.
std::string describe(const RbcParameters& p, const Units& units);

}  // namespace hemo::cells
