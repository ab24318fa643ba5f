#pragma once
// The parts of the executable shared by main.cpp and repl.cpp.
#include <lua.hpp>

namespace hemo::app {

// Runs the function on top of the stack (with nargs below it... above it) under a traceback
// handler, with Ctrl-C turned into a Lua error for this call; returns the Lua status.
int protectedRun(lua_State* L, int nargs, int nresults);
// Prints the error message on top of the stack to stderr and pops it.
void reportError(lua_State* L);
// The interactive loop: line editing on a terminal, plain lines from a pipe.
void runRepl(lua_State* L);

}  // namespace hemo::app
