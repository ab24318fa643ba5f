#include "core/system/domain.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>

#include "core/base/error.hpp"
#include "core/parallel/communicator.hpp"

namespace hemo::system {

namespace {
// One particle as it travels between ranks.
struct Record {
  double pos[3], vel[3], velHalf[3], force[3];
  int32_t image[3];
  int32_t body;
  uint32_t id;
  uint8_t species;
};

void append(std::vector<uint8_t>& out, const void* data, size_t bytes) {
  const auto* b = static_cast<const uint8_t*>(data);
  out.insert(out.end(), b, b + bytes);
}

Record recordOf(const Particles& p, size_t i, bool half) {
  Record r{};
  for (int a = 0; a < 3; ++a) {
    r.pos[a] = p.pos[3 * i + a];
    r.vel[a] = p.vel[3 * i + a];
    r.velHalf[a] = half ? p.velHalf[3 * i + a] : 0;
    r.force[a] = p.force[3 * i + a];
    r.image[a] = p.image[3 * i + a];
  }
  r.body = p.body[i];
  r.id = p.id[i];
  r.species = p.species[i];
  return r;
}

void store(Particles& p, size_t k, const Record& r, bool half, uint8_t ghost) {
  for (int a = 0; a < 3; ++a) {
    p.pos[3 * k + a] = r.pos[a];
    p.vel[3 * k + a] = r.vel[a];
    if (half) p.velHalf[3 * k + a] = r.velHalf[a];
    p.force[3 * k + a] = ghost ? 0 : r.force[a];
    p.image[3 * k + a] = r.image[a];
  }
  p.body[k] = r.body;
  p.id[k] = r.id;
  p.species[k] = r.species;
  p.ghost[k] = ghost;
}

// Appends the records of `bytes` to the particles, as ghosts or as their own.
void appendRecords(Particles& p, const std::vector<uint8_t>& bytes, bool half, uint8_t ghost) {
  const size_t count = bytes.size() / sizeof(Record), first = p.size();
  p.resize(first + count);
  if (half) p.velHalf.resize(3 * (first + count));
  p.ghost.resize(first + count);
  for (size_t q = 0; q < count; ++q) {
    Record r;
    std::memcpy(&r, bytes.data() + q * sizeof(Record), sizeof(Record));
    store(p, first + q, r, half, ghost);
  }
}
}  // namespace

Domain::Domain(const Box& box, std::array<int, 3> grid)
    : ranks_(parallel::size()), rank_(parallel::rank()), grid_(grid) {
  if (grid[0] < 1 || grid[1] < 1 || grid[2] < 1 || grid[0] * grid[1] * grid[2] != ranks_)
    fail("domain: a grid of ", grid[0], " x ", grid[1], " x ", grid[2], " boxes for ", ranks_,
         " ranks: the product must be the number of ranks");
  coords_ = {rank_ / (grid[1] * grid[2]), (rank_ / grid[2]) % grid[1], rank_ % grid[2]};
  for (int a = 0; a < 3; ++a) {
    periodic_[a] = box.periodic(a);
    length_[a] = box.length(a);
    width_[a] = length_[a] / grid_[a];
    lower_[a] = coords_[a] * width_[a];
    upper_[a] = coords_[a] == grid_[a] - 1 ? length_[a] : (coords_[a] + 1) * width_[a];
  }
  sentIds_.assign(ranks_, {});
  ghostFrom_.assign(ranks_ + 1, 0);
}

std::shared_ptr<Domain> Domain::fromKeys(const Box& box, Params& p) {
  const std::string decompose = p.string("decompose", "auto");
  int axis = -1;
  if (decompose != "auto" && decompose != "none") {
    if (decompose != "x" && decompose != "y" && decompose != "z")
      fail("Simulation: decompose must be \"auto\", \"x\", \"y\", \"z\" or \"none\", got \"",
           decompose, "\"");
    axis = decompose[0] - 'x';
  }
  std::array<int, 3> grid{0, 0, 0};
  if (p.has("grid")) {
    const std::vector<double> g = p.numbers("grid", 3);
    for (int a = 0; a < 3; ++a) {
      if (!(g[a] >= 1) || g[a] != std::floor(g[a]) || g[a] > 1e6)
        fail("Simulation: grid must be 3 whole numbers of ranks per axis, >= 1, got ", g[a]);
      grid[a] = static_cast<int>(g[a]);
    }
    if (axis >= 0)
      fail("Simulation: give either decompose = \"", decompose, "\" or grid, not both");
  }
  if (!parallel::decomposed() || decompose == "none") return nullptr;
  if (grid[0] == 0) grid = chooseGrid(box, parallel::size(), axis);
  return std::make_shared<Domain>(box, grid);
}

std::array<int, 3> Domain::chooseGrid(const Box& box, int ranks, int axis) {
  if (axis >= 0) {
    std::array<int, 3> g{1, 1, 1};
    g[axis] = ranks;
    return g;
  }
  // the cut faces of one rank's box: the ghosts it holds grow with their area
  std::array<int, 3> best{1, 1, 1};
  double bestArea = -1;
  int bestCuts = 4;
  for (int px = 1; px <= ranks; ++px) {
    if (ranks % px) continue;
    for (int py = 1; py <= ranks / px; ++py) {
      if ((ranks / px) % py) continue;
      const std::array<int, 3> g{px, py, ranks / px / py};
      double area = 0;
      int cuts = 0;
      for (int a = 0; a < 3; ++a) {
        if (g[a] == 1) continue;
        const int b = (a + 1) % 3, c = (a + 2) % 3;
        area += 2 * (box.length(b) / g[b]) * (box.length(c) / g[c]);
        ++cuts;
      }
      // the smallest area; then the fewest cut axes (fewer neighbours); then the longest axis cut
      const bool better =
          bestArea < 0 || area < bestArea * (1 - 1e-9) ||
          (area <= bestArea * (1 + 1e-9) &&
           (cuts < bestCuts || (cuts == bestCuts && cuts == 1 &&
                                box.length(g[0] > 1   ? 0
                                           : g[1] > 1 ? 1
                                                      : 2) > box.length(best[0] > 1   ? 0
                                                                        : best[1] > 1 ? 1
                                                                                      : 2))));
      if (better) {
        best = g;
        bestArea = area;
        bestCuts = cuts;
      }
    }
  }
  return best;
}

int Domain::cellAlong(int a, double x) const {
  const double c = std::floor(x / width_[a]);
  if (!(c > 0)) return 0;
  return c >= grid_[a] - 1 ? grid_[a] - 1 : static_cast<int>(c);
}

int Domain::ownerOf(const Box& box, const double* position) const {
  std::array<int, 3> c;
  for (int a = 0; a < 3; ++a) {
    double x = position[a];
    int image = 0;
    box.wrap(a, x, image);
    c[a] = cellAlong(a, x);
  }
  return rankAt(c);
}

void Domain::redistribute(const Box& box, Particles& p, double reach, bool half, int threads,
                          size_t bodies) {
  for (int a = 0; a < 3; ++a)
    if (grid_[a] > 1 && width_[a] < reach)
      fail("domain: ", grid_[a], " ranks along ", "xyz"[a], " cut the box's length ", length_[a],
           " into boxes ", width_[a], " wide, shorter than the pair reach (cutoff + skin) ", reach,
           ": use at most ", std::max(1, static_cast<int>(std::floor(length_[a] / reach))),
           " ranks along ", "xyz"[a], " for this box");
  // 1. the ghosts go; every particle is wrapped into the box
  if (!p.ghost.empty()) {
    std::vector<bool> keep(p.size());
    for (size_t i = 0; i < p.size(); ++i) keep[i] = p.ghost[i] == 0;
    p.compact(keep);
  }
  if (half && p.velHalf.size() != p.pos.size()) p.velHalf.resize(p.pos.size());
  p.ghost.assign(p.size(), 0);
  for (size_t i = 0; i < p.size(); ++i)
    for (int a = 0; a < 3; ++a) box.wrap(a, p.pos[3 * i + a], p.image[3 * i + a]);

  // 2. migration: each particle to the rank that owns its position, each cell's vertices to the
  //    rank that owns the cell's centre (the mean of its unwrapped vertices, summed over the
  //    ranks: a cell just added, or restored, may lie on several)
  std::vector<int> cellOwner = ownersOfCells(box, p, bodies);
  std::vector<std::vector<uint8_t>> send(ranks_);
  std::vector<bool> keep(p.size(), true);
  bool leaving = false;
  for (size_t i = 0; i < p.size(); ++i) {
    const int32_t b = p.body[i];
    const int owner =
        (b >= 0 && size_t(b) < bodies) ? cellOwner[size_t(b)] : ownerOf(box, &p.pos[3 * i]);
    if (owner == rank_) continue;
    const Record r = recordOf(p, i, half);
    append(send[owner], &r, sizeof r);
    keep[i] = false;
    leaving = true;
  }
  if (leaving) p.compact(keep);
  std::vector<uint8_t> received;
  std::vector<size_t> from;
  parallel::exchangeBytes(send, received, from);
  appendRecords(p, received, half, 0);

  // 3. ghosts: each particle to every other rank whose box it lies within reach of: for a free
  //    particle the ranks across the faces, edges and corners of its box that it is near (once
  //    to each rank, as with two ranks on a periodic axis, where the rank across both faces is
  //    the same); for a vertex of a cell, also the rank whose box holds it and that one's
  //    neighbours
  for (auto& s : send) s.clear();
  for (auto& ids : sentIds_) ids.clear();
  // a cell's vertices go to every rank that any of them goes to (one list per cell owned here)
  std::vector<std::vector<int>> cellTargets(bodies);
  std::vector<std::vector<int>> targetsOf(p.size());
  for (size_t i = 0; i < p.size(); ++i) {
    int near[3][3], counts[3];  // per axis: the offsets to the boxes within reach (0 first)
    std::array<int, 3> home;    // the box that holds the position
    for (int a = 0; a < 3; ++a) {
      const double x = p.pos[3 * i + a];
      home[a] = cellAlong(a, x);
      counts[a] = 0;
      near[a][counts[a]++] = 0;
      if (grid_[a] == 1) continue;
      const double lower = home[a] * width_[a],
                   upper = home[a] == grid_[a] - 1 ? length_[a] : (home[a] + 1) * width_[a];
      if (x - lower < reach) near[a][counts[a]++] = -1;
      if (upper - x < reach) near[a][counts[a]++] = 1;
    }
    int to[27], targets = 0;
    for (int ia = 0; ia < counts[0]; ++ia)
      for (int ib = 0; ib < counts[1]; ++ib)
        for (int ic = 0; ic < counts[2]; ++ic) {
          const int d[3] = {near[0][ia], near[1][ib], near[2][ic]};
          std::array<int, 3> c = home;
          bool inside = true;
          for (int a = 0; a < 3; ++a) {
            c[a] += d[a];
            if (c[a] < 0 || c[a] >= grid_[a]) {
              if (!periodic_[a]) inside = false;
              c[a] = (c[a] + grid_[a]) % grid_[a];
            }
          }
          if (!inside) continue;
          const int r = rankAt(c);
          if (r == rank_ || std::find(to, to + targets, r) != to + targets) continue;
          to[targets++] = r;
        }
    std::sort(to, to + targets);
    targetsOf[i].assign(to, to + targets);
    const int32_t b = p.body[i];
    if (b >= 0 && size_t(b) < bodies) {
      auto& all = cellTargets[size_t(b)];
      for (int t = 0; t < targets; ++t)
        if (std::find(all.begin(), all.end(), to[t]) == all.end()) all.push_back(to[t]);
    }
  }
  for (auto& all : cellTargets) std::sort(all.begin(), all.end());
  for (size_t i = 0; i < p.size(); ++i) {
    const int32_t b = p.body[i];
    const std::vector<int>& to =
        (b >= 0 && size_t(b) < bodies) ? cellTargets[size_t(b)] : targetsOf[i];
    for (int r : to) {
      const Record rec = recordOf(p, i, half);
      append(send[r], &rec, sizeof rec);
      sentIds_[r].push_back(p.id[i]);
    }
  }
  parallel::exchangeBytes(send, received, from);
  ghostIds_.resize(received.size() / sizeof(Record));
  for (int r = 0; r <= ranks_; ++r) ghostFrom_[r] = from[r] / sizeof(Record);
  for (size_t q = 0; q < ghostIds_.size(); ++q)
    std::memcpy(&ghostIds_[q], received.data() + q * sizeof(Record) + offsetof(Record, id),
                sizeof(uint32_t));
  appendRecords(p, received, half, 1);
  p.outside.resize(p.size());
  for (size_t i = 0; i < p.size(); ++i) p.outside[i] = ownerOf(box, &p.pos[3 * i]) != rank_;
  p.reindex(threads);
}

std::vector<int> Domain::ownersOfCells(const Box& box, const Particles& p, size_t bodies) const {
  if (bodies == 0) return {};
  std::vector<double> sums(4 * bodies, 0.0);  // unwrapped x, y, z and the vertex count
  for (size_t i = 0; i < p.size(); ++i) {
    const int32_t b = p.body[i];
    if (b < 0 || size_t(b) >= bodies) continue;
    double* s = &sums[4 * size_t(b)];
    for (int a = 0; a < 3; ++a) s[a] += p.pos[3 * i + a] + p.image[3 * i + a] * box.length(a);
    s[3] += 1;
  }
  // every rank adds the same sums and so takes the same decisions
  parallel::sum(sums.data(), static_cast<int>(sums.size()));
  std::vector<int> owner(bodies, rank_);
  for (size_t b = 0; b < bodies; ++b) {
    const double* s = &sums[4 * b];
    if (!(s[3] > 0)) continue;  // (a cell without vertices: nothing to place)
    const double centre[3] = {s[0] / s[3], s[1] / s[3], s[2] / s[3]};
    owner[b] = ownerOf(box, centre);
  }
  return owner;
}

void Domain::forward(Particles& p) {
  const bool half = !p.velHalf.empty();
  const int values = half ? 9 : 6;
  std::vector<std::vector<uint8_t>> send(ranks_);
  for (int r = 0; r < ranks_; ++r) {
    send[r].resize(sentIds_[r].size() * values * sizeof(double));
    double* out = reinterpret_cast<double*>(send[r].data());
    for (uint32_t id : sentIds_[r]) {
      const size_t k = p.indexOfId[id];
      for (int a = 0; a < 3; ++a) {
        out[a] = p.pos[3 * k + a];
        out[3 + a] = p.vel[3 * k + a];
        if (half) out[6 + a] = p.velHalf[3 * k + a];
      }
      out += values;
    }
  }
  // each rank sends here as many updates as it sent ghosts at the build
  std::vector<size_t> expected(ranks_);
  for (int r = 0; r < ranks_; ++r)
    expected[r] = (ghostFrom_[r + 1] - ghostFrom_[r]) * values * sizeof(double);
  std::vector<uint8_t> received;
  std::vector<size_t> from;
  parallel::exchangeBytes(send, received, from, &expected);
  const double* in = reinterpret_cast<const double*>(received.data());
  for (uint32_t id : ghostIds_) {
    const size_t k = p.indexOfId[id];
    for (int a = 0; a < 3; ++a) {
      p.pos[3 * k + a] = in[a];
      p.vel[3 * k + a] = in[3 + a];
      if (half) p.velHalf[3 * k + a] = in[6 + a];
    }
    in += values;
  }
}

// Sends, for each ghost here, 3 values (value(k, q, a): particle index k, its place q among the
// ghosts, axis a) back to the rank that sent it, which adds them into `field` of its particle.
// Each rank sends back in the order the ghosts arrived, so no counts are exchanged.
template <typename Value>
void Domain::addToOwners(Particles& p, std::vector<double>& field, Value value) {
  std::vector<std::vector<uint8_t>> send(ranks_);
  for (int r = 0; r < ranks_; ++r) {
    send[r].resize((ghostFrom_[r + 1] - ghostFrom_[r]) * 3 * sizeof(double));
    double* out = reinterpret_cast<double*>(send[r].data());
    for (size_t q = ghostFrom_[r]; q < ghostFrom_[r + 1]; ++q) {
      const size_t k = p.indexOfId[ghostIds_[q]];
      for (int a = 0; a < 3; ++a) *out++ = value(k, q, a);
    }
  }
  std::vector<size_t> expected(ranks_);
  for (int r = 0; r < ranks_; ++r) expected[r] = sentIds_[r].size() * 3 * sizeof(double);
  std::vector<uint8_t> received;
  std::vector<size_t> from;
  parallel::exchangeBytes(send, received, from, &expected);
  for (int r = 0; r < ranks_; ++r) {
    const double* in = reinterpret_cast<const double*>(received.data() + from[r]);
    for (size_t q = 0; q < sentIds_[r].size(); ++q) {
      const size_t k = p.indexOfId[sentIds_[r][q]];
      for (int a = 0; a < 3; ++a) field[3 * k + a] += in[3 * q + a];
    }
  }
}

void Domain::reverse(Particles& p) {
  // the forces on the ghosts back to their owners; the ghosts' own go to zero
  addToOwners(p, p.force, [&p](size_t k, size_t, int a) {
    const double f = p.force[3 * k + a];
    p.force[3 * k + a] = 0;
    return f;
  });
}

std::vector<double> Domain::ghostValues(const Particles& p,
                                        const std::vector<double>& field) const {
  std::vector<double> out(3 * ghostIds_.size());
  for (size_t q = 0; q < ghostIds_.size(); ++q) {
    const size_t k = p.indexOfId[ghostIds_[q]];
    for (int a = 0; a < 3; ++a) out[3 * q + a] = field[3 * k + a];
  }
  return out;
}

void Domain::reverseChanges(Particles& p, std::vector<double>& field,
                            const std::vector<double>& before) {
  addToOwners(p, field,
              [&](size_t k, size_t q, int a) { return field[3 * k + a] - before[3 * q + a]; });
}

void Domain::zeroGhostForces(Particles& p) const {
  for (uint32_t id : ghostIds_) {
    const size_t k = p.indexOfId[id];
    p.force[3 * k] = p.force[3 * k + 1] = p.force[3 * k + 2] = 0;
  }
}

}  // namespace hemo::system
