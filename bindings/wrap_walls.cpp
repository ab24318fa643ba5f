// Lua bindings of walls and flows: hd.walls.<shape>{...}, sim:add_wall{...},
// hd.ReversePoiseuille{...}, hd.Profile{...}.
#include <cmath>

#include "bindings/handles.hpp"
#include "bindings/lua_helpers.hpp"
#include "core/analysis/flow_profile.hpp"
#include "core/forces/external/reverse_poiseuille.hpp"
#include "core/io/csv.hpp"
#include "core/walls/wall.hpp"

namespace hemo::lua {

struct ShapeRef {
  walls::ShapePtr shape;
};
struct WallRef {
  std::shared_ptr<system::Simulation> sim;
  std::shared_ptr<walls::Wall> wall;
};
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
const char* typeName<ShapeRef>() {
  return "hemodpd.WallShape";
}
template <>
const char* typeName<WallRef>() {
  return "hemodpd.Wall";
}
template <>
const char* typeName<DriverRef>() {
  return "hemodpd.ReversePoiseuille";
}
template <>
const char* typeName<ProfileRef>() {
  return "hemodpd.Profile";
}

namespace {


bool fluidInside(Params& p, const char* fallback) {
  std::string where = p.string("fluid", fallback);
  if (where != "inside" && where != "outside")
    fail("fluid must be 'inside' or 'outside', got '", where, "'");
  return where == "inside";
}

walls::Point point3(Params& p, const char* key) {
  auto v = p.numbers(key, 3);
  return {v[0], v[1], v[2]};
}

int pushShape(lua_State* L, walls::ShapePtr s) {
  push(L, std::make_shared<ShapeRef>(ShapeRef{std::move(s)}));
  return 1;
}

// ---------------------------------------------------------------- shapes

int plane(lua_State* L) {
  Params p = toParams(L, 1, "plane");
  auto point = point3(p, "point");
  auto normal = point3(p, "normal");
  p.checkAllUsed();
  return pushShape(L, std::make_shared<walls::Plane>(point, normal));
}

int channel(lua_State* L) {
  Params p = toParams(L, 1, "channel");
  int axis = axisIndex(p.string("axis"), "axis");
  double lower = p.number("lower"), upper = p.number("upper");
  p.checkAllUsed();
  return pushShape(L, std::make_shared<walls::Channel>(axis, lower, upper));
}

int cylinder(lua_State* L) {
  Params p = toParams(L, 1, "cylinder");
  int axis = axisIndex(p.string("axis"), "axis");
  auto center = point3(p, "center");
  double radius = p.number("radius");
  bool inside = fluidInside(p, "inside");
  p.checkAllUsed();
  return pushShape(L, std::make_shared<walls::Cylinder>(axis, center, radius, inside));
}

int sphere(lua_State* L) {
  Params p = toParams(L, 1, "sphere");
  auto center = point3(p, "center");
  double radius = p.number("radius");
  bool inside = fluidInside(p, "outside");
  p.checkAllUsed();
  return pushShape(L, std::make_shared<walls::Sphere>(center, radius, inside));
}

int box(lua_State* L) {
  Params p = toParams(L, 1, "box");
  auto lower = point3(p, "lower");
  auto upper = point3(p, "upper");
  bool inside = fluidInside(p, "inside");
  p.checkAllUsed();
  return pushShape(L, std::make_shared<walls::BoxShape>(lower, upper, inside));
}

// hd.walls.union{ shape1, shape2, ... }
int shapeUnion(lua_State* L) {
  if (!lua_istable(L, 1)) fail("expected a list of shapes");
  std::vector<walls::ShapePtr> parts;
  for (lua_Integer k = 1; k <= luaL_len(L, 1); ++k) {
    lua_rawgeti(L, 1, k);
    if (!is<ShapeRef>(L, -1)) fail("item ", k, " is not a wall shape (from hd.walls.*)");
    parts.push_back(check<ShapeRef>(L, lua_gettop(L))->shape);
    lua_pop(L, 1);
  }
  return pushShape(L, std::make_shared<walls::Union>(std::move(parts)));
}

// hd.walls.grid{ sdf = function(x, y, z) ... end, lower = {...}, upper = {...}, spacing = h }
int grid(lua_State* L) {
  Params p = toParams(L, 1, "grid", {"sdf"});
  auto lower = point3(p, "lower");
  auto upper = point3(p, "upper");
  double h = p.number("spacing");
  p.checkAllUsed();
  if (!(h > 0) || !std::isfinite(h)) fail("spacing must be > 0, got ", h);
  std::array<int, 3> n{};
  double total = 1;
  for (int a = 0; a < 3; ++a) {
    if (!(upper[a] > lower[a])) fail("upper must exceed lower along ", "xyz"[a]);
    n[a] = static_cast<int>(std::ceil((upper[a] - lower[a]) / h - 1e-9)) + 1;
    total *= n[a];
  }
  if (total > 5.0e7) fail("the grid would have ", total, " points; use a coarser spacing");
  lua_getfield(L, 1, "sdf");
  if (!lua_isfunction(L, -1)) fail("sdf must be a function(x, y, z) returning the signed distance");
  const int fn = lua_gettop(L);
  std::vector<double> values(static_cast<size_t>(total));
  size_t k = 0;
  for (int iz = 0; iz < n[2]; ++iz)
    for (int iy = 0; iy < n[1]; ++iy)
      for (int ix = 0; ix < n[0]; ++ix) {
        lua_pushvalue(L, fn);
        lua_pushnumber(L, lower[0] + ix * h);
        lua_pushnumber(L, lower[1] + iy * h);
        lua_pushnumber(L, lower[2] + iz * h);
        protectedCall(L, 3, 1, "sdf");
        if (lua_type(L, -1) != LUA_TNUMBER)
          fail("sdf(", lower[0] + ix * h, ", ", lower[1] + iy * h, ", ", lower[2] + iz * h,
               ") returned ", luaL_typename(L, -1), ", not a number");
        values[k++] = lua_tonumber(L, -1);
        lua_pop(L, 1);
      }
  return pushShape(L, std::make_shared<walls::GridShape>(lower, n, h, std::move(values)));
}

// shape:distance(x, y, z) or shape:distance{x, y, z}
walls::Point pointArgs(lua_State* L, int first) {
  if (lua_istable(L, first)) return toVector3(L, first, "the point");
  return {checkNumber(L, first, "x"), checkNumber(L, first + 1, "y"),
          checkNumber(L, first + 2, "z")};
}

int shapeDistance(lua_State* L) {
  auto& s = check<ShapeRef>(L, 1);
  lua_pushnumber(L, s->shape->distance(pointArgs(L, 2)));
  return 1;
}

int shapeToString(lua_State* L) {
  lua_pushstring(L, ("WallShape: " + check<ShapeRef>(L, 1)->shape->describe()).c_str());
  return 1;
}

// ---------------------------------------------------------------- walls

// sim:add_wall{ shape = s, fluid = "solvent", density = 3, species = "wall", velocity = {...},
//               thickness = rc, equilibrate = 1000, bounce = {...}, gamma_factor = 1 or
//               viscosity = eta, image_velocities = true, image_memory = 100 }
int addWall(lua_State* L) {
  auto& sim = check<system::Simulation>(L, 1);
  Params p = toParams(L, 2, "add_wall", {"shape", "fluid", "bounce"});
  walls::WallSetup setup;
  lua_getfield(L, 2, "shape");
  if (lua_isnil(L, -1)) fail("missing required key 'shape' (a shape from hd.walls.*)");
  if (!is<ShapeRef>(L, -1))
    fail("shape must be a wall shape (from hd.walls.*), got ", luaL_typename(L, -1));
  setup.shape = check<ShapeRef>(L, lua_gettop(L))->shape;
  lua_pop(L, 1);
  lua_getfield(L, 2, "fluid");
  if (lua_isnil(L, -1)) fail("missing required key 'fluid' (the species the wall is made of)");
  setup.fluid = speciesArgument(L, lua_gettop(L), *sim);
  lua_pop(L, 1);
  setup.bounce = speciesListField(L, 2, "bounce", *sim);
  setup.density = p.number("density");
  setup.species = p.string("species", "");
  setup.velocity = [&] {
    auto v = p.numbers("velocity", 3, {0, 0, 0});
    return std::array<double, 3>{v[0], v[1], v[2]};
  }();
  setup.thickness = p.number("thickness", 0.0);
  if (p.has("thickness") && !(setup.thickness > 0))
    fail("thickness must be > 0, got ", setup.thickness);
  setup.equilibrate = static_cast<long>(p.integer("equilibrate", 1000));
  if (p.has("gamma_factor") && p.has("viscosity"))
    fail("give gamma_factor or viscosity, not both (viscosity sets the gamma factor)");
  setup.gammaFactor = p.number("gamma_factor", 1.0);
  setup.viscosity = p.number("viscosity", 0.0);
  if (p.has("viscosity") && !(setup.viscosity > 0))
    fail("viscosity must be > 0 (the fluid's shear viscosity), got ", setup.viscosity);
  setup.imageVelocities = p.boolean("image_velocities", true);
  setup.imageMemory = static_cast<long>(p.integer("image_memory", 100));
  p.checkAllUsed();
  auto wall = walls::Wall::add(*sim, setup);
  push(L, std::make_shared<WallRef>(WallRef{sim, wall}));
  return 1;
}

walls::Wall& wallSelf(lua_State* L) {
  return *check<WallRef>(L, 1)->wall;
}

int wallForce(lua_State* L) {
  auto f = wallSelf(L).meanForce();
  for (double c : f) lua_pushnumber(L, c);
  return 3;
}

int wallResetForce(lua_State* L) {
  wallSelf(L).resetForce();
  return 0;
}

int wallSamples(lua_State* L) {
  lua_pushinteger(L, wallSelf(L).forceSamples());
  return 1;
}

int wallBounces(lua_State* L) {
  lua_pushinteger(L, static_cast<lua_Integer>(wallSelf(L).bounces()));
  return 1;
}

int wallCount(lua_State* L) {
  lua_pushinteger(L, static_cast<lua_Integer>(wallSelf(L).particleCount()));
  return 1;
}

int wallGammaFactor(lua_State* L) {
  lua_pushnumber(L, wallSelf(L).gammaFactor());
  return 1;
}

int wallSpecies(lua_State* L) {
  auto& w = check<WallRef>(L, 1);
  lua_pushstring(L, w->sim->species(w->wall->species()).name.c_str());
  return 1;
}

int wallDistance(lua_State* L) {
  walls::Point x = pointArgs(L, 2);
  lua_pushnumber(L, wallSelf(L).distance(x.data()));
  return 1;
}

// wall:inside(species?) -> how many unfrozen particles lie inside the wall now
int wallInside(lua_State* L) {
  auto& w = check<WallRef>(L, 1);
  const auto& p = w->sim->particles();
  lua_Integer n = 0;
  for (size_t i = 0; i < p.size(); ++i)
    if (!w->sim->species(p.species[i]).frozen && w->wall->distance(&p.pos[3 * i]) > 0) ++n;
  lua_pushinteger(L, n);
  return 1;
}

int wallToString(lua_State* L) {
  auto& w = check<WallRef>(L, 1);
  lua_pushstring(L, message("Wall '", w->sim->species(w->wall->species()).name,
                            "': ", w->wall->shape().describe(), ", ", w->wall->particleCount(),
                            " particles, ", w->wall->thickness(), " thick, ",
                            w->wall->images() ? "image velocities" : "a plain frozen layer",
                            ", gamma factor ", w->wall->gammaFactor())
                        .c_str());
  return 1;
}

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
    component = sim->addHook(system::Stage::EndOfStep, every,
                             [profile](system::Simulation& s) { profile->sample(s); },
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

// profile:result() -> { position = {...} (or r), density, velocity_x, velocity_y, velocity_z,
//                       count, samples }
int profileResult(lua_State* L) {
  auto& prof = profileSelf(L);
  auto r = prof.result();
  lua_newtable(L);
  auto pushColumn = [&](const char* name, const std::vector<double>& v) {
    lua_createtable(L, static_cast<int>(v.size()), 0);
    for (size_t k = 0; k < v.size(); ++k) {
      lua_pushnumber(L, v[k]);
      lua_rawseti(L, -2, static_cast<lua_Integer>(k + 1));
    }
    lua_setfield(L, -2, name);
  };
  pushColumn(prof.setup().radial ? "r" : "position", r.position);
  for (int k = 0; k < 5; ++k) pushColumn(kColumns[k], column(r, k));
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
  io::writeCsv(path, header, rows);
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

lua_CFunction addWallFunction() {
  return wrap<addWall>;
}

std::shared_ptr<const walls::Shape> wallShapeArgument(lua_State* L, int index, const system::Simulation& sim) {
  auto& w = check<WallRef>(L, index);
  if (w->sim.get() != &sim) fail("the wall belongs to another simulation");
  return w->wall->sharedShape();
}

void openWalls(lua_State* L) {
  static const Function shapeMethods[] = {{"distance", wrap<shapeDistance>}, {nullptr, nullptr}};
  defineType<ShapeRef>(L, shapeMethods, wrap<shapeToString>, nullptr, "WallShape:");
  static const Function wallMethods[] = {{"force", wrap<wallForce>},
                                         {"reset_force", wrap<wallResetForce>},
                                         {"samples", wrap<wallSamples>},
                                         {"bounces", wrap<wallBounces>},
                                         {"count", wrap<wallCount>},
                                         {"species", wrap<wallSpecies>},
                                         {"gamma_factor", wrap<wallGammaFactor>},
                                         {"distance", wrap<wallDistance>},
                                         {"inside", wrap<wallInside>},
                                         {nullptr, nullptr}};
  defineType<WallRef>(L, wallMethods, wrap<wallToString>, nullptr, "Wall:");
  static const Function driverMethods[] = {
      {"set_force", wrap<driverSetForce>}, {"force", wrap<driverForce>}, {nullptr, nullptr}};
  defineType<DriverRef>(L, driverMethods, wrap<driverToString>, nullptr, "ReversePoiseuille:");
  static const Function profileMethods[] = {
      {"sample", wrap<profileSample>},      {"reset", wrap<profileReset>},
      {"samples", wrap<profileSamples>},    {"result", wrap<profileResult>},
      {"write_csv", wrap<profileWriteCsv>}, {"remove", wrap<removeAttachment<ProfileRef>>},
      {nullptr, nullptr}};
  defineType<ProfileRef>(L, profileMethods, wrap<profileToString>, nullptr, "Profile:");

  static const Function shapes[] = {{"plane", wrap<plane>},       {"channel", wrap<channel>},
                                    {"cylinder", wrap<cylinder>}, {"sphere", wrap<sphere>},
                                    {"box", wrap<box>},           {"union", wrap<shapeUnion>},
                                    {"grid", wrap<grid>},         {nullptr, nullptr}};
  lua_newtable(L);
  setFunctions(L, shapes, "hemodpd.walls.");
  lua_setfield(L, -2, "walls");
  static const Function functions[] = {{"ReversePoiseuille", wrap<newReversePoiseuille>},
                                       {"Profile", wrap<newProfile>},
                                       {nullptr, nullptr}};
  setFunctions(L, functions, "hemodpd.");
}

}  // namespace hemo::lua
