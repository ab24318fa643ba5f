// Lua bindings of flows: hd.ReversePoiseuille{...} (the driver of the viscosity measurement) and
// hd.Profile{...} (time-averaged density and velocity profiles).
#include <cmath>

#include "bindings/handles.hpp"
#include "bindings/lua_helpers.hpp"
#include "core/analysis/flow_profile.hpp"
#include "core/forces/external/reverse_poiseuille.hpp"
#include "core/io/csv.hpp"
#include "core/parallel/communicator.hpp"
#include "core/system/simulation.hpp"

namespace hemo::lua {

struct DriverRef {
  std::shared_ptr<system::Simulation> sim;
  forces::ReversePoiseuille* force;  // owned by the simulation
};
struct ProfileRef {
  std::shared_ptr<system::Simulation> sim;
  std::shared_ptr<analysis::FlowProfile> profile;
  int component = 0;  // the periodic sampling (every = n), 0 if none
};
template <>
const char* typeName<DriverRef>() {
  return "hemodpd.ReversePoiseuille";
}
template <>
const char* typeName<ProfileRef>() {
  return "hemodpd.Profile";
}

namespace {

// ---------------------------------------------------------------- drivers

// hd.ReversePoiseuille{ sim = sim, species = "solvent", force = 0.05, flow = "x", across = "z" }
int newReversePoiseuille(lua_State* L) {
  Params p = toParams(L, 1, "ReversePoiseuille", {"sim", "species"});
  auto sim = objectField<system::Simulation>(L, 1, "sim");
  lua_getfield(L, 1, "species");
  if (lua_isnil(L, -1)) fail("missing required key 'species'");
  int s = speciesArgument(L, lua_gettop(L), *sim);
  lua_pop(L, 1);
  double f = p.number("force");
  int flow = axisIndex(p.string("flow", "x"), "flow");
  int across = axisIndex(p.string("across", "z"), "across");
  p.checkAllUsed();
  if (!sim->box().periodic(across)) fail("the box must be periodic along the across axis");
  auto force = std::make_unique<forces::ReversePoiseuille>(s, f, flow, across);
  auto* raw = force.get();
  sim->addForce(std::move(force));
  push(L, std::make_shared<DriverRef>(DriverRef{sim, raw}));
  return 1;
}

int driverSetForce(lua_State* L) {
  auto& d = check<DriverRef>(L, 1);
  d->force->setForce(checkNumber(L, 2, "force"));
  d->sim->invalidate();
  return 0;
}

int driverForce(lua_State* L) {
  lua_pushnumber(L, check<DriverRef>(L, 1)->force->force());
  return 1;
}

int driverToString(lua_State* L) {
  auto& d = check<DriverRef>(L, 1);
  lua_pushstring(
      L, message("ReversePoiseuille: force +-", d->force->force(), " along ",
                 "xyz"[d->force->flowAxis()], ", halves along ", "xyz"[d->force->acrossAxis()])
             .c_str());
  return 1;
}

// ---------------------------------------------------------------- profiles

// hd.Profile{ sim = sim, species = "solvent", axis = "z" | radial = "x", center = {...},
//             lower = 0, upper = L, bins = 50, every = 10 }
int newProfile(lua_State* L) {
  Params p = toParams(L, 1, "Profile", {"sim", "species"});
  auto sim = objectField<system::Simulation>(L, 1, "sim");
  lua_getfield(L, 1, "species");
  if (lua_isnil(L, -1)) fail("missing required key 'species'");
  analysis::FlowProfile::Setup setup;
  setup.species = speciesArgument(L, lua_gettop(L), *sim);
  lua_pop(L, 1);
  if (p.has("axis") == p.has("radial"))
    fail("give exactly one of 'axis' (planar bins) or 'radial' (the tube's axis)");
  setup.radial = p.has("radial");
  setup.axis = axisIndex(setup.radial ? p.string("radial") : p.string("axis"),
                         setup.radial ? "radial" : "axis");
  if (setup.radial) {
    auto c = p.numbers(
        "center", 3,
        {0.5 * sim->box().length(0), 0.5 * sim->box().length(1), 0.5 * sim->box().length(2)});
    setup.center = {c[0], c[1], c[2]};
  }
  setup.lower = p.number("lower", 0.0);
  setup.upper = p.number("upper", 0.0);
  long long bins = p.integer("bins", 50);
  long long every = p.integer("every", 0);
  p.checkAllUsed();
  if (bins < 1) fail("bins must be a positive number, got ", bins);
  if (every < 0) fail("every must not be negative, got ", every);
  setup.bins = static_cast<int>(std::min<long long>(bins, 1000000));
  auto profile = std::make_shared<analysis::FlowProfile>(*sim, setup);
  int component = 0;
  if (every > 0)
    component = sim->addHook(
        system::Stage::EndOfStep, every, [profile](system::Simulation& s) { profile->sample(s); },
        system::order::kAnalysis, "profile");
  push(L, std::make_shared<ProfileRef>(ProfileRef{sim, profile, component}));
  return 1;
}

analysis::FlowProfile& profileSelf(lua_State* L) {
  return *check<ProfileRef>(L, 1)->profile;
}

int profileSample(lua_State* L) {
  auto& pr = check<ProfileRef>(L, 1);
  pr->profile->sample(*pr->sim);
  return 0;
}

int profileReset(lua_State* L) {
  profileSelf(L).reset();
  return 0;
}

int profileSamples(lua_State* L) {
  lua_pushinteger(L, profileSelf(L).samples());
  return 1;
}

const char* kColumns[] = {"density", "velocity_x", "velocity_y", "velocity_z", "count"};

const std::vector<double>& column(const analysis::FlowProfile::Result& r, int k) {
  switch (k) {
    case 0:
      return r.density;
    case 1:
      return r.velocity[0];
    case 2:
      return r.velocity[1];
    case 3:
      return r.velocity[2];
    default:
      return r.count;
  }
}

// sets field `name` of the table on top of the stack to the list of numbers `v`
void pushColumn(lua_State* L, const char* name, const std::vector<double>& v) {
  pushNumbers(L, v);
  lua_setfield(L, -2, name);
}

// profile:result() -> { position = {...} (or r), density, velocity_x, velocity_y, velocity_z,
//                       count, samples }
int profileResult(lua_State* L) {
  auto& prof = profileSelf(L);
  auto r = prof.result();
  lua_newtable(L);
  pushColumn(L, prof.setup().radial ? "r" : "position", r.position);
  for (int k = 0; k < 5; ++k) pushColumn(L, kColumns[k], column(r, k));
  lua_pushinteger(L, r.samples);
  lua_setfield(L, -2, "samples");
  return 1;
}

int profileWriteCsv(lua_State* L) {
  auto& prof = profileSelf(L);
  std::string path = checkString(L, 2, "the path");
  auto r = prof.result();
  std::vector<std::string> header{prof.setup().radial ? "r" : "position"};
  for (const char* c : kColumns) header.push_back(c);
  std::vector<std::vector<io::CsvCell>> rows;
  for (size_t b = 0; b < r.position.size(); ++b) {
    std::vector<io::CsvCell> row{r.position[b]};
    for (int k = 0; k < 5; ++k) row.emplace_back(column(r, k)[b]);
    rows.push_back(std::move(row));
  }
  if (parallel::rank() == 0) io::writeCsv(path, header, rows);  // over several ranks, rank 0
  return 0;
}

const char* kSumColumns[] = {"velocity_sum_x", "velocity_sum_y", "velocity_sum_z"};

// profile:sums() -> { samples, count = {...}, velocity_sum_x, velocity_sum_y, velocity_sum_z }:
// the running sums, for a restarted run to set back with :set_sums
int profileSums(lua_State* L) {
  const auto sums = profileSelf(L).sums();
  lua_newtable(L);
  pushColumn(L, "count", sums.count);
  for (int a = 0; a < 3; ++a) pushColumn(L, kSumColumns[a], sums.velocitySum[a]);
  lua_pushinteger(L, sums.samples);
  lua_setfield(L, -2, "samples");
  return 1;
}

// profile:set_sums{ samples, count, velocity_sum_x, velocity_sum_y, velocity_sum_z }
int profileSetSums(lua_State* L) {
  auto& prof = profileSelf(L);
  if (!lua_istable(L, 2))
    fail("set_sums: give the table of profile:sums(), got ", luaL_typename(L, 2));
  analysis::FlowProfile::Sums sums;
  lua_getfield(L, 2, "samples");
  int whole = 0;
  const lua_Integer samples = lua_tointegerx(L, -1, &whole);
  if (!whole)
    fail("set_sums: samples must be a whole number, got ", luaL_tolstring(L, -1, nullptr));
  sums.samples = static_cast<long>(samples);
  lua_pop(L, 1);
  sums.count = requiredNumberList(L, 2, "count", "the particles per bin, summed");
  for (int a = 0; a < 3; ++a)
    sums.velocitySum[a] = requiredNumberList(L, 2, kSumColumns[a], "their velocities, summed");
  prof.setSums(sums);
  return 0;
}

int profileToString(lua_State* L) {
  auto& prof = profileSelf(L);
  const auto& s = prof.setup();
  lua_pushstring(
      L, message("Profile ", s.radial ? "radial about " : "along ", "xyz"[s.axis], ", ", s.bins,
                 " bins from ", s.lower, " to ", s.upper, ", ", prof.samples(), " samples")
             .c_str());
  return 1;
}

}  // namespace

void openFlow(lua_State* L) {
  static const Function driverMethods[] = {
      {"set_force", wrap<driverSetForce>}, {"force", wrap<driverForce>}, {nullptr, nullptr}};
  defineType<DriverRef>(L, driverMethods, wrap<driverToString>, nullptr, "ReversePoiseuille:");
  static const Function profileMethods[] = {{"sample", wrap<profileSample>},
                                            {"reset", wrap<profileReset>},
                                            {"samples", wrap<profileSamples>},
                                            {"result", wrap<profileResult>},
                                            {"write_csv", wrap<profileWriteCsv>},
                                            {"sums", wrap<profileSums>},
                                            {"set_sums", wrap<profileSetSums>},
                                            {"remove", wrap<removeAttachment<ProfileRef>>},
                                            {nullptr, nullptr}};
  defineType<ProfileRef>(L, profileMethods, wrap<profileToString>, nullptr, "Profile:");
  static const Function functions[] = {{"ReversePoiseuille", wrap<newReversePoiseuille>},
                                       {"Profile", wrap<newProfile>},
                                       {nullptr, nullptr}};
  setFunctions(L, functions, "hemodpd.");
}

}  // namespace hemo::lua
