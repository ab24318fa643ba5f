#include "core/cells/membrane_population.hpp"

#include <algorithm>
#include <cmath>
#include <exception>

#include "core/base/error.hpp"
#include "core/parallel/communicator.hpp"
#include "core/system/box.hpp"
#include "core/system/particles.hpp"

namespace hemo::cells {

void dihedralCosSinFromGeometry(const Vec3& c, const Vec3& a, const Vec3& b, const Vec3& d,
                                const Vec3& nLeft, const Vec3& nRight, double inverseA,
                                double inverseB, const Vec3& G, double g, double inverseG,
                                double& cosTheta, double& sinTheta, Vec3* gradient) {
  // torsion angle phi of the chain c-a-b-d (Blondel & Karplus); theta = phi - pi (flat: phi = pi)
  // with A = F x G = nLeft, B = H x G = -nRight and G = a - b
  const Vec3 F = c - a, H = d - b;
  const Vec3& A = nLeft;
  const Vec3 B = -nRight;
  const double inverseAB = inverseA * inverseB, inverseA2 = inverseA * inverseA, inverseB2 = inverseB * inverseB;
  cosTheta = -A.dot(B) * inverseAB;
  sinTheta = -B.cross(A).dot(G) * inverseG * inverseAB;
  if (gradient) {
    const Vec3 dp1 = -(g * inverseA2) * A;
    const Vec3 dp4 = (g * inverseB2) * B;
    const double fg = F.dot(G) * inverseA2 * inverseG, hg = H.dot(G) * inverseB2 * inverseG;
    gradient[0] = dp1;  // d theta = d phi
    gradient[1] = -dp1 + fg * A - hg * B;
    gradient[2] = -dp4 - fg * A + hg * B;
    gradient[3] = dp4;
  }
}

void dihedralCosSinFromNormals(const Vec3& c, const Vec3& a, const Vec3& b, const Vec3& d,
                               const Vec3& nLeft, const Vec3& nRight, double& cosTheta,
                               double& sinTheta, Vec3* gradient) {
  const Vec3 G = a - b;
  const double g = G.norm();
  dihedralCosSinFromGeometry(c, a, b, d, nLeft, nRight, 1 / nLeft.norm(), 1 / nRight.norm(), G, g, 1 / g, cosTheta,
                             sinTheta, gradient);
}

void dihedralCosSin(const Vec3& c, const Vec3& a, const Vec3& b, const Vec3& d, double& cosTheta,
                    double& sinTheta, Vec3* gradient) {
  dihedralCosSinFromNormals(c, a, b, d, (b - a).cross(c - a), (a - b).cross(d - b), cosTheta,
                            sinTheta, gradient);
}

double dihedralAngle(const Vec3& c, const Vec3& a, const Vec3& b, const Vec3& d, Vec3* gradient) {
  double cosTheta, sinTheta;
  dihedralCosSin(c, a, b, d, cosTheta, sinTheta, gradient);
  return std::atan2(sinTheta, cosTheta);
}

MembranePopulation::MembranePopulation(std::string name, mesh::TriangleMesh reference, int species)
    : name_(std::move(name)), mesh_(std::move(reference)), species_(species) {
  const auto& x = mesh_.vertices();
  for (const auto& e : mesh_.edges()) {
    edgeLength0_.push_back((x[e.a] - x[e.b]).norm());
    dihedral0_.push_back(dihedralAngle(x[e.oppositeLeft], x[e.a], x[e.b], x[e.oppositeRight], nullptr));
  }
  for (const auto& t : mesh_.triangles()) triangleArea0_.push_back(mesh::triangleArea(x[t[0]], x[t[1]], x[t[2]]));
  area0_ = mesh_.area();
  volume0_ = mesh_.volume();
}

void MembranePopulation::setTargets(double area, double volume) {
  if (!(area > 0) || !(volume > 0)) fail("membrane targets: area and volume must be positive");
  // local areas scale with the global target, so the two constraints agree
  for (double& a : triangleArea0_) a *= area / area0_;
  area0_ = area;
  volume0_ = volume;
}

void MembranePopulation::gather(int cell, const system::Box& box, const system::Particles& p,
                                std::vector<Vec3>& x, std::vector<Vec3>* v,
                                std::vector<uint32_t>& indices) const {
  const int nv = verticesPerCell();
  x.resize(nv);
  indices.resize(nv);
  if (v) v->resize(nv);
  const uint32_t first = firstId_[cell];
  Vec3 origin;
  for (int k = 0; k < nv; ++k) {
    const uint32_t id = first + k;
    if (id >= p.indexOfId.size() || p.indexOfId[id] == UINT32_MAX)
      fail("membrane '", name_, "': vertex ", k, " of cell ", cell, " (particle ", id, ") is missing");
    const uint32_t i = p.indexOfId[id];
    indices[k] = i;
    Vec3 xi(p.pos[3 * i], p.pos[3 * i + 1], p.pos[3 * i + 2]);
    if (k == 0) {
      origin = xi;
      x[0] = xi;
    } else {
      for (int a = 0; a < 3; ++a) xi[a] = origin[a] + box.minimumImage(a, xi[a] - origin[a]);
      x[k] = xi;
    }
    if (v) (*v)[k] = Vec3(p.vel[3 * i], p.vel[3 * i + 1], p.vel[3 * i + 2]);
  }
}

const MembranePopulation::Gathered& MembranePopulation::gatherAll(uint64_t evaluation,
                                                                  const system::Box& box,
                                                                  const system::Particles& p,
                                                                  int threads) const {
  if (evaluation != 0 && evaluation == gatheredAt_) return gathered_;
  const int nv = verticesPerCell(), cells = cellCount();
  gathered_.x.resize(size_t(nv) * cells);
  gathered_.v.resize(size_t(nv) * cells);
  gathered_.index.resize(size_t(nv) * cells);
  gathered_.owned.clear();
  if (!p.ghost.empty()) {
    gathered_.owned.resize(cells);
    for (int c = 0; c < cells; ++c) gathered_.owned[c] = ownsCell(c, p);
  }
  // a missing vertex is an error; it must not leave the OpenMP region (that would end the
  // process): the first is kept and thrown after it
  std::exception_ptr failure;
#pragma omp parallel num_threads(threads)
  {
    std::vector<Vec3> x, v;
    std::vector<uint32_t> index;
#pragma omp for schedule(static)
    for (int c = 0; c < cells; ++c) {
      if (!gathered_.owned.empty() && !gathered_.owned[c]) continue;
      try {
        gather(c, box, p, x, &v, index);
      } catch (...) {
#pragma omp critical(gather_failure)
        if (!failure) failure = std::current_exception();
        continue;
      }
      std::copy(x.begin(), x.end(), gathered_.x.begin() + size_t(c) * nv);
      std::copy(v.begin(), v.end(), gathered_.v.begin() + size_t(c) * nv);
      std::copy(index.begin(), index.end(), gathered_.index.begin() + size_t(c) * nv);
    }
  }
  if (failure) std::rethrow_exception(failure);
  gatheredAt_ = evaluation;
  return gathered_;
}

bool MembranePopulation::ownsCell(int cell, const system::Particles& p) const {
  if (p.ghost.empty()) return true;
  const uint32_t id = firstId_.at(cell);
  return id < p.indexOfId.size() && p.indexOfId[id] != UINT32_MAX && !p.ghost[p.indexOfId[id]];
}

std::vector<std::vector<Vec3>> MembranePopulation::gatherWhole(
    const system::Box& box, const system::Particles& p, bool decomposed,
    const std::vector<int>& cells) const {
  std::vector<int> chosen = cells;
  if (chosen.empty())
    for (int c = 0; c < cellCount(); ++c) chosen.push_back(c);
  const int nv = verticesPerCell();
  std::vector<std::vector<Vec3>> out(chosen.size());
  std::vector<uint32_t> index;
  if (!decomposed) {
    for (size_t k = 0; k < chosen.size(); ++k) gather(chosen[k], box, p, out[k], nullptr, index);
    return out;
  }
  // over several ranks: each rank's own vertices of the chosen cells as (k, vertex, x, y, z)
  std::vector<double> mine;
  for (size_t k = 0; k < chosen.size(); ++k)
    for (int v = 0; v < nv; ++v) {
      const uint32_t id = firstId_.at(chosen[k]) + uint32_t(v);
      if (id >= p.indexOfId.size() || p.indexOfId[id] == UINT32_MAX) continue;
      const uint32_t i = p.indexOfId[id];
      if (!p.ghost.empty() && p.ghost[i]) continue;
      mine.insert(mine.end(),
                  {double(k), double(v), p.pos[3 * i], p.pos[3 * i + 1], p.pos[3 * i + 2]});
    }
  const std::vector<double> all = parallel::gatherAll(mine);
  std::vector<std::vector<uint8_t>> found(chosen.size(), std::vector<uint8_t>(nv, 0));
  for (auto& x : out) x.resize(nv);
  for (size_t q = 0; q + 4 < all.size(); q += 5) {
    const size_t k = size_t(all[q]);
    const int v = int(all[q + 1]);
    out[k][v] = Vec3(all[q + 2], all[q + 3], all[q + 4]);
    found[k][v] = 1;
  }
  for (size_t k = 0; k < chosen.size(); ++k) {
    for (int v = 0; v < nv; ++v)
      if (!found[k][v])
        fail("membrane '", name_, "': vertex ", v, " of cell ", chosen[k], " (particle ",
             firstId_[chosen[k]] + uint32_t(v), ") is missing");
    // unwrapped around vertex 0, as gather does
    for (int v = 1; v < nv; ++v)
      for (int a = 0; a < 3; ++a)
        out[k][v][a] = out[k][0][a] + box.minimumImage(a, out[k][v][a] - out[k][0][a]);
  }
  return out;
}

}  // namespace hemo::cells
