// Lua bindings of provenance: hd.run_info (how this run was made: command, version, source
// revision, threads, times, and a simulation's seed), hd.write_json (run.json and the like) and
// hd.nearest_names (the "did you mean" of the help system, for scripts' own errors).
#include <omp.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <iomanip>
#include <map>
#include <sstream>

#include "bindings/handles.hpp"
#include "bindings/lua_helpers.hpp"
#include "core/base/atomic_file.hpp"
#include "core/parallel/communicator.hpp"

namespace hemo::lua {

extern const char* const kSourceRevision;

namespace {

// When the module was opened: the run's start, for its wall time.
const auto processStart = std::chrono::steady_clock::now();
const std::time_t processStartUtc = std::time(nullptr);

std::string isoUtc(std::time_t t) {
  std::tm tm{};
  gmtime_r(&t, &tm);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return text;
}

void setString(lua_State* L, const char* key, const std::string& value) {
  lua_pushstring(L, value.c_str());
  lua_setfield(L, -2, key);
}

// hd.run_info([{sim = sim, parameters = {...}}]) -> a table of how this run was made
int runInfo(lua_State* L) {
  std::shared_ptr<system::Simulation> sim;
  bool hasParameters = false;
  if (!lua_isnoneornil(L, 1)) {
    if (!lua_istable(L, 1))
      fail("expected a table of keyword arguments, got ", luaL_typename(L, 1));
    lua_pushnil(L);
    while (lua_next(L, 1)) {
      const std::string key = lua_type(L, -2) == LUA_TSTRING ? lua_tostring(L, -2) : "(not a name)";
      lua_pop(L, 1);
      if (key != "sim" && key != "parameters")
        fail("unknown key '", key, "' (known: sim, parameters)");
    }
    sim = objectField<system::Simulation>(L, 1, "sim", false);
    lua_getfield(L, 1, "parameters");
    hasParameters = !lua_isnil(L, -1);
    if (hasParameters && !lua_istable(L, -1)) fail("parameters must be a table");
    lua_pop(L, 1);
  }
  lua_newtable(L);
  // the command line as the standalone lua's global arg holds it (arg[0] the script)
  lua_newtable(L);
  std::string line;
  if (lua_getglobal(L, "arg") == LUA_TTABLE) {
    lua_Integer first = 0;
    while (lua_rawgeti(L, -1, first - 1) == LUA_TSTRING) {
      lua_pop(L, 1);
      --first;
    }
    lua_pop(L, 1);
    lua_Integer n = 0;
    for (lua_Integer k = first; lua_rawgeti(L, -1, k) == LUA_TSTRING; ++k) {
      std::string word = lua_tostring(L, -1);
      lua_pop(L, 1);
      lua_pushstring(L, word.c_str());
      lua_rawseti(L, -3, ++n);
      line += (line.empty() ? "" : " ") + word;
    }
    lua_pop(L, 1);
  }
  lua_pop(L, 1);
  lua_setfield(L, -2, "command");
  setString(L, "command_line", line);
  setString(L, "hemodpd_version", HEMODPD_VERSION);
  setString(L, "source_revision", kSourceRevision);
  setString(L, "lua_version", LUA_RELEASE);
  char host[256] = "";
  if (gethostname(host, sizeof host - 1) == 0) setString(L, "host", host);
  std::error_code error;
  const auto cwd = std::filesystem::current_path(error);
  if (!error) setString(L, "working_directory", cwd.string());
  setString(L, "started_utc", isoUtc(processStartUtc));
  setString(L, "now_utc", isoUtc(std::time(nullptr)));
  lua_pushnumber(
      L, std::chrono::duration<double>(std::chrono::steady_clock::now() - processStart).count());
  lua_setfield(L, -2, "wall_seconds");
  lua_pushinteger(L, omp_get_max_threads());
  lua_setfield(L, -2, "threads_available");
  lua_pushinteger(L, parallel::size());  // MPI ranks (1 without mpirun)
  lua_setfield(L, -2, "ranks");
  if (sim) {
    lua_pushinteger(L, static_cast<lua_Integer>(sim->seed()));
    lua_setfield(L, -2, "seed");
    lua_pushinteger(L, sim->threads());
    lua_setfield(L, -2, "threads");
    lua_pushnumber(L, sim->dt());
    lua_setfield(L, -2, "dt");
    lua_pushinteger(L, sim->step());
    lua_setfield(L, -2, "step");
  }
  if (hasParameters) {
    lua_getfield(L, 1, "parameters");
    lua_setfield(L, -2, "parameters");
  }
  return 1;
}

// ---- JSON: tables with keys 1..n are arrays, other tables objects (keys sorted)
void writeJsonString(std::ostream& out, const std::string& s) {
  out << '"';
  for (unsigned char c : s) {
    if (c == '"')
      out << "\\\"";
    else if (c == '\\')
      out << "\\\\";
    else if (c == '\n')
      out << "\\n";
    else if (c == '\t')
      out << "\\t";
    else if (c < 0x20)
      out << "\\u" << std::hex << std::setw(4) << std::setfill('0') << int(c) << std::dec;
    else
      out << c;
  }
  out << '"';
}

void writeJsonValue(lua_State* L, int index, std::ostream& out, int depth,
                    const std::string& where) {
  index = lua_absindex(L, index);
  luaL_checkstack(L, 4, "write_json: nesting");
  if (depth > 32) fail("write_json: ", where, " nests more than 32 tables deep (a cycle?)");
  const std::string pad(2 * depth + 2, ' '), closePad(2 * depth, ' ');
  switch (lua_type(L, index)) {
    case LUA_TNIL:
      out << "null";
      return;
    case LUA_TBOOLEAN:
      out << (lua_toboolean(L, index) ? "true" : "false");
      return;
    case LUA_TNUMBER:
      if (lua_isinteger(L, index))
        out << lua_tointeger(L, index);
      else if (std::isfinite(lua_tonumber(L, index))) {
        // the shortest of 15, 16 or 17 digits that reads back as the same number
        const double v = lua_tonumber(L, index);
        std::string text;
        for (int digits = 15; digits <= 17; ++digits) {
          std::ostringstream number;
          number << std::setprecision(digits) << v;
          text = number.str();
          if (std::strtod(text.c_str(), nullptr) == v) break;
        }
        out << text;
      } else
        out << "null";  // JSON has no NaN or infinity
      return;
    case LUA_TSTRING:
      writeJsonString(out, lua_tostring(L, index));
      return;
    case LUA_TTABLE:
      break;
    default:
      // objects (a simulation, a mesh) as their description
      writeJsonString(out, luaL_tolstring(L, index, nullptr));
      lua_pop(L, 1);
      return;
  }
  const lua_Integer n = static_cast<lua_Integer>(lua_rawlen(L, index));
  std::map<std::string, int> keys;  // string keys in order; an array has none
  lua_pushnil(L);
  size_t total = 0;
  while (lua_next(L, index)) {
    ++total;
    if (lua_type(L, -2) == LUA_TSTRING)
      keys[lua_tostring(L, -2)] = 0;
    else if (!lua_isinteger(L, -2) || lua_tointeger(L, -2) < 1 || lua_tointeger(L, -2) > n) {
      lua_pop(L, 2);
      fail("write_json: ", where, " has a key that is neither a name nor an array index");
    }
    lua_pop(L, 1);
  }
  if (keys.empty() && total == static_cast<size_t>(n)) {
    if (n == 0) {
      out << "[]";
      return;
    }
    out << "[";
    for (lua_Integer k = 1; k <= n; ++k) {
      lua_rawgeti(L, index, k);
      out << (k > 1 ? ", " : "");
      writeJsonValue(L, -1, out, depth + 1, where + "[" + std::to_string(k) + "]");
      lua_pop(L, 1);
    }
    out << "]";
    return;
  }
  if (static_cast<size_t>(keys.size()) != total)
    fail("write_json: ", where, " mixes names and array indices");
  out << "{\n";
  size_t k = 0;
  for (const auto& [key, unused] : keys) {
    (void)unused;
    out << pad;
    writeJsonString(out, key);
    out << ": ";
    lua_getfield(L, index, key.c_str());
    writeJsonValue(L, -1, out, depth + 1, where + "." + key);
    lua_pop(L, 1);
    out << (++k < keys.size() ? ",\n" : "\n");
  }
  out << closePad << "}";
}

// hd.write_json(path, table): a JSON file, written to a temporary name and renamed
int writeJson(lua_State* L) {
  const std::string path = checkString(L, 1, "the path (argument #1)");
  if (parallel::rank() > 0) return 0;  // over several ranks, rank 0 writes the file
  if (!lua_istable(L, 2))
    fail("the value (argument #2) must be a table, got ", luaL_typename(L, 2));
  std::ostringstream text;
  writeJsonValue(L, 2, text, 0, "the table");
  AtomicFile file(path);
  file.stream() << text.str() << "\n";
  file.commit();
  return 0;
}

}  // namespace

void openRunInfo(lua_State* L) {
  static const Function functions[] = {{"run_info", wrap<runInfo>},
                                       {"write_json", wrap<writeJson>},
                                       {"nearest_names", nearestNamesLua},
                                       {nullptr, nullptr}};
  setFunctions(L, functions, "hemodpd.");
}

}  // namespace hemo::lua
