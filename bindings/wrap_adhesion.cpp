// Lua bindings of receptor-ligand adhesion (core/adhesion): sim:add_adhesion{...} and the
// Adhesion object. hd.adhesion_state (eq. 14-15) is with the analysis (wrap_analysis.cpp).
#include <cmath>
#include <set>

#include "bindings/handles.hpp"
#include "bindings/lua_helpers.hpp"
#include "core/adhesion/adhesion_sites.hpp"
#include "core/adhesion/bond_kinetics.hpp"
#include "core/base/units.hpp"
#include "core/walls/wall.hpp"

namespace hemo::lua {

struct AdhesionRef {
  std::shared_ptr<system::Simulation> sim;
  std::shared_ptr<adhesion::BondKinetics> kinetics;
};
template <>
const char* typeName<AdhesionRef>() {
  return "hemodpd.Adhesion";
}
template <>
const char* typeName<Units>();  // wrap_cell_models.cpp
// wrap_walls.cpp
std::shared_ptr<walls::Wall> wallArgument(lua_State* L, int index, const system::Simulation& sim);
walls::ShapePtr shapeField(lua_State* L, int table, const char* key);

namespace {

// The dimensional keys, with the SI unit each takes when `units` is given.
struct Dimensional {
  const char* key;
  const char* unit;
};
constexpr Dimensional kRates[] = {{"k_on", "1/s"},     {"k_off", "1/s"},     {"k_slip", "1/s"},
                                  {"sigma_on", "N/m"}, {"sigma_off", "N/m"}, {"k_s", "N/m"},
                                  {"l0", "m"},         {"d_on", "m"},        {"d_off", "m"},
                                  {"x_bell", "m"},     {"x_catch", "m"},     {"x_slip", "m"}};

// The value of a dimensional key: a number (model units, or SI in `unit` with units given) or
// a pair {value, "unit"} (with units given). Returns false when absent.
bool dimensionalField(lua_State* L, int table, const char* key, const char* unit,
                      const Units* units, double& out) {
  lua_getfield(L, table, key);
  const int t = lua_type(L, -1);
  if (t == LUA_TNIL) {
    lua_pop(L, 1);
    return false;
  }
  if (t == LUA_TNUMBER) {
    out = lua_tonumber(L, -1);
    lua_pop(L, 1);
    if (units) out = units->toModel(out, unit);
    return true;
  }
  if (t == LUA_TTABLE) {
    lua_rawgeti(L, -1, 1);
    lua_rawgeti(L, -2, 2);
    const bool ok = lua_type(L, -2) == LUA_TNUMBER && lua_type(L, -1) == LUA_TSTRING;
    const double value = lua_tonumber(L, -2);
    const std::string given = ok ? lua_tostring(L, -1) : "";
    lua_pop(L, 3);
    if (!ok) fail("'", key, "' must be a number or a pair {value, \"unit\"}");
    if (!units) fail("'", key, "' = {", value, ", \"", given, "\"} needs units = hd.Units{...}");
    out = units->toModel(value, given);
    return true;
  }
  const std::string got = luaL_typename(L, -1);
  lua_pop(L, 1);
  fail("'", key, "' must be a number, got a ", got);
}

// The rates and lengths of a keyword table into p (only the keys present); `required` lists
// the keys that must be there.
void readParameters(lua_State* L, int table, const Units* units, adhesion::BondParameters& p,
                    const std::set<std::string>& required) {
  double* slots[] = {&p.kOn, &p.kOff, &p.kSlip, &p.sigmaOn, &p.sigmaOff, &p.ks,
                     &p.l0,  &p.dOn,  &p.dOff,  &p.xBell,   &p.xCatch,   &p.xSlip};
  for (size_t k = 0; k < std::size(kRates); ++k) {
    const bool found = dimensionalField(L, table, kRates[k].key, kRates[k].unit, units, *slots[k]);
    if (!found && required.count(kRates[k].key)) fail("missing required key '", kRates[k].key, "'");
  }
}

// `density` of a table: a number per unit area, in model units or (with units) per m^2. Returns
// false when absent.
bool densityField(lua_State* L, int table, const Units* units, double& out) {
  lua_getfield(L, table, "density");
  const int t = lua_type(L, -1);
  if (t == LUA_TNIL) {
    lua_pop(L, 1);
    return false;
  }
  if (t != LUA_TNUMBER)
    fail("'density' must be a number per unit area (model units, or per m^2 with units), got a ",
         luaL_typename(L, -1));
  out = lua_tonumber(L, -1);
  lua_pop(L, 1);
  // per m^2 to per model area: a model area is 1e-12 / toModel(1, "um^2") m^2
  if (units) out = out * 1e-12 / units->toModel(1, "um^2");
  return true;
}

std::vector<std::string> rateKeys() {
  std::vector<std::string> keys;
  for (const auto& d : kRates) keys.push_back(d.key);
  return keys;
}

const Units* unitsField(lua_State* L, int table, std::shared_ptr<Units>& holder) {
  holder = objectField<Units>(L, table, "units", false);
  return holder.get();
}

// receptors = { vertices = {...} } | { count = n, patches = p, seed = s } | { density = d } | "all"
std::vector<int> receptorsField(lua_State* L, int table, const mesh::TriangleMesh& mesh,
                                const Units* units, uint64_t seed) {
  lua_getfield(L, table, "receptors");
  const int r = lua_gettop(L);
  std::vector<int> out;
  if (lua_type(L, r) == LUA_TSTRING && std::string(lua_tostring(L, r)) == "all") {
    for (int v = 0; v < mesh.vertexCount(); ++v) out.push_back(v);
  } else if (lua_istable(L, r)) {
    lua_getfield(L, r, "vertices");
    const bool listed = !lua_isnil(L, -1);
    lua_pop(L, 1);
    if (listed) {
      Params p = toParams(L, r, "receptors", {"vertices"});
      lua_getfield(L, r, "vertices");
      if (!lua_istable(L, -1))
        fail("receptors.vertices must be a list of vertex numbers (1-based)");
      const lua_Integer n = luaL_len(L, -1);
      for (lua_Integer k = 1; k <= n; ++k) {
        lua_rawgeti(L, -1, k);
        if (!lua_isinteger(L, -1))
          fail("receptors.vertices[", k, "] must be a whole vertex number");
        const lua_Integer v = lua_tointeger(L, -1);
        if (v < 1 || v > mesh.vertexCount())
          fail("receptor vertex ", v, " is not on the mesh (1 to ", mesh.vertexCount(), ")");
        out.push_back(static_cast<int>(v) - 1);
        lua_pop(L, 1);
      }
      lua_pop(L, 1);
      p.checkAllUsed();
    } else {
      Params p = toParams(L, r, "receptors", {"density"});
      adhesion::ReceptorPlacement placement;
      double density = 0;
      const bool byDensity = densityField(L, r, units, density);
      if (byDensity == p.has("count"))
        fail("receptors: give one of count, density or vertices (or \"all\")");
      const double count =
          byDensity ? std::round(density * mesh.area()) : double(p.integer("count"));
      if (count > mesh.vertexCount())
        fail("receptors: ", count, " receptors exceed the mesh's ", mesh.vertexCount(),
             " vertices");
      placement.count = static_cast<int>(count);
      if (byDensity && placement.count < 1)
        fail("receptors: density ", density, " gives no receptor on a cell of area ", mesh.area());
      placement.patches = static_cast<int>(p.integer("patches", 0));
      placement.seed = static_cast<uint64_t>(p.integer("seed", static_cast<long long>(seed)));
      p.checkAllUsed();
      out = adhesion::placeReceptors(mesh, placement);
    }
  } else {
    fail(
        "receptors must be a table ({vertices = {...}}, {count = n, patches = p} or {density = d}) "
        "or \"all\", got ",
        luaL_typename(L, r));
  }
  lua_pop(L, 1);
  return out;
}

// ligands = { positions = {{x, y, z}, ...} } | { wall = w (or shape = s), density = d | spacing =
// s,
//             region = {lower = {...}, upper = {...}}, seed = n }
std::vector<double> ligandsField(lua_State* L, int table, const system::Simulation& sim,
                                 const Units* units, std::shared_ptr<walls::Wall>& wallOut,
                                 uint64_t seed) {
  lua_getfield(L, table, "ligands");
  const int l = lua_gettop(L);
  if (!lua_istable(L, l))
    fail("ligands must be a table ({positions = {...}} or {wall = w, density | spacing})");
  std::vector<double> out;
  lua_getfield(L, l, "positions");
  const bool listed = !lua_isnil(L, -1);
  if (listed) {
    out = toPoints(L, lua_gettop(L), "ligands.positions");
    lua_pop(L, 1);
    Params p = toParams(L, l, "ligands", {"positions"});
    p.checkAllUsed();
  } else {
    lua_pop(L, 1);
    Params p = toParams(L, l, "ligands", {"wall", "shape", "density", "spacing", "region"});
    walls::ShapePtr shape = shapeField(L, l, "shape");
    lua_getfield(L, l, "wall");
    if (!lua_isnil(L, -1)) {
      if (shape) fail("ligands: give a wall or a shape, not both");
      wallOut = wallArgument(L, lua_gettop(L), sim);
      shape = wallOut->sharedShape();
    }
    lua_pop(L, 1);
    if (!shape) fail("ligands: give positions, or a wall (or shape) with a density or a spacing");
    adhesion::LigandPlacement placement;
    const bool d = densityField(L, l, units, placement.density);
    const bool s = dimensionalField(L, l, "spacing", "m", units, placement.spacing);
    if (d == s) fail("ligands: give one of density and spacing");
    lua_getfield(L, l, "region");
    if (!lua_isnil(L, -1)) {
      if (!lua_istable(L, -1))
        fail("ligands.region must be a table {lower = {x, y, z}, upper = {x, y, z}}");
      Params region = toParams(L, lua_gettop(L), "ligands.region");
      const auto lo = region.numbers("lower", 3, {-1e300, -1e300, -1e300});
      const auto hi = region.numbers("upper", 3, {1e300, 1e300, 1e300});
      region.checkAllUsed();
      for (int a = 0; a < 3; ++a) placement.lower[a] = lo[a], placement.upper[a] = hi[a];
    }
    lua_pop(L, 1);
    placement.seed = static_cast<uint64_t>(p.integer("seed", static_cast<long long>(seed)));
    p.checkAllUsed();
    out = adhesion::placeLigands(*shape, sim.box(), placement);
  }
  lua_pop(L, 1);
  return out;
}

// sim:add_adhesion{ cells, receptors, ligands, k_on, k_off, sigma_on = 0, sigma_off = 0, l0 = 0,
//                   k_s, d_on, d_off, kBT, units, wall, name = "adhesion", off_law = "chapter",
//                   x_bell, x_catch, x_slip, k_slip }
int addAdhesion(lua_State* L) {
  auto& sim = check<system::Simulation>(L, 1);
  std::vector<std::string> skip = rateKeys();
  for (const char* k : {"cells", "receptors", "ligands", "units", "wall"}) skip.push_back(k);
  Params p = toParams(L, 2, "add_adhesion", skip);
  for (const auto& k : skip) p.accept(k);  // read below: listed among the accepted keys
  std::shared_ptr<Units> unitsHolder;
  const Units* units = unitsField(L, 2, unitsHolder);
  auto cellsRef = objectField<CellsRef>(L, 2, "cells");
  if (cellsRef->sim != sim) fail("cells belong to another simulation");
  adhesion::AdhesionSetup setup;
  setup.name = p.string("name", "adhesion");
  setup.cells = cellsRef->population;
  const long long seed = p.integer("seed", static_cast<long long>(sim->seed()));
  setup.receptorVertices =
      receptorsField(L, 2, setup.cells->mesh(), units, static_cast<uint64_t>(seed));
  setup.ligands = ligandsField(L, 2, *sim, units, setup.wall, static_cast<uint64_t>(seed) + 1);
  lua_getfield(L, 2, "wall");
  if (!lua_isnil(L, -1)) {
    auto w = wallArgument(L, lua_gettop(L), *sim);
    if (setup.wall && setup.wall != w) fail("wall names another wall than ligands.wall");
    setup.wall = w;
  }
  lua_pop(L, 1);
  adhesion::BondParameters& b = setup.parameters;
  readParameters(L, 2, units, b, {"k_on", "k_off", "k_s", "d_on", "d_off"});
  b.kBT = p.number("kBT");
  b.offLaw = adhesion::offLawFromName(p.string("off_law", "chapter"));
  p.checkAllUsed();
  auto kinetics = adhesion::BondKinetics::add(*sim, setup);
  push(L, std::make_shared<AdhesionRef>(AdhesionRef{sim, kinetics}));
  return 1;
}

adhesion::BondKinetics& self(lua_State* L) {
  return *check<AdhesionRef>(L, 1)->kinetics;
}

int bondCount(lua_State* L) {
  lua_pushinteger(L, static_cast<lua_Integer>(self(L).bonds().size()));
  return 1;
}

// adhesion:bonds() -> { {vertex, ligand, length, cell}, ... } (1-based)
int bonds(lua_State* L) {
  auto& ref = check<AdhesionRef>(L, 1);
  const adhesion::BondKinetics& k = *ref->kinetics;
  const auto& list = k.bonds();
  lua_createtable(L, static_cast<int>(list.size()), 0);
  const int per = k.receptorsPerCell();
  const auto vectors = k.bondVectors(*ref->sim);  // (over several ranks: collective)
  for (size_t n = 0; n < list.size(); ++n) {
    const auto& d = vectors[n];
    lua_createtable(L, 4, 0);
    lua_pushinteger(L, k.receptorVertices()[list[n].receptor % per] + 1);
    lua_rawseti(L, -2, 1);
    lua_pushinteger(L, static_cast<lua_Integer>(list[n].ligand) + 1);
    lua_rawseti(L, -2, 2);
    lua_pushnumber(L, std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]));
    lua_rawseti(L, -2, 3);
    lua_pushinteger(L, static_cast<lua_Integer>(list[n].receptor / per) + 1);
    lua_rawseti(L, -2, 4);
    lua_rawseti(L, -2, static_cast<lua_Integer>(n + 1));
  }
  return 1;
}

int formed(lua_State* L) {
  lua_pushinteger(L, static_cast<lua_Integer>(self(L).formed()));
  return 1;
}

int ruptured(lua_State* L) {
  lua_pushinteger(L, static_cast<lua_Integer>(self(L).ruptured()));
  return 1;
}

// adhesion:set{ k_on = ..., ... , units = u, off_law = ... }: any of the rates and lengths
int setRates(lua_State* L) {
  auto& ref = check<AdhesionRef>(L, 1);
  adhesion::BondKinetics& k = *ref->kinetics;
  std::vector<std::string> skip = rateKeys();
  skip.push_back("units");
  Params p = toParams(L, 2, "set", skip);
  for (const auto& key : skip) p.accept(key);
  std::shared_ptr<Units> unitsHolder;
  const Units* units = unitsField(L, 2, unitsHolder);
  adhesion::BondParameters b = k.parameters();
  readParameters(L, 2, units, b, {});
  b.kBT = p.number("kBT", b.kBT);
  if (p.has("off_law")) b.offLaw = adhesion::offLawFromName(p.string("off_law"));
  p.checkAllUsed();
  const bool forcesChange = b.ks != k.parameters().ks || b.l0 != k.parameters().l0;
  k.setParameters(b);
  if (forcesChange) ref->sim->invalidate();  // the bond forces in hand are stale
  return 0;
}

// adhesion:parameters() -> the rates and lengths in force (model units)
int parameters(lua_State* L) {
  const adhesion::BondParameters& b = self(L).parameters();
  const double values[] = {b.kOn, b.kOff, b.kSlip, b.sigmaOn, b.sigmaOff, b.ks,
                           b.l0,  b.dOn,  b.dOff,  b.xBell,   b.xCatch,   b.xSlip};
  lua_createtable(L, 0, 14);
  for (size_t k = 0; k < std::size(kRates); ++k) {
    lua_pushnumber(L, values[k]);
    lua_setfield(L, -2, kRates[k].key);
  }
  lua_pushnumber(L, b.kBT);
  lua_setfield(L, -2, "kBT");
  lua_pushstring(L, adhesion::offLawName(b.offLaw));
  lua_setfield(L, -2, "off_law");
  return 1;
}

int receptorVertices(lua_State* L) {
  const auto& v = self(L).receptorVertices();
  lua_createtable(L, static_cast<int>(v.size()), 0);
  for (size_t k = 0; k < v.size(); ++k) {
    lua_pushinteger(L, v[k] + 1);
    lua_rawseti(L, -2, static_cast<lua_Integer>(k + 1));
  }
  return 1;
}

int receptorCount(lua_State* L) {
  lua_pushinteger(L, static_cast<lua_Integer>(self(L).receptorCount()));
  return 1;
}

int ligands(lua_State* L) {
  pushPoints(L, self(L).ligands());
  return 1;
}

int ligandCount(lua_State* L) {
  lua_pushinteger(L, static_cast<lua_Integer>(self(L).ligandCount()));
  return 1;
}

int energy(lua_State* L) {
  lua_pushnumber(L, self(L).energy());
  return 1;
}

int ligandForce(lua_State* L) {
  for (double f : self(L).ligandForce()) lua_pushnumber(L, f);
  return 3;
}

int adhesionToString(lua_State* L) {
  const adhesion::BondKinetics& k = self(L);
  const auto& b = k.parameters();
  lua_pushstring(L, message("Adhesion '", k.name(), "': ", k.receptorCount(), " receptors, ",
                            k.ligandCount(), " ligands, ", k.bonds().size(), " bonds (", k.formed(),
                            " formed, ", k.ruptured(), " ruptured), k_on ", b.kOn, ", k_off ",
                            b.kOff, ", ", adhesion::offLawName(b.offLaw), " off law")
                        .c_str());
  return 1;
}

}  // namespace

// sim:add_adhesion joins the simulation's methods (wrap_simulation.cpp)
const Function* adhesionMethods() {
  static const Function methods[] = {{"add_adhesion", wrap<addAdhesion>}, {nullptr, nullptr}};
  return methods;
}

void openAdhesion(lua_State* L) {
  static const Function methods[] = {{"bond_count", wrap<bondCount>},
                                     {"bonds", wrap<bonds>},
                                     {"formed", wrap<formed>},
                                     {"ruptured", wrap<ruptured>},
                                     {"set", wrap<setRates>},
                                     {"parameters", wrap<parameters>},
                                     {"receptor_vertices", wrap<receptorVertices>},
                                     {"receptor_count", wrap<receptorCount>},
                                     {"ligands", wrap<ligands>},
                                     {"ligand_count", wrap<ligandCount>},
                                     {"energy", wrap<energy>},
                                     {"ligand_force", wrap<ligandForce>},
                                     {nullptr, nullptr}};
  defineType<AdhesionRef>(L, methods, wrap<adhesionToString>, nullptr, "Adhesion:");
}

}  // namespace hemo::lua
