// Lua bindings of the simulation: hd.Simulation, species, callbacks, running, observables.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "bindings/lua_helpers.hpp"
#include "core/analysis/msd.hpp"
#include "core/analysis/rdf.hpp"
#include "core/forces/pair/dpd.hpp"
#include "core/forces/pair/pair_registry.hpp"
#include "core/io/checkpoint.hpp"
#include "core/system/simulation.hpp"

namespace hemo::lua {

using system::Simulation;

// A species handle: the simulation it belongs to and its index there.
struct SpeciesRef {
  std::shared_ptr<Simulation> sim;
  int index;
};
// A handle on a callback attached with sim:every.
struct HookRef {
  std::weak_ptr<Simulation> sim;
  int id;
  bool attached = true;
};
struct MsdRef {
  std::shared_ptr<Simulation> sim;
  analysis::MsdTracker tracker;
};

template <>
const char* typeName<Simulation>() { return "hemodpd.Simulation"; }
template <>
const char* typeName<SpeciesRef>() { return "hemodpd.Species"; }
template <>
const char* typeName<HookRef>() { return "hemodpd.Callback"; }
template <>
const char* typeName<MsdRef>() { return "hemodpd.Msd"; }

namespace {

Simulation& self(lua_State* L) { return *check<Simulation>(L, 1); }

// Argument i as a species of sim: a Species handle (of this simulation) or a species name.
int speciesArg(lua_State* L, int i, const Simulation& sim, bool allowAll = false) {
  if (allowAll && lua_isnoneornil(L, i)) return -1;
  if (lua_type(L, i) == LUA_TSTRING) {
    int s = sim.findSpecies(lua_tostring(L, i));
    if (s < 0) fail("no species named '", lua_tostring(L, i), "'");
    return s;
  }
  if (!is<SpeciesRef>(L, i))
    fail("argument #", i, " must be a species (from add_species) or a species name, got ",
         luaL_typename(L, i));
  auto& ref = check<SpeciesRef>(L, i);
  if (ref->sim.get() != &sim) fail("species '", ref->sim->species(ref->index).name,
                                   "' belongs to another simulation");
  return ref->index;
}

// The species under key `key` of the keyword table at index t.
int speciesKey(lua_State* L, int t, const char* key, const Simulation& sim) {
  lua_getfield(L, t, key);
  if (lua_isnil(L, -1)) {
    lua_pop(L, 1);
    fail("missing required key '", key, "'");
  }
  int s = speciesArg(L, lua_gettop(L), sim);
  lua_pop(L, 1);
  return s;
}

}  // namespace

// for the other areas' bindings (handles.hpp)
int speciesArgument(lua_State* L, int index, const Simulation& sim) { return speciesArg(L, index, sim); }

std::vector<int> speciesListField(lua_State* L, int table, const char* key, const Simulation& sim) {
  std::vector<int> out;
  lua_getfield(L, table, key);
  if (!lua_isnil(L, -1)) {
    if (!lua_istable(L, -1)) fail(key, " must be a list of species");
    const int t = lua_gettop(L);
    for (lua_Integer k = 1; k <= luaL_len(L, t); ++k) {
      lua_rawgeti(L, t, k);
      out.push_back(speciesArg(L, lua_gettop(L), sim));
      lua_pop(L, 1);
    }
  }
  lua_pop(L, 1);
  return out;
}
lua_CFunction addCellsFunction();
lua_CFunction addWallFunction();

namespace {

void pushSpecies(lua_State* L, const std::shared_ptr<Simulation>& sim, int index) {
  push(L, std::make_shared<SpeciesRef>(SpeciesRef{sim, index}));
}

void pushVector3(lua_State* L, const std::array<double, 3>& v) {
  for (double c : v) lua_pushnumber(L, c);
}

// ---------------------------------------------------------------- constructor

int newSimulation(lua_State* L) {
  Params p = toParams(L, 1, "Simulation");
  push(L, std::make_shared<Simulation>(std::move(p)));
  return 1;
}

// ---------------------------------------------------------------- set-up

int addSpecies(lua_State* L) {
  auto& sim = check<Simulation>(L, 1);
  Params p = toParams(L, 2, "add_species");
  std::string name = p.string("name");
  double mass = p.number("mass", 1.0);
  p.checkAllUsed();
  pushSpecies(L, sim, sim->addSpecies(name, mass));
  return 1;
}

int speciesByName(lua_State* L) {
  auto& sim = check<Simulation>(L, 1);
  int s = sim->findSpecies(checkString(L, 2, "species name"));
  if (s < 0) lua_pushnil(L);
  else pushSpecies(L, sim, s);
  return 1;
}

int fill(lua_State* L) {
  Simulation& sim = self(L);
  Params p = toParams(L, 2, "fill", {"species"});
  int s = speciesKey(L, 2, "species", sim);
  sim.fill(s, std::move(p));
  return 0;
}

int addParticles(lua_State* L) {
  Simulation& sim = self(L);
  int s = speciesArg(L, 2, sim);
  std::vector<double> x = toPoints(L, 3, "positions");
  std::vector<double> v = lua_isnoneornil(L, 4) ? std::vector<double>(x.size(), 0.0)
                                                : toPoints(L, 4, "velocities");
  if (v.size() != x.size()) fail("positions and velocities differ in count");
  sim.addParticles(s, x, v);
  return 0;
}

int addInteraction(lua_State* L) {
  Simulation& sim = self(L);
  std::string kind = checkString(L, 2, "interaction kind (argument #2)");
  int a = speciesArg(L, 3, sim), b = speciesArg(L, 4, sim);
  // the kinds are those of the registry (core/forces/pair/pair_registry.cpp)
  forces::pairForceEntry(kind);
  Params p = toParams(L, 5, kind);
  sim.pairForce(kind).setPair(a, b, p);
  return 0;
}

// hd.pair_forces() -> { {name = ..., summary = ..., keys = ...}, ... } in the registry's order
int pairForces(lua_State* L) {
  const auto& entries = forces::pairForceRegistry();
  lua_createtable(L, static_cast<int>(entries.size()), 0);
  for (size_t k = 0; k < entries.size(); ++k) {
    lua_createtable(L, 0, 3);
    lua_pushstring(L, entries[k].name);
    lua_setfield(L, -2, "name");
    lua_pushstring(L, entries[k].summary);
    lua_setfield(L, -2, "summary");
    lua_pushstring(L, entries[k].keys);
    lua_setfield(L, -2, "keys");
    lua_rawseti(L, -2, static_cast<lua_Integer>(k + 1));
  }
  return 1;
}

int setBodyForce(lua_State* L) {
  Simulation& sim = self(L);
  int s = speciesArg(L, 2, sim);
  auto f = toVector3(L, 3, "the force");
  sim.setBodyForce(s, f);
  return 0;
}

int bodyForce(lua_State* L) {
  Simulation& sim = self(L);
  pushVector3(L, sim.bodyForce(speciesArg(L, 2, sim)));
  return 3;
}

// ---------------------------------------------------------------- callbacks

// A Lua function kept in the registry for as long as the hook that calls it.
class LuaCallback {
 public:
  LuaCallback(lua_State* L, int index) {
    lua_rawgeti(L, LUA_REGISTRYINDEX, LUA_RIDX_MAINTHREAD);
    main_ = lua_tothread(L, -1);
    lua_pop(L, 1);
    lua_pushvalue(L, index);
    ref_ = luaL_ref(L, LUA_REGISTRYINDEX);
  }
  ~LuaCallback() { luaL_unref(main_, LUA_REGISTRYINDEX, ref_); }
  LuaCallback(const LuaCallback&) = delete;
  LuaCallback& operator=(const LuaCallback&) = delete;

  void call(const std::shared_ptr<Simulation>& sim) const {
    lua_State* L = activeState() ? activeState() : main_;
    luaL_checkstack(L, 4, "callback");
    lua_rawgeti(L, LUA_REGISTRYINDEX, ref_);
    push(L, sim);
    protectedCall(L, 1, 0, "callback failed");
  }

 private:
  lua_State* main_;
  int ref_;
};

int every(lua_State* L) {
  auto& sim = check<Simulation>(L, 1);
  long long n = checkInteger(L, 2, "the period (argument #2)");
  if (n < 1) fail("the period must be a positive number of steps, got ", n);
  if (!lua_isfunction(L, 3)) fail("argument #3 must be a function, got ", luaL_typename(L, 3));
  system::Stage stage = system::Stage::EndOfStep;
  long long order = system::order::kCallbacks;
  std::string name = "callback";
  if (lua_istable(L, 4)) {
    // {stage = "end_of_step", order = 500, name = "callback"}
    Params p = toParams(L, 4, "every");
    stage = system::stageFromName(p.string("stage", "end_of_step"));
    order = p.integer("order", order);
    name = p.string("name", name);
    p.checkAllUsed();
    if (name.empty()) fail("every: name must not be empty");
  } else if (!lua_isnoneornil(L, 4)) {
    stage = system::stageFromName(checkString(L, 4, "the stage"));
  }
  auto callback = std::make_shared<LuaCallback>(L, 3);
  std::weak_ptr<Simulation> weak = sim;
  int id = sim->addHook(
      stage, n,
      [callback, weak](Simulation&) {
        if (auto s = weak.lock()) callback->call(s);
      },
      static_cast<int>(order), name);
  push(L, std::make_shared<HookRef>(HookRef{sim, id}));
  return 1;
}

int hookRemove(lua_State* L) {
  auto& h = check<HookRef>(L, 1);
  bool removed = false;
  if (auto sim = h->sim.lock()) removed = sim->removeHook(h->id);
  h->attached = false;
  lua_pushboolean(L, removed);
  return 1;
}

int hookToString(lua_State* L) {
  auto& h = check<HookRef>(L, 1);
  lua_pushfstring(L, "Callback %d (%s)", h->id, h->attached ? "attached" : "removed");
  return 1;
}

// ---------------------------------------------------------------- timings

std::vector<system::TimingRecord> sortedTimings(const Simulation& sim) {
  auto t = sim.timings();
  std::stable_sort(t.begin(), t.end(), [](const auto& a, const auto& b) { return a.seconds > b.seconds; });
  return t;
}

// sim:timings() -> { {name, stage, seconds, calls}, ... }, the most expensive first
int timings(lua_State* L) {
  const auto t = sortedTimings(self(L));
  lua_createtable(L, static_cast<int>(t.size()), 0);
  for (size_t k = 0; k < t.size(); ++k) {
    lua_createtable(L, 0, 4);
    lua_pushstring(L, t[k].name.c_str());
    lua_setfield(L, -2, "name");
    lua_pushstring(L, t[k].stage.c_str());
    lua_setfield(L, -2, "stage");
    lua_pushnumber(L, t[k].seconds);
    lua_setfield(L, -2, "seconds");
    lua_pushinteger(L, t[k].calls);
    lua_setfield(L, -2, "calls");
    lua_rawseti(L, -2, static_cast<lua_Integer>(k + 1));
  }
  return 1;
}

int resetTimings(lua_State* L) {
  self(L).resetTimings();
  return 0;
}

// "dpd 61%, integrator 12%, wall 9%": the largest parts of the step time so far
std::string topTimings(const Simulation& sim, int count) {
  const auto t = sortedTimings(sim);
  double total = 0;
  for (const auto& r : t) total += r.seconds;
  std::string out;
  for (int k = 0; k < count && k < static_cast<int>(t.size()) && total > 0; ++k)
    out += message(k ? ", " : "", t[k].name, " ", static_cast<int>(std::lround(100 * t[k].seconds / total)), "%");
  return out;
}

// ---------------------------------------------------------------- running

struct ActiveStateGuard {
  lua_State* previous;
  explicit ActiveStateGuard(lua_State* L) : previous(activeState()) { activeState() = L; }
  ~ActiveStateGuard() { activeState() = previous; }
};

int run(lua_State* L) {
  Simulation& sim = self(L);
  long long steps = checkInteger(L, 2, "the number of steps (argument #2)");
  if (steps < 0) fail("the number of steps must not be negative, got ", steps);
  bool progress = isatty(STDERR_FILENO) && steps >= 1000;
  if (!lua_isnoneornil(L, 3)) {
    Params p = toParams(L, 3, "run");
    progress = p.boolean("progress", progress);
    p.checkAllUsed();
  }
  Simulation::RunControl control;
  control.interrupt = &interruptFlag();
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  auto last = start;
  bool lineOpen = false;  // a progress line without its newline yet
  struct CloseLine {
    bool& open;
    ~CloseLine() {
      if (open) std::fprintf(stderr, "\n");
    }
  } closeLine{lineOpen};
  if (progress) {
    control.progressEvery = 1;
    control.progress = [&](long done, long total) {
      auto now = Clock::now();
      if (done != total && now - last < std::chrono::milliseconds(200)) return;
      last = now;
      double elapsed = std::chrono::duration<double>(now - start).count();
      double rate = elapsed > 0 ? done / elapsed : 0;
      int width = 30, filled = static_cast<int>(width * double(done) / total);
      std::fprintf(stderr, "\r[%-*s] %ld/%ld steps  %.0f steps/s  %.0f s left  %s ", width,
                   std::string(filled, '#').c_str(), done, total, rate,
                   rate > 0 ? (total - done) / rate : 0.0, topTimings(sim, 3).c_str());
      lineOpen = done != total;
      if (!lineOpen) std::fprintf(stderr, "\n");
      std::fflush(stderr);
    };
  }
  ActiveStateGuard guard(L);
  try {
    sim.run(steps, control);
  } catch (const Interrupted&) {
    // the run stopped cleanly: drop the Ctrl-C hook so that the message stays ours
    lua_sethook(L, nullptr, 0, 0);
    throw;
  }
  return 0;
}

// ---------------------------------------------------------------- state and observables

int count(lua_State* L) {
  Simulation& sim = self(L);
  lua_pushinteger(L, static_cast<lua_Integer>(sim.count(speciesArg(L, 2, sim, true))));
  return 1;
}

int positions(lua_State* L) {
  Simulation& sim = self(L);
  pushPoints(L, sim.positions(speciesArg(L, 2, sim, true)));
  return 1;
}

int unwrappedPositions(lua_State* L) {
  Simulation& sim = self(L);
  pushPoints(L, sim.positions(speciesArg(L, 2, sim, true), true));
  return 1;
}

int velocities(lua_State* L) {
  Simulation& sim = self(L);
  pushPoints(L, sim.velocities(speciesArg(L, 2, sim, true)));
  return 1;
}

int ids(lua_State* L) {
  Simulation& sim = self(L);
  std::vector<uint32_t> list = sim.ids(speciesArg(L, 2, sim, true));
  lua_createtable(L, static_cast<int>(list.size()), 0);
  for (size_t i = 0; i < list.size(); ++i) {
    lua_pushinteger(L, list[i]);
    lua_rawseti(L, -2, static_cast<lua_Integer>(i + 1));
  }
  return 1;
}

int setPositions(lua_State* L) {
  Simulation& sim = self(L);
  int s = speciesArg(L, 2, sim, true);
  sim.setPositions(s, toPoints(L, 3, "positions"));
  return 0;
}

int setVelocities(lua_State* L) {
  Simulation& sim = self(L);
  int s = speciesArg(L, 2, sim, true);
  sim.setVelocities(s, toPoints(L, 3, "velocities"));
  return 0;
}

int temperature(lua_State* L) {
  Simulation& sim = self(L);
  lua_pushnumber(L, sim.temperature(speciesArg(L, 2, sim, true)));
  return 1;
}

int kineticEnergy(lua_State* L) {
  Simulation& sim = self(L);
  lua_pushnumber(L, sim.kineticEnergy(speciesArg(L, 2, sim, true)));
  return 1;
}

int pressure(lua_State* L) {
  Simulation& sim = self(L);
  sim.prepare();
  lua_pushnumber(L, sim.pressure());
  return 1;
}

int potentialEnergy(lua_State* L) {
  Simulation& sim = self(L);
  sim.prepare();
  lua_pushnumber(L, sim.potentialEnergy());
  return 1;
}

int momentum(lua_State* L) {
  Simulation& sim = self(L);
  pushVector3(L, sim.momentum(speciesArg(L, 2, sim, true)));
  return 3;
}

int rdf(lua_State* L) {
  Simulation& sim = self(L);
  int a = -1, b = -1;
  if (lua_istable(L, 2)) {
    lua_getfield(L, 2, "a");
    if (!lua_isnil(L, -1)) a = speciesArg(L, lua_gettop(L), sim);
    lua_pop(L, 1);
    lua_getfield(L, 2, "b");
    if (!lua_isnil(L, -1)) b = speciesArg(L, lua_gettop(L), sim);
    else b = a;
    lua_pop(L, 1);
  }
  Params p = toParams(L, 2, "rdf", {"a", "b"});
  double rMax = p.number("rmax");
  long long bins = p.integer("bins", 100);
  p.checkAllUsed();
  if (bins < 1 || bins > 100000) fail("bins must be between 1 and 100000, got ", bins);
  analysis::Rdf g = analysis::radialDistribution(sim, a, b, rMax, static_cast<int>(bins));
  lua_createtable(L, 0, 2);
  for (auto [name, values] : {std::pair{"r", &g.r}, std::pair{"g", &g.g}}) {
    lua_createtable(L, static_cast<int>(values->size()), 0);
    for (size_t k = 0; k < values->size(); ++k) {
      lua_pushnumber(L, (*values)[k]);
      lua_rawseti(L, -2, static_cast<lua_Integer>(k + 1));
    }
    lua_setfield(L, -2, name);
  }
  return 1;
}

int trackMsd(lua_State* L) {
  auto& sim = check<Simulation>(L, 1);
  int s = speciesArg(L, 2, *sim, true);
  push(L, std::make_shared<MsdRef>(MsdRef{sim, analysis::MsdTracker(*sim, s)}));
  return 1;
}

int msdValue(lua_State* L) {
  auto& m = check<MsdRef>(L, 1);
  lua_pushnumber(L, m->tracker.value(*m->sim));
  return 1;
}

int msdReset(lua_State* L) {
  auto& m = check<MsdRef>(L, 1);
  m->tracker.reset(*m->sim);
  return 0;
}

int msdElapsed(lua_State* L) {
  auto& m = check<MsdRef>(L, 1);
  lua_pushnumber(L, m->sim->time() - m->tracker.referenceTime());
  return 1;
}

int msdToString(lua_State* L) {
  auto& m = check<MsdRef>(L, 1);
  lua_pushfstring(L, "Msd (since t = %f)", m->tracker.referenceTime());
  return 1;
}

int neighborStats(lua_State* L) {
  Simulation& sim = self(L);
  sim.prepare();
  const auto& nl = sim.neighborList();
  lua_createtable(L, 0, 5);
  lua_pushinteger(L, static_cast<lua_Integer>(nl.pairCount()));
  lua_setfield(L, -2, "pairs");
  lua_pushinteger(L, nl.buildCount());
  lua_setfield(L, -2, "builds");
  lua_pushinteger(L, static_cast<lua_Integer>(nl.slabs().size()));
  lua_setfield(L, -2, "slabs");
  lua_pushnumber(L, nl.skin());
  lua_setfield(L, -2, "skin");
  lua_createtable(L, 3, 0);
  for (int a = 0; a < 3; ++a) {
    lua_pushinteger(L, nl.cellsPerAxis()[a]);
    lua_rawseti(L, -2, a + 1);
  }
  lua_setfield(L, -2, "cells");
  return 1;
}

int checkpoint(lua_State* L) {
  Simulation& sim = self(L);
  io::writeCheckpoint(checkString(L, 2, "the path (argument #2)"), sim);
  return 0;
}

int restore(lua_State* L) {
  Simulation& sim = self(L);
  io::readCheckpoint(checkString(L, 2, "the path (argument #2)"), sim);
  return 0;
}

// sim:checkpoint_every{ folder = "out/checkpoints", every = n, keep = 2 }: a checkpoint every n
// steps, the newest `keep` kept (a crash while writing one never leaves none valid)
int checkpointEvery(lua_State* L) {
  auto& sim = check<Simulation>(L, 1);
  Params p = toParams(L, 2, "checkpoint_every");
  std::string folder = p.string("folder", "out/checkpoints");
  long long every = p.integer("every");
  long long keep = p.integer("keep", 2);
  p.checkAllUsed();
  if (every < 1) fail("every must be a positive number of steps, got ", every);
  if (keep < 1) fail("keep must be at least 1, got ", keep);
  auto written = std::make_shared<std::vector<std::string>>();
  int id = sim->addHook(system::Stage::EndOfStep, every, [folder, keep, written](Simulation& s) {
    char name[64];
    std::snprintf(name, sizeof name, "/checkpoint_%09ld.h5", s.step());
    const std::string path = folder + name;
    io::writeCheckpoint(path, s);
    written->push_back(path);
    while (static_cast<long long>(written->size()) > keep) {
      std::remove(written->front().c_str());
      written->erase(written->begin());
    }
  }, system::order::kWriters, "checkpoint_every");
  push(L, std::make_shared<HookRef>(HookRef{sim, id}));
  return 1;
}

int simToString(lua_State* L) {
  Simulation& sim = self(L);
  const auto& L3 = sim.box().lengths();
  std::string s = message("Simulation: box ", L3[0], " x ", L3[1], " x ", L3[2], ", ",
                          sim.speciesCount(), " species, ", sim.count(), " particles, step ",
                          sim.step(), ", time ", sim.time());
  lua_pushstring(L, s.c_str());
  return 1;
}

int simProperty(lua_State* L) {
  Simulation& sim = *check<Simulation>(L, 1);
  const char* key = lua_tostring(L, 2);
  if (!key) return 0;
  std::string k = key;
  if (k == "step") lua_pushinteger(L, sim.step());
  else if (k == "time") lua_pushnumber(L, sim.time());
  else if (k == "dt") lua_pushnumber(L, sim.dt());
  else if (k == "seed") lua_pushinteger(L, static_cast<lua_Integer>(sim.seed()));
  else if (k == "threads") lua_pushinteger(L, sim.threads());
  else if (k == "volume") lua_pushnumber(L, sim.box().volume());
  else if (k == "box") {
    lua_createtable(L, 3, 0);
    for (int a = 0; a < 3; ++a) {
      lua_pushnumber(L, sim.box().length(a));
      lua_rawseti(L, -2, a + 1);
    }
  } else return 0;
  return 1;
}


int speciesToString(lua_State* L) {
  auto& r = check<SpeciesRef>(L, 1);
  const auto& sp = r->sim->species(r->index);
  lua_pushstring(L, message("Species '", sp.name, "' (mass ", sp.mass, ")").c_str());
  return 1;
}

int speciesProperty(lua_State* L) {
  auto* block = static_cast<std::shared_ptr<SpeciesRef>*>(luaL_testudata(L, 1, typeName<SpeciesRef>()));
  const char* key = lua_tostring(L, 2);
  if (!block || !*block || !key) return 0;
  const auto& sp = (*block)->sim->species((*block)->index);
  std::string k = key;
  if (k == "name") lua_pushstring(L, sp.name.c_str());
  else if (k == "mass") lua_pushnumber(L, sp.mass);
  else if (k == "index") lua_pushinteger(L, (*block)->index + 1);
  else return 0;
  return 1;
}

int speciesEq(lua_State* L) {
  auto* a = static_cast<std::shared_ptr<SpeciesRef>*>(luaL_testudata(L, 1, typeName<SpeciesRef>()));
  auto* b = static_cast<std::shared_ptr<SpeciesRef>*>(luaL_testudata(L, 2, typeName<SpeciesRef>()));
  lua_pushboolean(L, a && b && (*a)->sim == (*b)->sim && (*a)->index == (*b)->index);
  return 1;
}

}  // namespace

void openSimulation(lua_State* L) {
  static const Function simulationMethods[] = {
      {"add_species", wrap<addSpecies>},
      {"species", wrap<speciesByName>},
      {"fill", wrap<fill>},
      {"add_particles", wrap<addParticles>},
      {"add_interaction", wrap<addInteraction>},
      {"set_body_force", wrap<setBodyForce>},
      {"body_force", wrap<bodyForce>},
      {"every", wrap<every>},
      {"run", wrap<run>},
      {"timings", wrap<timings>},
      {"reset_timings", wrap<resetTimings>},
      {"count", wrap<count>},
      {"positions", wrap<positions>},
      {"unwrapped_positions", wrap<unwrappedPositions>},
      {"velocities", wrap<velocities>},
      {"ids", wrap<ids>},
      {"set_positions", wrap<setPositions>},
      {"set_velocities", wrap<setVelocities>},
      {"temperature", wrap<temperature>},
      {"kinetic_energy", wrap<kineticEnergy>},
      {"pressure", wrap<pressure>},
      {"potential_energy", wrap<potentialEnergy>},
      {"momentum", wrap<momentum>},
      {"rdf", wrap<rdf>},
      {"track_msd", wrap<trackMsd>},
      {"neighbor_stats", wrap<neighborStats>},
      {"add_cells", addCellsFunction()},
      {"add_wall", addWallFunction()},
      {"checkpoint", wrap<checkpoint>},
      {"restore", wrap<restore>},
      {"checkpoint_every", wrap<checkpointEvery>},
      {nullptr, nullptr}};
  defineType<Simulation>(L, simulationMethods, wrap<simToString>, wrap<simProperty>,
                         "Simulation:");

  static const Function speciesMethods[] = {{nullptr, nullptr}};
  defineType<SpeciesRef>(L, speciesMethods, wrap<speciesToString>, speciesProperty, "Species:");
  luaL_getmetatable(L, typeName<SpeciesRef>());
  lua_pushcfunction(L, speciesEq);
  lua_setfield(L, -2, "__eq");
  lua_pop(L, 1);

  static const Function hookMethods[] = {{"remove", wrap<hookRemove>}, {nullptr, nullptr}};
  defineType<HookRef>(L, hookMethods, wrap<hookToString>, nullptr, "Callback:");

  static const Function msdMethods[] = {{"value", wrap<msdValue>},
                                        {"reset", wrap<msdReset>},
                                        {"elapsed", wrap<msdElapsed>},
                                        {nullptr, nullptr}};
  defineType<MsdRef>(L, msdMethods, wrap<msdToString>, nullptr, "Msd:");

  // hd.Simulation{...}
  static const Function constructors[] = {
      {"Simulation", wrap<newSimulation>}, {"pair_forces", wrap<pairForces>}, {nullptr, nullptr}};
  setFunctions(L, constructors, "hemodpd.");
}

}  // namespace hemo::lua
