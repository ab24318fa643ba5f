// hemodpd: runs an experiment script, a chunk given with -e, or the interactive REPL.
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "bindings/interpreter.hpp"
#include "bindings/lua_helpers.hpp"
#include "bindings/module.hpp"
#include "core/parallel/communicator.hpp"

namespace hemo::app {

namespace {
lua_State* signalState = nullptr;

void stopHook(lua_State* L, lua_Debug*) {
  lua_sethook(L, nullptr, 0, 0);
  luaL_error(L, "interrupted!");
}

// Ctrl-C: a running sim:run stops at the next step; Lua code stops at the next instruction.
void onInterrupt(int) {
  std::signal(SIGINT, SIG_DFL);  // a second Ctrl-C ends the program
  hemo::lua::interruptFlag() = true;
  if (signalState) lua_sethook(signalState, stopHook, LUA_MASKCALL | LUA_MASKRET | LUA_MASKCOUNT, 1);
}

int traceback(lua_State* L) {
  const char* msg = lua_tostring(L, 1);
  if (!msg) {
    if (luaL_callmeta(L, 1, "__tostring") && lua_type(L, -1) == LUA_TSTRING) return 1;
    msg = lua_pushfstring(L, "(error object is a %s value)", luaL_typename(L, 1));
  }
  luaL_traceback(L, L, msg, 1);
  return 1;
}

void usage(const char* program) {
  std::printf(
      "usage: %s [options] [script.lua [args...]]\n"
      "  -e code   run the chunk 'code'\n"
      "  -i        enter the interactive REPL after running the script\n"
      "  -v        print the versions of hemodpd and its libraries\n"
      "  -h        this help\n"
      "With no script, starts the interactive REPL (statements and expressions, one per line).\n",
      program);
}
}  // namespace

int protectedRun(lua_State* L, int nargs, int nresults) {
  int base = lua_gettop(L) - nargs;
  lua_pushcfunction(L, traceback);
  lua_insert(L, base);
  hemo::lua::interruptFlag() = false;
  signalState = L;
  std::signal(SIGINT, onInterrupt);
  int status = lua_pcall(L, nargs, nresults, base);
  std::signal(SIGINT, SIG_DFL);
  lua_sethook(L, nullptr, 0, 0);
  hemo::lua::interruptFlag() = false;
  lua_remove(L, base);
  return status;
}

void reportError(lua_State* L) {
  const char* msg = lua_tostring(L, -1);
  std::fprintf(stderr, "hemodpd: %s\n", msg ? msg : "(error object is not a string)");
  std::fflush(stderr);
  lua_pop(L, 1);
}

}  // namespace hemo::app

namespace hemo::app {
namespace {

struct Options {
  std::vector<std::string> chunks;  // -e
  bool interactive = false, version = false;
  int script = 0;  // argv index of the script, 0 if none
};

// Reads the options; returns an exit code when the program should end at once (-h, a bad one).
int parseOptions(int argc, char** argv, Options& o) {
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--") == 0) {
      if (i + 1 < argc) o.script = i + 1;
      break;
    } else if (std::strcmp(argv[i], "-e") == 0) {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "hemodpd: '-e' needs an argument\n");
        return 1;
      }
      o.chunks.push_back(argv[++i]);
    } else if (std::strcmp(argv[i], "-i") == 0) {
      o.interactive = true;
    } else if (std::strcmp(argv[i], "-v") == 0 || std::strcmp(argv[i], "--version") == 0) {
      o.version = true;
    } else if (std::strcmp(argv[i], "-h") == 0 || std::strcmp(argv[i], "--help") == 0) {
      usage(argv[0]);
      return 0;
    } else if (argv[i][0] == '-' && argv[i][1] != '\0') {
      std::fprintf(stderr, "hemodpd: unknown option '%s'\n", argv[i]);
      usage(argv[0]);
      return 1;
    } else {
      o.script = i;
      break;
    }
  }
  return -1;
}

// The shared data: <prefix>/share/hemodpd beside an installed <prefix>/bin/hemodpd, else the
// source tree's share/ (a build run in place).
std::string findShareDirectory() {
  std::error_code error;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", error);
  if (!error) {
    const auto installed = exe.parent_path().parent_path() / "share" / "hemodpd";
    if (std::filesystem::exists(installed / "lua" / "hemodpd" / "flow.lua", error))
      return installed.string();
  }
  return HEMODPD_SHARE_DIR;
}

// The standard libraries, hemodpd as a preloaded module, share/lua on the search path, and arg
// as in the standalone lua (arg[0] the script, arg[1..] its arguments).
void setUpState(lua_State* L, int argc, char** argv, int script) {
  luaL_openlibs(L);
  luaL_getsubtable(L, LUA_REGISTRYINDEX, LUA_PRELOAD_TABLE);
  lua_pushcfunction(L, luaopen_hemodpd);
  lua_setfield(L, -2, "hemodpd");
  lua_pop(L, 1);
  // the Lua helpers in share/lua (require "hemodpd.flow") before the default search path
  lua_getglobal(L, "package");
  lua_getfield(L, -1, "path");
  hemo::lua::shareDirectory() = findShareDirectory();
  lua_pushfstring(L, "%s/lua/?.lua;%s", hemo::lua::shareDirectory().c_str(), lua_tostring(L, -1));
  lua_setfield(L, -3, "path");
  lua_pop(L, 2);
  lua_createtable(L, argc, 1);
  int first = script ? script : argc;
  for (int i = 0; i < argc; ++i) {
    lua_pushstring(L, argv[i]);
    lua_rawseti(L, -2, i - first);
  }
  lua_setglobal(L, "arg");
  // over several MPI ranks every rank runs the script: print writes on rank 0 only
  if (hemo::parallel::rank() > 0) {
    lua_pushcfunction(L, [](lua_State*) { return 0; });
    lua_setglobal(L, "print");
  }
}

// An error on one rank of several would leave the others waiting in a collective: end them all.
int endRun(lua_State* L, int code) {
  lua_close(L);
  if (code != 0 && hemo::parallel::decomposed()) hemo::parallel::abortAll(code);
  hemo::parallel::finalize();
  return code;
}

// Runs the script at argv[script] ("-": standard input) with its arguments.
int runScript(lua_State* L, int argc, char** argv, int script) {
  const char* path = std::strcmp(argv[script], "-") == 0 ? nullptr : argv[script];
  int status = luaL_loadfile(L, path);
  if (status == LUA_OK) {
    int nargs = argc - script - 1;
    for (int i = script + 1; i < argc; ++i) lua_pushstring(L, argv[i]);
    status = protectedRun(L, nargs, 0);
  }
  return status;
}

}  // namespace
}  // namespace hemo::app

int main(int argc, char** argv) {
  using namespace hemo::app;
  hemo::parallel::initialize(argc, argv);  // only under mpirun
  Options o;
  if (int code = parseOptions(argc, argv, o); code >= 0) {
    hemo::parallel::finalize();
    return code;
  }
  lua_State* L = luaL_newstate();
  if (!L) {
    std::fprintf(stderr, "hemodpd: cannot create a Lua state (out of memory)\n");
    return 1;
  }
  setUpState(L, argc, argv, o.script);
  int status = LUA_OK;
  if (o.version) luaL_dostring(L, "print(require('hemodpd').versions())");
  for (const auto& chunk : o.chunks) {
    status = luaL_loadbuffer(L, chunk.data(), chunk.size(), "=(command line)");
    if (status == LUA_OK) status = protectedRun(L, 0, 0);
    if (status != LUA_OK) {
      reportError(L);
      return endRun(L, 1);
    }
  }
  if (o.script) {
    status = runScript(L, argc, argv, o.script);
    if (status != LUA_OK) {
      reportError(L);
      if (!o.interactive || hemo::parallel::decomposed()) return endRun(L, 1);
    }
  }
  if (o.interactive || (!o.script && o.chunks.empty() && !o.version)) {
    if (hemo::parallel::decomposed()) {
      std::fprintf(stderr, "hemodpd: the REPL runs on one rank; under mpirun give a script\n");
      return endRun(L, 1);
    }
    runRepl(L);
  }
  return endRun(L, status == LUA_OK ? 0 : 1);
}
