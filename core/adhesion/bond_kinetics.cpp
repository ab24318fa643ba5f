#include "core/adhesion/bond_kinetics.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "core/base/error.hpp"
#include "core/base/rng.hpp"
#include "core/cells/membrane_population.hpp"
#include "core/parallel/communicator.hpp"
#include "core/system/simulation.hpp"
#include "core/walls/wall.hpp"

namespace hemo::adhesion {

namespace {
// purposes of the random numbers (with the adhesion's stream)
constexpr uint64_t kPurposeOff = 1, kPurposeOn = 2;

// The uniform number of one (receptor, ligand) pair under a step's key.
double pairUniform(uint64_t key, uint32_t receptor, uint32_t ligand) {
  return uniform01(key ^
                   ((static_cast<uint64_t>(receptor) << 32 | ligand) * 0x9e3779b97f4a7c15ULL));
}
}  // namespace

OffLaw offLawFromName(const std::string& name) {
  if (name == "chapter") return OffLaw::Chapter;
  if (name == "bell") return OffLaw::Bell;
  if (name == "catch_slip") return OffLaw::CatchSlip;
  fail("adhesion: unknown off_law '", name, "' (known: chapter, bell, catch_slip)");
}

const char* offLawName(OffLaw law) {
  switch (law) {
    case OffLaw::Bell:
      return "bell";
    case OffLaw::CatchSlip:
      return "catch_slip";
    default:
      return "chapter";
  }
}

void BondParameters::check() const {
  auto nonNegative = [](const char* name, double v) {
    if (!(v >= 0) || !std::isfinite(v)) fail("adhesion: ", name, " must be >= 0, got ", v);
  };
  auto positive = [](const char* name, double v) {
    if (!(v > 0) || !std::isfinite(v)) fail("adhesion: ", name, " must be > 0, got ", v);
  };
  nonNegative("k_on", kOn);
  nonNegative("k_off", kOff);
  nonNegative("sigma_on", sigmaOn);
  nonNegative("sigma_off", sigmaOff);
  nonNegative("l0", l0);
  nonNegative("k_s", ks);
  positive("d_on", dOn);
  positive("d_off", dOff);
  positive("kBT", kBT);
  if (dOn > dOff)
    fail("adhesion: d_on (", dOn, ") must not exceed d_off (", dOff,
         "): a bond would form only to break");
  if (offLaw == OffLaw::Bell) positive("x_bell (Bell's slip length)", xBell);
  if (offLaw == OffLaw::CatchSlip) {
    positive("x_catch (the catch pathway's length)", xCatch);
    positive("x_slip (the slip pathway's length)", xSlip);
    nonNegative("k_slip", kSlip);
  }
}

// eq. (12), left
double BondParameters::onRate(double length) const {
  const double s = length - l0;
  return kOn * std::exp(-sigmaOn * s * s / (2 * kBT));
}

// eq. (12), right, or a force-dependent law named instead
double BondParameters::offRate(double length) const {
  const double s = length - l0;
  switch (offLaw) {
    case OffLaw::Bell:
      return kOff * std::exp(xBell * std::fabs(ks * s) / kBT);
    case OffLaw::CatchSlip: {
      const double f = std::fabs(ks * s);
      return kOff * std::exp(-xCatch * f / kBT) + kSlip * std::exp(xSlip * f / kBT);
    }
    default:
      return kOff * std::exp(sigmaOff * s * s / (2 * kBT));
  }
}

std::shared_ptr<BondKinetics> BondKinetics::add(system::Simulation& sim, AdhesionSetup setup) {
  std::shared_ptr<BondKinetics> k(new BondKinetics(std::move(setup)));
  k->decomposed_ = sim.domain() != nullptr;
  for (int a = 0; a < 3; ++a) {
    k->boxLength_[a] = sim.box().length(a);
    k->periodic_[a] = sim.box().periodic(a);
  }
  k->checkSetup(sim);
  // a stream of random numbers of its own: the count of adhesions added before it
  k->setup_.stream = 0;
  for (const auto& c : sim.components())
    if (dynamic_cast<const BondKinetics*>(c.get())) ++k->setup_.stream;
  k->ligandPartner_.assign(k->ligandCount(), -1);
  k->receptorBonds_.assign(k->receptorCount(), 0);
  sim.addComponent(k);
  sim.addForce(std::make_unique<AdhesionBondForce>(k));
  return k;
}

void BondKinetics::checkSetup(const system::Simulation& sim) const {
  const AdhesionSetup& s = setup_;
  if (s.name.empty()) fail("adhesion: the name must not be empty");
  for (const auto& c : sim.components())
    if (c->name() == s.name)
      fail("adhesion: a component named '", s.name, "' exists already (give another name)");
  if (!s.cells) fail("adhesion: no cells (the population that carries the receptors)");
  if (s.cells->cellCount() == 0)
    fail("adhesion: the population '", s.cells->name(), "' has no cells");
  bool registered = false;
  for (const auto& p : sim.populations()) registered = registered || p == s.cells;
  if (!registered)
    fail("adhesion: the population '", s.cells->name(), "' belongs to another simulation");
  if (s.receptorVertices.empty())
    fail("adhesion: no receptors (give at least one membrane vertex)");
  const int nv = s.cells->verticesPerCell();
  std::vector<int> sorted = s.receptorVertices;
  std::sort(sorted.begin(), sorted.end());
  for (size_t k = 0; k < sorted.size(); ++k) {
    if (sorted[k] < 0 || sorted[k] >= nv)
      fail("adhesion: receptor vertex ", sorted[k] + 1, " is not on the mesh (1 to ", nv, ")");
    if (k > 0 && sorted[k] == sorted[k - 1])
      fail("adhesion: receptor vertex ", sorted[k] + 1, " is listed twice");
  }
  if (s.ligands.empty()) fail("adhesion: no ligands");
  if (s.ligands.size() % 3 != 0) fail("adhesion: the ligand positions must come in threes");
  const system::Box& box = sim.box();
  for (size_t i = 0; i < s.ligands.size(); ++i) {
    const int a = static_cast<int>(i % 3);
    const double x = s.ligands[i];
    if (!std::isfinite(x) || x < 0 || x > box.length(a))
      fail("adhesion: ligand ", i / 3 + 1, " lies outside the box (coordinate ", "xyz"[a], " = ", x,
           ")");
  }
  if (s.ligands.size() / 3 > 0x7fffffffULL)
    fail("adhesion: too many ligands (", s.ligands.size() / 3, ")");
  if (double(s.cells->cellCount()) * double(s.receptorVertices.size()) > 2147483647.0)
    fail("adhesion: too many receptors (", s.cells->cellCount(), " cells of ",
         s.receptorVertices.size(), ")");
  s.parameters.check();
  checkReach(s.parameters);
}

void BondKinetics::setParameters(const BondParameters& p) {
  p.check();
  checkReach(p);
  setup_.parameters = p;
}

// A bond is measured by the minimum image: it must not reach half a periodic box.
void BondKinetics::checkReach(const BondParameters& p) const {
  for (int a = 0; a < 3; ++a)
    if (periodic_[a] && !(p.dOff < 0.5 * boxLength_[a]))
      fail("adhesion: d_off (", p.dOff, ") must be below half the periodic box along ", "xyz"[a],
           " (", 0.5 * boxLength_[a], ")");
}

// The particle index of a receptor now; a missing particle is an error that names it.
size_t BondKinetics::receptorIndex(const system::Particles& p, uint32_t receptor) const {
  const uint32_t id = receptorId(receptor);
  if (id >= p.indexOfId.size() || p.indexOfId[id] == UINT32_MAX)
    fail("adhesion '", setup_.name, "': receptor ", receptor + 1, " has no particle (id ", id, ")");
  return p.indexOfId[id];
}

size_t BondKinetics::receptorCount() const {
  return static_cast<size_t>(setup_.cells->cellCount()) * setup_.receptorVertices.size();
}

uint32_t BondKinetics::receptorId(uint32_t receptor) const {
  const size_t per = setup_.receptorVertices.size();
  return setup_.cells->firstId(static_cast<int>(receptor / per)) +
         static_cast<uint32_t>(setup_.receptorVertices[receptor % per]);
}

std::vector<system::Component::Slot> BondKinetics::slots() const {
  return {{system::Stage::BeforeForces, system::order::kKinetics},
          {system::Stage::AfterForces, system::order::kKinetics}};
}

void BondKinetics::act(system::Stage stage, system::Simulation& sim) {
  if (stage == system::Stage::BeforeForces) {
    // the step's positions are those after the drift; the noise of the step is keyed step + 1
    updateBonds(sim, sim.step() + 1);
  } else if (stage == system::Stage::AfterForces && setup_.wall) {
    setup_.wall->addForce(ligandForce_);
  }
}

std::array<double, 3> BondKinetics::bondVector(const system::Simulation& sim, const Bond& b) const {
  const system::Particles& p = sim.particles();
  const size_t i = receptorIndex(p, b.receptor);
  std::array<double, 3> d;
  for (int a = 0; a < 3; ++a)
    d[a] = sim.box().minimumImage(a, setup_.ligands[3 * size_t(b.ligand) + a] - p.pos[3 * i + a]);
  return d;
}

void BondKinetics::updateBonds(const system::Simulation& sim, long step) {
  const BondParameters& par = setup_.parameters;
  const double dt = sim.dt();
  const system::Box& box = sim.box();
  if (receptorBonds_.size() != receptorCount()) recount();
  receptorPositions(sim);
  auto length = [&](uint32_t r, uint32_t l) {
    double s = 0;
    for (int a = 0; a < 3; ++a) {
      const double d =
          box.minimumImage(a, setup_.ligands[3 * size_t(l) + a] - receptorX_[3 * size_t(r) + a]);
      s += d * d;
    }
    return std::sqrt(s);
  };

  // 1. ruptures: beyond d_off at once, else with P_off = 1 - exp(-k_off(l) dt)
  const uint64_t offKey =
      stepKey(sim.seed(), static_cast<uint64_t>(step), 1000 * setup_.stream + kPurposeOff);
  size_t kept = 0;
  for (const Bond& b : bonds_) {
    const double l = length(b.receptor, b.ligand);
    bool rupture = l > par.dOff;
    if (!rupture) {
      const double pOff = -std::expm1(-par.offRate(l) * dt);
      rupture = pairUniform(offKey, b.receptor, b.ligand) < pOff;
    }
    if (rupture) {
      ligandPartner_[b.ligand] = -1;
      --receptorBonds_[b.receptor];
      ++ruptured_;
    } else {
      bonds_[kept++] = b;
    }
  }
  bonds_.resize(kept);

  // 2. formation: each free ligand tries its receptors within d_on in receptor order and stops
  // at the first bond formed
  if (par.kOn > 0)
    bindLigands(
        sim, stepKey(sim.seed(), static_cast<uint64_t>(step), 1000 * setup_.stream + kPurposeOn));
}

// The ligands binned on a grid of cells at least d_on wide (ligands never move: built again only
// when d_on changes).
void BondKinetics::binLigands() {
  const double dOn = setup_.parameters.dOn;
  if (binnedFor_ == dOn) return;
  // at most about 2^22 bins: wider bins in a large box (still at least d_on)
  double width = dOn;
  for (;;) {
    double total = 1;
    for (int a = 0; a < 3; ++a) total *= std::max(1.0, std::floor(boxLength_[a] / width));
    if (total <= 4194304) break;
    width *= 1.25;
  }
  for (int a = 0; a < 3; ++a) {
    bins_[a] = static_cast<int>(std::max(1.0, std::floor(boxLength_[a] / width)));
    binInverse_[a] = bins_[a] / boxLength_[a];
  }
  const size_t nb = size_t(bins_[0]) * bins_[1] * bins_[2], nl = ligandCount();
  binStart_.assign(nb + 1, 0);
  std::vector<uint32_t> binOf(nl);
  for (size_t l = 0; l < nl; ++l) {
    binOf[l] = static_cast<uint32_t>(binIndex(&setup_.ligands[3 * l]));
    ++binStart_[binOf[l] + 1];
  }
  for (size_t k = 0; k < nb; ++k) binStart_[k + 1] += binStart_[k];
  binItems_.resize(nl);
  std::vector<uint32_t> fill(binStart_.begin(), binStart_.end() - 1);
  for (size_t l = 0; l < nl; ++l)
    binItems_[fill[binOf[l]]++] = static_cast<uint32_t>(l);  // by ligand, in each bin
  binnedFor_ = dOn;
}

size_t BondKinetics::binIndex(const double* x) const {
  int c[3];
  for (int a = 0; a < 3; ++a) c[a] = system::Box::cellIndex(x[a], binInverse_[a], bins_[a]);
  return (size_t(c[2]) * bins_[1] + c[1]) * bins_[0] + c[0];
}

// Formation: the free ligands within d_on of each receptor (from the ligands' bins), grouped by
// ligand; each ligand tries its receptors in receptor order and stops at the first bond formed.
// The ligands decide independently (a receptor may hold any number of bonds), so this is the
// chapter's loop over free ligands.
void BondKinetics::bindLigands(const system::Simulation& sim, uint64_t key) {
  const BondParameters& par = setup_.parameters;
  const system::Box& box = sim.box();
  binLigands();
  const size_t nr = receptorCount();
  const double dOn2 = par.dOn * par.dOn;
  candidates_.clear();
  for (size_t r = 0; r < nr; ++r) {
    const double* x = &receptorX_[3 * r];
    int c[3], near[3][3], count[3];
    for (int a = 0; a < 3; ++a) {
      c[a] = system::Box::cellIndex(x[a], binInverse_[a], bins_[a]);
      count[a] = 0;
      for (int d = -1; d <= 1; ++d) {  // each neighbouring bin once, also with fewer than three
        int k = c[a] + d;
        if (periodic_[a])
          k = (k + bins_[a]) % bins_[a];
        else if (k < 0 || k >= bins_[a])
          continue;
        bool seen = false;
        for (int j = 0; j < count[a]; ++j) seen = seen || near[a][j] == k;
        if (!seen) near[a][count[a]++] = k;
      }
    }
    for (int i = 0; i < count[2]; ++i)
      for (int j = 0; j < count[1]; ++j)
        for (int k = 0; k < count[0]; ++k) {
          const size_t bin = (size_t(near[2][i]) * bins_[1] + near[1][j]) * bins_[0] + near[0][k];
          for (uint32_t m = binStart_[bin]; m < binStart_[bin + 1]; ++m) {
            const uint32_t l = binItems_[m];
            if (ligandPartner_[l] >= 0) continue;
            const double* y = &setup_.ligands[3 * size_t(l)];
            double s = 0;
            for (int a = 0; a < 3; ++a) {
              const double d = box.minimumImage(a, y[a] - x[a]);
              s += d * d;
            }
            if (s <= dOn2) candidates_.push_back({l, static_cast<uint32_t>(r), std::sqrt(s)});
          }
        }
  }
  std::sort(candidates_.begin(), candidates_.end(), [](const Candidate& a, const Candidate& b) {
    return a.ligand != b.ligand ? a.ligand < b.ligand : a.receptor < b.receptor;
  });
  for (size_t k = 0; k < candidates_.size(); ++k) {
    const Candidate& cand = candidates_[k];
    if (ligandPartner_[cand.ligand] >= 0) continue;  // bound by an earlier receptor of this step
    const double pOn = -std::expm1(-par.onRate(cand.length) * sim.dt());
    if (pairUniform(key, cand.receptor, cand.ligand) < pOn) {
      bonds_.push_back({cand.receptor, cand.ligand});
      ligandPartner_[cand.ligand] = static_cast<int32_t>(cand.receptor);
      ++receptorBonds_[cand.receptor];
      ++formed_;
    }
  }
}

// eq. (13): F = k_s (l - l0) along the bond, on the receptor's vertex; the ligand's share is
// summed (it goes to the wall, when one is named)
void BondKinetics::addForces(forces::ForceContext& ctx) {
  ctx.energy += bondSums(ctx.box, ctx.particles, true);
}

// The bonds' forces on their receptors (added to the particles when `add`), their sum on the
// ligands and their energy.
double BondKinetics::bondSums(const system::Box& box, system::Particles& p, bool add) {
  const BondParameters& par = setup_.parameters;
  ligandForce_ = {0, 0, 0};
  energy_ = 0;
  const bool cut = decomposed_;  // over several ranks: this rank's own receptors here
  for (const Bond& b : bonds_) {
    if (cut) {
      const uint32_t id = receptorId(b.receptor);
      if (id >= p.indexOfId.size() || p.indexOfId[id] == UINT32_MAX ||
          (!p.ghost.empty() && p.ghost[p.indexOfId[id]]))
        continue;
    }
    const size_t i = receptorIndex(p, b.receptor);
    double d[3], l2 = 0;
    for (int a = 0; a < 3; ++a) {
      d[a] = box.minimumImage(a, setup_.ligands[3 * size_t(b.ligand) + a] - p.pos[3 * i + a]);
      l2 += d[a] * d[a];
    }
    const double l = std::sqrt(l2);
    const double stretch = l - par.l0;
    energy_ += 0.5 * par.ks * stretch * stretch;
    if (l < 1e-12) continue;  // no direction: a bond at zero length pulls nowhere
    const double scale =
        par.ks * stretch / l;  // > 0: stretched, the receptor is pulled to the ligand
    for (int a = 0; a < 3; ++a) {
      if (add) p.force[3 * i + a] += scale * d[a];
      ligandForce_[a] -= scale * d[a];
    }
  }
  const double own = energy_;  // this rank's share (the force evaluation sums the ranks)
  if (cut) {
    double sums[4] = {ligandForce_[0], ligandForce_[1], ligandForce_[2], energy_};
    parallel::sum(sums, 4);
    ligandForce_ = {sums[0], sums[1], sums[2]};
    energy_ = sums[3];
  }
  return own;
}

void BondKinetics::recount() {
  receptorBonds_.assign(receptorCount(), 0);
  ligandPartner_.assign(ligandCount(), -1);
  for (const Bond& b : bonds_) {
    if (b.receptor >= receptorBonds_.size() || b.ligand >= ligandPartner_.size())
      fail("adhesion '", setup_.name, "': a bond names receptor ", b.receptor + 1, " and ligand ",
           b.ligand + 1, ", beyond the ", receptorBonds_.size(), " receptors and ",
           ligandPartner_.size(), " ligands");
    ++receptorBonds_[b.receptor];
    ligandPartner_[b.ligand] = static_cast<int32_t>(b.receptor);
  }
}

void BondKinetics::beginStep() {
  beforeStep_.bonds = bonds_;
  beforeStep_.formed = formed_;
  beforeStep_.ruptured = ruptured_;
  beforeStep_.ligandForce = ligandForce_;
  beforeStep_.energy = energy_;
  beforeStep_.parameters = setup_.parameters;  // a callback inside the step may set{} them
}

void BondKinetics::undoStep(system::Simulation&, bool) {
  bonds_ = beforeStep_.bonds;
  formed_ = beforeStep_.formed;
  ruptured_ = beforeStep_.ruptured;
  ligandForce_ = beforeStep_.ligandForce;
  energy_ = beforeStep_.energy;
  setup_.parameters = beforeStep_.parameters;
  recount();
}

}  // namespace hemo::adhesion
