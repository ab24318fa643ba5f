// Lua bindings of analysis on a running simulation: sim:rdf, sim:track_msd, sim:neighbor_stats;
// and of recorded data: hd.adhesion_state (the motion states of eq. 14-15).
#include "bindings/handles.hpp"
#include "bindings/lua_helpers.hpp"
#include "core/analysis/adhesion_state.hpp"
#include "core/analysis/msd.hpp"
#include "core/analysis/rdf.hpp"
#include "core/analysis/sinusoid_fit.hpp"
#include "core/system/simulation.hpp"

namespace hemo::lua {

using system::Simulation;

struct MsdRef {
  std::shared_ptr<Simulation> sim;
  analysis::MsdTracker tracker;
};
template <>
const char* typeName<MsdRef>() {
  return "hemodpd.Msd";
}

namespace {

Simulation& self(lua_State* L) {
  return *check<Simulation>(L, 1);
}

int rdf(lua_State* L) {
  Simulation& sim = self(L);
  int a = -1, b = -1;
  if (lua_istable(L, 2)) {
    lua_getfield(L, 2, "a");
    if (!lua_isnil(L, -1)) a = speciesArgument(L, lua_gettop(L), sim);
    lua_pop(L, 1);
    lua_getfield(L, 2, "b");
    if (!lua_isnil(L, -1))
      b = speciesArgument(L, lua_gettop(L), sim);
    else
      b = a;
    lua_pop(L, 1);
  }
  Params p = toParams(L, 2, "rdf", {"a", "b"});
  double rMax = p.number("rmax");
  long long bins = p.integer("bins", 100);
  p.checkAllUsed();
  if (bins < 1 || bins > 100000) fail("bins must be between 1 and 100000, got ", bins);
  analysis::Rdf g = analysis::radialDistribution(sim, a, b, rMax, static_cast<int>(bins));
  lua_createtable(L, 0, 2);
  for (auto [name, values] : {std::pair{"r", &g.r}, std::pair{"g", &g.g}}) {
    lua_createtable(L, static_cast<int>(values->size()), 0);
    for (size_t k = 0; k < values->size(); ++k) {
      lua_pushnumber(L, (*values)[k]);
      lua_rawseti(L, -2, static_cast<lua_Integer>(k + 1));
    }
    lua_setfield(L, -2, name);
  }
  return 1;
}

int trackMsd(lua_State* L) {
  auto& sim = check<Simulation>(L, 1);
  int s = speciesArgumentOrAll(L, 2, *sim);
  push(L, std::make_shared<MsdRef>(MsdRef{sim, analysis::MsdTracker(*sim, s)}));
  return 1;
}

int msdValue(lua_State* L) {
  auto& m = check<MsdRef>(L, 1);
  lua_pushnumber(L, m->tracker.value(*m->sim));
  return 1;
}

int msdReset(lua_State* L) {
  auto& m = check<MsdRef>(L, 1);
  m->tracker.reset(*m->sim);
  return 0;
}

int msdElapsed(lua_State* L) {
  auto& m = check<MsdRef>(L, 1);
  lua_pushnumber(L, m->sim->time() - m->tracker.referenceTime());
  return 1;
}

int msdToString(lua_State* L) {
  auto& m = check<MsdRef>(L, 1);
  lua_pushfstring(L, "Msd (since t = %f)", m->tracker.referenceTime());
  return 1;
}

int neighborStats(lua_State* L) {
  Simulation& sim = self(L);
  sim.prepare();
  const auto& nl = sim.neighborList();
  lua_createtable(L, 0, 5);
  lua_pushinteger(L, static_cast<lua_Integer>(nl.pairCount()));
  lua_setfield(L, -2, "pairs");
  lua_pushinteger(L, nl.buildCount());
  lua_setfield(L, -2, "builds");
  lua_pushinteger(L, static_cast<lua_Integer>(nl.slabs().size()));
  lua_setfield(L, -2, "slabs");
  lua_pushnumber(L, nl.skin());
  lua_setfield(L, -2, "skin");
  lua_createtable(L, 3, 0);
  for (int a = 0; a < 3; ++a) {
    lua_pushinteger(L, nl.cellsPerAxis()[a]);
    lua_rawseti(L, -2, a + 1);
  }
  lua_setfield(L, -2, "cells");
  return 1;
}

// hd.adhesion_state{ x = {...}, dt = 0.01, V_m = 1500, arrest = 0.01, firm_pause = 0.5,
//                    rolling_pause = 0.1, free = 0.8 } -> {state, pause_time, mean_velocity, ...}
int adhesionState(lua_State* L) {
  Params p = toParams(L, 1, "adhesion_state", {"x"});
  const std::vector<double> x =
      requiredNumberList(L, 1, "x", "the centre-of-mass positions along the flow");
  analysis::AdhesionThresholds t;
  const double dt = p.number("dt"), vm = p.number("V_m");
  t.arrest = p.number("arrest", t.arrest);
  t.firmPause = p.number("firm_pause", t.firmPause);
  t.rollingPause = p.number("rolling_pause", t.rollingPause);
  t.free = p.number("free", t.free);
  p.checkAllUsed();
  const analysis::AdhesionState s = analysis::classifyAdhesion(x, dt, vm, t);
  lua_createtable(L, 0, 5);
  lua_pushstring(L, s.state.c_str());
  lua_setfield(L, -2, "state");
  lua_pushnumber(L, s.pauseTime);
  lua_setfield(L, -2, "pause_time");
  lua_pushnumber(L, s.meanVelocity);
  lua_setfield(L, -2, "mean_velocity");
  lua_pushinteger(L, s.pauses);
  lua_setfield(L, -2, "pauses");
  lua_pushnumber(L, s.arrestFraction);
  lua_setfield(L, -2, "arrest_fraction");
  return 1;
}

// hd.fit_sinusoid{ t = {...}, y = {...}, omega = w, drift = true }
//   -> {amplitude, phase, offset, slope, amplitude_error, phase_error, residual_rms}
int fitSinusoid(lua_State* L) {
  Params p = toParams(L, 1, "fit_sinusoid", {"t", "y"});
  const std::vector<double> t = requiredNumberList(L, 1, "t", "the sample times"),
                            y = requiredNumberList(L, 1, "y", "the samples");
  const double omega = p.number("omega");
  const bool drift = p.boolean("drift", true);
  p.checkAllUsed();
  const analysis::SinusoidFit f = analysis::fitSinusoid(t, y, omega, drift);
  lua_createtable(L, 0, 7);
  const std::pair<const char*, double> fields[] = {{"amplitude", f.amplitude},
                                                   {"phase", f.phase},
                                                   {"offset", f.offset},
                                                   {"slope", f.slope},
                                                   {"amplitude_error", f.amplitudeError},
                                                   {"phase_error", f.phaseError},
                                                   {"residual_rms", f.residualRms}};
  for (const auto& [key, value] : fields) {
    lua_pushnumber(L, value);
    lua_setfield(L, -2, key);
  }
  return 1;
}

}  // namespace

const Function* analysisMethods() {
  static const Function methods[] = {{"rdf", wrap<rdf>},
                                     {"track_msd", wrap<trackMsd>},
                                     {"neighbor_stats", wrap<neighborStats>},
                                     {nullptr, nullptr}};
  return methods;
}

void openAnalysis(lua_State* L) {
  static const Function msdMethods[] = {{"value", wrap<msdValue>},
                                        {"reset", wrap<msdReset>},
                                        {"elapsed", wrap<msdElapsed>},
                                        {nullptr, nullptr}};
  defineType<MsdRef>(L, msdMethods, wrap<msdToString>, nullptr, "Msd:");
  static const Function functions[] = {{"adhesion_state", wrap<adhesionState>},
                                       {"fit_sinusoid", wrap<fitSinusoid>},
                                       {nullptr, nullptr}};
  setFunctions(L, functions, "hemodpd.");
}

}  // namespace hemo::lua
