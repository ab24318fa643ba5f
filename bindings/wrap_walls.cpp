// Lua bindings of walls: hd.walls.<shape>{...}, sim:add_wall{...} and the Wall object. The
// flow drivers and profiles are in wrap_flow.cpp.
#include <cmath>

#include "bindings/handles.hpp"
#include "bindings/lua_helpers.hpp"
#include "core/parallel/communicator.hpp"
#include "core/walls/wall.hpp"
#include "core/walls/wall_contact.hpp"

namespace hemo::lua {

struct ShapeRef {
  walls::ShapePtr shape;
};
struct WallRef {
  std::shared_ptr<system::Simulation> sim;
  std::shared_ptr<walls::Wall> wall;
};
template <>
const char* typeName<ShapeRef>() {
  return "hemodpd.WallShape";
}
template <>
const char* typeName<WallRef>() {
  return "hemodpd.Wall";
}

// The wall shape under `key` of a keyword table (hd.walls.<shape>{...}), or null when missing.
walls::ShapePtr shapeField(lua_State* L, int table, const char* key) {
  auto ref = objectField<ShapeRef>(L, table, key, false);
  return ref ? ref->shape : nullptr;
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

// wall:add_contact{species = s, epsilon = e, sigma = d}: the WCA repulsion of the particles of s
// from the wall's surface (core/walls/wall_contact.hpp), in model units
int wallAddContact(lua_State* L) {
  auto& w = check<WallRef>(L, 1);
  if (!lua_istable(L, 2))
    fail("wall:add_contact: expected a table {species = ..., epsilon = ..., sigma = ...}, got ",
         valueTypeName(L, 2));
  Params p = toParams(L, 2, "wall:add_contact", {"species"});
  lua_getfield(L, 2, "species");
  if (lua_isnil(L, -1)) fail("wall:add_contact: missing required key 'species'");
  const int s = speciesArgument(L, lua_gettop(L), *w->sim);
  lua_pop(L, 1);
  const double epsilon = p.number("epsilon"), sigma = p.number("sigma");
  p.checkAllUsed();
  if (w->sim->midStep())
    fail("wall:add_contact: not from inside a step (a before_forces or after_forces callback)");
  walls::WallContact::add(*w->sim, w->wall, s, epsilon, sigma);
  return 0;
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
  long long n = 0;  // over several ranks: each rank's own particles, summed over the ranks
  for (size_t i = 0; i < p.size(); ++i)
    if (!(!p.ghost.empty() && p.ghost[i]) && !w->sim->species(p.species[i]).frozen &&
        w->wall->distance(&p.pos[3 * i]) > 0)
      ++n;
  if (w->sim->domain()) parallel::sum(&n, 1);
  lua_pushinteger(L, static_cast<lua_Integer>(n));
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

}  // namespace

lua_CFunction addWallFunction() {
  return wrap<addWall>;
}

std::shared_ptr<const walls::Shape> wallShapeArgument(lua_State* L, int index, const system::Simulation& sim) {
  auto& w = check<WallRef>(L, index);
  if (w->sim.get() != &sim) fail("the wall belongs to another simulation");
  return w->wall->sharedShape();
}

std::shared_ptr<walls::Wall> wallArgument(lua_State* L, int index, const system::Simulation& sim) {
  if (!is<WallRef>(L, index))
    fail("expected a wall (from sim:add_wall), got ", valueTypeName(L, index));
  auto& w = check<WallRef>(L, index);
  if (w->sim.get() != &sim) fail("the wall belongs to another simulation");
  return w->wall;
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
                                         {"add_contact", wrap<wallAddContact>},
                                         {nullptr, nullptr}};
  defineType<WallRef>(L, wallMethods, wrap<wallToString>, nullptr, "Wall:");

  static const Function shapes[] = {{"plane", wrap<plane>},       {"channel", wrap<channel>},
                                    {"cylinder", wrap<cylinder>}, {"sphere", wrap<sphere>},
                                    {"box", wrap<box>},           {"union", wrap<shapeUnion>},
                                    {"grid", wrap<grid>},         {nullptr, nullptr}};
  lua_newtable(L);
  setFunctions(L, shapes, "hemodpd.walls.");
  lua_setfield(L, -2, "walls");
}

}  // namespace hemo::lua
