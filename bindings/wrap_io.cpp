// Lua bindings of output: hd.write_csv, hd.versions, hd.VtuWriter.
#include "bindings/handles.hpp"
#include "bindings/lua_helpers.hpp"
#include "core/io/csv.hpp"
#include "core/io/vtu_writer.hpp"

namespace hemo::lua {

// A VTU series and the simulation it writes.
struct VtuRef {
  std::shared_ptr<system::Simulation> sim;
  std::shared_ptr<io::VtuSeries> series;
};
template <>
const char* typeName<VtuRef>() { return "hemodpd.VtuWriter"; }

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

// hd.VtuWriter{ sim = sim, folder = "out/vtu", name = "fluid", species = {water} | cells = c,
//               every = n }
int newVtuWriter(lua_State* L) {
  if (!lua_istable(L, 1)) fail("expected a table of keyword arguments");
  lua_getfield(L, 1, "sim");
  auto sim = check<system::Simulation>(L, lua_gettop(L));
  lua_pop(L, 1);
  std::shared_ptr<const cells::MembranePopulation> membranes;
  lua_getfield(L, 1, "cells");
  if (!lua_isnil(L, -1)) {
    auto& c = check<CellsRef>(L, lua_gettop(L));
    if (c->sim != sim) fail("the cells belong to another simulation");
    membranes = c->population;
  }
  lua_pop(L, 1);
  std::vector<int> species = speciesListField(L, 1, "species", *sim);
  if (membranes && !species.empty()) fail("give either 'species' or 'cells', not both");
  Params p = toParams(L, 1, "VtuWriter", {"sim", "cells", "species"});
  std::string folder = p.string("folder", "out/vtu");
  std::string name = p.string("name", membranes ? "cells" : "particles");
  long long every = p.integer("every", 0);
  p.checkAllUsed();
  if (every < 0) fail("every must not be negative, got ", every);
  auto series = std::make_shared<io::VtuSeries>(folder, name, species, membranes);
  if (every > 0) {
    sim->addHook(system::Stage::EndOfStep, every, [series](system::Simulation& s) { series->write(s); });
  }
  push(L, std::make_shared<VtuRef>(VtuRef{sim, series}));
  return 1;
}

int vtuWrite(lua_State* L) {
  auto& w = check<VtuRef>(L, 1);
  w->sim->prepare();
  lua_pushstring(L, w->series->write(*w->sim).c_str());
  return 1;
}

int vtuFrames(lua_State* L) {
  lua_pushinteger(L, check<VtuRef>(L, 1)->series->frames());
  return 1;
}

int vtuPvd(lua_State* L) {
  lua_pushstring(L, check<VtuRef>(L, 1)->series->pvdPath().c_str());
  return 1;
}

int vtuToString(lua_State* L) {
  auto& w = check<VtuRef>(L, 1);
  lua_pushstring(L, message("VtuWriter ", w->series->pvdPath(), " (", w->series->frames(), " frames)").c_str());
  return 1;
}

int versions(lua_State* L) {
  lua_pushstring(L, (io::libraryVersions() + "\n" + LUA_RELEASE).c_str());
  return 1;
}

}  // namespace

void openIo(lua_State* L) {
  static const Function vtuMethods[] = {
      {"write", wrap<vtuWrite>}, {"frames", wrap<vtuFrames>}, {"pvd", wrap<vtuPvd>}, {nullptr, nullptr}};
  defineType<VtuRef>(L, vtuMethods, wrap<vtuToString>, nullptr, "VtuWriter:");
  static const Function functions[] = {{"write_csv", wrap<writeCsv>},
                                       {"versions", wrap<versions>},
                                       {"VtuWriter", wrap<newVtuWriter>},
                                       {nullptr, nullptr}};
  setFunctions(L, functions, "hemodpd.");
}

}  // namespace hemo::lua
