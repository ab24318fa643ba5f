#pragma once
#include <lua.hpp>

// Opens the hemodpd module: `local hd = require "hemodpd"`.
extern "C" int luaopen_hemodpd(lua_State* L);
