// The hemodpd Lua module: one table with the constructors and functions of every area.
#include "bindings/module.hpp"

#include "bindings/lua_helpers.hpp"

namespace hemo::lua {
void openSimulation(lua_State* L);
void openIo(lua_State* L);
void openMesh(lua_State* L);
void openCells(lua_State* L);
void openRender(lua_State* L);
void openWalls(lua_State* L);
void openRun(lua_State* L);
void openFlow(lua_State* L);
void openCellModels(lua_State* L);
void openAnalysis(lua_State* L);
}  // namespace hemo::lua

extern "C" int luaopen_hemodpd(lua_State* L) {
  lua_newtable(L);
  hemo::lua::openSimulation(L);
  hemo::lua::openIo(L);
  hemo::lua::openMesh(L);
  hemo::lua::openCells(L);
  hemo::lua::openRender(L);
  hemo::lua::openWalls(L);
  hemo::lua::openRun(L);
  hemo::lua::openFlow(L);
  hemo::lua::openCellModels(L);
  hemo::lua::openAnalysis(L);
  lua_pushstring(L, HEMODPD_VERSION);
  lua_setfield(L, -2, "version");
  return 1;
}
