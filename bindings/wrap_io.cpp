// Lua bindings of output: hd.write_csv, hd.versions, hd.VtuWriter, hd.Trajectory,
// hd.read_trajectory.
#include <chrono>

#include "bindings/handles.hpp"
#include "bindings/lua_helpers.hpp"
#include "core/io/csv.hpp"
#include "core/io/trajectory.hpp"
#include "core/io/vtu_writer.hpp"
#include "core/parallel/communicator.hpp"

namespace hemo::lua {

// A VTU series and the simulation it writes.
struct VtuRef {
  std::shared_ptr<system::Simulation> sim;
  std::shared_ptr<io::VtuSeries> series;
  int component = 0;  // the periodic writing (every = n), 0 if none
};
template <>
const char* typeName<VtuRef>() { return "hemodpd.VtuWriter"; }

// An HDF5 trajectory writer and the simulation it writes.
struct TrajectoryRef {
  std::shared_ptr<system::Simulation> sim;
  std::shared_ptr<io::TrajectoryWriter> writer;
  int component = 0;  // the periodic writing (every = n), 0 if none
};
template <>
const char* typeName<TrajectoryRef>() { return "hemodpd.Trajectory"; }
template <>
const char* typeName<io::TrajectoryFile>() { return "hemodpd.TrajectoryFile"; }

namespace {

// hd.write_csv(path, {"col1", "col2"}, {{1, 2}, {3, 4}} [, {"comment line", ...}])
int writeCsv(lua_State* L) {
  std::string path = checkString(L, 1, "the path (argument #1)");
  if (parallel::rank() > 0) return 0;  // over several ranks, rank 0 writes the file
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
  std::vector<std::string> comments;
  if (lua_type(L, 4) == LUA_TSTRING) {
    comments.push_back(lua_tostring(L, 4));
  } else if (lua_istable(L, 4)) {
    for (lua_Integer c = 1; c <= luaL_len(L, 4); ++c) {
      lua_rawgeti(L, 4, c);
      if (lua_type(L, -1) != LUA_TSTRING) fail("comments[", c, "] must be a string");
      comments.push_back(lua_tostring(L, -1));
      lua_pop(L, 1);
    }
  } else if (!lua_isnoneornil(L, 4)) {
    fail("the comments (argument #4) must be a string or a table of lines, got a ",
         luaL_typename(L, 4));
  }
  io::writeCsv(path, header, rows, comments);
  return 0;
}

// The cells of keyword 'cells' (nil where absent), checked to belong to `sim`.
std::shared_ptr<const cells::MembranePopulation> cellsField(lua_State* L, int table,
                                                            const std::shared_ptr<system::Simulation>& sim) {
  std::shared_ptr<const cells::MembranePopulation> membranes;
  lua_getfield(L, table, "cells");
  if (!lua_isnil(L, -1)) {
    auto& c = check<CellsRef>(L, lua_gettop(L));
    if (c->sim != sim) fail("the cells belong to another simulation");
    membranes = c->population;
  }
  lua_pop(L, 1);
  return membranes;
}

// hd.VtuWriter{ sim = sim, folder = "out/vtu", name = "fluid", species = {water} | cells = c,
//               every = n, earlier_times = {t1, t2, ...} }
int newVtuWriter(lua_State* L) {
  if (!lua_istable(L, 1)) fail("expected a table of keyword arguments");
  auto sim = objectField<system::Simulation>(L, 1, "sim");
  auto membranes = cellsField(L, 1, sim);
  std::vector<int> species = speciesListField(L, 1, "species", *sim);
  if (membranes && !species.empty()) fail("give either 'species' or 'cells', not both");
  Params p = toParams(L, 1, "VtuWriter", {"sim", "cells", "species", "earlier_times"});
  lua_getfield(L, 1, "earlier_times");
  const bool continues = !lua_isnil(L, -1);
  lua_pop(L, 1);
  const std::vector<double> earlier =
      continues ? requiredNumberList(L, 1, "earlier_times",
                                     "the times of the frames written before a restart")
                : std::vector<double>{};
  std::string folder = p.string("folder", "out/vtu");
  std::string name = p.string("name", membranes ? "cells" : "particles");
  long long every = p.integer("every", 0);
  p.checkAllUsed();
  if (every < 0) fail("every must not be negative, got ", every);
  auto series = std::make_shared<io::VtuSeries>(folder, name, species, membranes);
  series->continueAfter(earlier);
  int component = 0;
  if (every > 0)
    component = sim->addHook(system::Stage::EndOfStep, every,
                             [series](system::Simulation& s) { series->write(s); },
                             system::order::kWriters, "vtu " + name);
  push(L, std::make_shared<VtuRef>(VtuRef{sim, series, component}));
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

int vtuTimes(lua_State* L) {
  pushNumbers(L, check<VtuRef>(L, 1)->series->times());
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

// hd.Trajectory{ sim = sim, path = "out/trajectory.h5", species = {...} | cells = c,
//                fields = {"velocity", ...}, every = n }
int newTrajectory(lua_State* L) {
  if (!lua_istable(L, 1)) fail("expected a table of keyword arguments");
  auto sim = objectField<system::Simulation>(L, 1, "sim");
  auto membranes = cellsField(L, 1, sim);
  std::vector<int> species = speciesListField(L, 1, "species", *sim);
  if (membranes && !species.empty()) fail("give either 'species' or 'cells', not both");
  std::vector<std::string> fields;
  lua_getfield(L, 1, "fields");
  if (!lua_isnil(L, -1)) {
    if (!lua_istable(L, -1)) fail("fields must be a table of field names, got a ", luaL_typename(L, -1));
    for (lua_Integer k = 1; k <= luaL_len(L, -1); ++k) {
      lua_rawgeti(L, -1, k);
      if (lua_type(L, -1) != LUA_TSTRING) fail("fields[", k, "] must be a string");
      fields.push_back(lua_tostring(L, -1));
      lua_pop(L, 1);
    }
  } else {
    fields = {"velocity", "species", "id"};
  }
  lua_pop(L, 1);
  Params p = toParams(L, 1, "Trajectory", {"sim", "cells", "species", "fields"});
  std::string path = p.string("path", "out/trajectory.h5");
  long long every = p.integer("every", 0);
  p.checkAllUsed();
  if (every < 0) fail("every must not be negative, got ", every);
  auto writer = std::make_shared<io::TrajectoryWriter>(path, *sim, fields, species, membranes);
  int component = 0;
  if (every > 0)
    component = sim->addHook(system::Stage::EndOfStep, every,
                             [writer](system::Simulation& s) { writer->write(s); },
                             system::order::kWriters, "trajectory " + path);
  push(L, std::make_shared<TrajectoryRef>(TrajectoryRef{sim, writer, component}));
  return 1;
}

int trajectoryWrite(lua_State* L) {
  auto& t = check<TrajectoryRef>(L, 1);
  t->sim->prepare();
  t->writer->write(*t->sim);
  return 0;
}

int trajectoryFrames(lua_State* L) {
  lua_pushinteger(L, check<TrajectoryRef>(L, 1)->writer->frames());
  return 1;
}

int trajectoryPath(lua_State* L) {
  lua_pushstring(L, check<TrajectoryRef>(L, 1)->writer->path().c_str());
  return 1;
}

int trajectoryXdmf(lua_State* L) {
  lua_pushstring(L, check<TrajectoryRef>(L, 1)->writer->xdmfPath().c_str());
  return 1;
}

int trajectoryToString(lua_State* L) {
  auto& t = check<TrajectoryRef>(L, 1);
  lua_pushstring(L, message("Trajectory ", t->writer->path(), " (", t->writer->frames(), " frames)").c_str());
  return 1;
}

void pushStrings(lua_State* L, const std::vector<std::string>& items) {
  lua_createtable(L, static_cast<int>(items.size()), 0);
  for (size_t k = 0; k < items.size(); ++k) {
    lua_pushstring(L, items[k].c_str());
    lua_rawseti(L, -2, static_cast<lua_Integer>(k + 1));
  }
}

// hd.read_trajectory(path): the file, for reading frames back.
int readTrajectory(lua_State* L) {
  push(L, std::make_shared<io::TrajectoryFile>(checkString(L, 1, "the path (argument #1)")));
  return 1;
}

// Frames are numbered from 1 in Lua.
int fileFrame(lua_State* L, const io::TrajectoryFile& file) {
  long long k = checkInteger(L, 2, "the frame number (argument #1)");
  if (k < 1 || k > file.frames())
    fail("frame ", k, " does not exist: the trajectory has ", file.frames(), " frames, numbered from 1");
  return static_cast<int>(k - 1);
}

int fileFrames(lua_State* L) {
  lua_pushinteger(L, check<io::TrajectoryFile>(L, 1)->frames());
  return 1;
}

int fileFields(lua_State* L) {
  pushStrings(L, check<io::TrajectoryFile>(L, 1)->fields());
  return 1;
}

int fileSpecies(lua_State* L) {
  pushStrings(L, check<io::TrajectoryFile>(L, 1)->speciesNames());
  return 1;
}

int fileContent(lua_State* L) {
  lua_pushstring(L, check<io::TrajectoryFile>(L, 1)->content().c_str());
  return 1;
}

// file:frame(k) -> {step =, time =, count =, position = {{x, y, z}, ...}, velocity = ..., id = {...}}
int fileReadFrame(lua_State* L) {
  auto& file = *check<io::TrajectoryFile>(L, 1);
  const int k = fileFrame(L, file);
  lua_newtable(L);
  lua_pushinteger(L, file.step(k));
  lua_setfield(L, -2, "step");
  lua_pushnumber(L, file.time(k));
  lua_setfield(L, -2, "time");
  lua_pushinteger(L, file.count(k));
  lua_setfield(L, -2, "count");
  for (const auto& f : file.fields()) {
    std::vector<double> values = file.read(k, f);
    if (values.size() == 3 * size_t(file.count(k)) && f != "species" && f != "id" && f != "cell_id") {
      pushPoints(L, values);
    } else {
      lua_createtable(L, static_cast<int>(values.size()), 0);
      for (size_t i = 0; i < values.size(); ++i) {
        lua_pushinteger(L, static_cast<lua_Integer>(values[i]));
        lua_rawseti(L, -2, static_cast<lua_Integer>(i + 1));
      }
    }
    lua_setfield(L, -2, f.c_str());
  }
  return 1;
}

int fileToString(lua_State* L) {
  auto& file = *check<io::TrajectoryFile>(L, 1);
  lua_pushstring(L, message("TrajectoryFile (", file.content(), ", ", file.frames(), " frames)").c_str());
  return 1;
}

// hd.wall_clock() -> seconds of a steady clock (for timing runs: os.clock counts the CPU time
// of every thread)
int wallClock(lua_State* L) {
  const auto now = std::chrono::steady_clock::now().time_since_epoch();
  lua_pushnumber(L, std::chrono::duration<double>(now).count());
  return 1;
}

int versions(lua_State* L) {
  lua_pushstring(L, (io::libraryVersions() + "\n" + LUA_RELEASE).c_str());
  return 1;
}

}  // namespace

void openIo(lua_State* L) {
  static const Function vtuMethods[] = {{"write", wrap<vtuWrite>},
                                        {"frames", wrap<vtuFrames>},
                                        {"times", wrap<vtuTimes>},
                                        {"pvd", wrap<vtuPvd>},
                                        {"remove", wrap<removeAttachment<VtuRef>>},
                                        {nullptr, nullptr}};
  defineType<VtuRef>(L, vtuMethods, wrap<vtuToString>, nullptr, "VtuWriter:");
  static const Function trajectoryMethods[] = {{"write", wrap<trajectoryWrite>},
                                               {"frames", wrap<trajectoryFrames>},
                                               {"path", wrap<trajectoryPath>},
                                               {"xdmf", wrap<trajectoryXdmf>},
                                               {"remove", wrap<removeAttachment<TrajectoryRef>>},
                                               {nullptr, nullptr}};
  defineType<TrajectoryRef>(L, trajectoryMethods, wrap<trajectoryToString>, nullptr, "Trajectory:");
  static const Function fileMethods[] = {{"frames", wrap<fileFrames>},   {"frame", wrap<fileReadFrame>},
                                         {"fields", wrap<fileFields>},   {"species", wrap<fileSpecies>},
                                         {"content", wrap<fileContent>}, {nullptr, nullptr}};
  defineType<io::TrajectoryFile>(L, fileMethods, wrap<fileToString>, nullptr, "TrajectoryFile:");
  static const Function functions[] = {{"write_csv", wrap<writeCsv>},
                                       {"versions", wrap<versions>},
                                       {"wall_clock", wrap<wallClock>},
                                       {"VtuWriter", wrap<newVtuWriter>},
                                       {"Trajectory", wrap<newTrajectory>},
                                       {"read_trajectory", wrap<readTrajectory>},
                                       {nullptr, nullptr}};
  setFunctions(L, functions, "hemodpd.");
}

}  // namespace hemo::lua
