#include "core/cells/rbc_model.hpp"

#include <cmath>
#include <iomanip>
#include <sstream>

#include "core/base/error.hpp"
#include "core/forces/membrane/wlc_pow_spring.hpp"

namespace hemo::cells {

Units publishedRbcUnits() {
  return Units::fromScales(1e-6, 1, 310, 0.0945);
}

RbcParameters rbcParameters(const RbcProperties& q, const Units& u, const mesh::TriangleMesh& mesh) {
  if (!(q.shearModulus > 0)) fail("rbc: shear modulus must be positive, got ", q.shearModulus);
  if (!(q.bendingRigidity >= 0)) fail("rbc: bending rigidity must be >= 0, got ", q.bendingRigidity);
  if (!(q.membraneViscosity >= 0)) fail("rbc: membrane viscosity must be >= 0, got ", q.membraneViscosity);
  if (!(q.temperatureK > 0)) fail("rbc: temperature must be positive, got ", q.temperatureK);
  if (!(q.x0 > 0 && q.x0 < 1)) fail("rbc: x0 = l0/lm must be in (0, 1), got ", q.x0);
  RbcParameters p{};
  p.kBT = u.toModel(q.temperatureK, "K");
  p.mu0 = u.toModel(q.shearModulus, "N/m");
  p.kc = u.toModel(q.bendingRigidity, "J");
  // a 2D viscosity: eta_m (Pa s) times the published model length (1 um), in the simulation's
  // units (the factor is exactly 1 when the simulation's length unit is 1 um)
  const Units published = publishedRbcUnits();
  p.etaM = u.toModel(q.membraneViscosity, "Pa s") * (published.lengthScale() / u.lengthScale());
  p.kb = 2 * p.kc / std::sqrt(3.0);
  // eta_m = sqrt(3) (gamma^T + gamma^C / 4): the chapter's gamma^C = ratio gamma^T, or the
  // central form's gamma^T = 0
  if (q.viscosityForm == RbcProperties::ViscosityForm::central) {
    p.gammaT = 0;
    p.gammaC = 4 * p.etaM / std::sqrt(3.0);
  } else {
    p.gammaT = p.etaM / (std::sqrt(3.0) * (1 + q.gammaCRatio / 4));
    p.gammaC = q.gammaCRatio * p.gammaT;
  }
  // eq. (6)'s coefficients: moduli given in the published units, converted (a ratio of exactly 1
  // in the published units themselves)
  const double perArea = published.scaleOf(Units::unit("N/m")) / u.scaleOf(Units::unit("N/m"));
  const double perVolume = published.scaleOf(Units::unit("Pa")) / u.scaleOf(Units::unit("Pa"));
  p.ka = q.ka * perArea;
  p.kd = q.kd * perArea;
  p.kv = q.kv * perVolume;
  p.x0 = q.x0;
  p.n = q.n;
  p.area0 = q.area > 0 ? q.area / std::pow(u.lengthScale(), 2) : mesh.area();
  p.volume0 = q.volume > 0 ? q.volume / std::pow(u.lengthScale(), 3) : mesh.volume();
  p.meanL0 = mesh.edgeLengths().mean;
  auto s = forces::WlcPowSpring::springFor(p.meanL0, {p.kBT, p.mu0, p.x0, p.n});
  p.meanLm = s.lm;
  p.meanP = s.p;
  p.meanKp = s.kp;
  p.areaModulus = 2 * p.mu0 + p.ka + p.kd;
  p.youngModulus = 4 * p.areaModulus * p.mu0 / (p.areaModulus + p.mu0);
  const double R0 = std::sqrt(p.area0 / (4 * M_PI));
  p.foppl = p.kc > 0 ? p.youngModulus * R0 * R0 / p.kc : INFINITY;
  return p;
}

std::string describe(const RbcParameters& p, const Units& u) {
  std::ostringstream out;
  out << std::setprecision(5);
  auto row = [&](const char* name, double model, const char* unit) {
    out << std::left << std::setw(34) << name << std::setw(14) << model;
    if (unit) out << u.toPhysical(model, unit) << ' ' << unit;
    out << '\n';
  };
  out << "parameter                         model         physical\n";
  row("kBT", p.kBT, "J");
  row("shear modulus mu0", p.mu0, "N/m");
  row("bending rigidity k_c", p.kc, "J");
  row("bending constant k_b", p.kb, "J");
  row("membrane viscosity eta_m (2D)", p.etaM, "N s/m");
  row("gamma^T", p.gammaT, nullptr);
  row("gamma^C", p.gammaC, nullptr);
  row("mean spring length l0", p.meanL0, "um");
  row("mean maximum length lm", p.meanLm, "um");
  row("persistence length p (mean)", p.meanP, "um");
  row("POW constant k_p (mean)", p.meanKp, nullptr);
  row("k_a (global area)", p.ka, "N/m");
  row("k_d (local area)", p.kd, "N/m");
  row("k_v (volume)", p.kv, "Pa");
  row("area target A0tot", p.area0, "um^2");
  row("volume target V0tot", p.volume0, "um^3");
  row("area-compression modulus K", p.areaModulus, "N/m");
  row("Young's modulus Y", p.youngModulus, "N/m");
  row("Foppl-von Karman number", p.foppl, nullptr);
  return out.str();
}

}  // namespace hemo::cells
