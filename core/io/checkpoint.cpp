#include "core/io/checkpoint.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <type_traits>

#include "core/base/atomic_file.hpp"
#include "core/base/error.hpp"
#include "core/cells/membrane_population.hpp"
#include "core/io/hdf5_file.hpp"
#include "core/parallel/communicator.hpp"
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

std::vector<std::shared_ptr<system::Component>> boundaryList(const system::Simulation& sim) {
  return {sim.boundaries().begin(), sim.boundaries().end()};
}

// The own state of each component of `list` in group `name`: count, then for each k its
// signature_k (and name_k when `named`), integers_k and reals_k.
void writeStates(const Where& w, hid_t file, const char* name,
                 const std::vector<std::shared_ptr<system::Component>>& list, bool named) {
  Handle group(H5Gcreate2(file, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
  writeScalar<int64_t>(w, group.id, "count", static_cast<int64_t>(list.size()));
  for (size_t k = 0; k < list.size(); ++k) {
    const auto saved = list[k]->checkpointState();
    const std::string key = std::to_string(k);
    if (named) writeText(w, group.id, ("name_" + key).c_str(), list[k]->name());
    writeText(w, group.id, ("signature_" + key).c_str(), list[k]->checkpointSignature());
    writeArray(w, group.id, ("integers_" + key).c_str(), saved.integers, 1);
    writeArray(w, group.id, ("reals_" + key).c_str(), saved.reals, 1);
  }
}

// Reads the states that writeStates wrote and has each component check its own; nothing changes
// here. An absent group: the boundaries (named = false) keep their own state (older files), a
// component that keeps state is an error.
std::vector<system::ComponentState> readStates(
    const Where& w, hid_t file, const char* name,
    const std::vector<std::shared_ptr<system::Component>>& list, bool named, uintmax_t fileBytes) {
  const std::string& path = w.path;
  const char* what = named ? "components that keep state" : "boundaries (walls, membrane bounce-back)";
  if (H5Lexists(file, name, H5P_DEFAULT) <= 0) {
    if (named && !list.empty())
      fail(path, ": the checkpoint has no component state, the simulation has ", list.size(),
           " components that keep state (first: '", list[0]->name(), "')");
    return {};
  }
  Handle group(H5Gopen2(file, name, H5P_DEFAULT), H5Gclose);
  if (group.id < 0) fail(path, ": not a valid checkpoint (unreadable ", name, ")");
  const int64_t count = readScalar<int64_t>(w, group.id, "count");
  if (count < 0 || count > (1 << 20))
    fail(path, ": the checkpoint is damaged (", what, " count ", count, ")");
  if (count != static_cast<int64_t>(list.size())) {
    // name the first one that is missing (or extra), with the call that adds it
    std::string first;
    const size_t k = std::min<size_t>(size_t(count), list.size());
    if (size_t(count) > list.size()) {
      const std::string key = std::to_string(k);
      if (H5Aexists(group.id, ("signature_" + key).c_str()) > 0)
        first = readText(w, group.id, ("signature_" + key).c_str());
    }
    const char* call =
        named ? "the call that made it"
              : (first.rfind("wall", 0) == 0 ? "sim:add_wall{...}" : "cells:bounce_back{...}");
    const std::string nameKey = "name_" + std::to_string(k);
    if (named && size_t(count) > list.size() && H5Aexists(group.id, nameKey.c_str()) > 0)
      first = "component named '" + readText(w, group.id, nameKey.c_str()) + "'";
    if (size_t(count) > list.size())
      fail(path, ": the checkpoint has ", count, " ", what, ", the simulation ", list.size(),
           "; the first missing is ", k + 1, ": a ",
           first.empty() ? std::string(named ? "component" : "membrane bounce-back") : first,
           ": add it with ", call,
           " (in the same order as the run that wrote the file) before restoring");
    fail(path, ": the checkpoint has ", count, " ", what, ", the simulation ", list.size(), " (",
         list[k]->checkpointSignature(), " is not in the file)");
  }
  std::vector<system::ComponentState> states(list.size());
  for (size_t k = 0; k < list.size(); ++k) {
    const system::Component& c = *list[k];
    const std::string key = std::to_string(k);
    const std::string stored = named ? readText(w, group.id, ("name_" + key).c_str()) : c.name();
    const std::string signature = readText(w, group.id, ("signature_" + key).c_str());
    if (stored != c.name() || !c.acceptsSignature(signature))
      fail(path, ": ", named ? "component " : "boundary ", k + 1, " of the checkpoint is a ",
           signature, named ? " named '" + stored + "'" : "", ", the simulation's a ",
           c.checkpointSignature(), named ? " named '" + c.name() + "'" : "",
           named ? " (add the same components in the same order before restoring)"
                 : " (add the same walls in the same order before restoring)");
    const std::string ints = "integers_" + key, reals = "reals_" + key;
    const long long ni = arraySize(group.id, ints.c_str()), nr = arraySize(group.id, reals.c_str());
    if (ni < 0 || nr < 0) fail(path, ": not a valid checkpoint (no state of ", named ? "component '" + c.name() + "'" : "boundary " + std::to_string(k + 1), ")");
    // a count the file claims is believed only as far as the file is long
    if (double(ni + nr) * 8 > double(fileBytes))
      fail(path, ": the checkpoint is damaged (the state of ", c.name(), " claims ", ni + nr,
           " values, more than the file's ", fileBytes, " bytes hold)");
    states[k].integers = readArray<int64_t>(w, group.id, ints.c_str(), size_t(ni));
    states[k].reals = readArray<double>(w, group.id, reals.c_str(), size_t(nr));
    c.checkCheckpointState(states[k]);
  }
  return states;
}

// The groups whose attributes the digest covers.
const std::vector<std::string>& digestGroups() {
  static const std::vector<std::string> groups = {"/", "particles", "boundaries", "components"};
  return groups;
}

// The checkpoint's species against the simulation's, by name and mass, in order: a missing,
// extra or different species is named with the call that adds it.
void checkSpecies(const std::string& path, const std::string& stored,
                  const system::Simulation& sim) {
  if (stored == speciesSignature(sim)) return;
  std::istringstream in(stored);
  std::string line;
  int s = 0;
  for (; std::getline(in, line); ++s) {
    const std::string name = line.substr(0, line.rfind(' ')),
                      mass = line.substr(line.rfind(' ') + 1);
    if (s >= sim.speciesCount())
      fail(path, ": the checkpoint has species '", name, "' (number ", s + 1,
           ") that the simulation lacks: add sim:add_species{name = \"", name, "\", mass = ", mass,
           "} before restoring");
    std::ostringstream mine;
    mine.precision(17);
    mine << sim.species(s).name << ' ' << sim.species(s).mass;
    if (mine.str() != line)
      fail(path, ": species ", s + 1, " of the checkpoint is '", name, "' (mass ", mass,
           "), the simulation's is '", sim.species(s).name, "' (mass ", sim.species(s).mass,
           "): add the same species in the same order before restoring");
  }
  if (s >= sim.speciesCount())
    fail(path, ": the checkpoint's species (", stored, ") differ from the simulation's (",
         speciesSignature(sim), ")");
  fail(path, ": the simulation has species '", sim.species(s).name,
       "' that the checkpoint does not (", s, " species there)");
}

// The words of a text joined by single spaces (population names compared as words).
std::string joinedWords(const std::string& text, std::vector<std::string>* out = nullptr) {
  std::istringstream split(text);
  std::vector<std::string> list;
  for (std::string word; split >> word;) list.push_back(word);
  std::string joined;
  for (const auto& w : list) joined += (joined.empty() ? "" : " ") + w;
  if (out) *out = std::move(list);
  return joined;
}

// One line of the populations' signature, "<name> <cells> <vertices> <first id>...". A name
// may hold spaces: the line is read after `expected` (the simulation's own name for that
// population) when it begins with it, else from its end, the cell count saying how many ids
// follow it (the reading with the most cells first). False when the line has no such reading.
bool parsePopulation(const std::string& line, const std::string* expected, std::string& name,
                     long long& cells, long long& vertices, std::vector<uint32_t>& ids) {
  auto number = [](const std::string& text, long long& value) {
    char* end = nullptr;
    value = std::strtoll(text.c_str(), &end, 10);
    return !text.empty() && *end == '\0' && value >= 0 && value <= UINT32_MAX;
  };
  // the numbers of w from `at`: the cell count, the vertex count and exactly that many ids
  auto numbersFrom = [&](const std::vector<std::string>& w, size_t at) {
    long long n = -1, v = -1;
    if (at + 2 > w.size() || !number(w[at], n) || !number(w[at + 1], v) ||
        w.size() - at - 2 != static_cast<size_t>(n))
      return false;
    std::vector<uint32_t> found;
    for (size_t j = at + 2; j < w.size(); ++j) {
      long long id = -1;
      if (!number(w[j], id)) return false;
      found.push_back(static_cast<uint32_t>(id));
    }
    cells = n;
    vertices = v;
    ids = std::move(found);
    return true;
  };
  if (expected && line.rfind(*expected + " ", 0) == 0) {
    std::vector<std::string> rest;
    joinedWords(line.substr(expected->size()), &rest);
    if (numbersFrom(rest, 0)) {
      name = joinedWords(*expected);
      return true;
    }
  }
  std::vector<std::string> w;
  joinedWords(line, &w);
  for (size_t at = 0; at + 2 <= w.size(); ++at) {
    if (!numbersFrom(w, at)) continue;
    name.clear();
    for (size_t j = 0; j < at; ++j) name += (j ? " " : "") + w[j];
    return true;
  }
  return false;
}

// The checkpoint's cell populations against the simulation's: each must be rebuilt with
// sim:add_cells (its mesh and parameters are not in the file), with the same name, cell count
// and mesh size; where its particles are comes from the file. Returns the file's first ids.
std::vector<std::vector<uint32_t>> checkPopulations(const std::string& path,
                                                    const std::string& stored,
                                                    const system::Simulation& sim) {
  std::istringstream in(stored);
  std::string line;
  std::vector<std::vector<uint32_t>> firstIds;
  const auto& mine = sim.populations();
  while (std::getline(in, line)) {
    std::string name;
    long long cells = -1, vertices = -1;
    std::vector<uint32_t> ids;
    const size_t k = firstIds.size();
    const std::string* expected = k < mine.size() ? &mine[k]->name() : nullptr;
    if (!parsePopulation(line, expected, name, cells, vertices, ids) || cells > (1 << 24))
      fail(path, ": the checkpoint is damaged (a cell population reads '", line, "')");
    if (k >= mine.size())
      fail(path, ": the checkpoint has the cell population '", name, "' (", cells, " cells of ",
           vertices, " vertices) that the simulation lacks: add it with sim:add_cells{name = \"",
           name, "\", ...} (the same mesh, parameters and forces; ", cells,
           " centers) before restoring");
    if (joinedWords(mine[k]->name()) != name || mine[k]->cellCount() != cells ||
        mine[k]->verticesPerCell() != vertices)
      fail(path, ": cell population ", k + 1, " of the checkpoint is '", name, "' (", cells,
           " cells of ", vertices, " vertices), the simulation's is '", mine[k]->name(), "' (",
           mine[k]->cellCount(), " cells of ", mine[k]->verticesPerCell(),
           " vertices): add the same populations in the same order before restoring");
    firstIds.push_back(std::move(ids));
  }
  if (firstIds.size() < mine.size())
    fail(path, ": the simulation has the cell population '", mine[firstIds.size()]->name(),
         "' that the checkpoint does not");
  return firstIds;
}

// Every restored value checked before anything changes: finite, inside the box, species known,
// ids unique and below the next id, counters sane.
void checkRestoredValues(const std::string& path, const system::Simulation& sim,
                         const system::Simulation::State& st, const system::Particles& q,
                         const std::vector<std::vector<uint32_t>>& firstIds) {
  auto damaged = [&](auto&&... what) { fail(path, ": the checkpoint is damaged (", what..., ")"); };
  if (st.step < 0) damaged("step ", st.step);
  if (!std::isfinite(st.time) || st.time < 0) damaged("time ", st.time);
  if (st.fills < 0) damaged("fill count ", st.fills);
  if (!std::isfinite(st.energy) || !std::isfinite(st.virial))
    damaged("energy or virial not finite");
  const size_t n = q.size();
  if (st.nextId < n) damaged("next id ", st.nextId, " below the particle count ", n);
  const system::Box& box = sim.box();
  for (size_t i = 0; i < n; ++i) {
    if (q.species[i] >= sim.speciesCount())
      damaged("particle ", i + 1, " has species index ", int(q.species[i]), ", the simulation has ",
              sim.speciesCount(), " species");
    if (q.id[i] >= st.nextId)
      damaged("particle ", i + 1, " has id ", q.id[i], ", not below the next id ", st.nextId);
    for (int a = 0; a < 3; ++a) {
      const double x = q.pos[3 * i + a], v = q.vel[3 * i + a], f = q.force[3 * i + a];
      // inside a bounded axis; near the box on a periodic one (wrapped where a neighbour list is)
      if (!box.acceptable(a, x))
        damaged("particle ", q.id[i], " has ", "xyz"[a], " = ", x, ", a position the box [0, ",
                box.length(a), "] cannot hold");
      if (!std::isfinite(v)) damaged("particle ", q.id[i], " has a velocity that is not finite");
      if (!std::isfinite(f)) damaged("particle ", q.id[i], " has a force that is not finite");
      if (!box.periodic(a) && q.image[3 * i + a] != 0)
        damaged("particle ", q.id[i], " has an image count along the bounded axis ", "xyz"[a]);
    }
  }
  std::vector<uint32_t> ids(q.id.begin(), q.id.end());
  std::sort(ids.begin(), ids.end());
  if (auto twice = std::adjacent_find(ids.begin(), ids.end()); twice != ids.end())
    damaged("id ", *twice, " appears twice");
  // every vertex of every cell is a particle of the file
  for (size_t k = 0; k < firstIds.size(); ++k)
    for (uint32_t first : firstIds[k])
      for (int v = 0; v < sim.populations()[k]->verticesPerCell(); ++v)
        if (!std::binary_search(ids.begin(), ids.end(), first + uint32_t(v)))
          damaged("cell population ", sim.populations()[k]->name(), " has a vertex of id ",
                  first + uint32_t(v), " that is not among its particles");
}

}  // namespace

namespace {
void writeParticles(const std::string& path, system::Simulation& sim,
                    const system::Particles& particles);
}  // namespace

void writeCheckpoint(const std::string& path, system::Simulation& sim) {
  quietErrors();
  sim.settleForCheckpoint();
  const bool cut = sim.domain() != nullptr;
  if (cut) {
    // over several ranks: every rank's particles gathered, and rank 0 writes the same file as
    // one rank would (any number of ranks restores it); the others learn whether it worked
    system::Particles all = sim.ownedParticles();
    all.forEachField([&](const system::FieldInfo& f, auto& array) {
      if (f.saved) array = parallel::gatherToRoot(array);
    });
    std::string error;
    if (parallel::rank() == 0) {
      try {
        writeParticles(path, sim, all);
      } catch (const std::exception& e) {
        error = e.what();
        if (error.empty()) error = "checkpoint: writing '" + path + "' failed";
      }
    }
    parallel::broadcast(error);
    if (!error.empty()) fail(error);
    return;
  }
  writeParticles(path, sim, sim.particles());
}

namespace {
void writeParticles(const std::string& path, system::Simulation& sim,
                    const system::Particles& particles) {
  writeThroughTemporary(path, [&](const std::string& tmp) {
    const Where w{"checkpoint", path, /*checksummed=*/true};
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
    particles.forEachField([&](const system::FieldInfo& f, const auto& array) {
      if (f.saved) writeArray(w, group.id, f.name, array, f.width);
    });
    // the boundaries' own state (walls: force sums, image-velocity means), in their order; the
    // other components' (bond kinetics, rigid bodies), each with its name
    writeStates(w, file.id, "boundaries", boundaryList(sim), false);
    writeStates(w, file.id, "components", statefulComponents(sim), true);
    // the attributes' digest, last (the datasets carry their own checksums)
    writeScalar<uint64_t>(w, root.id, "digest",
                          attributeDigest(w, file.id, digestGroups(), "digest"));
    if (H5Fflush(file.id, H5F_SCOPE_GLOBAL) < 0) fail("checkpoint: writing '", path, "' failed");
  });
}
}  // namespace

void readCheckpoint(const std::string& path, system::Simulation& sim) {
  const Where w{"checkpoint", path};
  if (!std::filesystem::exists(path)) fail("restore: no checkpoint file '", path, "'");
  Handle file(openForReading(w), H5Fclose);
  Handle root(H5Gopen2(file.id, "/", H5P_DEFAULT), H5Gclose);
  int version = readScalar<int32_t>(w, root.id, "format_version");
  if (version != kCheckpointVersion && version != 1)
    fail(path, ": checkpoint format version ", version, ", this hemodpd reads versions 1 and ",
         kCheckpointVersion);
  if (version >= 2 && readScalar<uint64_t>(w, root.id, "digest") !=
                          attributeDigest(w, file.id, digestGroups(), "digest"))
    fail(path, ": the checkpoint is damaged (its attributes do not match their digest)");
  const uintmax_t fileBytes = std::filesystem::file_size(path);
  checkSpecies(path, readText(w, root.id, "species"), sim);
  Handle group(H5Gopen2(file.id, "particles", H5P_DEFAULT), H5Gclose);
  if (group.id < 0) fail(path, ": not a valid checkpoint (no particles)");
  // the file's particles replace the simulation's, whatever it holds now
  const long long stored = arraySize(group.id, "id");
  if (stored < 0) fail(path, ": not a valid checkpoint (no particle ids)");
  if (double(stored) * 4 > double(fileBytes))
    fail(path, ": the checkpoint is damaged (it claims ", stored,
         " particles, more than the file's ", fileBytes, " bytes hold)");
  const size_t n = static_cast<size_t>(stored);
  const auto firstIds = checkPopulations(path, readText(w, root.id, "populations"), sim);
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
  // the boundaries' and the other components' state: read and checked before anything changes
  // (a checkpoint written before the boundaries' state was kept has none: they keep their own)
  const auto bounds = boundaryList(sim), stateful = statefulComponents(sim);
  checkRestoredValues(path, sim, st, q, firstIds);
  const auto saved = readStates(w, file.id, "boundaries", bounds, false, fileBytes);
  const auto others = readStates(w, file.id, "components", stateful, true, fileBytes);
  sim.restoreState(st, std::move(q), firstIds);
  for (size_t k = 0; k < saved.size(); ++k) bounds[k]->restoreCheckpointState(sim, saved[k]);
  for (size_t k = 0; k < others.size(); ++k) stateful[k]->restoreCheckpointState(sim, others[k]);
}

}  // namespace hemo::io
