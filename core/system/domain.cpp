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

Domain::Domain(const Box& box, int axis)
    : axis_(axis),
      ranks_(parallel::size()),
      rank_(parallel::rank()),
      periodic_(box.periodic(axis)),
      length_(box.length(axis)) {
  if (axis < 0 || axis > 2) fail("domain: the axis must be 0, 1 or 2, got ", axis);
  width_ = length_ / ranks_;
  lower_ = rank_ * width_;
  upper_ = rank_ == ranks_ - 1 ? length_ : (rank_ + 1) * width_;
  sentIds_.assign(ranks_, {});
  ghostFrom_.assign(ranks_ + 1, 0);
}

int Domain::ownerOf(double x) const {
  const double c = std::floor(x / width_);
  if (!(c > 0)) return 0;
  return c >= ranks_ - 1 ? ranks_ - 1 : static_cast<int>(c);
}

void Domain::redistribute(const Box& box, Particles& p, double reach, bool half, int threads) {
  if (width_ < reach)
    fail("domain: ", ranks_, " ranks cut the box's ", "xyz"[axis_], " length ", length_,
         " into slabs of ", width_, ", shorter than the pair reach (cutoff + skin) ", reach,
         ": use at most ", std::max(1, static_cast<int>(std::floor(length_ / reach))),
         " ranks for this box");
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

  // 2. migration: each particle to the rank that owns its position
  std::vector<std::vector<uint8_t>> send(ranks_);
  std::vector<bool> keep(p.size(), true);
  bool leaving = false;
  for (size_t i = 0; i < p.size(); ++i) {
    const int owner = ownerOf(p.pos[3 * i + axis_]);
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

  // 3. ghosts: the particles within reach of a face, to the rank across it (once to a rank that
  //    lies across both faces, as with two ranks on a periodic axis)
  const int left = rank_ > 0 ? rank_ - 1 : (periodic_ ? ranks_ - 1 : -1);
  const int right = rank_ < ranks_ - 1 ? rank_ + 1 : (periodic_ ? 0 : -1);
  for (auto& s : send) s.clear();
  for (auto& ids : sentIds_) ids.clear();
  for (size_t i = 0; i < p.size(); ++i) {
    const double x = p.pos[3 * i + axis_];
    const bool nearLower = x - lower_ < reach, nearUpper = upper_ - x < reach;
    int to[2], targets = 0;
    if (nearLower && left >= 0 && left != rank_) to[targets++] = left;
    if (nearUpper && right >= 0 && right != rank_ && !(targets == 1 && to[0] == right))
      to[targets++] = right;
    for (int t = 0; t < targets; ++t) {
      const Record r = recordOf(p, i, half);
      append(send[to[t]], &r, sizeof r);
      sentIds_[to[t]].push_back(p.id[i]);
    }
  }
  parallel::exchangeBytes(send, received, from);
  ghostIds_.resize(received.size() / sizeof(Record));
  for (int r = 0; r <= ranks_; ++r) ghostFrom_[r] = from[r] / sizeof(Record);
  for (size_t q = 0; q < ghostIds_.size(); ++q)
    std::memcpy(&ghostIds_[q], received.data() + q * sizeof(Record) + offsetof(Record, id),
                sizeof(uint32_t));
  appendRecords(p, received, half, 1);
  p.reindex(threads);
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
  std::vector<uint8_t> received;
  std::vector<size_t> from;
  parallel::exchangeBytes(send, received, from);
  if (received.size() != ghostIds_.size() * values * sizeof(double))
    fail("domain: ", received.size() / (values * sizeof(double)), " ghost updates for ",
         ghostIds_.size(), " ghosts");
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

void Domain::reverse(Particles& p) {
  std::vector<std::vector<uint8_t>> send(ranks_);
  for (int r = 0; r < ranks_; ++r) {
    send[r].resize((ghostFrom_[r + 1] - ghostFrom_[r]) * 3 * sizeof(double));
    double* out = reinterpret_cast<double*>(send[r].data());
    for (size_t q = ghostFrom_[r]; q < ghostFrom_[r + 1]; ++q) {
      const size_t k = p.indexOfId[ghostIds_[q]];
      for (int a = 0; a < 3; ++a) {
        *out++ = p.force[3 * k + a];
        p.force[3 * k + a] = 0;
      }
    }
  }
  std::vector<uint8_t> received;
  std::vector<size_t> from;
  parallel::exchangeBytes(send, received, from);
  // each rank's part holds the forces on the ghosts this rank sent it, in the order sent
  for (int r = 0; r < ranks_; ++r) {
    const double* in = reinterpret_cast<const double*>(received.data() + from[r]);
    const size_t count = (from[r + 1] - from[r]) / (3 * sizeof(double));
    if (count != sentIds_[r].size())
      fail("domain: ", count, " ghost forces back from rank ", r, " for ", sentIds_[r].size(),
           " ghosts sent");
    for (size_t q = 0; q < count; ++q) {
      const size_t k = p.indexOfId[sentIds_[r][q]];
      for (int a = 0; a < 3; ++a) p.force[3 * k + a] += in[3 * q + a];
    }
  }
}

void Domain::zeroGhostForces(Particles& p) const {
  for (uint32_t id : ghostIds_) {
    const size_t k = p.indexOfId[id];
    p.force[3 * k] = p.force[3 * k + 1] = p.force[3 * k + 2] = 0;
  }
}

}  // namespace hemo::system
