// DPD pair force (eq. 16-19) against hand-computed values, antisymmetry and the noise.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <tuple>

#include "core/base/error.hpp"
#include "core/base/rng.hpp"
#include "core/system/simulation.hpp"
#include "tests/pair_separation.hpp"
#include "tests/relative_tolerance.hpp"

using hemo::testing::within;

using hemo::forces::DpdCoefficients;
using hemo::system::Simulation;

namespace {

// A small LCG: the tests' own numbers, uniform in [0, 1)
struct TestNumbers {
  uint64_t state;
  double operator()() {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return double(state >> 11) * 0x1.0p-53;
  }
};

// a periodic box of side L, step dt, two threads
hemo::Params cubeOnTwoThreads(double L, double dt) {
  hemo::Params p;
  p.set("box", std::vector<double>{L, L, L});
  p.set("dt", dt);
  p.set("threads", 2.0);
  return p;
}

}  // namespace

TEST_CASE("pair force magnitude by hand, k = 1 and k = 0.25") {
  // a = 25, gamma = 4.5, kBT = 1, rc = 1 -> sigma = 3; r = 0.5, v.e = 1, xi = 0.7, dt = 0.01
  double energy = 0;
  auto c1 = DpdCoefficients::make(25, 4.5, 1, 1, 1);
  CHECK(c1.sigma * c1.sigma == doctest::Approx(2 * 4.5 * 1));
  // 25*0.5 - 4.5*0.25*1 + 3*0.5*0.7/0.1 = 12.5 - 1.125 + 10.5
  CHECK(c1.force(0.5, 1.0, 0.7, 10.0, energy) == doctest::Approx(21.875));
  CHECK(energy == doctest::Approx(0.5 * 25 * 1 * 0.25));  // U = a rc (1 - r/rc)^2 / 2

  auto c4 = DpdCoefficients::make(25, 4.5, 1, 1, 0.25);
  const double wR = std::pow(0.5, 0.25);
  CHECK(c4.force(0.5, 1.0, 0.7, 10.0, energy) ==
        doctest::Approx(12.5 - 4.5 * wR * wR + 3 * wR * 0.7 * 10));

  // rc = 1.5, a = 4, gamma = 30, kBT = 0.0945 (the blood model's solvent), generic exponent
  auto cb = DpdCoefficients::make(4, 30, 0.0945, 1.5, 0.3);
  const double s = 1 - 0.9 / 1.5, w = std::pow(s, 0.3);
  CHECK(cb.force(0.9, -0.2, -1.1, 1 / std::sqrt(0.005), energy) ==
        doctest::Approx(4 * s + 30 * w * w * 0.2 - std::sqrt(2 * 30 * 0.0945) * w * 1.1 / std::sqrt(0.005)));
}

TEST_CASE("dissipative viscosity: the closed form against a numerical integral") {
  // eta_D = 2 pi gamma rho^2 / 15 * int_0^rc (1 - r/rc)^(2k) r^4 dr, by the midpoint rule (the
  // integrand's root singularity at rc for k = 0.25 is integrable; 2e5 points give 1e-7)
  for (auto [gamma, rc, k] :
       {std::tuple{4.5, 1.0, 1.0}, std::tuple{30.0, 1.5, 0.25}, std::tuple{10.0, 1.2, 0.5}}) {
    const auto c = DpdCoefficients::make(25, gamma, 1, rc, k);
    const int n = 200000;
    double integral = 0;
    for (int q = 0; q < n; ++q) {
      const double r = (q + 0.5) / n * rc;
      integral += std::pow(1 - r / rc, 2 * k) * std::pow(r, 4) * rc / n;
    }
    const double rho = 3;
    CHECK(c.dissipativeViscosity(rho) ==
          within(2 * M_PI * gamma * rho * rho / 15 * integral, 1e-6));
  }
  // Groot-Warren by hand: B(5, 3) = 1/105
  CHECK(DpdCoefficients::make(25, 4.5, 1, 1, 1).dissipativeViscosity(3) ==
        doctest::Approx(2 * M_PI * 4.5 * 9 / 15 / 105));
}

TEST_CASE("bad coefficients are rejected with the name of the parameter") {
  CHECK_THROWS_WITH_AS(DpdCoefficients::make(25, -1, 1, 1, 1), doctest::Contains("gamma"), hemo::Error);
  CHECK_THROWS_WITH_AS(DpdCoefficients::make(25, 4.5, 1, 0, 1), doctest::Contains("rc"), hemo::Error);
  CHECK_THROWS_WITH_AS(DpdCoefficients::make(25, 4.5, 1, 1, 0), doctest::Contains("k"), hemo::Error);
  hemo::Params p("dpd");
  p.set("a", 25.0);
  p.set("gamma", 4.5);
  p.set("kBT", 1.0);
  p.set("gama", 4.5);
  CHECK_THROWS_WITH_AS(DpdCoefficients::fromParams(p), doctest::Contains("'gama'"), hemo::Error);
}

namespace {
Simulation twoParticles(double a, double gamma, double kBT, double k, bool secondSpecies) {
  hemo::Params p;
  p.set("box", std::vector<double>{5, 5, 5});
  p.set("dt", 0.01);
  p.set("seed", 11.0);
  p.set("threads", 1.0);
  Simulation sim(p);
  int w = sim.addSpecies("w", 1);
  if (secondSpecies) sim.addSpecies("unused", 1);  // takes the kernel's species-table path
  // particle 0 near the upper x edge, particle 1 across the periodic boundary
  sim.addParticles(w, {4.8, 1.0, 1.0, 0.2, 1.3, 0.8}, {0.3, -0.1, 0.2, -0.4, 0.5, 0.1});
  sim.dpd().set(w, w, DpdCoefficients::make(a, gamma, kBT, 1, k));
  sim.prepare();
  return sim;
}
}  // namespace

TEST_CASE("two particles across a periodic boundary: force by hand, equal and opposite") {
  for (auto [k, second] : {std::pair{1.0, false}, {0.25, false}, {0.7, false}, {1.0, true}, {0.25, true}}) {
    Simulation sim = twoParticles(25, 4.5, 1, k, second);
    const auto& p = sim.particles();
    size_t i = p.indexOfId[0], j = p.indexOfId[1];
    // r_ij = r_i - r_j with the minimum image: (4.8 - 5.2, 1.0 - 1.3, 1.0 - 0.8)
    const double d[3] = {-0.4, -0.3, 0.2};
    const double dv[3] = {0.7, -0.6, 0.1};
    const double r = std::sqrt(0.16 + 0.09 + 0.04);
    const double e[3] = {d[0] / r, d[1] / r, d[2] / r};
    const double vDotE = dv[0] * e[0] + dv[1] * e[1] + dv[2] * e[2];
    const double xi = hemo::pairNoise(hemo::stepKey(11, 0), 0, 1);
    const double wR = std::pow(1 - r, k);
    const double f = 25 * (1 - r) - 4.5 * wR * wR * vDotE + 3 * wR * xi / std::sqrt(0.01);
    for (int a = 0; a < 3; ++a) {
      CHECK(p.force[3 * i + a] == within(f * e[a], 1e-12));
      CHECK(p.force[3 * j + a] == within(-f * e[a], 1e-12));
    }
    CHECK(sim.virial() == doctest::Approx(f * r));
    CHECK(sim.potentialEnergy() == doctest::Approx(0.5 * 25 * (1 - r) * (1 - r)));
  }
}

TEST_CASE("pair noise: symmetric, a pure function of its key, zero mean and unit variance") {
  const uint64_t key = hemo::stepKey(7, 123);
  CHECK(hemo::pairNoise(key, 3, 9) == hemo::pairNoise(key, 9, 3));
  CHECK(hemo::pairNoise(key, 3, 9) == hemo::pairNoise(hemo::stepKey(7, 123), 3, 9));
  CHECK(hemo::pairNoise(key, 3, 9) != hemo::pairNoise(hemo::stepKey(7, 124), 3, 9));
  CHECK(hemo::pairNoise(key, 3, 9) != hemo::pairNoise(hemo::stepKey(8, 123), 3, 9));
  // statistics over pairs and steps; n = 2e6 gives a standard error of 7e-4 on the mean
  double sum = 0, sum2 = 0, lag = 0, previous = 0, maxAbs = 0;
  const int n = 2000000;
  for (int k = 0; k < n; ++k) {
    double x = hemo::pairNoise(hemo::stepKey(7, k / 1000), k % 1000, 1000 + k % 997);
    sum += x;
    sum2 += x * x;
    lag += x * previous;
    previous = x;
    maxAbs = std::max(maxAbs, std::abs(x));
  }
  CHECK(std::abs(sum / n) < 5 * 7.1e-4);
  CHECK(sum2 / n == within(1.0, 0.005));  // var of x^2 is 0.8: s.e. 6e-4
  CHECK(std::abs(lag / n) < 5 * 7.1e-4);
  CHECK(maxAbs <= std::sqrt(3.0));
}

TEST_CASE("Gaussian pair noise: symmetric, a pure function of its key, two independent normals") {
  // gaussianPairNoise (the DPD sweep's) and gaussianPairNoise2 (Box-Muller's cosine and sine of
  // one hash; with gaussianPairNoise, the reference of the membrane sweep's gaussianPairNoise3)
  const uint64_t key = hemo::stepKey(5, 77);
  double a1, a2, b1, b2;
  hemo::gaussianPairNoise2(key, 4, 11, a1, a2);
  hemo::gaussianPairNoise2(key, 11, 4, b1, b2);
  CHECK(a1 == b1);
  CHECK(a2 == b2);
  CHECK(a1 == hemo::gaussianPairNoise(key, 4, 11));
  hemo::gaussianPairNoise2(hemo::stepKey(5, 78), 4, 11, b1, b2);
  CHECK(a1 != b1);
  // moments over pairs and steps: n = 1e6 gives standard errors of 1e-3 on the mean and the
  // correlation, 1.4e-3 on the variance and 1e-2 on the fourth moment (its variance is 96)
  const int n = 1000000;
  double m1[2] = {0, 0}, m2[2] = {0, 0}, m4[2] = {0, 0}, cross = 0, tail[2] = {0, 0};
  for (int k = 0; k < n; ++k) {
    double x[2];
    hemo::gaussianPairNoise2(hemo::stepKey(9, k / 1000), k % 1000, 1000 + k % 997, x[0], x[1]);
    for (int c = 0; c < 2; ++c) {
      m1[c] += x[c];
      m2[c] += x[c] * x[c];
      m4[c] += x[c] * x[c] * x[c] * x[c];
      tail[c] += std::abs(x[c]) > 2;  // P(|x| > 2) = 0.0455 for a normal number
    }
    cross += x[0] * x[1];
  }
  for (int c = 0; c < 2; ++c) {
    CHECK(std::abs(m1[c] / n) < 5e-3);
    CHECK(m2[c] / n == within(1.0, 7e-3));
    CHECK(m4[c] / n == within(3.0, 0.017));
    CHECK(tail[c] / n == within(0.0455, 0.025));  // s.e. 2.1e-4: 0.5% of it
  }
  CHECK(std::abs(cross / n) < 5e-3);
}

TEST_CASE("the vectorisable logarithm, sine and cosine against the library's, and three normals") {
  // logOfUnit and sinCosOfTurn (the membrane viscosity sweep's noise, drawn for a cell's edges in
  // a vector loop) over the uniform numbers Box-Muller takes, the ends included
  std::mt19937_64 rng(21);
  double worstLog = 0, worstSin = 0, worstCos = 0;
  auto checkLog = [&](double u) {
    const double exact = std::log(u), ours = hemo::logOfUnit(u);
    // relative to the value, or absolute near u = 1 (where log u is small and equals u - 1)
    worstLog = std::max(worstLog, std::abs(ours - exact) / std::max(std::abs(exact), 1e-300));
  };
  auto checkTurn = [&](double u) {
    double s, c;
    hemo::sinCosOfTurn(u, s, c);
    worstSin = std::max(worstSin, std::abs(s - std::sin(2 * M_PI * u)));
    worstCos = std::max(worstCos, std::abs(c - std::cos(2 * M_PI * u)));
  };
  for (double u : {1.0, 0.5, 0.25, std::nextafter(1.0, 0.0), 1.0 / 4294967296.0,
                   0.70710678118654752, 0.70710678118654757, 1e-300})
    checkLog(u);
  for (double u : {0.0, 0.125, 0.25, 0.375, 0.5, 0.625, 0.75, 0.875, std::nextafter(1.0, 0.0)})
    checkTurn(u);
  std::uniform_real_distribution<double> unit(0, 1);
  for (int k = 0; k < 200000; ++k) {
    const double u = unit(rng);
    if (u > 0) checkLog(u);
    checkLog(std::ldexp(1 - u, -int(k % 40)));  // down to 2^-40
    checkTurn(u);
  }
  CHECK(worstLog < 1e-15);
  CHECK(worstSin < 1e-15);
  CHECK(worstCos < 1e-15);
  // gaussianPairNoise3: the numbers of gaussianPairNoise2 on the first key and gaussianPairNoise
  // on the second, to those few ulps, symmetric in the pair
  const uint64_t k1 = hemo::stepKey(5, 77), k2 = hemo::stepKey(5, 77, 3);
  double worst = 0;
  for (uint32_t a = 0; a < 2000; ++a) {
    const uint32_t b = 7919 * a % 3001 + 1;
    double x[3], y[3], e[3];
    hemo::gaussianPairNoise3(k1, k2, a, b, x[0], x[1], x[2]);
    hemo::gaussianPairNoise3(k1, k2, b, a, y[0], y[1], y[2]);
    hemo::gaussianPairNoise2(k1, a, b, e[0], e[1]);
    e[2] = hemo::gaussianPairNoise(k2, a, b);
    for (int c = 0; c < 3; ++c) {
      CHECK(x[c] == y[c]);
      worst = std::max(worst, std::abs(x[c] - e[c]) / (1 + std::abs(e[c])));
    }
  }
  CHECK(worst < 1e-14);
}

TEST_CASE(
    "pairs of several reaches (the force's own short list): brute-force forces through rebuilds "
    "and a longer rc") {
  // two species whose pairs reach 1.5, 0.8 and 1.0; no noise (kBT = 0), so the forces follow from
  // positions and velocities alone
  hemo::Params p = cubeOnTwoThreads(7, 0.01);
  Simulation sim(p);
  const int a = sim.addSpecies("a", 1), b = sim.addSpecies("b", 1);
  sim.dpd().set(a, a, DpdCoefficients::make(5, 0.5, 0, 1.5, 0.25));
  sim.dpd().set(a, b, DpdCoefficients::make(8, 0.3, 0, 0.8, 1));
  sim.dpd().set(b, b, DpdCoefficients::make(3, 0.2, 0, 1.0, 0.5));
  // (sim.dpd() marks the list stale: the force is taken once here, and changed later behind the
  // list's back)
  hemo::forces::DpdForce& dpd = sim.dpd();
  TestNumbers uniform{777};
  for (int s : {a, b}) {
    std::vector<double> x, v;
    for (int n = 0; n < 500; ++n)
      for (int k = 0; k < 3; ++k) {
        x.push_back(7 * uniform());
        v.push_back(3 * (2 * uniform() - 1));
      }
    sim.addParticles(s, x, v);
  }
  auto wrongComponents = [&]() {
    const auto& q = sim.particles();
    std::vector<double> expected(3 * q.size(), 0.0);
    for (size_t i = 0; i < q.size(); ++i)
      for (size_t j = i + 1; j < q.size(); ++j) {
        const DpdCoefficients& c = dpd.get(q.species[i], q.species[j]);
        double d[3];
        const double r = hemo::testing::separation(q, i, j, 7, d);
        if (r >= c.rc) continue;
        double vDotE = 0, energy = 0;
        for (int k = 0; k < 3; ++k) vDotE += (q.vel[3 * i + k] - q.vel[3 * j + k]) * d[k] / r;
        const double f = c.force(r, vDotE, 0, 10, energy);
        for (int k = 0; k < 3; ++k) {
          expected[3 * i + k] += f * d[k] / r;
          expected[3 * j + k] -= f * d[k] / r;
        }
      }
    double largest = 0;
    for (double fk : expected) largest = std::max(largest, std::abs(fk));
    int wrong = 0;
    for (size_t k = 0; k < expected.size(); ++k)
      wrong += std::abs(q.force[k] - expected[k]) > 1e-9 * largest;
    return wrong;
  };
  // the DPD force alone on the list as it is, with the velocities as they are (a step's forces
  // see the integrator's predicted velocities)
  auto dpdAlone = [&sim, &dpd]() {
    auto& q = sim.particles();
    std::fill(q.force.begin(), q.force.end(), 0.0);
    hemo::forces::ForceContext ctx{sim.box(), q, sim.neighborList(), 0, sim.dt(), 2};
    dpd.compute(ctx);
  };
  sim.prepare();
  const long long builds = sim.neighborList().buildCount();
  for (int round = 0; round < 10; ++round) {
    sim.run(10);
    dpdAlone();
    CHECK(wrongComponents() == 0);
  }
  CHECK(sim.neighborList().buildCount() - builds >= 5);
  // a longer reach of a-b without a rebuild: its pairs beyond the old reach plus the skin come in
  dpd.set(a, b, DpdCoefficients::make(8, 0.3, 0, 1.45, 1));
  dpdAlone();
  CHECK(wrongComponents() == 0);
}

namespace {

// The DPD force of every pair within its pair's reach by brute force (pairs i < j of a periodic
// cube of side L), with the pair noise of `key`: expected forces, energy, virial, the pairs, and
// each particle's row length in a half list by index.
struct BruteForceDpd {
  std::vector<double> force;
  double energy = 0, virial = 0;
  long pairs = 0;
  std::vector<int> rowLength;
};
BruteForceDpd bruteForceDpd(const hemo::system::Particles& q, const hemo::forces::DpdForce& dpd,
                            double L, uint64_t key, double dt) {
  BruteForceDpd b;
  b.force.assign(3 * q.size(), 0.0);
  b.rowLength.assign(q.size(), 0);
  for (size_t i = 0; i < q.size(); ++i)
    for (size_t j = i + 1; j < q.size(); ++j) {
      const DpdCoefficients& c = dpd.get(q.species[i], q.species[j]);
      if (!c.active) continue;
      double d[3];
      const double r = hemo::testing::separation(q, i, j, L, d);
      if (r >= c.rc) continue;
      ++b.pairs;
      ++b.rowLength[i];  // i < j: the row of the pair in a half list by index
      double vDotE = 0;
      for (int k = 0; k < 3; ++k) vDotE += (q.vel[3 * i + k] - q.vel[3 * j + k]) * d[k] / r;
      const double xi = hemo::pairNoise(key, q.id[i], q.id[j]);
      const double f = c.force(r, vDotE, xi, 1 / std::sqrt(dt), b.energy);
      b.virial += f * r;
      for (int k = 0; k < 3; ++k) {
        b.force[3 * i + k] += f * d[k] / r;
        b.force[3 * j + k] -= f * d[k] / r;
      }
    }
  return b;
}

// force components further than `tolerance` of the largest expected component from expected
int wrongComponents(const std::vector<double>& force, const std::vector<double>& expected,
                    double tolerance) {
  double largest = 0;
  for (double fk : expected) largest = std::max(largest, std::abs(fk));
  int wrong = 0;
  for (size_t k = 0; k < expected.size(); ++k)
    wrong += std::abs(force[k] - expected[k]) > tolerance * largest;
  return wrong;
}

}  // namespace

TEST_CASE(
    "one coefficient set (the batched rows of 12 pairs and more, and the short ones): forces, "
    "energy and virial with noise against a brute-force sum") {
  // the blood solvent's weight and reach (rows of about 21 pairs: batched) and Groot-Warren's
  // (about 6: pair by pair), with the noise on
  for (const DpdCoefficients& c :
       {DpdCoefficients::make(4, 30, 0.0945, 1.5, 0.25), DpdCoefficients::make(25, 4.5, 1, 1, 1)}) {
    hemo::Params p = cubeOnTwoThreads(7, 0.005);
    Simulation sim(p);
    const int a = sim.addSpecies("a", 1);
    sim.dpd().set(a, a, c);
    hemo::forces::DpdForce& dpd = sim.dpd();  // (sim.dpd() marks the list stale: taken once)
    TestNumbers uniform{4242};
    std::vector<double> x, v;
    for (int n = 0; n < 1029; ++n)  // density 3
      for (int k = 0; k < 3; ++k) {
        x.push_back(7 * uniform());
        v.push_back(2 * uniform() - 1);
      }
    sim.addParticles(a, x, v);
    sim.prepare();
    auto& q = sim.particles();
    std::fill(q.force.begin(), q.force.end(), 0.0);
    const uint64_t key = hemo::stepKey(11, 3);
    hemo::forces::ForceContext ctx{sim.box(), q, sim.neighborList(), key, sim.dt(), 2};
    dpd.compute(ctx);

    const BruteForceDpd expected = bruteForceDpd(q, dpd, 7, key, sim.dt());
    long batchedRows = 0;
    for (int length : expected.rowLength) batchedRows += length >= 12;
    CHECK(expected.pairs > 2000);
    CHECK(wrongComponents(q.force, expected.force, 1e-11) == 0);
    CHECK(ctx.energy == within(expected.energy, 1e-12));
    CHECK(ctx.virial == within(expected.virial, 1e-12));
    // the brute force's rows are not the list's, but both kinds are present
    CHECK(batchedRows > 0);
    CHECK(batchedRows < long(q.size()));
  }
}

TEST_CASE(
    "species-pair table (rows of one weight kind batched with their pairs' coefficients, rows "
    "of mixed kinds pair by pair): forces, energy and virial with noise against a brute-force "
    "sum") {
  // a's rows hold quarter-root pairs only and d's power-law pairs only, of two exponents (both
  // batched: each pair's coefficients, k too, gathered from the table's columns); b's and c's
  // rows mix two weight kinds (pair by pair); b-c, a-d and c-d are inactive. The noise on.
  hemo::Params p = cubeOnTwoThreads(7, 0.005);
  Simulation sim(p);
  const int a = sim.addSpecies("a", 1), b = sim.addSpecies("b", 1), c = sim.addSpecies("c", 1),
            d = sim.addSpecies("d", 1);
  sim.dpd().set(a, a, DpdCoefficients::make(4, 30, 0.0945, 1.5, 0.25));
  sim.dpd().set(a, b, DpdCoefficients::make(0, 20, 0.0945, 1.0, 0.25));
  sim.dpd().set(b, b, DpdCoefficients::make(3, 10, 0.0945, 1.2, 0.25));
  sim.dpd().set(a, c, DpdCoefficients::make(6, 5, 0.0945, 1.5, 0.25));
  sim.dpd().set(c, c, DpdCoefficients::make(25, 4.5, 0.0945, 1.0, 1));
  sim.dpd().set(d, d, DpdCoefficients::make(3, 10, 0.0945, 1.5, 0.7));
  sim.dpd().set(b, d, DpdCoefficients::make(2, 8, 0.0945, 1.5, 0.3));
  hemo::forces::DpdForce& dpd = sim.dpd();  // (sim.dpd() marks the list stale: taken once)
  TestNumbers uniform{99};
  for (int s : {a, b, c, d}) {
    std::vector<double> x, v;
    for (int n = 0; n < 343; ++n)  // density 4 in all
      for (int k = 0; k < 3; ++k) {
        x.push_back(7 * uniform());
        v.push_back(2 * uniform() - 1);
      }
    sim.addParticles(s, x, v);
  }
  sim.prepare();
  auto& q = sim.particles();
  std::fill(q.force.begin(), q.force.end(), 0.0);
  const uint64_t key = hemo::stepKey(5, 8);
  hemo::forces::ForceContext ctx{sim.box(), q, sim.neighborList(), key, sim.dt(), 2};
  dpd.compute(ctx);

  const BruteForceDpd expected = bruteForceDpd(q, dpd, 7, key, sim.dt());
  CHECK(expected.pairs > 5000);
  CHECK(wrongComponents(q.force, expected.force, 1e-11) == 0);
  CHECK(ctx.energy == within(expected.energy, 1e-12));
  CHECK(ctx.virial == within(expected.virial, 1e-12));
  // the list's long rows (12 pairs and more in reach) of each species: a's and d's batched, b's
  // and c's pair by pair
  std::vector<long> longRows(4, 0);
  for (const auto& slab : sim.neighborList().slabs())
    for (uint32_t i = slab.begin; i < slab.end; ++i) {
      int inReach = 0;
      for (uint32_t k = slab.rowStart[i - slab.begin]; k < slab.rowStart[i - slab.begin + 1]; ++k) {
        const uint32_t j = slab.neighbors[k] & hemo::system::NeighborList::kIndexMask;
        const DpdCoefficients& cij = dpd.get(q.species[i], q.species[j]);
        double sep[3];
        inReach += cij.active && hemo::testing::separation(q, i, j, 7, sep) < cij.rc;
      }
      longRows[q.species[i]] += inReach >= 12;
    }
  for (int s : {a, b, c, d}) CHECK(longRows[s] > 20);
}

TEST_CASE(
    "species-pair table, rows of one coefficient set (DpdForce::RowClasses): the same forces to "
    "the bit as gathering each pair's, and the brute-force sum, through a rebuild and a new "
    "pair") {
  // Two fluids in layers, a sparse sheet of "vertices" between them (as cells in fluid): the
  // fluids' own pairs share one set (k = 0.25), fluid-vertex pairs another (k = 0.3, the same
  // for both fluids, so a vertex's row is of one class), the fluids' pairs across the sheet a
  // third (conservative), vertex-vertex pairs a fourth (k = 1, short). Rows away from the sheet
  // are of one class, rows beside it mixed. Every species' pairs mix weight kinds, so where the
  // gathering loop goes pair by pair, a row of one class is batched. Noise on.
  hemo::Params p = cubeOnTwoThreads(9, 0.005);
  Simulation sim(p);
  const int a = sim.addSpecies("a", 1), b = sim.addSpecies("b", 1), m = sim.addSpecies("m", 1);
  const DpdCoefficients solvent = DpdCoefficients::make(4, 30, 0.0945, 1.5, 0.25);
  sim.dpd().set(a, a, solvent);
  sim.dpd().set(b, b, solvent);
  sim.dpd().set(a, b, DpdCoefficients::make(4, 0, 0.0945, 1.5, 0.25));
  const DpdCoefficients coupling = DpdCoefficients::make(0, 12, 0.0945, 1.0, 0.3);
  sim.dpd().set(a, m, coupling);
  sim.dpd().set(b, m, coupling);
  sim.dpd().set(m, m, DpdCoefficients::make(10, 5, 0.0945, 0.2, 1));
  hemo::forces::DpdForce& dpd = sim.dpd();  // (sim.dpd() marks the list stale: taken once)
  TestNumbers uniform{7};
  auto add = [&](int species, int count, double xFrom, double xTo) {
    std::vector<double> x, v;
    for (int n = 0; n < count; ++n) {
      x.insert(x.end(), {xFrom + (xTo - xFrom) * uniform(), 9 * uniform(), 9 * uniform()});
      v.insert(v.end(), {2 * uniform() - 1, 2 * uniform() - 1, 2 * uniform() - 1});
    }
    sim.addParticles(species, x, v);
  };
  add(a, 3 * 4 * 81, 0, 4);  // density 3
  add(b, 3 * 4 * 81, 4.5, 8.5);
  add(m, 60, 4.05, 4.45);
  sim.prepare();
  auto& q = sim.particles();
  const uint64_t key = hemo::stepKey(3, 11);
  auto forces = [&](bool classes, double& energy, double& virial) {
    dpd.useRowClasses(classes);
    std::fill(q.force.begin(), q.force.end(), 0.0);
    hemo::forces::ForceContext ctx{sim.box(), q, sim.neighborList(), key, sim.dt(), 2};
    dpd.compute(ctx);
    energy = ctx.energy;
    virial = ctx.virial;
    return q.force;
  };
  // the classes, per species: rows of one class and mixed ones
  auto count = [&](std::vector<long>& own, std::vector<long>& mixed) {
    const auto& classes = dpd.rowClasses();
    REQUIRE(classes.partner.size() == q.size());
    own.assign(3, 0);
    mixed.assign(3, 0);
    for (size_t i = 0; i < q.size(); ++i)
      (classes.partner[i] == classes.kMixed ? mixed : own)[q.species[i]] += 1;
  };
  // with the classes and without, to the bit; both against the brute-force sum
  auto compare = [&]() {
    double energy, virial, energyGathered, virialGathered;
    const std::vector<double> classed = forces(true, energy, virial);
    std::vector<long> own, mixed;
    count(own, mixed);
    const std::vector<double> gathered = forces(false, energyGathered, virialGathered);
    long differ = 0;
    for (size_t k = 0; k < classed.size(); ++k) differ += classed[k] != gathered[k];
    CHECK(differ == 0);
    CHECK(virial == virialGathered);
    CHECK(energy == within(energyGathered, 1e-13));
    const BruteForceDpd expected = bruteForceDpd(q, dpd, 9, key, sim.dt());
    CHECK(wrongComponents(classed, expected.force, 1e-11) == 0);
    CHECK(energy == within(expected.energy, 1e-12));
    CHECK(virial == within(expected.virial, 1e-12));
  };

  // vertices and the fluids away from the sheet of one class; the fluids beside it (and across
  // the periodic boundary in x, where a meets b) mixed, and the vertices with a vertex partner
  compare();
  std::vector<long> own, mixed;
  count(own, mixed);
  CHECK(own[m] > 10);
  CHECK(mixed[m] > 5);
  CHECK(own[a] > 300);
  CHECK(own[b] > 300);
  CHECK(mixed[a] > 100);
  CHECK(mixed[b] > 100);
  for (size_t i = 0; i < q.size(); ++i)
    if (q.species[i] == m && dpd.rowClasses().partner[i] != dpd.rowClasses().kMixed)
      CHECK(dpd.get(m, dpd.rowClasses().partner[i]).k == coupling.k);

  // the particles moved (b's layer by 0.7 along y, beyond the skin): the list and the classes
  // are made again
  const std::vector<uint8_t> before = dpd.rowClasses().partner;
  for (size_t i = 0; i < q.size(); ++i)
    if (q.species[i] == b) q.pos[3 * i + 1] += 0.7;
  sim.invalidate();
  sim.prepare();
  compare();
  CHECK(dpd.rowClasses().partner != before);
  count(own, mixed);

  // b-vertex pairs differ from a-vertex ones now (the same list, a new table): a vertex with
  // partners of both is mixed
  dpd.set(b, m, DpdCoefficients::make(0, 15, 0.0945, 1.0, 0.3));
  compare();
  std::vector<long> ownAfter, mixedAfter;
  count(ownAfter, mixedAfter);
  CHECK(mixedAfter[m] > mixed[m] + 5);
}
