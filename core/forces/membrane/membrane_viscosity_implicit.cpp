#include "core/forces/membrane/membrane_viscosity_implicit.hpp"

#include <algorithm>
#include <cmath>

#include "core/base/rng.hpp"
#include "core/forces/membrane/membrane_viscosity_sweep.hpp"
#include "core/system/simulation.hpp"

namespace hemo::forces {

namespace {
constexpr uint64_t kImplicitStream = 0x5a4d12;  // apart from the sweep's and the forces' noise

// A thread's arrays for one cell at a time, sized once: the cell's positions and half-step
// velocities (and predicted ones) in the mesh's order, the edges' Gaussian numbers and unit
// vectors, the inverses of the system's 3x3 diagonal blocks (six numbers each: xx, yy, zz, xy,
// xz, yz) and the conjugate-gradient vectors.
struct CellScratch {
  std::vector<uint32_t> index;
  std::vector<double> xl, vl, pl, g0, g1, g2, normal, rhs, inverseBlock, change, r, z, p, q;
  CellScratch(uint32_t nv, size_t ne, bool predicted)
      : index(nv),
        xl(3 * size_t(nv)),
        vl(3 * size_t(nv)),
        pl(predicted ? 3 * size_t(nv) : 0),
        g0(ne),
        g1(ne),
        g2(ne),
        normal(3 * ne),
        rhs(3 * size_t(nv)),
        inverseBlock(6 * size_t(nv)),
        change(3 * size_t(nv)),
        r(3 * size_t(nv)),
        z(3 * size_t(nv)),
        p(3 * size_t(nv)),
        q(3 * size_t(nv)) {}
};

// The inverse of the symmetric 3x3 matrix b (xx, yy, zz, xy, xz, yz) into out, by its adjugate.
void invertSymmetric3(const double* b, double* out) {
  const double xx = b[0], yy = b[1], zz = b[2], xy = b[3], xz = b[4], yz = b[5];
  const double cxx = yy * zz - yz * yz, cyy = xx * zz - xz * xz, czz = xx * yy - xy * xy;
  const double cxy = xz * yz - xy * zz, cxz = xy * yz - xz * yy, cyz = xy * xz - xx * yz;
  const double inverseDeterminant = 1 / (xx * cxx + xy * cxy + xz * cxz);
  out[0] = cxx * inverseDeterminant;
  out[1] = cyy * inverseDeterminant;
  out[2] = czz * inverseDeterminant;
  out[3] = cxy * inverseDeterminant;
  out[4] = cxz * inverseDeterminant;
  out[5] = cyz * inverseDeterminant;
}

// z = the block-diagonal preconditioner applied to r; returns r . z
double precondition(const std::vector<double>& inverseBlock, const std::vector<double>& r,
                    std::vector<double>& z, uint32_t nv) {
  double rz = 0;
  for (uint32_t i = 0; i < nv; ++i) {
    const double* c = &inverseBlock[6 * size_t(i)];
    const double* ri = &r[3 * size_t(i)];
    double* zi = &z[3 * size_t(i)];
    zi[0] = c[0] * ri[0] + c[3] * ri[1] + c[4] * ri[2];
    zi[1] = c[3] * ri[0] + c[1] * ri[1] + c[5] * ri[2];
    zi[2] = c[4] * ri[0] + c[5] * ri[1] + c[2] * ri[2];
    rz += ri[0] * zi[0] + ri[1] * zi[1] + ri[2] * zi[2];
  }
  return rz;
}

// One cell's solve (the header) on the cell's copies in `s`: its velocities (and predicted ones,
// with `predicted`) and positions change by the solve.
void relaxCellImplicit(const std::vector<mesh::Edge>& edges, uint32_t nv, CellScratch& s,
                       bool predicted, double gammaT, double gammaC, double kBT, double mass,
                       double dt, const double* L, const double* inverseL) {
  const size_t n3 = 3 * size_t(nv), ne = edges.size();
  std::vector<double>&xl = s.xl, &vl = s.vl, &normal = s.normal, &rhs = s.rhs,
  &inverseBlock = s.inverseBlock, &change = s.change, &r = s.r, &z = s.z, &p = s.p, &q = s.q;
  const double *g0 = s.g0.data(), *g1 = s.g1.data(), *g2 = s.g2.data();
  const double h = 0.5 * dt;
  // the edges' unit vectors, and the diagonal blocks of m + dt/2 Gamma: m 1 plus, for each edge
  // at the vertex, dt/2 (gammaT 1 + gammaC e e^T) (kept in `inverseBlock` until inverted)
  std::fill(normal.begin(), normal.end(), 0.0);
  std::fill(inverseBlock.begin(), inverseBlock.end(), 0.0);
  for (uint32_t i = 0; i < nv; ++i)
    for (int k = 0; k < 3; ++k) inverseBlock[6 * size_t(i) + k] = mass;
  for (size_t e = 0; e < ne; ++e) {
    const size_t a = 3 * size_t(edges[e].a), b = 3 * size_t(edges[e].b);
    double d[3];
    for (int k = 0; k < 3; ++k) {
      d[k] = xl[a + k] - xl[b + k];
      d[k] -= L[k] * std::rint(d[k] * inverseL[k]);
    }
    const double length2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
    double n[3] = {0, 0, 0};
    if (length2 > 0) {  // coincident vertices: the edge has no direction, the isotropic part only
      const double inverse = 1 / std::sqrt(length2);
      for (int k = 0; k < 3; ++k) n[k] = normal[3 * e + k] = d[k] * inverse;
    }
    const double hT = h * gammaT, hC = h * gammaC;
    const double block[6] = {hT + hC * n[0] * n[0], hT + hC * n[1] * n[1], hT + hC * n[2] * n[2],
                             hC * n[0] * n[1],      hC * n[0] * n[2],      hC * n[1] * n[2]};
    for (int k = 0; k < 6; ++k) {
      inverseBlock[2 * a + k] += block[k];  // 6 * vertex = 2 * (3 * vertex)
      inverseBlock[2 * b + k] += block[k];
    }
  }
  for (uint32_t i = 0; i < nv; ++i) {
    double block[6];
    std::copy_n(&inverseBlock[6 * size_t(i)], 6, block);
    invertSymmetric3(block, &inverseBlock[6 * size_t(i)]);
  }
  // Gamma u, added to out times `scale`; returns u . Gamma u
  auto friction = [&](const std::vector<double>& u, double scale, std::vector<double>& out) {
    double energy = 0;
    for (size_t e = 0; e < ne; ++e) {
      const double* n = &normal[3 * e];
      const size_t a = 3 * size_t(edges[e].a), b = 3 * size_t(edges[e].b);
      const double d[3] = {u[a] - u[b], u[a + 1] - u[b + 1], u[a + 2] - u[b + 2]};
      const double along = d[0] * n[0] + d[1] * n[1] + d[2] * n[2];
      energy += gammaT * (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]) + gammaC * along * along;
      for (int k = 0; k < 3; ++k) {
        const double t = scale * (gammaT * d[k] + gammaC * along * n[k]);
        out[a + k] += t;
        out[b + k] -= t;
      }
    }
    return energy;
  };
  // the right-hand side for the change: -dt Gamma v* + beta
  std::fill(rhs.begin(), rhs.end(), 0.0);
  friction(vl, -dt, rhs);
  const double noise = std::sqrt(2 * kBT * dt);
  const double rootT = std::sqrt(gammaT), rootAlong = std::sqrt(gammaT + gammaC);
  for (size_t e = 0; e < ne; ++e) {
    const double* n = &normal[3 * e];
    const double g[3] = {g0[e], g1[e], g2[e]};
    const double gAlong = g[0] * n[0] + g[1] * n[1] + g[2] * n[2];
    const size_t a = 3 * size_t(edges[e].a), b = 3 * size_t(edges[e].b);
    for (int k = 0; k < 3; ++k) {
      // (gammaT 1 + gammaC n n^T)^(1/2) g: sqrt(gammaT) across the edge, sqrt(gammaT + gammaC)
      // along it (an edge without a direction gets the isotropic part only)
      const double t = noise * (rootT * (g[k] - gAlong * n[k]) + rootAlong * gAlong * n[k]);
      rhs[a + k] += t;
      rhs[b + k] -= t;
    }
  }
  // preconditioned conjugate gradients for (m + dt/2 Gamma) change = rhs, from 0, with each
  // vertex's 3x3 diagonal block inverted as the preconditioner, to a residual of 1e-5 of the
  // right-hand side: a red cell's rotational friction and its temperature come out as with 1e-7
  // (to 5e-4 and to the four digits measured) in 13 iterations instead of 19 (docs/cells.md)
  std::fill(change.begin(), change.end(), 0.0);
  r = rhs;
  double rhsNorm2 = 0;
  for (double v : rhs) rhsNorm2 += v * v;
  const double stop2 = 1e-10 * rhsNorm2;
  double rz = precondition(inverseBlock, r, z, nv);
  p = z;
  int iterations = 0;
  const int most = 10 * int(n3) + 100;
  for (double r2 = rhsNorm2; r2 > stop2 && iterations < most; ++iterations) {
    for (size_t i = 0; i < n3; ++i) q[i] = mass * p[i];
    // p . (m + dt/2 Gamma) p, from the edges as the product is formed
    double pq = h * friction(p, h, q);
    for (size_t i = 0; i < n3; ++i) pq += mass * p[i] * p[i];
    if (!(pq > 0)) break;
    const double alpha = rz / pq;
    r2 = 0;
    for (size_t i = 0; i < n3; ++i) {
      change[i] += alpha * p[i];
      r[i] -= alpha * q[i];
      r2 += r[i] * r[i];
    }
    const double rzNext = precondition(inverseBlock, r, z, nv);
    const double beta = rzNext / rz;
    rz = rzNext;
    for (size_t i = 0; i < n3; ++i) p[i] = z[i] + beta * p[i];
  }
  // the change conserves the cell's momentum exactly in the exact solution: the solve's
  // remainder is removed
  double mean[3] = {0, 0, 0};
  for (uint32_t i = 0; i < nv; ++i)
    for (int k = 0; k < 3; ++k) mean[k] += change[3 * size_t(i) + k] / nv;
  for (uint32_t i = 0; i < nv; ++i)
    for (int k = 0; k < 3; ++k) {
      const double c = change[3 * size_t(i) + k] - mean[k];
      vl[3 * size_t(i) + k] += c;
      if (predicted) s.pl[3 * size_t(i) + k] += c;
      xl[3 * size_t(i) + k] += h * c;
    }
}

}  // namespace

MembraneViscosityImplicit::MembraneViscosityImplicit(
    std::shared_ptr<const cells::MembranePopulation> population, double gammaT, double gammaC,
    double kBT)
    : population_(std::move(population)), gammaT_(gammaT), gammaC_(gammaC), kBT_(kBT) {
  MembraneViscositySweep::checkParameters(gammaT, gammaC, kBT);
  if (population_)
    for (const auto& e : population_->mesh().edges()) {
      edgeA_.push_back(static_cast<uint32_t>(e.a));
      edgeB_.push_back(static_cast<uint32_t>(e.b));
    }
}

void MembraneViscosityImplicit::afterDrift(system::Simulation& sim, Drift& drift) {
  MembraneViscositySweep::checkVertices(sim, *population_, "implicit");
  const system::Species& species = sim.species(population_->species());
  system::Particles& p = sim.particles();
  const int cells = population_->cellCount();
  const uint32_t nv = static_cast<uint32_t>(population_->verticesPerCell());
  double* v = drift.velocityHalf;
  double* predicted = drift.velocityPredicted;
  double* x = p.pos.data();
  const auto& edges = population_->mesh().edges();
  const double dt = sim.dt();
  const uint64_t key = stepKey(sim.seed(), static_cast<uint64_t>(sim.step() + 1), kImplicitStream);
  const system::Box& box = sim.box();
  const double L[3] = {box.length(0), box.length(1), box.length(2)};
  const double inverseL[3] = {box.inversePeriod(0), box.inversePeriod(1), box.inversePeriod(2)};
  const size_t ne = edges.size();
#pragma omp parallel num_threads(sim.threads())
  {
    CellScratch s(nv, ne, predicted != nullptr);
#pragma omp for schedule(dynamic, 1)
    for (int cell = 0; cell < cells; ++cell) {
      const uint32_t first = population_->firstId(cell);
      MembraneViscositySweep::gatherCell(p, first, nv, v, predicted, s.index.data(), s.xl.data(),
                                         s.vl.data(), s.pl.data());
      MembraneViscositySweep::edgeNoise(key, first, edgeA_, edgeB_, s.g0.data(), s.g1.data(),
                                        s.g2.data());
      relaxCellImplicit(edges, nv, s, predicted != nullptr, gammaT_, gammaC_, kBT_, species.mass,
                        dt, L, inverseL);
      MembraneViscositySweep::scatterCell(s.index.data(), nv, s.xl.data(), s.vl.data(), s.pl.data(),
                                          x, v, predicted);
    }
  }
  // every vertex moved (the neighbour list's check after the boundaries looks at them)
  for (int cell = 0; cell < cells; ++cell) {
    const uint32_t first = population_->firstId(cell);
    for (uint32_t k = 0; k < nv; ++k) drift.moved.push_back(p.indexOfId[first + k]);
  }
}

}  // namespace hemo::forces
