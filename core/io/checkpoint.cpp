#include "core/io/checkpoint.hpp"

#include <cstdio>
#include <filesystem>
#include <sstream>
#include <cstring>
#include <type_traits>

#include "core/base/atomic_file.hpp"
#include "core/base/error.hpp"
#include "core/io/hdf5_file.hpp"
#include "core/cells/membrane_population.hpp"
#include "core/system/simulation.hpp"

namespace hemo::io {

using namespace h5;

namespace {

std::string speciesSignature(const system::Simulation& sim) {
  std::ostringstream out;
  out.precision(17);
  for (int s = 0; s < sim.speciesCount(); ++s) out << sim.species(s).name << ' ' << sim.species(s).mass << '\n';
  return out.str();
}

std::string populationSignature(const system::Simulation& sim) {
  std::ostringstream out;
  for (const auto& p : sim.populations()) {
    out << p->name() << ' ' << p->cellCount() << ' ' << p->verticesPerCell();
    for (int c = 0; c < p->cellCount(); ++c) out << ' ' << p->firstId(c);
    out << '\n';
  }
  return out.str();
}

// The components other than boundaries (kept under "boundaries") that keep a state: those
// with a signature, in order of addition.
std::vector<std::shared_ptr<system::Component>> statefulComponents(const system::Simulation& sim) {
  std::vector<std::shared_ptr<system::Component>> out;
  for (auto& c : sim.components())
    if (!dynamic_cast<const system::Boundary*>(c.get()) && !c->checkpointSignature().empty())
      out.push_back(c);
  return out;
}

}  // namespace

void writeCheckpoint(const std::string& path, system::Simulation& sim) {
  quietErrors();
  sim.settleForCheckpoint();
  writeThroughTemporary(path, [&](const std::string& tmp) {
    const Where w{"checkpoint", path};
    Handle file(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose);
    if (file.id < 0) fail("checkpoint: cannot create '", tmp, "'");
    Handle root(H5Gopen2(file.id, "/", H5P_DEFAULT), H5Gclose);
    writeText(w, root.id, "hemodpd", "checkpoint");
    writeScalar<int32_t>(w, root.id, "format_version", kCheckpointVersion);
    const auto st = sim.state();
    writeScalar<int64_t>(w, root.id, "step", st.step);
    writeScalar<double>(w, root.id, "time", st.time);
    writeScalar<int64_t>(w, root.id, "seed", static_cast<int64_t>(sim.seed()));
    writeScalar<int64_t>(w, root.id, "fills", st.fills);
    writeScalar<int64_t>(w, root.id, "next_id", st.nextId);
    writeScalar<double>(w, root.id, "energy", st.energy);
    writeScalar<double>(w, root.id, "virial", st.virial);
    writeText(w, root.id, "species", speciesSignature(sim));
    writeText(w, root.id, "populations", populationSignature(sim));
    Handle group(H5Gcreate2(file.id, "particles", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
    // every saved per-particle field, under its own name
    sim.particles().forEachField([&](const system::FieldInfo& f, const auto& array) {
      if (f.saved) writeArray(w, group.id, f.name, array, f.width);
    });
    // the boundaries' own state (walls: force sums, image-velocity means), in their order
    Handle bounds(H5Gcreate2(file.id, "boundaries", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                  H5Gclose);
    writeScalar<int64_t>(w, bounds.id, "count", static_cast<int64_t>(sim.boundaries().size()));
    for (size_t k = 0; k < sim.boundaries().size(); ++k) {
      const auto saved = sim.boundaries()[k]->checkpointState();
      writeText(w, bounds.id, ("signature_" + std::to_string(k)).c_str(),
                sim.boundaries()[k]->checkpointSignature());
      writeArray(w, bounds.id, ("integers_" + std::to_string(k)).c_str(), saved.integers, 1);
      writeArray(w, bounds.id, ("reals_" + std::to_string(k)).c_str(), saved.reals, 1);
    }
    // the other components' state (bond kinetics, rigid bodies), each under its name
    const auto stateful = statefulComponents(sim);
    Handle comps(H5Gcreate2(file.id, "components", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
    writeScalar<int64_t>(w, comps.id, "count", static_cast<int64_t>(stateful.size()));
    for (size_t k = 0; k < stateful.size(); ++k) {
      const auto saved = stateful[k]->checkpointState();
      const std::string key = std::to_string(k);
      writeText(w, comps.id, ("name_" + key).c_str(), stateful[k]->name());
      writeText(w, comps.id, ("signature_" + key).c_str(), stateful[k]->checkpointSignature());
      writeArray(w, comps.id, ("integers_" + key).c_str(), saved.integers, 1);
      writeArray(w, comps.id, ("reals_" + key).c_str(), saved.reals, 1);
    }
    if (H5Fflush(file.id, H5F_SCOPE_GLOBAL) < 0) fail("checkpoint: writing '", path, "' failed");
  });
}

void readCheckpoint(const std::string& path, system::Simulation& sim) {
  const Where w{"checkpoint", path};
  if (!std::filesystem::exists(path)) fail("restore: no checkpoint file '", path, "'");
  Handle file(openForReading(w), H5Fclose);
  Handle root(H5Gopen2(file.id, "/", H5P_DEFAULT), H5Gclose);
  int version = readScalar<int32_t>(w, root.id, "format_version");
  if (version != kCheckpointVersion)
    fail(path, ": checkpoint format version ", version, ", this hemodpd reads version ", kCheckpointVersion);
  if (readText(w, root.id, "species") != speciesSignature(sim))
    fail(path, ": the checkpoint's species (", readText(w, root.id, "species"),
         ") differ from the simulation's (", speciesSignature(sim), ")");
  Handle group(H5Gopen2(file.id, "particles", H5P_DEFAULT), H5Gclose);
  if (group.id < 0) fail(path, ": not a valid checkpoint (no particles)");
  const size_t n = sim.count();
  const long long stored = arraySize(group.id, "id");
  if (stored < 0) fail(path, ": not a valid checkpoint (no particle ids)");
  if (stored != static_cast<long long>(n))
    fail(path, ": the checkpoint holds ", stored, " particles, the simulation ", n,
         " (rebuild the same set-up before restoring)");
  if (readText(w, root.id, "populations") != populationSignature(sim))
    fail(path, ": the checkpoint's cell populations differ from the simulation's");
  if (static_cast<uint64_t>(readScalar<int64_t>(w, root.id, "seed")) != sim.seed())
    fail(path, ": the checkpoint was written with seed ", readScalar<int64_t>(w, root.id, "seed"),
         ", the simulation has seed ", sim.seed());
  system::Simulation::State st;
  st.step = readScalar<int64_t>(w, root.id, "step");
  st.time = readScalar<double>(w, root.id, "time");
  st.fills = readScalar<int64_t>(w, root.id, "fills");
  st.nextId = static_cast<uint32_t>(readScalar<int64_t>(w, root.id, "next_id"));
  st.energy = readScalar<double>(w, root.id, "energy");
  st.virial = readScalar<double>(w, root.id, "virial");
  system::Particles q;
  q.forEachField([&](const system::FieldInfo& f, auto& array) {
    using T = typename std::decay_t<decltype(array)>::value_type;
    if (f.saved) array = readArray<T>(w, group.id, f.name, f.width * n);
  });
  // the boundaries' state: read and checked before anything changes (a checkpoint written
  // before it was kept has none: the boundaries then keep their own)
  std::vector<system::Boundary::SavedState> saved;
  if (H5Lexists(file.id, "boundaries", H5P_DEFAULT) > 0) {
    Handle bounds(H5Gopen2(file.id, "boundaries", H5P_DEFAULT), H5Gclose);
    if (bounds.id < 0) fail(path, ": not a valid checkpoint (unreadable boundaries)");
    const int64_t count = readScalar<int64_t>(w, bounds.id, "count");
    if (count != static_cast<int64_t>(sim.boundaries().size()))
      fail(path, ": the checkpoint has ", count, " boundaries (walls, membrane bounce-back), ",
           "the simulation ", sim.boundaries().size(),
           " (rebuild the same set-up before restoring)");
    saved.resize(sim.boundaries().size());
    for (size_t k = 0; k < saved.size(); ++k) {
      const system::Boundary& b = *sim.boundaries()[k];
      const std::string key = std::to_string(k);
      const std::string signature = readText(w, bounds.id, ("signature_" + key).c_str());
      if (signature != b.checkpointSignature())
        fail(path, ": boundary ", k + 1, " of the checkpoint is a ", signature,
             ", the simulation's a ", b.checkpointSignature(),
             " (add the same walls in the same order before restoring)");
      const std::string ints = "integers_" + key, reals = "reals_" + key;
      const long long ni = arraySize(bounds.id, ints.c_str()),
                      nr = arraySize(bounds.id, reals.c_str());
      if (ni < 0 || nr < 0)
        fail(path, ": not a valid checkpoint (no state of boundary ", k + 1, ")");
      saved[k].integers = readArray<int64_t>(w, bounds.id, ints.c_str(), size_t(ni));
      saved[k].reals = readArray<double>(w, bounds.id, reals.c_str(), size_t(nr));
      b.checkCheckpointState(saved[k]);
    }
  }
  // the other components' state, checked the same way (files without the group have none)
  const auto stateful = statefulComponents(sim);
  std::vector<system::ComponentState> others(stateful.size());
  if (H5Lexists(file.id, "components", H5P_DEFAULT) > 0) {
    Handle comps(H5Gopen2(file.id, "components", H5P_DEFAULT), H5Gclose);
    if (comps.id < 0) fail(path, ": not a valid checkpoint (unreadable components)");
    const int64_t count = readScalar<int64_t>(w, comps.id, "count");
    if (count != static_cast<int64_t>(stateful.size()))
      fail(path, ": the checkpoint has the state of ", count, " components, the simulation has ",
           stateful.size(), " that keep state (rebuild the same set-up before restoring)");
    for (size_t k = 0; k < stateful.size(); ++k) {
      const std::string key = std::to_string(k);
      const std::string name = readText(w, comps.id, ("name_" + key).c_str());
      const std::string signature = readText(w, comps.id, ("signature_" + key).c_str());
      if (name != stateful[k]->name() || signature != stateful[k]->checkpointSignature())
        fail(path, ": component ", k + 1, " of the checkpoint is '", name, "' (", signature,
             "), the simulation's '", stateful[k]->name(), "' (", stateful[k]->checkpointSignature(), ")");
      const std::string ints = "integers_" + key, reals = "reals_" + key;
      const long long ni = arraySize(comps.id, ints.c_str()), nr = arraySize(comps.id, reals.c_str());
      if (ni < 0 || nr < 0) fail(path, ": not a valid checkpoint (no state of component '", name, "')");
      others[k].integers = readArray<int64_t>(w, comps.id, ints.c_str(), size_t(ni));
      others[k].reals = readArray<double>(w, comps.id, reals.c_str(), size_t(nr));
      stateful[k]->checkCheckpointState(others[k]);
    }
  } else if (!stateful.empty()) {
    fail(path, ": the checkpoint has no component state, the simulation has ", stateful.size(),
         " components that keep state (first: '", stateful[0]->name(), "')");
  }
  sim.restoreState(st, std::move(q));
  for (size_t k = 0; k < saved.size(); ++k)
    sim.boundaries()[k]->restoreCheckpointState(sim, saved[k]);
  for (size_t k = 0; k < stateful.size(); ++k) stateful[k]->restoreCheckpointState(sim, others[k]);
}

}  // namespace hemo::io
