#pragma once
// A rigid body made of particles (section 2.4 of the seed: the twisting-cytometry bead, vertices
// on a rigid sphere), optionally with membrane vertices glued to it (the attachment patch).
// Its translation and rotation follow the total force and torque on its particles:
//   M dV/dt = F + F_ext,    dL/dt = T + T_ext + A sin(omega t + phase),
// integrated by velocity Verlet for the centre of mass and, for the orientation (a unit
// quaternion), by the symplectic splitting of the free rotor into rotations about the principal
// axes (3, 2, 1, 2, 3; Dullweber, Leimkuhler & McLachlan 1997), which keeps |L| and the energy of
// a free body. The inertia tensor comes from the particles; each step, after the drift, the
// particles are placed by the body's pose (x = R + Q b) with the rigid velocities V + w x (Q b).
//
// Members are particles of any species. A species of its own (the bead's) is made
// not-integrated; glued membrane vertices keep their species, and the body sets their half-step
// velocity so that the integrator's final kick lands on the rigid velocity.
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/system/component.hpp"

namespace hemo::cells {
class MembranePopulation;
}

namespace hemo::bodies {

// Vertices of one cell that move with the body; their ids follow the cell (a restore may
// renumber it).
struct AttachedVertices {
  std::shared_ptr<const cells::MembranePopulation> cells;
  int cell = 0;               // 0-based
  std::vector<int> vertices;  // mesh vertices, 0-based
};

// The load on the body beyond its particles' forces (model units).
struct BodyLoad {
  std::array<double, 3> force{0, 0, 0};      // F_ext at the centre of mass
  std::array<double, 3> torque{0, 0, 0};     // T_ext, constant
  std::array<double, 3> amplitude{0, 0, 0};  // A of the oscillating torque A sin(omega t + phase)
  double omega = 0, phase = 0;
  // The torque at simulation time t.
  std::array<double, 3> torqueAt(double t) const;
};

struct RigidBodySetup {
  std::string name = "body";        // its component and checkpoint name
  std::vector<uint32_t> particles;  // particle ids (e.g. the bead's vertices)
  std::vector<AttachedVertices> attached;
  bool fixed = false;  // held in place: its forces are summed (the reaction) but it never moves
  BodyLoad load;
};

class RigidBody : public system::Component {
 public:
  // Checks the members (they exist, none twice, none in another body), takes the body frame
  // from their present positions and adds the body to the simulation.
  static std::shared_ptr<RigidBody> add(system::Simulation& sim, RigidBodySetup setup);

  std::string name() const override { return setup_.name; }
  std::vector<Slot> slots() const override;
  void act(system::Stage stage, system::Simulation& sim) override;
  void afterRebuild(system::Simulation& sim) override;
  void beginStep() override;
  void undoStep(system::Simulation& sim, bool resorted) override;
  SavedState checkpointState() const override;
  std::string checkpointSignature() const override;
  void checkCheckpointState(const SavedState& state) const override;
  void restoreCheckpointState(system::Simulation& sim, const SavedState& state) override;

  // --- the body's state (model units; the centre is unwrapped)
  double mass() const { return mass_; }
  const std::array<double, 3>& principalMoments() const { return moments_; }
  const std::array<double, 3>& center() const { return motion_.center; }
  const std::array<double, 3>& velocity() const { return motion_.velocity; }
  const std::array<double, 3>& angularMomentum() const { return motion_.angularMomentum; }
  std::array<double, 3> angularVelocity() const;
  const std::array<double, 4>& orientation() const { return motion_.quaternion; }  // w, x, y, z
  // The particles' force and torque (about the centre) in the last force pass, load excluded.
  const std::array<double, 3>& force() const { return motion_.force; }
  const std::array<double, 3>& torque() const { return motion_.torque; }
  double kineticEnergy() const;
  size_t memberCount() const { return body_.size() / 3; }
  std::vector<uint32_t> memberIds() const;
  bool fixed() const { return setup_.fixed; }

  // --- changing it (between runs or from a callback)
  const BodyLoad& load() const { return setup_.load; }
  void setLoad(const BodyLoad& load);
  // Sets the centre-of-mass velocity and the angular velocity (space frame) and moves the
  // particles' velocities with them.
  void setMotion(system::Simulation& sim, std::array<double, 3> velocity,
                 std::array<double, 3> angularVelocity);

 private:
  explicit RigidBody(RigidBodySetup setup) : setup_(std::move(setup)) {}
  void findIndices(const system::Simulation& sim);
  void place(system::Simulation& sim);                     // the members' positions by the pose
  // motion_.force and motion_.torque (`overRanks`: summed over the MPI ranks; collective)
  void sumForces(const std::vector<double>& f, bool overRanks);
  void setVelocities(system::Simulation& sim, bool half);  // rigid velocities on the particles
  void rotate(double dt);                                  // the free-rotor splitting
  std::array<double, 3> leverArm(size_t k) const;          // Q b_k in the space frame

  // The members' unwrapped positions, velocities (3 each), masses and species, in member order,
  // wherever they are (over several ranks, from every rank; collective).
  struct Members {
    std::vector<double> x, v, mass;
    std::vector<int> species;
  };
  Members members(const system::Simulation& sim) const;

  RigidBodySetup setup_;
  std::vector<double> body_;  // 3 per member: its position in the principal frame
  // members' particle indices now; over several MPI ranks kAbsent for those another rank owns
  // (the body's state is the same on every rank: each rank moves its own members, and the
  // members' forces and torques are summed over the ranks)
  std::vector<uint32_t> index_;
  static constexpr uint32_t kAbsent = UINT32_MAX;
  double mass_ = 0;
  std::array<double, 3> moments_{0, 0, 0};  // principal moments of inertia
  // what a step changes (centre unwrapped; force and torque: the particles' in the last pass)
  struct Motion {
    std::array<double, 3> center{0, 0, 0}, velocity{0, 0, 0}, angularMomentum{0, 0, 0};
    std::array<double, 4> quaternion{1, 0, 0, 0};
    std::array<double, 3> force{0, 0, 0}, torque{0, 0, 0};
  } motion_;
  struct Saved {
    Motion motion;
    BodyLoad load;
  } saved_{};
};

}  // namespace hemo::bodies
