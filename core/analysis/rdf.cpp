#include "core/analysis/rdf.hpp"

#include <algorithm>
#include <cmath>

#include "core/base/error.hpp"
#include "core/system/simulation.hpp"

namespace hemo::analysis {

Rdf radialDistribution(const system::Simulation& sim, int sa, int sb, double rMax, int bins) {
  const system::Box& box = sim.box();
  if (bins < 1) fail("rdf: bins must be a positive integer, got ", bins);
  if (!(rMax > 0)) fail("rdf: rmax must be positive, got ", rMax);
  for (int a = 0; a < 3; ++a)
    if (box.periodic(a) && rMax > 0.5 * box.length(a))
      fail("rdf: rmax ", rMax, " exceeds half the box length ", box.length(a), " along ", "xyz"[a]);
  if (sa < -1 || sa >= sim.speciesCount() || sb < -1 || sb >= sim.speciesCount())
    fail("rdf: no such species");
  std::vector<double> xa = sim.positions(sa), xb = sim.positions(sb);
  std::vector<uint32_t> ida = sim.ids(sa), idb = sim.ids(sb);
  const size_t na = ida.size(), nb = idb.size();

  // bin the b particles in cells of at least rMax
  int cells[3];
  for (int a = 0; a < 3; ++a) cells[a] = std::max(1, int(box.length(a) / rMax));
  auto cellOf = [&](const double* x) {
    int c[3];
    for (int a = 0; a < 3; ++a)
      c[a] = std::clamp(int(x[a] / box.length(a) * cells[a]), 0, cells[a] - 1);
    return (size_t(c[2]) * cells[1] + c[1]) * cells[0] + c[0];
  };
  const size_t cellCount = size_t(cells[0]) * cells[1] * cells[2];
  std::vector<uint32_t> start(cellCount + 1, 0), sorted(nb);
  for (size_t j = 0; j < nb; ++j) ++start[cellOf(&xb[3 * j]) + 1];
  for (size_t c = 0; c < cellCount; ++c) start[c + 1] += start[c];
  {
    std::vector<uint32_t> fill(start.begin(), start.end() - 1);
    for (size_t j = 0; j < nb; ++j) sorted[fill[cellOf(&xb[3 * j])]++] = uint32_t(j);
  }

  std::vector<double> count(bins, 0);
  const double binWidth = rMax / bins, r2Max = rMax * rMax;
  for (size_t i = 0; i < na; ++i) {
    const double* xi = &xa[3 * i];
    int c[3];
    for (int a = 0; a < 3; ++a)
      c[a] = std::clamp(int(xi[a] / box.length(a) * cells[a]), 0, cells[a] - 1);
    // distinct neighbour cells along each axis
    std::vector<int> off[3];
    for (int a = 0; a < 3; ++a) {
      if (cells[a] == 1) off[a] = {0};
      else if (cells[a] == 2 && box.periodic(a)) off[a] = {0, 1};
      else off[a] = {-1, 0, 1};
    }
    for (int dz : off[2])
      for (int dy : off[1])
        for (int dx : off[0]) {
          int q[3] = {c[0] + dx, c[1] + dy, c[2] + dz};
          bool skip = false;
          for (int a = 0; a < 3; ++a)
            if (q[a] < 0 || q[a] >= cells[a]) {
              if (!box.periodic(a)) skip = true;
              q[a] = (q[a] + cells[a]) % cells[a];
            }
          if (skip) continue;
          size_t cell = (size_t(q[2]) * cells[1] + q[1]) * cells[0] + q[0];
          for (uint32_t k = start[cell]; k < start[cell + 1]; ++k) {
            const uint32_t j = sorted[k];
            if (idb[j] == ida[i]) continue;
            double r2 = 0;
            for (int a = 0; a < 3; ++a) {
              double d = box.minimumImage(a, xb[3 * j + a] - xi[a]);
              r2 += d * d;
            }
            if (r2 < r2Max) {
              int bin = std::min(bins - 1, int(std::sqrt(r2) / binWidth));
              count[bin] += 1;
            }
          }
        }
  }
  Rdf out;
  const double rhoB = nb / box.volume();
  for (int b = 0; b < bins; ++b) {
    double r0 = b * binWidth, r1 = r0 + binWidth;
    double shell = 4.0 / 3.0 * M_PI * (r1 * r1 * r1 - r0 * r0 * r0);
    out.r.push_back(r0 + 0.5 * binWidth);
    out.g.push_back(na && nb ? count[b] / (na * rhoB * shell) : 0.0);
  }
  return out;
}

}  // namespace hemo::analysis
