// Lua bindings of the membranes' sides: the Cells methods for the fluid inside the cells
// (split_inside), bounce-back and its handle, the inside test, the fluid on the wrong side and
// the vertices inside other cells.
#include "bindings/handles.hpp"
#include "bindings/lua_helpers.hpp"
#include "core/cells/membrane_bounce.hpp"
#include "core/cells/membrane_population.hpp"
#include "core/parallel/communicator.hpp"
#include "core/system/simulation.hpp"

namespace hemo::lua {

// A bounce-back of fluid on a population's membranes.
struct BounceRef {
  std::shared_ptr<system::Simulation> sim;
  std::shared_ptr<cells::MembraneBounce> bounce;
};
template <>
const char* typeName<BounceRef>() { return "hemodpd.MembraneBounce"; }

namespace {

// the species of keyword `key` of the table at `table`, required
int requiredSpecies(lua_State* L, int table, const char* key, const system::Simulation& sim) {
  lua_getfield(L, table, key);
  if (lua_isnil(L, -1)) fail("missing required key '", key, "'");
  const int s = speciesArgument(L, lua_gettop(L), sim);
  lua_pop(L, 1);
  return s;
}

// cells:split_inside{from = plasma, to = cytosol} -> how many particles of `from` inside the
// cells became `to`
int cellsSplitInside(lua_State* L) {
  auto& c = cellsSelf(L);
  if (!lua_istable(L, 2)) fail("expected a table of keyword arguments {from = ..., to = ...}");
  const int from = requiredSpecies(L, 2, "from", *c.sim), to = requiredSpecies(L, 2, "to", *c.sim);
  Params p = toParams(L, 2, "split_inside", {"from", "to"});
  p.checkAllUsed();
  lua_pushinteger(L, static_cast<lua_Integer>(cells::splitInside(*c.sim, *c.population, from, to)));
  return 1;
}

// cells:bounce_back{species = {plasma, cytosol}} -> a handle with :bounces()
int cellsBounceBack(lua_State* L) {
  auto& c = cellsSelf(L);
  if (!lua_istable(L, 2)) fail("expected a table of keyword arguments");
  std::vector<int> species = speciesListField(L, 2, "species", *c.sim);
  Params p = toParams(L, 2, "bounce_back", {"species"});
  p.checkAllUsed();
  auto bounce = cells::addBounceBack(*c.sim, c.population, species);
  push(L, std::make_shared<BounceRef>(BounceRef{c.sim, bounce}));
  return 1;
}

// a count of every rank's bounce-back summed (over several ranks each counts its own particles)
int pushSummedCount(lua_State* L, const BounceRef& b, long long n) {
  if (b.sim->domain()) parallel::sum(&n, 1);
  lua_pushinteger(L, static_cast<lua_Integer>(n));
  return 1;
}

int bounceCount(lua_State* L) {
  auto& b = check<BounceRef>(L, 1);
  return pushSummedCount(L, *b, b->bounce->bounces());
}

// bounce:moved_off_creases() -> the bounces whose particle was moved into the triangle it met,
// its first place lying across a sharp crease of the membrane
int bounceMovedOffCreases(lua_State* L) {
  auto& b = check<BounceRef>(L, 1);
  return pushSummedCount(L, *b, b->bounce->movedOffCreases());
}

int bounceToString(lua_State* L) {
  auto& b = check<BounceRef>(L, 1);
  lua_pushstring(
      L, message("MembraneBounce on '", b->bounce->population().name(), "': ", b->bounce->bounces(),
                 " bounces, ", b->bounce->movedOffCreases(), " moved off creases")
             .c_str());
  return 1;
}

// cells:inside(cell, {x, y, z}) -> whether the point (any periodic image) is inside the cell
int cellsInside(lua_State* L) {
  auto& c = cellsSelf(L);
  const int cell = cellArg(L, 2, c);
  const auto x = toVector3(L, 3, "the point");
  lua_pushboolean(L, cells::insideCell(*c.sim, *c.population, cell, x.data()));
  return 1;
}

// cells:wrong_side{ outer = plasma, inner = cytosol [, list = true] } -> the particles of outer
// inside any cell and of inner inside none; with list, also a table of them, one
// { id =, species =, cell = } each in the order of their ids (cell: the one it is inside, from 1;
// nil if none)
int cellsWrongSide(lua_State* L) {
  auto& c = cellsSelf(L);
  if (!lua_istable(L, 2)) fail("expected a table {outer = species, inner = species}");
  lua_getfield(L, 2, "outer");
  if (lua_isnil(L, -1)) fail("missing required key 'outer'");
  const int outer = speciesArgument(L, lua_gettop(L), *c.sim);
  lua_pop(L, 1);
  lua_getfield(L, 2, "inner");
  if (lua_isnil(L, -1)) fail("missing required key 'inner'");
  const int inner = speciesArgument(L, lua_gettop(L), *c.sim);
  lua_pop(L, 1);
  Params p = toParams(L, 2, "wrong_side", {"outer", "inner"});
  const bool list = p.boolean("list", false);
  p.checkAllUsed();
  const auto wrong = cells::wrongSideParticles(*c.sim, *c.population, outer, inner);
  lua_pushinteger(L, static_cast<lua_Integer>(wrong.size()));
  if (!list) return 1;
  lua_createtable(L, static_cast<int>(wrong.size()), 0);
  for (size_t k = 0; k < wrong.size(); ++k) {
    lua_createtable(L, 0, 3);
    lua_pushinteger(L, wrong[k].id);
    lua_setfield(L, -2, "id");
    lua_pushstring(L, c.sim->species(wrong[k].species).name.c_str());
    lua_setfield(L, -2, "species");
    if (wrong[k].cell >= 0) {
      lua_pushinteger(L, wrong[k].cell + 1);
      lua_setfield(L, -2, "cell");
    }
    lua_rawseti(L, -2, static_cast<lua_Integer>(k + 1));
  }
  return 2;
}

// cells:crossings() -> the vertices of any cell inside another cell of the population
int cellsCrossings(lua_State* L) {
  auto& c = cellsSelf(L);
  lua_pushinteger(L,
                  static_cast<lua_Integer>(cells::verticesInsideOtherCells(*c.sim, *c.population)));
  return 1;
}

}  // namespace

const Function* cellSideMethods() {
  static const Function methods[] = {{"split_inside", wrap<cellsSplitInside>},
                                     {"bounce_back", wrap<cellsBounceBack>},
                                     {"inside", wrap<cellsInside>},
                                     {"wrong_side", wrap<cellsWrongSide>},
                                     {"crossings", wrap<cellsCrossings>},
                                     {nullptr, nullptr}};
  return methods;
}

void openCellSides(lua_State* L) {
  static const Function bounceMethods[] = {{"bounces", wrap<bounceCount>},
                                           {"moved_off_creases", wrap<bounceMovedOffCreases>},
                                           {nullptr, nullptr}};
  defineType<BounceRef>(L, bounceMethods, wrap<bounceToString>, nullptr, "MembraneBounce:");
}

}  // namespace hemo::lua
