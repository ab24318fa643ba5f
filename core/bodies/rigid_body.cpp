#include "core/bodies/rigid_body.hpp"

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "core/base/error.hpp"
#include "core/base/rng.hpp"
#include "core/cells/membrane_population.hpp"
#include "core/parallel/communicator.hpp"
#include "core/system/simulation.hpp"

namespace hemo::bodies {

namespace {
constexpr int64_t kStateVersion = 1;
using Vec = Eigen::Vector3d;
Vec vec(const std::array<double, 3>& a) {
  return {a[0], a[1], a[2]};
}
std::array<double, 3> arr(const Vec& v) {
  return {v[0], v[1], v[2]};
}
Eigen::Quaterniond quat(const std::array<double, 4>& q) {
  return {q[0], q[1], q[2], q[3]};
}

bool finite3(const std::array<double, 3>& a) {
  return std::isfinite(a[0]) && std::isfinite(a[1]) && std::isfinite(a[2]);
}
}  // namespace

std::array<double, 3> BodyLoad::torqueAt(double t) const {
  const double s = std::sin(omega * t + phase);
  return {torque[0] + amplitude[0] * s, torque[1] + amplitude[1] * s, torque[2] + amplitude[2] * s};
}

std::shared_ptr<RigidBody> RigidBody::add(system::Simulation& sim, RigidBodySetup setup) {
  std::shared_ptr<RigidBody> b(new RigidBody(std::move(setup)));
  const RigidBodySetup& s = b->setup_;
  if (s.name.empty()) fail("rigid body: the name must not be empty");
  if (!sim.undoesSteps())
    fail("rigid body: needs the forces each step starts from, which a simulation made with ",
         "undo = false does not keep");
  for (const auto& c : sim.components())
    if (c->name() == s.name)
      fail("rigid body: a component named '", s.name, "' exists already (give another name)");
  for (const auto& a : s.attached) {
    if (!a.cells) fail("rigid body '", s.name, "': attached vertices without their cells");
    bool registered = false;
    for (const auto& p : sim.populations()) registered = registered || p == a.cells;
    if (!registered)
      fail("rigid body '", s.name, "': the population '", a.cells->name(),
           "' belongs to another simulation");
    if (a.cell < 0 || a.cell >= a.cells->cellCount())
      fail("rigid body '", s.name, "': cell ", a.cell + 1, " is not in '", a.cells->name(),
           "' (1 to ", a.cells->cellCount(), ")");
    for (int v : a.vertices)
      if (v < 0 || v >= a.cells->verticesPerCell())
        fail("rigid body '", s.name, "': vertex ", v + 1, " is not on the mesh of '",
             a.cells->name(), "' (1 to ", a.cells->verticesPerCell(), ")");
  }
  b->setLoad(s.load);
  const std::vector<uint32_t> ids = b->memberIds();
  if (ids.empty()) fail("rigid body '", s.name, "': no particles");
  {
    std::vector<uint32_t> sorted = ids;
    std::sort(sorted.begin(), sorted.end());
    for (size_t k = 1; k < sorted.size(); ++k)
      if (sorted[k] == sorted[k - 1])
        fail("rigid body '", s.name, "': particle ", sorted[k], " is listed twice");
    for (const auto& c : sim.components())
      if (const auto* other = dynamic_cast<const RigidBody*>(c.get()))
        for (uint32_t id : other->memberIds())
          if (std::binary_search(sorted.begin(), sorted.end(), id))
            fail("rigid body '", s.name, "': particle ", id, " belongs to the body '",
                 other->name(), "' already");
  }
  b->findIndices(sim);
  const Members all = b->members(sim);
  for (size_t k = 0; k < ids.size(); ++k) {
    const system::Species& spec = sim.species(all.species[k]);
    if (spec.frozen)
      fail("rigid body '", s.name, "': particle ", ids[k], " is a wall particle (species '",
           spec.name, "')");
  }

  // the body frame: centre of mass, principal axes, members' positions in that frame
  const system::Particles& p = sim.particles();
  const system::Box& box = sim.box();
  const size_t n = ids.size();
  std::vector<Vec> d(n);
  std::vector<double> masses(n);
  Vec x0;
  for (int a = 0; a < 3; ++a) x0[a] = all.x[a];
  Vec sum = Vec::Zero();
  double mass = 0;
  for (size_t k = 0; k < n; ++k) {
    for (int a = 0; a < 3; ++a) d[k][a] = box.minimumImage(a, all.x[3 * k + a] - x0[a]);
    const double m = all.mass[k];
    masses[k] = m;
    sum += m * d[k];
    mass += m;
  }
  const Vec com = sum / mass;
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
  for (size_t k = 0; k < n; ++k) {
    d[k] -= com;
    inertia +=
        masses[k] * (d[k].squaredNorm() * Eigen::Matrix3d::Identity() - d[k] * d[k].transpose());
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(inertia);
  Eigen::Matrix3d axes = eigen.eigenvectors();
  if (axes.determinant() < 0) axes.col(2) = -axes.col(2);  // a proper rotation
  b->body_.resize(3 * n);
  for (size_t k = 0; k < n; ++k) {
    const Vec local = axes.transpose() * d[k];
    for (int a = 0; a < 3; ++a) b->body_[3 * k + a] = local[a];
  }
  b->mass_ = mass;
  for (int a = 0; a < 3; ++a) b->moments_[a] = std::max(0.0, eigen.eigenvalues()[a]);
  Eigen::Quaterniond q(axes);
  q.normalize();
  b->motion_.quaternion = {q.w(), q.x(), q.y(), q.z()};
  b->motion_.center = arr(x0 + com);
  // the members' present momenta become the body's
  Vec momentum = Vec::Zero(), angular = Vec::Zero();
  for (size_t k = 0; k < n; ++k) {
    const Vec v(all.v[3 * k], all.v[3 * k + 1], all.v[3 * k + 2]);
    momentum += masses[k] * v;
    angular += masses[k] * d[k].cross(v);
  }
  if (s.fixed) momentum.setZero(), angular.setZero();
  b->motion_.velocity = arr(momentum / mass);
  b->motion_.angularMomentum = arr(angular);

  // a species whose particles are all members is the body's own: the integrator leaves it alone
  std::vector<long long> perSpecies(sim.speciesCount(), 0), memberSpecies(sim.speciesCount(), 0);
  for (size_t i = 0; i < p.size(); ++i)
    if (p.ghost.empty() || !p.ghost[i]) ++perSpecies[p.species[i]];
  if (sim.domain()) parallel::sum(perSpecies.data(), static_cast<int>(perSpecies.size()));
  for (size_t k = 0; k < n; ++k) ++memberSpecies[all.species[k]];
  for (int sp = 0; sp < sim.speciesCount(); ++sp) {
    const system::Species& spec = sim.species(sp);
    if (memberSpecies[sp] > 0 && memberSpecies[sp] == perSpecies[sp] && spec.integrated)
      sim.setSpeciesFlags(sp, false, spec.pairsAmongThemselves, spec.counted, spec.bounced);
  }
  sim.addComponent(b);
  b->setVelocities(sim, false);
  return b;
}

std::vector<RigidBody::Slot> RigidBody::slots() const {
  return {{system::Stage::BeforeForces, system::order::kKinetics},
          {system::Stage::AfterForces, system::order::kKinetics}};
}

std::vector<uint32_t> RigidBody::memberIds() const {
  std::vector<uint32_t> ids = setup_.particles;
  for (const auto& a : setup_.attached) {
    const uint32_t first = a.cells->firstId(a.cell);
    for (int v : a.vertices) ids.push_back(first + static_cast<uint32_t>(v));
  }
  return ids;
}

void RigidBody::afterRebuild(system::Simulation& sim) {
  findIndices(sim);
}

std::array<double, 3> RigidBody::leverArm(size_t k) const {
  const Vec b(body_[3 * k], body_[3 * k + 1], body_[3 * k + 2]);
  return arr(quat(motion_.quaternion) * b);
}

std::array<double, 3> RigidBody::angularVelocity() const {
  // w = Q I^-1 Q^T L, a zero moment (particles on a line) giving no spin about its axis
  const Eigen::Quaterniond q = quat(motion_.quaternion);
  Vec pi = q.conjugate() * vec(motion_.angularMomentum);
  for (int a = 0; a < 3; ++a) pi[a] = moments_[a] > 0 ? pi[a] / moments_[a] : 0;
  return arr(q * pi);
}

double RigidBody::kineticEnergy() const {
  const Vec v = vec(motion_.velocity), w = vec(angularVelocity());
  return 0.5 * mass_ * v.squaredNorm() + 0.5 * w.dot(vec(motion_.angularMomentum));
}

// Free rotation over dt with L fixed in space, split into exact rotations about the principal
// axes: about axis k by theta = h pi_k / I_k, the body-frame momentum pi turns by -theta.
void RigidBody::rotate(double dt) {
  Eigen::Quaterniond q = quat(motion_.quaternion);
  Vec pi = q.conjugate() * vec(motion_.angularMomentum);
  auto about = [&](int k, double h) {
    if (!(moments_[k] > 0)) return;
    const double theta = h * pi[k] / moments_[k];
    const Eigen::AngleAxisd turn(theta, Vec::Unit(k));
    q = q * Eigen::Quaterniond(turn);
    pi = Eigen::AngleAxisd(-theta, Vec::Unit(k)) * pi;
  };
  about(2, 0.5 * dt);
  about(1, 0.5 * dt);
  about(0, dt);
  about(1, 0.5 * dt);
  about(2, 0.5 * dt);
  q.normalize();
  motion_.quaternion = {q.w(), q.x(), q.y(), q.z()};
}

void RigidBody::sumForces(const std::vector<double>& f, bool overRanks) {
  // the particles' force and their torque about the centre, in member order (any thread count)
  Vec force = Vec::Zero(), torque = Vec::Zero();
  for (size_t k = 0; k < index_.size(); ++k) {
    const size_t i = index_[k];
    if (i == kAbsent) continue;  // (over several ranks: another rank's member)
    const Vec fk(f[3 * i], f[3 * i + 1], f[3 * i + 2]);
    force += fk;
    torque += vec(leverArm(k)).cross(fk);
  }
  if (overRanks) {
    double sums[6] = {force[0], force[1], force[2], torque[0], torque[1], torque[2]};
    parallel::sum(sums, 6);
    force = Vec(sums[0], sums[1], sums[2]);
    torque = Vec(sums[3], sums[4], sums[5]);
  }
  motion_.force = arr(force);
  motion_.torque = arr(torque);
}

void RigidBody::place(system::Simulation& sim) {
  // x = R + Q b on the particle's own periodic image (it moves a little each step)
  system::Particles& p = sim.particles();
  const system::Box& box = sim.box();
  std::vector<uint32_t> placed;
  placed.reserve(index_.size());
  for (size_t k = 0; k < index_.size(); ++k) {
    const size_t i = index_[k];
    if (i == kAbsent) continue;
    placed.push_back(static_cast<uint32_t>(i));
    const std::array<double, 3> d = leverArm(k);
    for (int a = 0; a < 3; ++a) {
      const double unwrapped = p.pos[3 * i + a] + p.image[3 * i + a] * box.length(a);
      const double target = motion_.center[a] + d[a];
      p.pos[3 * i + a] += box.minimumImage(a, target - unwrapped);
    }
  }
  sim.movedAfterDrift(placed);
}

void RigidBody::setVelocities(system::Simulation& sim, bool half) {
  // the rigid velocities V + w x (Q b); at the end of the step, the half-step velocity is set so
  // that the final kick (v = v_half + dt/2 f/m, for an integrated species) lands on them
  system::Particles& p = sim.particles();
  const bool modified = sim.lambda() != 0.5 && p.velHalf.size() == p.vel.size();
  const Vec V = vec(motion_.velocity), w = vec(angularVelocity());
  const double h = 0.5 * sim.dt();
  const std::vector<double>& f = p.force;
  for (size_t k = 0; k < index_.size(); ++k) {
    const size_t i = index_[k];
    if (i == kAbsent) continue;
    const Vec v = V + w.cross(vec(leverArm(k)));
    const system::Species& spec = sim.species(p.species[i]);
    const double kick = !half && spec.integrated && sim.midStep() ? h / spec.mass : 0;
    for (int a = 0; a < 3; ++a) {
      const double vh = v[a] - kick * f[3 * i + a];
      if (modified) {
        p.vel[3 * i + a] = v[a];
        p.velHalf[3 * i + a] = vh;
      } else {
        p.vel[3 * i + a] = vh;
      }
    }
  }
}

void RigidBody::act(system::Stage stage, system::Simulation& sim) {
  const double h = 0.5 * sim.dt();
  if (stage == system::Stage::BeforeForces) {
    // half kick with the step's starting forces and lever arms, drift, rotation; then the
    // particles go where the pose puts them
    if (!setup_.fixed) {
      sumForces(sim.stepStartForces(), sim.domain() != nullptr);
      const Vec F = vec(motion_.force) + vec(setup_.load.force);
      const Vec T = vec(motion_.torque) + vec(setup_.load.torqueAt(sim.time()));
      const Vec V = vec(motion_.velocity) + (h / mass_) * F;
      motion_.velocity = arr(V);
      motion_.angularMomentum = arr(vec(motion_.angularMomentum) + h * T);
      motion_.center = arr(vec(motion_.center) + sim.dt() * V);
      rotate(sim.dt());
    }
    place(sim);
    setVelocities(sim, true);
  } else if (stage == system::Stage::AfterForces) {
    // the second half kick with the new forces at the new pose (time t + dt)
    sumForces(sim.particles().force, sim.domain() != nullptr);
    if (!setup_.fixed) {
      const Vec F = vec(motion_.force) + vec(setup_.load.force);
      const Vec T = vec(motion_.torque) + vec(setup_.load.torqueAt(sim.time() + sim.dt()));
      motion_.velocity = arr(vec(motion_.velocity) + (h / mass_) * F);
      motion_.angularMomentum = arr(vec(motion_.angularMomentum) + h * T);
    }
    setVelocities(sim, false);
  }
}

void RigidBody::setLoad(const BodyLoad& load) {
  if (!finite3(load.force) || !finite3(load.torque) || !finite3(load.amplitude) ||
      !std::isfinite(load.omega) || !std::isfinite(load.phase))
    fail("rigid body '", setup_.name,
         "': the load (force, torque, amplitude, omega, phase) must be finite");
  setup_.load = load;
}

void RigidBody::setMotion(system::Simulation& sim, std::array<double, 3> velocity,
                          std::array<double, 3> angularVelocity) {
  if (!finite3(velocity) || !finite3(angularVelocity))
    fail("rigid body '", setup_.name, "': the velocity and angular velocity must be finite");
  if (setup_.fixed) fail("rigid body '", setup_.name, "' is fixed: it cannot be set moving");
  findIndices(sim);
  motion_.velocity = velocity;
  // L = Q I Q^T w
  const Eigen::Quaterniond q = quat(motion_.quaternion);
  Vec wb = q.conjugate() * vec(angularVelocity);
  for (int a = 0; a < 3; ++a) wb[a] *= moments_[a];
  motion_.angularMomentum = arr(q * wb);
  setVelocities(sim, false);
  sim.invalidate();
}

void RigidBody::beginStep() {
  saved_ = {motion_, setup_.load};
}

void RigidBody::undoStep(system::Simulation&, bool) {
  motion_ = saved_.motion;
  setup_.load = saved_.load;
}

// --- checkpoints: the pose, the momenta, the load and the body frame (so that a restore does
// not depend on where the set-up put the particles)
system::Component::SavedState RigidBody::checkpointState() const {
  SavedState s;
  s.integers = {kStateVersion, static_cast<int64_t>(memberCount()), setup_.fixed ? 1 : 0};
  const BodyLoad& L = setup_.load;
  auto put = [&](const auto& values) {
    s.reals.insert(s.reals.end(), values.begin(), values.end());
  };
  put(motion_.center), put(motion_.velocity), put(motion_.angularMomentum), put(motion_.quaternion);
  put(L.force), put(L.torque), put(L.amplitude);
  put(std::array<double, 3>{L.omega, L.phase, mass_});
  put(moments_);
  put(body_);
  return s;
}

std::string RigidBody::checkpointSignature() const {
  uint64_t h = mix64(0x7b1d);
  for (uint32_t id : setup_.particles) h = mix64(h ^ id);
  for (const auto& a : setup_.attached) {
    h = mix64(h ^ static_cast<uint64_t>(a.cell));
    for (int v : a.vertices) h = mix64(h ^ static_cast<uint64_t>(v) ^ 0x9e37);
  }
  return "rigid body of " + std::to_string(memberCount()) + " particles, members " + hexDigest(h);
}

void RigidBody::checkCheckpointState(const SavedState& s) const {
  if (s.integers.size() != 3 || s.integers[0] != kStateVersion ||
      s.integers[1] != static_cast<int64_t>(memberCount()) ||
      s.reals.size() != 28 + 3 * memberCount())
    fail("the checkpoint's state of the rigid body '", setup_.name, "' is damaged (",
         s.integers.size(), " integers, ", s.reals.size(), " reals for ", memberCount(),
         " particles)");
  for (double x : s.reals)
    if (!std::isfinite(x))
      fail("the checkpoint's state of the rigid body '", setup_.name, "' holds a non-finite value");
}

void RigidBody::restoreCheckpointState(system::Simulation& sim, const SavedState& s) {
  // the order of checkpointState
  const double* r = s.reals.data();
  auto take = [&](auto& values) {
    for (auto& v : values) v = *r++;
  };
  BodyLoad& L = setup_.load;
  take(motion_.center), take(motion_.velocity), take(motion_.angularMomentum),
      take(motion_.quaternion);
  take(L.force), take(L.torque), take(L.amplitude);
  std::array<double, 3> scalars;
  take(scalars);
  L.omega = scalars[0], L.phase = scalars[1], mass_ = scalars[2];
  take(moments_);
  body_.assign(r, s.reals.data() + s.reals.size());
  setup_.fixed = s.integers[2] != 0;
  findIndices(sim);
}

}  // namespace hemo::bodies
