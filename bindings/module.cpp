// The hemodpd Lua module: one table with the constructors and functions of every area.
#include "bindings/module.hpp"

#include <cstring>

#include "bindings/lua_helpers.hpp"

namespace hemo::lua {
void openSimulation(lua_State* L);
void openIo(lua_State* L);
void openMesh(lua_State* L);
void openCells(lua_State* L);
void openPacking(lua_State* L);
void openAdhesion(lua_State* L);
void openBodies(lua_State* L);
void openRender(lua_State* L);
void openWalls(lua_State* L);
void openRun(lua_State* L);
void openFlow(lua_State* L);
void openCellModels(lua_State* L);
void openAnalysis(lua_State* L);
void openRunInfo(lua_State* L);
void openMpi(lua_State* L);
extern const char* const kHelpLua;
extern const char* const kApiLua;

namespace {
// The help system (bindings/help): help.lua runs with the module, the API texts and the
// nearest-name function, and adds hd.help, hd.complete, ... to the module.
void openHelp(lua_State* L) {
  const int module = lua_gettop(L);
  if (luaL_loadbuffer(L, kHelpLua, std::strlen(kHelpLua), "=bindings/help/help.lua") != LUA_OK)
    lua_error(L);
  lua_pushvalue(L, module);
  if (luaL_loadbuffer(L, kApiLua, std::strlen(kApiLua), "=bindings/help/api.lua") != LUA_OK)
    lua_error(L);
  lua_call(L, 0, 1);
  lua_pushcfunction(L, nearestNamesLua);
  lua_call(L, 3, 0);
}
}  // namespace
}  // namespace hemo::lua

extern "C" int luaopen_hemodpd(lua_State* L) {
  lua_newtable(L);
  hemo::lua::openSimulation(L);
  hemo::lua::openIo(L);
  hemo::lua::openMesh(L);
  hemo::lua::openCells(L);
  hemo::lua::openPacking(L);
  hemo::lua::openAdhesion(L);
  hemo::lua::openBodies(L);
  hemo::lua::openRender(L);
  hemo::lua::openWalls(L);
  hemo::lua::openRun(L);
  hemo::lua::openFlow(L);
  hemo::lua::openCellModels(L);
  hemo::lua::openAnalysis(L);
  hemo::lua::openRunInfo(L);
  hemo::lua::openMpi(L);
  lua_pushstring(L, HEMODPD_VERSION);
  lua_setfield(L, -2, "version");
  if (!hemo::lua::shareDirectory().empty()) {
    lua_pushstring(L, hemo::lua::shareDirectory().c_str());
    lua_setfield(L, -2, "share_dir");
  }
  hemo::lua::openHelp(L);
  return 1;
}
