#include "bindings/lua_helpers.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>

namespace hemo::lua {

void setFunctions(lua_State* L, const Function* list, const std::string& prefix) {
  for (; list->name; ++list) {
    lua_pushstring(L, (prefix + list->name).c_str());
    lua_pushcclosure(L, list->fn, 1);
    lua_setfield(L, -2, list->name);
  }
}

std::vector<std::string> nearestNames(const std::string& name,
                                      const std::vector<std::string>& candidates) {
  // edit distance, case-insensitive; a candidate that starts with the name counts as near
  auto lower = [](std::string s) {
    for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
  };
  const std::string a = lower(name);
  std::vector<std::pair<size_t, std::string>> scored;
  for (const auto& candidate : candidates) {
    const std::string b = lower(candidate);
    // optimal string alignment: a swap of two neighbours counts as one edit ("stpe" -> "step")
    std::vector<std::vector<size_t>> d(a.size() + 1, std::vector<size_t>(b.size() + 1));
    for (size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
    for (size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
    for (size_t i = 1; i <= a.size(); ++i)
      for (size_t j = 1; j <= b.size(); ++j) {
        d[i][j] = std::min(
            {d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
        if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
          d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
      }
    size_t distance = d[a.size()][b.size()];
    if (!a.empty() && b.rfind(a, 0) == 0) distance = std::min<size_t>(distance, 1);
    const size_t allowed = std::max<size_t>(1, a.size() / 3);
    if (distance <= allowed && candidate != name) scored.emplace_back(distance, candidate);
  }
  std::sort(scored.begin(), scored.end());
  scored.erase(std::unique(scored.begin(), scored.end()), scored.end());
  std::vector<std::string> out;
  for (size_t k = 0; k < scored.size() && k < 3; ++k) out.push_back(scored[k].second);
  return out;
}

int nearestNamesLua(lua_State* L) {
  const std::string name = luaL_checkstring(L, 1);
  luaL_checktype(L, 2, LUA_TTABLE);
  std::vector<std::string> candidates;
  for (lua_Integer k = 1; k <= luaL_len(L, 2); ++k) {
    if (lua_rawgeti(L, 2, k) == LUA_TSTRING) candidates.emplace_back(lua_tostring(L, -1));
    lua_pop(L, 1);
  }
  const auto near = nearestNames(name, candidates);
  lua_createtable(L, static_cast<int>(near.size()), 0);
  for (size_t k = 0; k < near.size(); ++k) {
    lua_pushstring(L, near[k].c_str());
    lua_rawseti(L, -2, static_cast<lua_Integer>(k + 1));
  }
  return 1;
}

int indexObject(lua_State* L) {
  lua_pushvalue(L, 2);
  lua_rawget(L, lua_upvalueindex(1));
  if (!lua_isnil(L, -1)) return 1;
  lua_pop(L, 1);
  if (!lua_isnil(L, lua_upvalueindex(2))) {
    lua_pushvalue(L, lua_upvalueindex(2));
    lua_pushvalue(L, 1);
    lua_pushvalue(L, 2);
    lua_call(L, 2, 1);
    if (!lua_isnil(L, -1)) return 1;
    lua_pop(L, 1);
  }
  // an unknown name: the methods and the documented fields are the candidates
  std::vector<std::string> candidates;
  lua_pushnil(L);
  while (lua_next(L, lua_upvalueindex(1))) {
    if (lua_type(L, -2) == LUA_TSTRING) candidates.emplace_back(lua_tostring(L, -2));
    lua_pop(L, 1);
  }
  const size_t methodCount = candidates.size();
  if (lua_getmetatable(L, 1)) {
    if (lua_getfield(L, -1, "__fields") == LUA_TTABLE) {
      lua_pushnil(L);
      while (lua_next(L, -2)) {
        if (lua_type(L, -2) == LUA_TSTRING) candidates.emplace_back(lua_tostring(L, -2));
        lua_pop(L, 1);
      }
    }
    lua_pop(L, 2);
  }
  const char* type = lua_tostring(L, lua_upvalueindex(3));
  std::string key =
      lua_type(L, 2) == LUA_TSTRING ? lua_tostring(L, 2) : luaL_tolstring(L, 2, nullptr);
  const auto near = nearestNames(key, candidates);
  // "no method" when every suggestion is one (or there are no fields), else "method or field"
  bool onlyMethods = true;
  for (const auto& n : near)
    onlyMethods &= std::find(candidates.begin(), candidates.begin() + methodCount, n) !=
                   candidates.begin() + methodCount;
  if (near.empty()) onlyMethods = candidates.size() == methodCount;
  std::string text = std::string(type) + " has no " + (onlyMethods ? "method" : "method or field") +
                     " '" + key + "'";
  for (size_t k = 0; k < near.size(); ++k)
    text += (k == 0 ? "; did you mean '" : "' or '") + near[k] + (k + 1 == near.size() ? "'?" : "");
  if (near.empty()) text += " (help(" + std::string(type) + ") lists them)";
  luaL_where(L, 1);
  lua_pushstring(L, text.c_str());
  lua_concat(L, 2);
  return lua_error(L);
}

namespace {
const char* typeOf(lua_State* L, int i) { return luaL_typename(L, i); }
}  // namespace

Params toParams(lua_State* L, int index, const std::string& context,
                const std::vector<std::string>& skip) {
  index = lua_absindex(L, index);
  if (!lua_istable(L, index))
    fail("expected a table of keyword arguments, got ", typeOf(L, index));
  Params params(context);
  lua_pushnil(L);
  while (lua_next(L, index)) {
    if (lua_type(L, -2) != LUA_TSTRING) {
      lua_pop(L, 2);
      fail("keyword table has a non-string key (use name = value)");
    }
    std::string key = lua_tostring(L, -2);
    bool skipped = false;
    for (const auto& s : skip) skipped |= (s == key);
    if (skipped) {
      params.accept(key);
    } else if (lua_type(L, -1) == LUA_TNUMBER) {
      params.set(key, lua_tonumber(L, -1));
    } else if (lua_type(L, -1) == LUA_TBOOLEAN) {
      params.set(key, static_cast<bool>(lua_toboolean(L, -1)));
    } else if (lua_type(L, -1) == LUA_TSTRING) {
      params.set(key, std::string(lua_tostring(L, -1)));
    } else if (lua_istable(L, -1)) {
      lua_Integer n = luaL_len(L, -1);
      std::vector<double> numbers;
      std::vector<bool> flags;
      for (lua_Integer k = 1; k <= n; ++k) {
        int t = lua_rawgeti(L, -1, k);
        if (t == LUA_TNUMBER) numbers.push_back(lua_tonumber(L, -1));
        else if (t == LUA_TBOOLEAN) flags.push_back(lua_toboolean(L, -1));
        else {
          lua_pop(L, 3);
          fail(context, ": key '", key, "' must be a list of numbers or booleans");
        }
        lua_pop(L, 1);
      }
      if (!numbers.empty() && !flags.empty()) {
        lua_pop(L, 2);
        fail(context, ": key '", key, "' mixes numbers and booleans");
      }
      if (!flags.empty()) params.set(key, flags);
      else params.set(key, numbers);
    } else {
      std::string type = typeOf(L, -1);
      lua_pop(L, 2);
      fail(context, ": key '", key, "' has an unsupported value of type ", type);
    }
    lua_pop(L, 1);
  }
  return params;
}

std::vector<double> requiredNumberList(lua_State* L, int table, const char* key, const char* what) {
  lua_getfield(L, table, key);
  if (lua_isnil(L, -1)) fail("missing required key '", key, "' (", what, ")");
  if (!lua_istable(L, -1))
    fail(key, " must be a list of numbers (", what, "), got a ", luaL_typename(L, -1));
  std::vector<double> out;
  const lua_Integer n = luaL_len(L, -1);
  for (lua_Integer k = 1; k <= n; ++k) {
    lua_rawgeti(L, -1, k);
    if (lua_type(L, -1) != LUA_TNUMBER) fail(key, "[", k, "] must be a number");
    out.push_back(lua_tonumber(L, -1));
    lua_pop(L, 1);
  }
  lua_pop(L, 1);
  return out;
}

std::vector<double> toPoints(lua_State* L, int index, const char* what) {
  index = lua_absindex(L, index);
  if (!lua_istable(L, index)) fail(what, " must be a table of {x, y, z}, got ", typeOf(L, index));
  lua_Integer n = luaL_len(L, index);
  std::vector<double> out;
  out.reserve(3 * n);
  for (lua_Integer i = 1; i <= n; ++i) {
    lua_rawgeti(L, index, i);
    if (!lua_istable(L, -1)) {
      lua_pop(L, 1);
      fail(what, "[", i, "] must be a table {x, y, z}");
    }
    for (int a = 1; a <= 3; ++a) {
      lua_rawgeti(L, -1, a);
      int isNumber = 0;
      double v = lua_tonumberx(L, -1, &isNumber);
      lua_pop(L, 1);
      if (!isNumber) {
        lua_pop(L, 1);
        fail(what, "[", i, "][", a, "] must be a number");
      }
      out.push_back(v);
    }
    lua_pop(L, 1);
  }
  return out;
}

std::array<double, 3> toVector3(lua_State* L, int index, const char* what) {
  if (!lua_istable(L, index)) fail(what, " must be a table of 3 numbers {x, y, z}");
  std::array<double, 3> v{};
  for (int a = 0; a < 3; ++a) {
    lua_rawgeti(L, index, a + 1);
    if (lua_type(L, -1) != LUA_TNUMBER) {
      lua_pop(L, 1);
      fail(what, " must be a table of 3 numbers {x, y, z}");
    }
    v[a] = lua_tonumber(L, -1);
    lua_pop(L, 1);
  }
  return v;
}

void pushVector3(lua_State* L, const std::array<double, 3>& v) {
  for (double c : v) lua_pushnumber(L, c);
}

void pushNumbers(lua_State* L, const std::vector<double>& values) {
  lua_createtable(L, static_cast<int>(values.size()), 0);
  for (size_t k = 0; k < values.size(); ++k) {
    lua_pushnumber(L, values[k]);
    lua_rawseti(L, -2, static_cast<lua_Integer>(k + 1));
  }
}

void pushPoints(lua_State* L, const std::vector<double>& xyz) {
  const size_t n = xyz.size() / 3;
  lua_createtable(L, static_cast<int>(n), 0);
  for (size_t i = 0; i < n; ++i) {
    lua_createtable(L, 3, 0);
    for (int a = 0; a < 3; ++a) {
      lua_pushnumber(L, xyz[3 * i + a]);
      lua_rawseti(L, -2, a + 1);
    }
    lua_rawseti(L, -2, static_cast<lua_Integer>(i + 1));
  }
}

long long checkInteger(lua_State* L, int index, const char* what) {
  int isNumber = 0;
  double v = lua_tonumberx(L, index, &isNumber);
  if (!isNumber || lua_type(L, index) != LUA_TNUMBER)
    fail(what, " must be an integer, got ", typeOf(L, index));
  if (!std::isfinite(v) || v != std::floor(v)) fail(what, " must be an integer, got ", v);
  return static_cast<long long>(v);
}

double checkNumber(lua_State* L, int index, const char* what) {
  if (lua_type(L, index) != LUA_TNUMBER) fail(what, " must be a number, got ", typeOf(L, index));
  return lua_tonumber(L, index);
}

std::string checkString(lua_State* L, int index, const char* what) {
  if (lua_type(L, index) != LUA_TSTRING) fail(what, " must be a string, got ", typeOf(L, index));
  return lua_tostring(L, index);
}

int axisIndex(const std::string& name, const char* what) {
  if (name == "x") return 0;
  if (name == "y") return 1;
  if (name == "z") return 2;
  fail(what, " must be 'x', 'y' or 'z', got '", name, "'");
}

std::string& shareDirectory() {
  static std::string folder;
  return folder;
}

std::atomic<bool>& interruptFlag() {
  static std::atomic<bool> flag{false};
  return flag;
}

lua_State*& activeState() {
  static lua_State* state = nullptr;
  return state;
}

void protectedCall(lua_State* L, int nargs, int nresults, const char* what) {
  int base = lua_gettop(L) - nargs;  // the function's index
  lua_pushcfunction(L, [](lua_State* S) -> int {
    const char* msg = lua_tostring(S, 1);
    if (!msg) msg = luaL_tolstring(S, 1, nullptr);
    luaL_traceback(S, S, msg, 1);
    return 1;
  });
  lua_insert(L, base);
  int status = lua_pcall(L, nargs, nresults, base);
  lua_remove(L, base);
  if (status != LUA_OK) {
    std::string msg = lua_tostring(L, -1) ? lua_tostring(L, -1) : "(error object is not a string)";
    lua_pop(L, 1);
    throw Error(message(what, ": ", msg));
  }
}

}  // namespace hemo::lua
