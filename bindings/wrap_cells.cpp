// Lua bindings of cells: sim:add_cells and the Cells object (per-cell queries, vertex selections,
// constant forces on selections). The inner fluid, bounce-back and the sides of the membranes
// are in wrap_cell_sides.cpp, units and cell models in wrap_cell_models.cpp.
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <numeric>

#include "bindings/handles.hpp"
#include "bindings/lua_helpers.hpp"
#include "core/analysis/cell_shape.hpp"
#include "core/cells/cell_assembly.hpp"
#include "core/cells/cell_packing.hpp"  // the packing that add_cells takes
#include "core/cells/membrane_population.hpp"
#include "core/forces/external/constant_force.hpp"
#include "core/forces/membrane/membrane_registry.hpp"
#include "core/system/simulation.hpp"

namespace hemo::lua {

using system::Simulation;

struct ForceRef {
  std::shared_ptr<Simulation> sim;
  forces::ConstantForce* force;  // owned by the simulation
};

template <>
const char* typeName<CellsRef>() { return "hemodpd.Cells"; }
template <>
const char* typeName<ForceRef>() { return "hemodpd.ConstantForce"; }
// defined in wrap_packing.cpp
template <>
const char* typeName<cells::PackingResult>();
// defined in wrap_mesh.cpp
template <>
const char* typeName<mesh::TriangleMesh>();

// defined in wrap_cell_models.cpp, beside hd.rbc_parameters
cells::RbcParameters parametersTable(lua_State* L, int pt);
// defined in wrap_cell_sides.cpp
const Function* cellSideMethods();
void openCellSides(lua_State* L);

CellsRef& cellsSelf(lua_State* L) { return *check<CellsRef>(L, 1); }

int cellArg(lua_State* L, int index, const CellsRef& c) {
  long long i = checkInteger(L, index, "the cell number");
  if (i < 1 || i > c.population->cellCount())
    fail("no cell ", i, " (there are ", c.population->cellCount(), ")");
  return static_cast<int>(i - 1);
}

namespace {

// ---------------------------------------------------------------- cells

// sim:add_cells{ name, mesh, species, centers, rotations (or packing = hd.pack_cells{...}),
//                 parameters, stress_free, theta0, per_edge_angles, forces }
// The exact sweep relaxes each edge's relative velocity exactly, but apart from the drift: where
// the edges' rate times dt is not small it brakes a cell's smooth motions (a turn, a strain) less
// than eq. (3) asks (tests/validation/test_membrane_viscosity_realised.lua). Said on stderr, once
// a process, above 0.35 (where about 2% are missing).
void warnOfSweepShortfall(const Simulation& sim, const cells::CellSetup& setup) {
  static bool warned = false;
  const double mass = sim.species(setup.species).mass;
  const double rate = (setup.parameters.gammaT + setup.parameters.gammaC) * (2 / mass) * sim.dt();
  if (warned || !(rate > 0.35)) return;
  warned = true;
  std::fprintf(
      stderr,
      "hemodpd: warning: add_cells '%s': viscosity_integration = \"exact\" at dt %g, where "
      "the edges' rate (gamma^T + gamma^C) (2/m) dt is %.3g: the sweep then realises less "
      "of eq. (3)'s membrane viscosity than asked (a red cell's rotational friction at "
      "the chapter's eta_m with vertex mass 1: 0.57 of it at dt 0.002, 0.81 at 0.001, "
      "0.93 at 0.0005; docs/cells.md). A smaller dt gives more of it.\n",
      setup.name.c_str(), sim.dt(), rate);
  std::fflush(stderr);
}

int addCells(lua_State* L) {
  auto& sim = check<Simulation>(L, 1);
  if (!lua_istable(L, 2)) fail("expected a table of keyword arguments");
  cells::CellSetup setup;
  setup.mesh = *objectField<mesh::TriangleMesh>(L, 2, "mesh");
  lua_getfield(L, 2, "species");
  if (lua_isnil(L, -1)) fail("missing required key 'species'");
  setup.species = speciesArgument(L, lua_gettop(L), *sim);
  lua_pop(L, 1);
  if (auto packing = objectField<cells::PackingResult>(L, 2, "packing", false)) {
    const bool centers = lua_getfield(L, 2, "centers") != LUA_TNIL;
    const bool rotations = lua_getfield(L, 2, "rotations") != LUA_TNIL;
    lua_pop(L, 2);
    if (centers || rotations) fail("give packing or centers (and rotations), not both");
    if (packing->placed > 0 && packing->positions.size() !=
                                   static_cast<size_t>(packing->placed) * setup.mesh.vertexCount())
      fail("the packing's cells have ", packing->positions.size() / std::max(packing->placed, 1),
           " vertices, the mesh ", setup.mesh.vertexCount(), ": pack and add the same mesh");
    setup.centers = packing->centers;
    setup.positions = packing->positions;
  } else {
    lua_getfield(L, 2, "centers");
    std::vector<double> centers = toPoints(L, lua_gettop(L), "centers");
    lua_pop(L, 1);
    for (size_t c = 0; c < centers.size() / 3; ++c)
      setup.centers.emplace_back(centers[3 * c], centers[3 * c + 1], centers[3 * c + 2]);
  }
  lua_getfield(L, 2, "rotations");
  if (!lua_isnil(L, -1)) {
    int t = lua_gettop(L);
    if (!lua_istable(L, t)) fail("rotations must be a table of {ax, ay, az, angle}");
    if (static_cast<size_t>(luaL_len(L, t)) != setup.centers.size())
      fail("rotations and centers differ in count");
    for (lua_Integer k = 1; k <= luaL_len(L, t); ++k) {
      lua_rawgeti(L, t, k);
      if (!lua_istable(L, -1)) fail("rotations[", k, "] must be {ax, ay, az, angle}");
      double r[4];
      for (int a = 1; a <= 4; ++a) {
        lua_rawgeti(L, -1, a);
        if (lua_type(L, -1) != LUA_TNUMBER) fail("rotations[", k, "] must be {ax, ay, az, angle}");
        r[a - 1] = lua_tonumber(L, -1);
        lua_pop(L, 1);
      }
      lua_pop(L, 1);
      setup.rotations.push_back(cells::rotationAbout(r[0], r[1], r[2], r[3]));
    }
  }
  lua_pop(L, 1);
  lua_getfield(L, 2, "parameters");
  if (!lua_istable(L, -1)) fail("missing required key 'parameters' (a table from hd.rbc_parameters)");
  setup.parameters = parametersTable(L, lua_gettop(L));
  lua_pop(L, 1);
  Params p = toParams(L, 2, "add_cells",
                      {"mesh", "species", "centers", "rotations", "parameters", "packing"});
  setup.name = p.string("name", "cells");
  setup.options.stressFree = p.boolean("stress_free", true);
  setup.options.theta0 = p.number("theta0", 0.0);
  setup.options.perEdgeAngles = p.boolean("per_edge_angles", false);
  const std::string integration = p.string("viscosity_integration", "verlet");
  if (integration != "verlet" && integration != "exact" && integration != "implicit")
    fail(
        "add_cells: viscosity_integration must be \"verlet\" (the force), \"exact\" (the sweep) "
        "or \"implicit\" (each cell's network solved at once), got \"",
        integration, "\"");
  using Integration = forces::MembraneTermOptions::ViscosityIntegration;
  setup.options.viscosityIntegration = integration == "exact"      ? Integration::EdgeSweep
                                       : integration == "implicit" ? Integration::Implicit
                                                                   : Integration::Force;
  setup.terms = forces::parseMembraneTerms(p.string("forces", "springs,bending,area_volume,viscosity"));
  p.checkAllUsed();
  auto population = cells::addCells(*sim, setup);
  if (setup.options.viscosityIntegration == Integration::EdgeSweep &&
      std::find(setup.terms.begin(), setup.terms.end(), "viscosity") != setup.terms.end())
    warnOfSweepShortfall(*sim, setup);
  push(L, std::make_shared<CellsRef>(CellsRef{sim, population}));
  return 1;
}

// (over several ranks from the rank that owns the cell: every rank calls it)
std::vector<mesh::Vec3> cellPositions(const CellsRef& c, int cell) {
  return c.population->gatherWhole(c.sim->box(), c.sim->particles(), c.sim->domain() != nullptr,
                                   {cell})[0];
}

int cellsCount(lua_State* L) {
  lua_pushinteger(L, cellsSelf(L).population->cellCount());
  return 1;
}

int cellsVertexCount(lua_State* L) {
  lua_pushinteger(L, cellsSelf(L).population->verticesPerCell());
  return 1;
}

int cellsCenter(lua_State* L) {
  auto& c = cellsSelf(L);
  auto x = cellPositions(c, cellArg(L, 2, c));
  mesh::Vec3 s = mesh::Vec3::Zero();
  for (const auto& xi : x) s += xi;
  s /= x.size();
  for (int a = 0; a < 3; ++a) lua_pushnumber(L, s[a]);
  return 3;
}

int cellsArea(lua_State* L) {
  auto& c = cellsSelf(L);
  lua_pushnumber(L, c.population->mesh().withVertices(cellPositions(c, cellArg(L, 2, c))).area());
  return 1;
}

int cellsVolume(lua_State* L) {
  auto& c = cellsSelf(L);
  lua_pushnumber(L, c.population->mesh().withVertices(cellPositions(c, cellArg(L, 2, c))).volume());
  return 1;
}

int cellsVertices(lua_State* L) {
  auto& c = cellsSelf(L);
  auto x = cellPositions(c, cellArg(L, 2, c));
  std::vector<double> xyz;
  for (const auto& xi : x) xyz.insert(xyz.end(), {xi.x(), xi.y(), xi.z()});
  pushPoints(L, xyz);
  return 1;
}


std::vector<int> selectionArg(lua_State* L, int index, int nv, const char* what) {
  if (!lua_istable(L, index)) fail(what, " must be a table of vertex numbers (from cells:select)");
  std::vector<int> out;
  for (lua_Integer k = 1; k <= luaL_len(L, index); ++k) {
    lua_rawgeti(L, index, k);
    long long v = checkInteger(L, -1, what);
    lua_pop(L, 1);
    if (v < 1 || v > nv) fail(what, ": vertex ", v, " out of range 1..", nv);
    out.push_back(static_cast<int>(v - 1));
  }
  if (out.empty()) fail(what, " is empty");
  return out;
}

void pushSelection(lua_State* L, const std::vector<int>& s) {
  lua_createtable(L, static_cast<int>(s.size()), 0);
  for (size_t k = 0; k < s.size(); ++k) {
    lua_pushinteger(L, s[k] + 1);
    lua_rawseti(L, -2, static_cast<lua_Integer>(k + 1));
  }
}

// cells:select{ cell = 1, fraction = 0.02, axis = "x", side = "max" } -> vertex numbers
int cellsSelect(lua_State* L) {
  auto& c = cellsSelf(L);
  Params p = toParams(L, 2, "select");
  long long cell = p.integer("cell", 1);
  double fraction = p.number("fraction", 0.02);
  int axis = axisIndex(p.string("axis", "x"));
  std::string side = p.string("side", "max");
  p.checkAllUsed();
  if (cell < 1 || cell > c.population->cellCount()) fail("no cell ", cell);
  if (!(fraction > 0 && fraction <= 1)) fail("fraction must be in (0, 1], got ", fraction);
  if (side != "max" && side != "min") fail("side must be 'max' or 'min', got '", side, "'");
  auto x = cellPositions(c, static_cast<int>(cell - 1));
  std::vector<int> order(x.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return side == "max" ? x[a][axis] > x[b][axis] : x[a][axis] < x[b][axis];
  });
  const size_t count = std::max<size_t>(1, static_cast<size_t>(std::lround(fraction * x.size())));
  order.resize(count);
  std::sort(order.begin(), order.end());
  pushSelection(L, order);
  return 1;
}

// cells:stretch_diameters(cell, plus, minus [, axis]) -> D_A, D_T (section 2.3)
int cellsStretchDiameters(lua_State* L) {
  auto& c = cellsSelf(L);
  int cell = cellArg(L, 2, c);
  const int nv = c.population->verticesPerCell();
  auto plus = selectionArg(L, 3, nv, "plus"), minus = selectionArg(L, 4, nv, "minus");
  int axis = lua_isnoneornil(L, 5) ? 0 : axisIndex(checkString(L, 5, "the axis"));
  auto x = cellPositions(c, cell);
  mesh::Vec3 n = mesh::Vec3::Zero();
  n[axis] = 1;
  lua_pushnumber(L, analysis::axialDiameter(x, plus, minus));
  lua_pushnumber(L, analysis::transverseDiameter(x, n));
  return 2;
}

// cells:shape_deviation(cell) -> rms and largest distance of the vertices from the reference
// shape after the best rigid alignment (a bump shows as a large maximum)
int cellsShapeDeviation(lua_State* L) {
  auto& c = cellsSelf(L);
  auto d = analysis::rigidDeviation(c.population->mesh().vertices(), cellPositions(c, cellArg(L, 2, c)));
  lua_pushnumber(L, d.first);
  lua_pushnumber(L, d.second);
  return 2;
}

// cells:gyration(cell) -> three eigenvalues of eq. (10), ascending;
// cells:gyration(cell, axis) -> the eigenvalue whose eigenvector lies closest to the axis ("x",
// "y" or "z") and |cos| of the angle between them
int cellsGyration(lua_State* L) {
  auto& c = cellsSelf(L);
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(analysis::gyrationTensor(cellPositions(c, cellArg(L, 2, c))));
  if (lua_isnoneornil(L, 3)) {
    for (int k = 0; k < 3; ++k) lua_pushnumber(L, solver.eigenvalues()[k]);
    return 3;
  }
  const int axis = axisIndex(checkString(L, 3, "the axis (argument #2)"));
  int best = 0;
  for (int k = 1; k < 3; ++k)
    if (std::abs(solver.eigenvectors()(axis, k)) > std::abs(solver.eigenvectors()(axis, best))) best = k;
  lua_pushnumber(L, solver.eigenvalues()[best]);
  lua_pushnumber(L, std::abs(solver.eigenvectors()(axis, best)));
  return 2;
}

// cells:apply_force(cell, vertices, {fx, fy, fz}) -> a handle with :set{fx, fy, fz}
int cellsApplyForceImpl(lua_State* L) {
  auto& c = cellsSelf(L);
  int cell = cellArg(L, 2, c);
  auto sel = selectionArg(L, 3, c.population->verticesPerCell(), "vertices");
  auto total = toVector3(L, 4, "the force");
  // on the cell's vertices, wherever a restore puts their ids
  std::vector<uint32_t> offsets(sel.begin(), sel.end());
  std::weak_ptr<const cells::MembranePopulation> population = c.population;
  auto firstId = [population, cell]() -> uint32_t {
    auto p = population.lock();
    if (!p) fail("constant force: its cells no longer exist");
    return p->firstId(cell);
  };
  auto force = std::make_unique<forces::ConstantForce>(firstId, offsets, total);
  forces::ConstantForce* raw = force.get();
  c.sim->addForce(std::move(force));
  push(L, std::make_shared<ForceRef>(ForceRef{c.sim, raw}));
  return 1;
}

int forceSet(lua_State* L) {
  auto& f = check<ForceRef>(L, 1);
  f->force->setTotal(toVector3(L, 2, "the force"));
  f->sim->invalidate();
  return 0;
}

int forceToString(lua_State* L) {
  auto& f = check<ForceRef>(L, 1);
  auto t = f->force->total();
  lua_pushstring(L, message("ConstantForce on ", f->force->size(), " particles: (", t[0], ", ",
                            t[1], ", ", t[2], ")")
                        .c_str());
  return 1;
}

int cellsToString(lua_State* L) {
  auto& c = cellsSelf(L);
  lua_pushstring(L, message("Cells '", c.population->name(), "': ", c.population->cellCount(), " of ",
                            c.population->verticesPerCell(), " vertices").c_str());
  return 1;
}

}  // namespace

void openCells(lua_State* L) {
  static const Function cellsMethods[] = {{"count", wrap<cellsCount>},
                                          {"vertex_count", wrap<cellsVertexCount>},
                                          {"center", wrap<cellsCenter>},
                                          {"area", wrap<cellsArea>},
                                          {"volume", wrap<cellsVolume>},
                                          {"vertices", wrap<cellsVertices>},
                                          {"select", wrap<cellsSelect>},
                                          {"stretch_diameters", wrap<cellsStretchDiameters>},
                                          {"gyration", wrap<cellsGyration>},
                                          {"shape_deviation", wrap<cellsShapeDeviation>},
                                          {"apply_force", wrap<cellsApplyForceImpl>},
                                          {nullptr, nullptr}};
  // with the methods of the membranes' sides (wrap_cell_sides.cpp)
  static std::vector<Function> methods;
  methods.clear();
  for (const Function* f = cellsMethods; f->name; ++f) methods.push_back(*f);
  for (const Function* f = cellSideMethods(); f->name; ++f) methods.push_back(*f);
  methods.push_back({nullptr, nullptr});
  defineType<CellsRef>(L, methods.data(), wrap<cellsToString>, nullptr, "Cells:");
  static const Function forceMethods[] = {{"set", wrap<forceSet>}, {nullptr, nullptr}};
  defineType<ForceRef>(L, forceMethods, wrap<forceToString>, nullptr, "ConstantForce:");
  openCellSides(L);
}

// sim:add_cells lives with the other simulation methods' table
lua_CFunction addCellsFunction() { return wrap<addCells>; }

}  // namespace hemo::lua
