#pragma once
// Receptor-ligand adhesion (section 3.1 of the seed, eq. 12-13): receptors on membrane vertices
// of a cell population, ligands at fixed points on a wall. Every step, after the drift and
// before the forces, in the chapter's order:
//   1. each bond ruptures with P_off = 1 - exp(-k_off(l) dt), or at once when l > d_off;
//   2. each free ligand tries the receptors within d_on (by receptor number) with
//      P_on = 1 - exp(-k_on(l) dt) and stops at the first bond formed: one bond per ligand,
//      any number per receptor;
//   3. the bond forces F = k_s (l - l0) of eq. (13) act in the force pass (AdhesionBondForce).
// Rates of eq. (12): k_on = k_on0 exp(-sigma_on (l - l0)^2 / 2kBT) and
// k_off = k_off0 exp(sigma_off (l - l0)^2 / 2kBT). Two force-dependent laws go beyond the
// chapter, each under its own name: Bell's slip bond k_off = k_off0 exp(x_b |F| / kBT), and the
// two-pathway catch-slip bond k_off = k_off0 exp(-x_c |F| / kBT) + k_slip0 exp(x_s |F| / kBT).
// Random numbers are a pure function of (seed, step, receptor, ligand, purpose), the receptor by
// its number (cell x receptors per cell + k), not its particle id: the kinetics
// do not depend on the thread count or the particle order, and a restart from a checkpoint
// (bonds, counts and the rates in force are saved) continues bitwise.
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/forces/force.hpp"
#include "core/system/component.hpp"

namespace hemo::cells {
class MembranePopulation;
}
namespace hemo::system {
class Box;
class Particles;
}  // namespace hemo::system
namespace hemo::walls {
class Wall;
}

namespace hemo::adhesion {

enum class OffLaw { Chapter, Bell, CatchSlip };
OffLaw offLawFromName(const std::string& name);
const char* offLawName(OffLaw law);

// The kinetic and mechanical parameters (model units). set{} may change any of them mid-run.
struct BondParameters {
  double kOn = 0;       // k_on^0, 1 / time
  double kOff = 0;      // k_off^0, 1 / time
  double sigmaOn = 0;   // eq. (12), energy / length^2
  double sigmaOff = 0;  // eq. (12), energy / length^2
  double l0 = 0;        // the bond's rest length
  double ks = 0;        // eq. (13), energy / length^2
  double dOn = 0;       // reactive distance: no bond forms beyond it
  double dOff = 0;      // rupture distance: every bond longer breaks
  double kBT = 0;       // the energy unit of eq. (12)
  OffLaw offLaw = OffLaw::Chapter;
  double xBell = 0;   // Bell: x_b, the slip length (length)
  double xCatch = 0;  // catch-slip: x_c of the catch pathway (length)
  double xSlip = 0;   // catch-slip: x_s of the slip pathway (length)
  double kSlip = 0;   // catch-slip: k_slip^0 of the slip pathway (1 / time)
  // Throws, naming the parameter, for a negative rate, a non-positive kBT or distance, d_on
  // beyond d_off, or a law's missing length.
  void check() const;
  double onRate(double length) const;
  double offRate(double length) const;
  double force(double length) const { return ks * (length - l0); }
};

struct AdhesionSetup {
  std::string name = "adhesion";  // its component and checkpoint name
  std::shared_ptr<const cells::MembranePopulation> cells;
  std::vector<int>
      receptorVertices;         // mesh vertices (0-based) that carry a receptor, on every cell
  std::vector<double> ligands;  // 3 per ligand: fixed points (inside the box)
  std::shared_ptr<walls::Wall>
      wall;  // optional: the wall whose measured force takes the ligand side
  BondParameters parameters;
  // separates the random numbers of several adhesions in one simulation; set by add() to the
  // number of adhesions added before this one
  uint64_t stream = 0;
};

struct Bond {
  uint32_t receptor;  // index into the receptor list (cell * receptors per cell + k)
  uint32_t ligand;    // index into the ligand list
};

class BondKinetics : public system::Component {
 public:
  // Checks the setup (vertices on the mesh, ligands in the box, parameters) and adds the
  // kinetics and the bond force to the simulation.
  static std::shared_ptr<BondKinetics> add(system::Simulation& sim, AdhesionSetup setup);

  std::string name() const override { return setup_.name; }
  std::vector<Slot> slots() const override;
  void act(system::Stage stage, system::Simulation& sim) override;
  void beginStep() override;
  void undoStep(system::Simulation& sim, bool resorted) override;
  SavedState checkpointState() const override;
  std::string checkpointSignature() const override;
  void checkCheckpointState(const SavedState& state) const override;
  void restoreCheckpointState(system::Simulation& sim, const SavedState& state) override;

  const BondParameters& parameters() const { return setup_.parameters; }
  // Checks and takes new parameters; the caller invalidates the simulation's forces (a changed
  // k_s or l0 changes them).
  void setParameters(const BondParameters& p);
  size_t receptorCount() const;
  size_t ligandCount() const { return setup_.ligands.size() / 3; }
  const std::vector<double>& ligands() const { return setup_.ligands; }
  const std::vector<int>& receptorVertices() const { return setup_.receptorVertices; }
  int receptorsPerCell() const { return static_cast<int>(setup_.receptorVertices.size()); }
  const std::vector<Bond>& bonds() const { return bonds_; }
  long long formed() const { return formed_; }
  long long ruptured() const { return ruptured_; }
  // Live counts: bonds held by each receptor, the ligands' partners (-1 when free).
  const std::vector<int>& receptorBonds() const { return receptorBonds_; }
  const std::vector<int32_t>& ligandPartner() const { return ligandPartner_; }
  // The particle id of a receptor now (its cell's first id plus its vertex).
  uint32_t receptorId(uint32_t receptor) const;
  // The bond's vector from the receptor to the ligand (minimum image) at the current positions.
  std::array<double, 3> bondVector(const system::Simulation& sim, const Bond& b) const;
  // (over several ranks every rank keeps the same bonds: the receptors' positions are gathered
  // from their ranks, the kinetics run on every rank alike, and each rank applies the forces on
  // its own receptors; the ligands' force and the energy are summed over the ranks)
  // Every bond's, in the order of bonds() (over several MPI ranks from the receptors' positions
  // on every rank: collective).
  std::vector<std::array<double, 3>> bondVectors(const system::Simulation& sim) const;
  // The bond forces' sum on the ligands in the last force pass, and their energy.
  const std::array<double, 3>& ligandForce() const { return ligandForce_; }
  double energy() const { return energy_; }

  // The kinetics of one step (ruptures, then formation) at the current positions; act() calls it.
  void updateBonds(const system::Simulation& sim, long step);
  // Adds the bond forces (eq. 13) to the receptors' particles; the force pass calls it.
  void addForces(forces::ForceContext& ctx);

 private:
  explicit BondKinetics(AdhesionSetup setup) : setup_(std::move(setup)) {}
  void checkSetup(const system::Simulation& sim) const;
  void receptorPositions(const system::Simulation& sim);
  std::vector<double> gatherReceptors(const system::Simulation& sim) const;
  void bindLigands(const system::Simulation& sim, uint64_t key);
  void binLigands();
  void checkReach(const BondParameters& p) const;
  size_t receptorIndex(const system::Particles& p, uint32_t receptor) const;
  // returns this rank's share of the energy (over several ranks the sums are the whole system's)
  double bondSums(const system::Box& box, system::Particles& p, bool add);
  bool decomposed_ = false;  // the simulation runs over several MPI ranks
  static constexpr int kStateVersion = 1;  // of the checkpoint state
  size_t binIndex(const double* x) const;
  void recount();

  AdhesionSetup setup_;
  std::vector<Bond> bonds_;
  std::vector<int> receptorBonds_;      // by receptor
  std::vector<int32_t> ligandPartner_;  // by ligand: its receptor, -1 when free
  long long formed_ = 0, ruptured_ = 0;
  std::array<double, 3> ligandForce_{0, 0, 0};
  double energy_ = 0;
  std::array<double, 3> boxLength_{};
  std::array<bool, 3> periodic_{};
  std::vector<double> receptorX_;  // scratch: the receptors' positions, wrapped
  // the ligands' bins (built for d_on = binnedFor_) and the formation pass's candidate pairs
  double binnedFor_ = -1;
  std::array<int, 3> bins_{1, 1, 1};
  std::array<double, 3> binInverse_{1, 1, 1};
  std::vector<uint32_t> binStart_, binItems_;
  struct Candidate {
    uint32_t ligand, receptor;
    double length;
  };
  std::vector<Candidate> candidates_;
  struct Saved {
    std::vector<Bond> bonds;
    long long formed = 0, ruptured = 0;
    std::array<double, 3> ligandForce{0, 0, 0};
    double energy = 0;
    BondParameters parameters;
  } beforeStep_{};
};

// The bond force of an adhesion in the force pass (the kinetics keep the bonds).
class AdhesionBondForce : public forces::Force {
 public:
  explicit AdhesionBondForce(std::shared_ptr<BondKinetics> kinetics)
      : kinetics_(std::move(kinetics)) {}
  std::string name() const override { return kinetics_->name() + "_bonds"; }
  void compute(forces::ForceContext& ctx) override { kinetics_->addForces(ctx); }

 private:
  std::shared_ptr<BondKinetics> kinetics_;
};

}  // namespace hemo::adhesion
