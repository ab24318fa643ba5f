#pragma once
// The one helper header of the Lua bindings: userdata of shared_ptr<T> with a metatable per
// type, the exception boundary, and conversions between Lua tables and core types.
#include <lua.hpp>

#include <array>
#include <atomic>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "core/base/error.hpp"
#include "core/base/params.hpp"

namespace hemo::lua {

// Each bound type names its metatable: template <> const char* typeName<T>() { ... }
template <typename T>
const char* typeName();

// Pushes a new userdata holding p, with T's metatable.
template <typename T>
void push(lua_State* L, std::shared_ptr<T> p) {
  void* block = lua_newuserdatauv(L, sizeof(std::shared_ptr<T>), 0);
  new (block) std::shared_ptr<T>(std::move(p));
  luaL_setmetatable(L, typeName<T>());
}

// What the value at index i is, for error messages: a hemodpd object by its type ("Species"),
// anything else by its Lua type ("number").
inline std::string valueTypeName(lua_State* L, int i) {
  std::string name = luaL_typename(L, i);
  const int kind = luaL_getmetafield(L, i, "__name");  // pushes the field unless it is nil
  if (kind == LUA_TNIL) return name;
  if (kind == LUA_TSTRING) {
    name = lua_tostring(L, -1);
    if (name.rfind("hemodpd.", 0) == 0) name = name.substr(8);
  }
  lua_pop(L, 1);
  return name;
}

// The shared_ptr in argument i, or a Lua error naming the expected type.
template <typename T>
std::shared_ptr<T>& check(lua_State* L, int i) {
  void* block = luaL_testudata(L, i, typeName<T>());
  if (!block) {
    std::string expected = typeName<T>();
    expected = expected.substr(expected.find('.') + 1);
    fail("argument #", i, " must be a ", expected, ", got ", valueTypeName(L, i));
  }
  auto& p = *static_cast<std::shared_ptr<T>*>(block);
  if (!p) fail("argument #", i, " is a released object");
  return p;
}

template <typename T>
bool is(lua_State* L, int i) {
  return luaL_testudata(L, i, typeName<T>()) != nullptr;
}

// Exception boundary: runs F, turns a C++ exception into a Lua error prefixed with the script
// position and the function's name (upvalue 1). The Lua error is raised outside the catch
// block, so C++ destructors have run and Lua's own error objects pass through untouched.
template <int (*F)(lua_State*)>
int wrap(lua_State* L) {
  {
    std::string what;
    try {
      return F(L);
    } catch (const std::exception& e) {
      what = e.what();
    }
    const char* name = lua_tostring(L, lua_upvalueindex(1));
    std::string fname = name ? name : "hemodpd";
    // drop a repeated short name ("fill: ..." inside "Simulation:fill")
    std::string shortName = fname.substr(fname.find_last_of(".:") + 1);
    if (what.rfind(shortName + ": ", 0) == 0) what = what.substr(shortName.size() + 2);
    luaL_where(L, 1);
    lua_pushfstring(L, "%s: %s", fname.c_str(), what.c_str());
    lua_concat(L, 2);
  }
  return lua_error(L);
}

struct Function {
  const char* name;
  lua_CFunction fn;
};

// Sets each function of list (ending with {nullptr, nullptr}) into the table at the top of the
// stack, as a closure carrying "<prefix><name>" for error messages.
void setFunctions(lua_State* L, const Function* list, const std::string& prefix);

// The names of `candidates` nearest to `name` (edit distance, at most three, the closest
// first), for "did you mean" in errors; empty when none is close.
std::vector<std::string> nearestNames(const std::string& name,
                                      const std::vector<std::string>& candidates);
// Lua: nearest(name, {candidates}) -> {names}, the same for the help system.
int nearestNamesLua(lua_State* L);

// __index of a hemodpd type: upvalues (methods, property getter or nil, type name). A method,
// else the property's value, else an error naming the type and the nearest names.
int indexObject(lua_State* L);

// Creates T's metatable with __gc, __tostring (given), __methods (the methods table, for
// completion and help), and __index looking first in the methods, then in the optional property
// getter (which pushes a value or returns 0); any other name is an error.
template <typename T>
void defineType(lua_State* L, const Function* methods, lua_CFunction toString,
                lua_CFunction property, const std::string& prefix) {
  luaL_newmetatable(L, typeName<T>());
  lua_pushcfunction(L, [](lua_State* S) -> int {
    auto* p = static_cast<std::shared_ptr<T>*>(luaL_testudata(S, 1, typeName<T>()));
    if (p) p->~shared_ptr<T>();
    return 0;
  });
  lua_setfield(L, -2, "__gc");
  lua_pushcfunction(L, toString);
  lua_setfield(L, -2, "__tostring");
  lua_newtable(L);
  setFunctions(L, methods, prefix);
  lua_pushvalue(L, -1);
  lua_setfield(L, -3, "__methods");
  if (property)
    lua_pushcfunction(L, property);
  else
    lua_pushnil(L);
  std::string type = typeName<T>();
  lua_pushstring(L, type.substr(type.find('.') + 1).c_str());
  lua_pushcclosure(L, indexObject, 3);
  lua_setfield(L, -2, "__index");
  lua_pop(L, 1);
}

// The object of type T under `key` of the keyword table at `table`. A missing key is an error
// ("missing required key 'sim'") unless `required` is false (then nullptr); a value of another
// type is an error that names the key, the type expected and the type given.
template <typename T>
std::shared_ptr<T> objectField(lua_State* L, int table, const char* key, bool required = true) {
  if (!lua_istable(L, table)) fail("expected a table of keyword arguments, got ", luaL_typename(L, table));
  lua_getfield(L, table, key);
  if (lua_isnil(L, -1)) {
    lua_pop(L, 1);
    if (required) fail("missing required key '", key, "'");
    return nullptr;
  }
  void* block = luaL_testudata(L, -1, typeName<T>());
  if (!block) {
    std::string expected = typeName<T>(), given = valueTypeName(L, -1);
    lua_pop(L, 1);
    fail("'", key, "' must be a ", expected.substr(expected.find('.') + 1), ", got a ", given);
  }
  std::shared_ptr<T> p = *static_cast<std::shared_ptr<T>*>(block);
  lua_pop(L, 1);
  if (!p) fail("'", key, "' is a released object");
  return p;
}

// A registry as a Lua array of records: for each entry of `entries`, a table whose string
// fields are given by `fields` as {key, member pointer} pairs (hd.pair_forces(), ...).
template <typename Entry, size_t N>
void pushRecords(lua_State* L, const std::vector<Entry>& entries,
                 const std::pair<const char*, const char* Entry::*> (&fields)[N]) {
  lua_createtable(L, static_cast<int>(entries.size()), 0);
  for (size_t k = 0; k < entries.size(); ++k) {
    lua_createtable(L, 0, static_cast<int>(N));
    for (const auto& [key, member] : fields) {
      lua_pushstring(L, entries[k].*member);
      lua_setfield(L, -2, key);
    }
    lua_rawseti(L, -2, static_cast<lua_Integer>(k + 1));
  }
}

// A keyword table as Params; keys in `skip` are left for the caller. Non-table -> error.
Params toParams(lua_State* L, int index, const std::string& context,
                const std::vector<std::string>& skip = {});
// The numbers under `key` of the table at `table` (required); `what` says what they are.
std::vector<double> requiredNumberList(lua_State* L, int table, const char* key, const char* what);
// A table of {x, y, z} tables as 3N numbers.
std::vector<double> toPoints(lua_State* L, int index, const char* what);
// A table {x, y, z} of three numbers.
std::array<double, 3> toVector3(lua_State* L, int index, const char* what);
// 3N numbers as a table of {x, y, z} tables.
void pushPoints(lua_State* L, const std::vector<double>& xyz);
// N numbers as a list.
void pushNumbers(lua_State* L, const std::vector<double>& values);
// A vector as three return values (x, y, z).
void pushVector3(lua_State* L, const std::array<double, 3>& v);
// An integer argument, with a clear error for non-integers.
long long checkInteger(lua_State* L, int index, const char* what);
double checkNumber(lua_State* L, int index, const char* what);
std::string checkString(lua_State* L, int index, const char* what);
// "x", "y" or "z" as 0, 1 or 2; anything else is an error naming `what`.
int axisIndex(const std::string& name, const char* what = "axis");

// The folder of hemodpd's shared data (Lua helpers, reference data): set by the executable
// (installed: <prefix>/share/hemodpd next to <prefix>/bin; in the build: the source's share/),
// published as hd.share_dir.
std::string& shareDirectory();

// Set by the executable's SIGINT handler; a running sim:run stops at the next step.
std::atomic<bool>& interruptFlag();
// The lua_State running the present sim:run, so callbacks run on the caller's thread.
lua_State*& activeState();

// Calls the function at stack index `fn` (with nargs arguments above it) under a traceback
// handler; on error throws hemo::Error with the message and traceback.
void protectedCall(lua_State* L, int nargs, int nresults, const char* what);

}  // namespace hemo::lua
