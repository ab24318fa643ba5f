// Units and the red-cell parameter model (eq. 7 and the relations after it).
#include <doctest/doctest.h>

#include <cmath>

#include "core/base/error.hpp"
#include "core/base/units.hpp"
#include "core/cells/rbc_model.hpp"
#include "core/forces/membrane/wlc_pow_spring.hpp"
#include "core/mesh/generators.hpp"

using namespace hemo;

TEST_CASE("conversions by hand: 1 model length = 1 um, 1 model energy = 1e-20 J, 1 model time = 1 ms") {
  Units u(1e-6, 1e-20, 1e-3);
  CHECK(u.toModel(7.82, "um") == doctest::Approx(7.82));
  CHECK(u.toModel(1, "pN") == doctest::Approx(100));  // force unit 1e-20 / 1e-6 = 1e-14 N
  CHECK(u.toModel(6.3e-6, "N/m") == doctest::Approx(630));  // E / L^2 = 1e-8 N/m
  CHECK(u.toModel(1e-3, "Pa s") == doctest::Approx(1e-3 / (1e-20 * 1e-3 / 1e-18)));
  CHECK(u.toModel(310, "K") == doctest::Approx(Units::boltzmann * 310 / 1e-20));
  CHECK(u.toModel(65, "um/s") == doctest::Approx(65e-6 / (1e-6 / 1e-3)));
  for (const char* unit : {"m", "s", "pN", "N/m", "Pa s", "J", "K", "kg", "um/s"})
    CHECK(u.toPhysical(u.toModel(3.7, unit), unit) == doctest::Approx(3.7));
  CHECK_THROWS_WITH_AS(u.toModel(1, "furlong"), doctest::Contains("unknown unit 'furlong'"), Error);
  CHECK_THROWS_WITH_AS(Units(0, 1, 1), doctest::Contains("positive"), Error);
  Units v = Units::fromScales(7.82e-6, 7.82, 310, 0.0945);
  CHECK(v.lengthScale() == doctest::Approx(1e-6));
  CHECK(v.toModel(310, "K") == doctest::Approx(0.0945));
}

TEST_CASE("red-cell parameters follow the seed's relations") {
  Units u = Units::fromScales(7.82e-6, 7.82, 310, 0.0945, 1e-3);
  auto m = mesh::biconcave(500, mesh::BiconcaveShape{}, 100);  // model length = 1 um
  cells::RbcProperties props;
  CHECK(cells::rbcParameters(props, u, m).area0 == doctest::Approx(m.area()));  // default: the mesh's
  props.area = 135e-12;
  props.volume = 94e-18;
  auto p = cells::rbcParameters(props, u, m);
  CHECK(p.kBT == doctest::Approx(0.0945));
  CHECK(p.mu0 == doctest::Approx(6.3e-6 * 1e-12 / u.energyScale()));
  CHECK(p.kb == doctest::Approx(2 * p.kc / std::sqrt(3.0)));
  CHECK(std::sqrt(3.0) * (p.gammaT + p.gammaC / 4) == doctest::Approx(p.etaM));
  CHECK(p.gammaC == doctest::Approx(p.gammaT / 3));
  CHECK(p.areaModulus == doctest::Approx(2 * p.mu0 + 4900 + 100));
  CHECK(p.youngModulus == doctest::Approx(4 * p.areaModulus * p.mu0 / (p.areaModulus + p.mu0)));
  CHECK(p.area0 == doctest::Approx(135));
  CHECK(p.volume0 == doctest::Approx(94));
  // eq. (7) holds at the mean spring with the returned p and kp
  const double x0 = p.x0, l0 = p.meanL0, lm = p.meanLm;
  CHECK(lm == doctest::Approx(2.2 * l0));
  double mu7 = std::sqrt(3.0) * p.kBT / (4 * p.meanP * lm * x0) *
                   (x0 / (2 * std::pow(1 - x0, 3)) - 1 / (4 * (1 - x0) * (1 - x0)) + 0.25) +
               std::sqrt(3.0) * p.meanKp * (p.n + 1) / (4 * std::pow(l0, p.n + 1));
  CHECK(mu7 == doctest::Approx(p.mu0));
  // Foppl-von Karman number with R0 = sqrt(A0 / 4 pi)
  CHECK(p.foppl == doctest::Approx(p.youngModulus * p.area0 / (4 * M_PI) / p.kc));
  auto text = cells::describe(p, u);
  CHECK(text.find("shear modulus mu0") != std::string::npos);
  CHECK(text.find("6.3e-06 N/m") != std::string::npos);
  props.shearModulus = -1;
  CHECK_THROWS_WITH_AS(cells::rbcParameters(props, u, m), doctest::Contains("shear modulus"), Error);
}
