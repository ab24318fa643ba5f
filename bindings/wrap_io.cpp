// Lua bindings of output helpers: hd.write_csv, hd.versions.
#include "bindings/lua_helpers.hpp"
#include "core/io/csv.hpp"

namespace hemo::lua {

namespace {

// hd.write_csv(path, {"col1", "col2"}, {{1, 2}, {3, 4}})
int writeCsv(lua_State* L) {
  std::string path = checkString(L, 1, "the path (argument #1)");
  if (!lua_istable(L, 2)) fail("the header (argument #2) must be a table of column names");
  if (!lua_istable(L, 3)) fail("the rows (argument #3) must be a table of rows");
  std::vector<std::string> header;
  for (lua_Integer c = 1; c <= luaL_len(L, 2); ++c) {
    lua_rawgeti(L, 2, c);
    if (lua_type(L, -1) != LUA_TSTRING) fail("header[", c, "] must be a string");
    header.push_back(lua_tostring(L, -1));
    lua_pop(L, 1);
  }
  std::vector<std::vector<io::CsvCell>> rows;
  for (lua_Integer r = 1; r <= luaL_len(L, 3); ++r) {
    lua_rawgeti(L, 3, r);
    if (!lua_istable(L, -1)) fail("rows[", r, "] must be a table");
    std::vector<io::CsvCell> row;
    for (lua_Integer c = 1; c <= luaL_len(L, -1); ++c) {
      lua_rawgeti(L, -1, c);
      if (lua_type(L, -1) == LUA_TNUMBER) row.emplace_back(lua_tonumber(L, -1));
      else if (lua_type(L, -1) == LUA_TSTRING) row.emplace_back(std::string(lua_tostring(L, -1)));
      else fail("rows[", r, "][", c, "] must be a number or a string");
      lua_pop(L, 1);
    }
    lua_pop(L, 1);
    rows.push_back(std::move(row));
  }
  io::writeCsv(path, header, rows);
  return 0;
}

int versions(lua_State* L) {
  lua_pushstring(L, (io::libraryVersions() + "\n" + LUA_RELEASE).c_str());
  return 1;
}

}  // namespace

void openIo(lua_State* L) {
  static const Function functions[] = {
      {"write_csv", wrap<writeCsv>}, {"versions", wrap<versions>}, {nullptr, nullptr}};
  setFunctions(L, functions, "hemodpd.");
}

}  // namespace hemo::lua
