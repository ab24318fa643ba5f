// Lua bindings of units and cell models: hd.Units, hd.rbc_parameters (the red-cell parameter
// model), hd.membrane_terms() (the registry) and hd.no_slip_gamma (the membrane-fluid coupling).
#include "bindings/handles.hpp"
#include "bindings/lua_helpers.hpp"
#include "core/base/units.hpp"
#include "core/cells/cell_models.hpp"
#include "core/cells/fluid_coupling.hpp"
#include "core/cells/rbc_model.hpp"
#include "core/forces/membrane/membrane_registry.hpp"

namespace hemo::lua {

template <>
const char* typeName<Units>() {
  return "hemodpd.Units";
}
// defined in wrap_mesh.cpp
template <>
const char* typeName<mesh::TriangleMesh>();

static double numberField(lua_State* L, int t, const char* key) {
  lua_getfield(L, t, key);
  if (lua_type(L, -1) != LUA_TNUMBER)
    fail("parameters.", key, " must be a number (use hd.rbc_parameters)");
  double v = lua_tonumber(L, -1);
  lua_pop(L, 1);
  return v;
}

// The cell model's parameters from a table of hd.rbc_parameters (read by add_cells in
// wrap_cells.cpp and by hd.pack_cells in wrap_packing.cpp).
cells::RbcParameters parametersTable(lua_State* L, int pt) {
  cells::RbcParameters q{};
  q.kBT = numberField(L, pt, "kBT");
  q.mu0 = numberField(L, pt, "mu0");
  q.x0 = numberField(L, pt, "x0");
  q.n = numberField(L, pt, "n");
  q.kb = numberField(L, pt, "kb");
  q.ka = numberField(L, pt, "ka");
  q.kd = numberField(L, pt, "kd");
  q.kv = numberField(L, pt, "kv");
  q.gammaT = numberField(L, pt, "gamma_T");
  q.gammaC = numberField(L, pt, "gamma_C");
  q.area0 = numberField(L, pt, "area0");
  q.volume0 = numberField(L, pt, "volume0");
  return q;
}

namespace {

// ---------------------------------------------------------------- units

// hd.Units{ length = m, energy = J, time = s } (SI per model unit), or
// hd.Units{ length_um = 7.82, model_length = 7.82, temperature = 310, model_kBT = 0.0945, time = s
// }
int newUnits(lua_State* L) {
  Params p = toParams(L, 1, "Units");
  if (p.has("model_kBT") || p.has("temperature")) {
    double lengthUm = p.number("length_um", 1.0), modelLength = p.number("model_length", 1.0);
    double T = p.number("temperature"), kBT = p.number("model_kBT");
    double time = p.number("time", 1.0);
    p.checkAllUsed();
    push(L, std::make_shared<Units>(Units::fromScales(lengthUm * 1e-6, modelLength, T, kBT, time)));
  } else {
    double length = p.number("length"), energy = p.number("energy"), time = p.number("time", 1.0);
    p.checkAllUsed();
    push(L, std::make_shared<Units>(length, energy, time));
  }
  return 1;
}

int unitsToModel(lua_State* L) {
  auto& u = check<Units>(L, 1);
  lua_pushnumber(L, u->toModel(checkNumber(L, 2, "the value"), checkString(L, 3, "the unit")));
  return 1;
}

int unitsToPhysical(lua_State* L) {
  auto& u = check<Units>(L, 1);
  lua_pushnumber(L, u->toPhysical(checkNumber(L, 2, "the value"), checkString(L, 3, "the unit")));
  return 1;
}

int unitsToString(lua_State* L) {
  auto& u = check<Units>(L, 1);
  lua_pushstring(L, message("Units: 1 model length = ", u->lengthScale(), " m, 1 model energy = ",
                            u->energyScale(), " J, 1 model time = ", u->timeScale(), " s")
                        .c_str());
  return 1;
}

// ---------------------------------------------------------------- red-cell parameters

void setField(lua_State* L, const char* name, double value) {
  lua_pushnumber(L, value);
  lua_setfield(L, -2, name);
}

// hd.rbc_parameters{ units = u, mesh = m, shear_modulus = 6.3e-6, ... } -> table (model units)
int rbcParameters(lua_State* L) {
  auto units = objectField<Units>(L, 1, "units");
  auto m = objectField<mesh::TriangleMesh>(L, 1, "mesh");
  Params p = toParams(L, 1, "rbc_parameters", {"units", "mesh"});
  // the named model's properties, then each one the script gives
  const cells::CellModel& model = cells::cellModel(p.string("model", "rbc"));
  cells::RbcProperties q = model.properties;
  q.temperatureK = p.number("temperature", q.temperatureK);
  q.shearModulus = p.number("shear_modulus", q.shearModulus);
  q.bendingRigidity = p.number("bending_rigidity", q.bendingRigidity);
  q.membraneViscosity = p.number("membrane_viscosity", q.membraneViscosity);
  q.area = p.number("area", q.area);
  q.volume = p.number("volume", q.volume);
  q.ka = p.number("ka", q.ka);
  q.kd = p.number("kd", q.kd);
  q.kv = p.number("kv", q.kv);
  q.x0 = p.number("x0", q.x0);
  q.n = p.number("n", q.n);
  const std::string form = p.string("viscosity_form", "chapter");
  if (form == "central")
    q.viscosityForm = cells::RbcProperties::ViscosityForm::central;
  else if (form != "chapter")
    fail(
        "rbc_parameters: viscosity_form must be 'chapter' (gamma^C = gamma^T / 3) or 'central' "
        "(gamma^T = 0), got '",
        form, "'");
  p.checkAllUsed();
  cells::RbcParameters r = cells::rbcParameters(q, *units, *m);
  lua_createtable(L, 0, 24);
  setField(L, "kBT", r.kBT);
  setField(L, "mu0", r.mu0);
  setField(L, "kc", r.kc);
  setField(L, "kb", r.kb);
  setField(L, "eta_m", r.etaM);
  setField(L, "gamma_T", r.gammaT);
  setField(L, "gamma_C", r.gammaC);
  setField(L, "ka", r.ka);
  setField(L, "kd", r.kd);
  setField(L, "kv", r.kv);
  setField(L, "x0", r.x0);
  setField(L, "n", r.n);
  setField(L, "area0", r.area0);
  setField(L, "volume0", r.volume0);
  setField(L, "l0", r.meanL0);
  setField(L, "lm", r.meanLm);
  setField(L, "p", r.meanP);
  setField(L, "kp", r.meanKp);
  setField(L, "K", r.areaModulus);
  setField(L, "Y", r.youngModulus);
  setField(L, "foppl", r.foppl);
  lua_pushstring(L, cells::describe(r, *units).c_str());
  lua_setfield(L, -2, "description");
  lua_pushstring(L, model.name);
  lua_setfield(L, -2, "model");
  lua_pushstring(L, model.terms);
  lua_setfield(L, -2, "terms");
  lua_pushstring(L, form.c_str());
  lua_setfield(L, -2, "viscosity_form");
  return 1;
}

// hd.cell_models() -> { {name, summary, terms}, ... }
int cellModelList(lua_State* L) {
  using M = cells::CellModel;
  static const std::pair<const char*, const char * M::*> fields[] = {
      {"name", &M::name}, {"summary", &M::summary}, {"terms", &M::terms}};
  pushRecords(L, cells::cellModels(), fields);
  return 1;
}

// hd.membrane_terms() -> { {name = ..., summary = ...}, ... } in the registry's order
int membraneTerms(lua_State* L) {
  using E = forces::MembraneTermEntry;
  static const std::pair<const char*, const char * E::*> fields[] = {{"name", &E::name},
                                                                     {"summary", &E::summary}};
  pushRecords(L, forces::membraneTermRegistry(), fields);
  return 1;
}

// hd.no_slip_gamma{viscosity = eta, density = n, cells = c | vertex_density = n_s, rc = 1, k = 1}
// -> the membrane-fluid gamma of fluid_coupling.hpp
int noSlipGamma(lua_State* L) {
  if (!lua_istable(L, 1)) fail("expected a table of keyword arguments");
  double vertexDensity = 0;
  lua_getfield(L, 1, "cells");
  const bool fromCells = !lua_isnil(L, -1);
  if (fromCells) {
    auto& c = check<CellsRef>(L, lua_gettop(L));
    vertexDensity = c->population->verticesPerCell() / c->population->area0();
  }
  lua_pop(L, 1);
  Params p = toParams(L, 1, "no_slip_gamma", {"cells"});
  const double eta = p.number("viscosity"), n = p.number("density");
  if (p.has("vertex_density")) {
    if (fromCells) fail("give either 'cells' or 'vertex_density', not both");
    vertexDensity = p.number("vertex_density");
  } else if (!fromCells) {
    fail("give the membrane as 'cells' or its vertices per area as 'vertex_density'");
  }
  const double rc = p.number("rc", 1.0), k = p.number("k", 1.0);
  p.checkAllUsed();
  lua_pushnumber(L, cells::noSlipGamma(eta, n, vertexDensity, rc, k));
  return 1;
}

}  // namespace

void openCellModels(lua_State* L) {
  static const Function unitsMethods[] = {
      {"to_model", wrap<unitsToModel>}, {"to_physical", wrap<unitsToPhysical>}, {nullptr, nullptr}};
  defineType<Units>(L, unitsMethods, wrap<unitsToString>, nullptr, "Units:");
  static const Function functions[] = {{"Units", wrap<newUnits>},
                                       {"rbc_parameters", wrap<rbcParameters>},
                                       {"no_slip_gamma", wrap<noSlipGamma>},
                                       {"membrane_terms", wrap<membraneTerms>},
                                       {"cell_models", wrap<cellModelList>},
                                       {nullptr, nullptr}};
  setFunctions(L, functions, "hemodpd.");
}

}  // namespace hemo::lua
