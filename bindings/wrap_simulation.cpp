// Lua bindings of the simulation: hd.Simulation, species, set-up, state and observables. Running,
// callbacks and checkpoints are in wrap_run.cpp, analysis in wrap_analysis.cpp.
#include <vector>

#include "bindings/handles.hpp"
#include "bindings/lua_helpers.hpp"
#include "core/forces/pair/dpd.hpp"
#include "core/forces/pair/pair_registry.hpp"
#include "core/forces/pair/shardlow_sweep.hpp"
#include "core/parallel/communicator.hpp"
#include "core/system/simulation.hpp"

namespace hemo::lua {

using system::Simulation;

// A species handle: the simulation it belongs to and its index there.
struct SpeciesRef {
  std::shared_ptr<Simulation> sim;
  int index;
};

template <>
const char* typeName<Simulation>() { return "hemodpd.Simulation"; }
template <>
const char* typeName<SpeciesRef>() { return "hemodpd.Species"; }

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
int speciesArgumentOrAll(lua_State* L, int index, const Simulation& sim) {
  return speciesArg(L, index, sim, true);
}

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
const Function* runMethods();       // wrap_run.cpp
const Function* analysisMethods();  // wrap_analysis.cpp
const Function* adhesionMethods();  // wrap_adhesion.cpp
const Function* bodyMethods();      // wrap_bodies.cpp

namespace {

void pushSpecies(lua_State* L, const std::shared_ptr<Simulation>& sim, int index) {
  push(L, std::make_shared<SpeciesRef>(SpeciesRef{sim, index}));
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
  // the coefficients are checked on a scratch force first: a bad call leaves no force behind
  Params check = toParams(L, 5, kind);
  const auto scratch = forces::pairForceEntry(kind).make(sim.speciesCount());
  scratch->setPair(a, b, check);
  if (const auto* dpd = dynamic_cast<const forces::DpdForce*>(scratch.get());
      dpd && dpd->anyShardlow())
    forces::ShardlowSweep::refuseOverRanks(sim);
  Params p = toParams(L, 5, kind);
  sim.pairForce(kind).setPair(a, b, p);
  forces::ShardlowSweep::attachIfNeeded(sim);  // a DPD pair with dissipation = "shardlow"
  return 0;
}

// hd.pair_forces() -> { {name = ..., summary = ..., keys = ...}, ... } in the registry's order
int pairForces(lua_State* L) {
  using E = forces::PairForceEntry;
  static const std::pair<const char*, const char* E::*> fields[] = {
      {"name", &E::name}, {"summary", &E::summary}, {"keys", &E::keys}};
  pushRecords(L, forces::pairForceRegistry(), fields);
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

// ---------------------------------------------------------------- state and observables

int count(lua_State* L) {
  Simulation& sim = self(L);
  lua_pushinteger(L, static_cast<lua_Integer>(sim.count(speciesArg(L, 2, sim, true))));
  return 1;
}

// sim:domain() -> nil on one rank, else this rank's box: {grid, lower, upper, axis (when one
// axis only is cut), rank, ranks, owned, ghosts}
int domain(lua_State* L) {
  Simulation& sim = self(L);
  const hemo::system::Domain* d = sim.domain();
  if (!d) {
    lua_pushnil(L);
    return 1;
  }
  lua_createtable(L, 0, 8);
  auto vector3 = [&](auto value, const char* name) {
    lua_createtable(L, 3, 0);
    for (int a = 0; a < 3; ++a) {
      lua_pushnumber(L, value(a));
      lua_rawseti(L, -2, a + 1);
    }
    lua_setfield(L, -2, name);
  };
  vector3([&](int a) { return double(d->grid()[a]); }, "grid");
  vector3([&](int a) { return d->lower(a); }, "lower");
  vector3([&](int a) { return d->upper(a); }, "upper");
  int cut = -1, cuts = 0;
  for (int a = 0; a < 3; ++a)
    if (d->grid()[a] > 1) cut = a, ++cuts;
  if (cuts == 1) {
    const char axis[2] = {static_cast<char>('x' + cut), 0};
    lua_pushstring(L, axis);
    lua_setfield(L, -2, "axis");
  }
  lua_pushinteger(L, hemo::parallel::rank());
  lua_setfield(L, -2, "rank");
  lua_pushinteger(L, hemo::parallel::size());
  lua_setfield(L, -2, "ranks");
  lua_pushinteger(L, static_cast<lua_Integer>(sim.ownedCount()));
  lua_setfield(L, -2, "owned");
  lua_pushinteger(L, static_cast<lua_Integer>(sim.particles().size() - sim.ownedCount()));
  lua_setfield(L, -2, "ghosts");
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
  static const Function simulationMethods[] = {{"add_species", wrap<addSpecies>},
                                               {"species", wrap<speciesByName>},
                                               {"fill", wrap<fill>},
                                               {"add_particles", wrap<addParticles>},
                                               {"add_interaction", wrap<addInteraction>},
                                               {"set_body_force", wrap<setBodyForce>},
                                               {"body_force", wrap<bodyForce>},
                                               {"count", wrap<count>},
                                               {"domain", wrap<domain>},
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
                                               {"add_cells", addCellsFunction()},
                                               {"add_wall", addWallFunction()},
                                               {nullptr, nullptr}};
  // the methods of the other files (wrap_run.cpp, wrap_analysis.cpp) join the table
  static std::vector<Function> methods;
  if (methods.empty()) {
    for (const Function* list :
         {simulationMethods, runMethods(), analysisMethods(), adhesionMethods(), bodyMethods()})
      for (const Function* f = list; f->name; ++f) methods.push_back(*f);
    methods.push_back({nullptr, nullptr});
  }
  defineType<Simulation>(L, methods.data(), wrap<simToString>, wrap<simProperty>, "Simulation:");

  static const Function speciesMethods[] = {{nullptr, nullptr}};
  defineType<SpeciesRef>(L, speciesMethods, wrap<speciesToString>, speciesProperty, "Species:");
  luaL_getmetatable(L, typeName<SpeciesRef>());
  lua_pushcfunction(L, speciesEq);
  lua_setfield(L, -2, "__eq");
  lua_pop(L, 1);


  // hd.Simulation{...}
  static const Function constructors[] = {
      {"Simulation", wrap<newSimulation>}, {"pair_forces", wrap<pairForces>}, {nullptr, nullptr}};
  setFunctions(L, constructors, "hemodpd.");
}

}  // namespace hemo::lua
