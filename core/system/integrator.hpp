#pragma once
// The integrator: modified velocity-Verlet (Groot & Warren 1997, the chapter's appendix) over an
// owned range of particles [begin, end), so that a decomposed run can give it a part of the box.
//   v~(t + dt) = v(t) + lambda dt f(t) / m,  v(t + dt/2) = v(t) + dt/2 f(t) / m,
//   x(t + dt) = x(t) + dt v(t + dt/2),       v(t + dt) = v(t + dt/2) + dt/2 f(t + dt) / m;
// lambda = 1/2 is the plain velocity-Verlet (the predicted velocity is then the half-step one).
// Frozen (wall) particles have inverse mass 0: no kick, they drift with their own velocity.
#include <array>
#include <cstddef>
#include <cstdint>

namespace hemo::system {

struct IntegratorArrays {
  double* x;
  double* v;
  double* vHalf;  // == v for lambda = 1/2
  double* f;
  // Where the half kick and drift read the step's starting state; null: x, v and f themselves.
  // With arrays of their own, the starting state is kept as it was (the step can be undone).
  const double* x0 = nullptr;
  const double* v0 = nullptr;
  const double* f0 = nullptr;
  const uint8_t* species;
  const double* inverseMass;          // by species
  const std::array<double, 3>* body;  // body force by species: where the next force starts
  // Over several MPI ranks, the ghost flags (else null): a ghost drifts with a kick of only
  // this rank's share of its force, and its state is its owner's again before the forces, so it
  // takes no part in the rebuild and blow-up checks (its owner's rank checks it)
  const uint8_t* ghost = nullptr;
};

class VelocityVerlet {
 public:
  VelocityVerlet(double dt, double lambda) : dt_(dt), lambda_(lambda) {}
  bool modified() const { return lambda_ != 0.5; }
  // Half kick and drift; the force is reset to the body force. With `reference`, returns whether
  // a particle moved further than sqrt(threshold2) from it (a neighbour-list rebuild is due).
  bool kickAndDrift(const IntegratorArrays& a, size_t begin, size_t end, const float* reference,
                    double threshold2, int threads) const;
  // The final half kick; returns the lowest index whose speed exceeds sqrt(limit2) or whose
  // position is not finite, or `end` if none.
  size_t finalKick(const IntegratorArrays& a, size_t begin, size_t end, double limit2,
                   int threads) const;

 private:
  double dt_, lambda_;
};

}  // namespace hemo::system
