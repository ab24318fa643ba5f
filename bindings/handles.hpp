#pragma once
// Handles shared between the areas' bindings.
#include <memory>
#include <vector>

#include "bindings/lua_helpers.hpp"
#include "core/cells/membrane_population.hpp"
#include "core/system/simulation.hpp"
#include "core/walls/shape.hpp"

namespace hemo::lua {

// A population of cells in a simulation (from sim:add_cells).
struct CellsRef {
  std::shared_ptr<system::Simulation> sim;
  std::shared_ptr<cells::MembranePopulation> population;
};

template <>
const char* typeName<CellsRef>();
// The Cells object that a method is called on (argument 1).
CellsRef& cellsSelf(lua_State* L);
// Argument `index` as a cell number of the population (from 1): its index (from 0).
int cellArg(lua_State* L, int index, const CellsRef& c);
template <>
const char* typeName<system::Simulation>();
// Argument `index` as a species of sim (a Species handle or a name).
int speciesArgument(lua_State* L, int index, const system::Simulation& sim);
// The same, or -1 (every species) when the argument is absent or nil.
int speciesArgumentOrAll(lua_State* L, int index, const system::Simulation& sim);
// The list of species under `key` of the keyword table at `table` (empty when absent).
std::vector<int> speciesListField(lua_State* L, int table, const char* key,
                                  const system::Simulation& sim);

// Argument `index` as a wall of sim (from sim:add_wall): its shape.
std::shared_ptr<const walls::Shape> wallShapeArgument(lua_State* L, int index,
                                                      const system::Simulation& sim);

// obj:remove() for a handle whose attachment (every = n) is a component of its simulation:
// detaches it (true), or false when it was not attached or is detached already.
template <typename Ref>
int removeAttachment(lua_State* L) {
  auto& ref = check<Ref>(L, 1);
  const bool removed = ref->component != 0 && ref->sim->removeComponent(ref->component);
  ref->component = 0;
  lua_pushboolean(L, removed);
  return 1;
}

}  // namespace hemo::lua
