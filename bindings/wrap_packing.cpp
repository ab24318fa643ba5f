// Lua bindings of dense packings: hd.pack_cells{...} (core/cells/cell_packing.hpp) and the
// CellPacking it returns, which sim:add_cells{packing = ...} (wrap_cells.cpp) takes.
#include <cstdio>

#include "bindings/lua_helpers.hpp"
#include "core/cells/cell_packing.hpp"

namespace hemo::lua {

template <>
const char* typeName<cells::PackingResult>() {
  return "hemodpd.CellPacking";
}
// defined in wrap_mesh.cpp
template <>
const char* typeName<mesh::TriangleMesh>();
// defined in wrap_walls.cpp
walls::ShapePtr shapeField(lua_State* L, int table, const char* key);
// defined in wrap_cell_models.cpp
cells::RbcParameters parametersTable(lua_State* L, int pt);

namespace {

// hd.pack_cells{ mesh, parameters, box, periodic, shape, hematocrit | count, gap, wall_gap,
//                start_scale, scale_step, stage_iterations, final_iterations, seed, threads }
int packCellsLua(lua_State* L) {
  if (!lua_istable(L, 1)) fail("expected a table of keyword arguments");
  cells::PackingSetup setup;
  setup.mesh = *objectField<mesh::TriangleMesh>(L, 1, "mesh");
  lua_getfield(L, 1, "parameters");
  if (!lua_istable(L, -1))
    fail("missing required key 'parameters' (a table from hd.rbc_parameters)");
  setup.parameters = parametersTable(L, lua_gettop(L));
  lua_pop(L, 1);
  setup.shape = shapeField(L, 1, "shape");
  Params p = toParams(L, 1, "pack_cells", {"mesh", "parameters", "shape"});
  const auto box = p.numbers("box", 3);
  for (int a = 0; a < 3; ++a) setup.box[a] = box[a];
  const auto periodic = p.booleans("periodic", 3, {true, true, true});
  for (int a = 0; a < 3; ++a) setup.periodic[a] = periodic[a];
  setup.hematocrit = p.number("hematocrit", 0.0);
  const long long count = p.integer("count", 0);
  if (count < 0) fail("count must be >= 0, got ", count);
  setup.count = static_cast<int>(count);
  setup.gap = p.number("gap", setup.gap);
  setup.wallGap = p.number("wall_gap", setup.wallGap);
  setup.startScale = p.number("start_scale", setup.startScale);
  setup.scaleStep = p.number("scale_step", setup.scaleStep);
  setup.stageIterations = static_cast<int>(p.integer("stage_iterations", setup.stageIterations));
  setup.finalIterations = static_cast<int>(p.integer("final_iterations", setup.finalIterations));
  const long long seed = p.integer("seed", 1);
  if (seed < 0) fail("seed must be >= 0, got ", seed);
  setup.seed = static_cast<uint64_t>(seed);
  setup.threads = static_cast<int>(p.integer("threads", 1));
  if (p.boolean("verbose", false))
    setup.progress = [](double scale, long iterations, double worst) {
      std::printf("pack_cells: size %.3f, %ld relaxation steps, worst gap violation %.4f\n", scale,
                  iterations, worst);
      std::fflush(stdout);
    };
  p.checkAllUsed();
  push(L, std::make_shared<cells::PackingResult>(cells::packCells(setup)));
  return 1;
}

int packingProperty(lua_State* L) {
  auto* block = static_cast<std::shared_ptr<cells::PackingResult>*>(
      luaL_testudata(L, 1, typeName<cells::PackingResult>()));
  const char* key = lua_tostring(L, 2);
  if (!block || !*block || !key) return 0;
  const cells::PackingResult& r = **block;
  const std::string k = key;
  if (k == "requested")
    lua_pushinteger(L, r.requested);
  else if (k == "placed")
    lua_pushinteger(L, r.placed);
  else if (k == "hematocrit")
    lua_pushnumber(L, r.hematocrit);
  else if (k == "target_hematocrit")
    lua_pushnumber(L, r.targetHematocrit);
  else if (k == "measured_hematocrit")
    lua_pushnumber(L, r.measuredHematocrit);
  else if (k == "fluid_volume")
    lua_pushnumber(L, r.fluidVolume);
  else if (k == "cell_volume")
    lua_pushnumber(L, r.cellVolume);
  else if (k == "scale")
    lua_pushnumber(L, r.scale);
  else if (k == "min_gap")
    lua_pushnumber(L, r.minGap);
  else if (k == "min_wall_distance")
    lua_pushnumber(L, r.minWallDistance);
  else if (k == "iterations")
    lua_pushinteger(L, r.iterations);
  else if (k == "vertices_inside_others")
    lua_pushinteger(L, r.verticesInsideOthers);
  else if (k == "complete")
    lua_pushboolean(L, r.complete);
  else if (k == "message")
    lua_pushstring(L, r.message.c_str());
  else
    return 0;
  return 1;
}

// packing:centers() -> {{x, y, z}, ...}, each cell's centroid
int packingCenters(lua_State* L) {
  auto& r = check<cells::PackingResult>(L, 1);
  std::vector<double> xyz;
  for (const auto& c : r->centers) xyz.insert(xyz.end(), {c.x(), c.y(), c.z()});
  pushPoints(L, xyz);
  return 1;
}

// packing:vertices(cell) -> {{x, y, z}, ...}, a cell's vertices as packed (wrapped into the box)
int packingVertices(lua_State* L) {
  auto& r = check<cells::PackingResult>(L, 1);
  const long long cell = checkInteger(L, 2, "the cell number");
  if (cell < 1 || cell > r->placed) fail("no cell ", cell, " (", r->placed, " placed)");
  const size_t nv = r->positions.size() / r->placed;
  std::vector<double> xyz;
  for (size_t k = (cell - 1) * nv; k < static_cast<size_t>(cell) * nv; ++k)
    xyz.insert(xyz.end(), {r->positions[k].x(), r->positions[k].y(), r->positions[k].z()});
  pushPoints(L, xyz);
  return 1;
}

int packingToString(lua_State* L) {
  auto& r = check<cells::PackingResult>(L, 1);
  std::string text = message("CellPacking: ", r->placed, " of ", r->requested,
                             " cells, hematocrit ", r->hematocrit, " (asked ", r->targetHematocrit,
                             "), smallest gap ", r->minGap, ", wall distance ", r->minWallDistance,
                             r->complete ? "" : ", incomplete: " + r->message);
  lua_pushstring(L, text.c_str());
  return 1;
}
}  // namespace

void openPacking(lua_State* L) {
  static const Function packingMethods[] = {
      {"centers", wrap<packingCenters>}, {"vertices", wrap<packingVertices>}, {nullptr, nullptr}};
  defineType<cells::PackingResult>(L, packingMethods, wrap<packingToString>, packingProperty,
                                   "CellPacking:");
  static const Function functions[] = {{"pack_cells", wrap<packCellsLua>}, {nullptr, nullptr}};
  setFunctions(L, functions, "hemodpd.");
}

}  // namespace hemo::lua
