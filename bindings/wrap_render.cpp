// Lua bindings of pictures: hd.Scene (PNG frames), hd.plot (XY plots), hd.movie (MP4).
#include "bindings/handles.hpp"
#include "bindings/lua_helpers.hpp"
#include "core/parallel/communicator.hpp"
#include "core/render/scene.hpp"

namespace hemo::lua {

template <>
const char* typeName<render::Scene>() { return "hemodpd.Scene"; }

namespace {

std::vector<double> numberList(lua_State* L, int t, const char* key, const std::string& what) {
  std::vector<double> out;
  lua_getfield(L, t, key);
  if (lua_isnil(L, -1)) {
    lua_pop(L, 1);
    return out;
  }
  if (!lua_istable(L, -1)) fail(what, ".", key, " must be a list of numbers");
  for (lua_Integer k = 1; k <= luaL_len(L, -1); ++k) {
    lua_rawgeti(L, -1, k);
    if (lua_type(L, -1) != LUA_TNUMBER) fail(what, ".", key, "[", k, "] must be a number");
    out.push_back(lua_tonumber(L, -1));
    lua_pop(L, 1);
  }
  lua_pop(L, 1);
  return out;
}

// hd.Scene{ sim, cells = c or {c1, c2}, species = {...}, walls = {...}, width, height, view,
//           title, zoom, particle_fraction, color_by, color, color_range, follow, wall_opacity,
//           margin, length_unit_um, scale_bar }
int newScene(lua_State* L) {
  if (!lua_istable(L, 1)) fail("expected a table of keyword arguments");
  auto sim = objectField<system::Simulation>(L, 1, "sim");
  std::vector<std::shared_ptr<const cells::MembranePopulation>> membranes;
  lua_getfield(L, 1, "cells");
  const int ct = lua_gettop(L);
  if (is<CellsRef>(L, ct)) {
    membranes.push_back(check<CellsRef>(L, ct)->population);
  } else if (lua_istable(L, ct)) {
    for (lua_Integer k = 1; k <= luaL_len(L, ct); ++k) {
      lua_rawgeti(L, ct, k);
      membranes.push_back(check<CellsRef>(L, lua_gettop(L))->population);
      lua_pop(L, 1);
    }
  } else if (!lua_isnil(L, ct)) {
    fail("cells must be a Cells object or a list of them");
  }
  lua_pop(L, 1);
  std::vector<int> species = speciesListField(L, 1, "species", *sim);
  std::vector<std::shared_ptr<const walls::Shape>> walls;
  lua_getfield(L, 1, "walls");
  const int wt = lua_gettop(L);
  if (!lua_isnil(L, wt)) {
    if (!lua_istable(L, wt)) fail("walls must be a list of walls (from sim:add_wall)");
    for (lua_Integer k = 1; k <= luaL_len(L, wt); ++k) {
      lua_rawgeti(L, wt, k);
      walls.push_back(wallShapeArgument(L, lua_gettop(L), *sim));
      lua_pop(L, 1);
    }
  }
  lua_pop(L, 1);
  Params p = toParams(L, 1, "Scene", {"sim", "cells", "species", "walls"});
  render::SceneOptions o;
  o.width = static_cast<int>(p.integer("width", o.width));
  o.height = static_cast<int>(p.integer("height", o.height));
  o.view = p.string("view", o.view);
  o.title = p.string("title", "");
  o.fit = !p.has("zoom");
  o.zoom = p.number("zoom", 1.0);
  o.margin = p.number("margin", o.margin);
  o.lengthUnitUm = p.number("length_unit_um", o.lengthUnitUm);
  if (p.has("length_unit_um") && !(o.lengthUnitUm > 0))
    fail("length_unit_um must be the micrometres of one model length (> 0), got ", o.lengthUnitUm);
  o.scaleBar = p.string("scale_bar", o.scaleBar);
  o.particleFraction = p.number("particle_fraction", o.particleFraction);
  o.colorBy = p.string("color_by", p.has("color") ? "constant" : "cell");
  auto rgb = p.numbers("color", 3, {o.color[0], o.color[1], o.color[2]});
  o.color = {rgb[0], rgb[1], rgb[2]};
  auto range = p.numbers("color_range", 2, {0, 0});
  o.colorRange = {range[0], range[1]};
  long long follow = p.integer("follow", 0);
  if (follow < 0) fail("follow must be a cell number (1, 2, ...), got ", follow);
  o.followCell = static_cast<int>(follow) - 1;
  o.wallOpacity = p.number("wall_opacity", o.wallOpacity);
  p.checkAllUsed();
  if (membranes.empty() && species.empty()) fail("a scene needs cells or species to show");
  push(L, std::make_shared<render::Scene>(sim, membranes, species, o, walls));
  return 1;
}

// scene:frame(path): the scale bar's length in micrometres (nil without one)
int sceneFrame(lua_State* L) {
  auto& s = check<render::Scene>(L, 1);
  const render::FrameInfo info = s->frame(checkString(L, 2, "the path (argument #2)"));
  if (info.scaleBarUm > 0)
    lua_pushnumber(L, info.scaleBarUm);
  else
    lua_pushnil(L);
  return 1;
}

int sceneSetTitle(lua_State* L) {
  auto& s = check<render::Scene>(L, 1);
  s->options().title = checkString(L, 2, "the title");
  return 0;
}

int sceneToString(lua_State* L) {
  auto& s = check<render::Scene>(L, 1);
  lua_pushstring(L, message("Scene ", s->options().width, " x ", s->options().height, ", view ", s->options().view).c_str());
  return 1;
}

// The keys of the table at `t` must be among `known` (the error names the key and lists them).
void checkKeys(lua_State* L, int t, const std::string& what,
               std::initializer_list<const char*> known) {
  lua_pushnil(L);
  while (lua_next(L, t)) {
    const bool named = lua_type(L, -2) == LUA_TSTRING;
    const std::string key =
        named ? lua_tostring(L, -2) : std::string("[") + luaL_typename(L, -2) + " key]";
    lua_pop(L, 1);
    bool ok = false;
    for (const char* k : known) ok |= named && key == k;
    if (!ok) {
      std::string list;
      for (const char* k : known) list += std::string(list.empty() ? "" : ", ") + k;
      lua_pop(L, 1);
      fail(what, ": unknown key '", key, "' (accepted: ", list, ")");
    }
  }
}

std::array<double, 3> colorField(lua_State* L, int t, const std::string& what,
                                 std::array<double, 3> fallback) {
  const auto c = numberList(L, t, "color", what);
  if (c.empty()) return fallback;
  if (c.size() != 3) fail(what, ".color must be {r, g, b}");
  return {c[0], c[1], c[2]};
}

bool booleanField(lua_State* L, int t, const char* key, bool fallback) {
  lua_getfield(L, t, key);
  const bool value = lua_isnil(L, -1) ? fallback : lua_toboolean(L, -1);
  lua_pop(L, 1);
  return value;
}

// vlines = {{x = 42, label = "transition", dashed = true, color = {r, g, b}}, ...} (hlines: y)
std::vector<render::PlotLine> referenceLines(lua_State* L, const char* key) {
  std::vector<render::PlotLine> lines;
  lua_getfield(L, 1, key);
  const int lt = lua_gettop(L);
  if (!lua_isnil(L, lt)) {
    if (!lua_istable(L, lt))
      fail(key, " must be a list of {", key[0] == 'v' ? "x" : "y", " = ..., label, dashed, color}");
    const char* at = key[0] == 'v' ? "x" : "y";
    for (lua_Integer k = 1; k <= luaL_len(L, lt); ++k) {
      lua_rawgeti(L, lt, k);
      const int t = lua_gettop(L);
      const std::string what = message(key, "[", k, "]");
      if (!lua_istable(L, t)) fail(what, " must be a table");
      checkKeys(L, t, what, {at, "label", "dashed", "color"});
      render::PlotLine line;
      lua_getfield(L, t, at);
      if (lua_type(L, -1) != LUA_TNUMBER) fail(what, ".", at, " must be a number");
      line.at = lua_tonumber(L, -1);
      lua_getfield(L, t, "label");
      if (!lua_isnil(L, -1) && !lua_isstring(L, -1)) fail(what, ".label must be a string");
      line.label = lua_isnil(L, -1) ? "" : lua_tostring(L, -1);
      lua_pop(L, 2);
      line.dashed = booleanField(L, t, "dashed", line.dashed);
      line.color = colorField(L, t, what, line.color);
      lines.push_back(line);
      lua_pop(L, 1);
    }
  }
  lua_pop(L, 1);
  return lines;
}

// hd.plot{ path, title, xlabel, ylabel, width, height, legend = "auto", xrange, yrange,
//          vlines, hlines, vector = true,
//          series = {{name, x = {...}, y = {...}, lo, hi, points = false, err, err_lo, err_hi,
//                     markers = false, dashed = false, color}, ...} }
// Returns the SVG copy's path (nil without one) and the legend's placement.
int plot(lua_State* L) {
  if (!lua_istable(L, 1)) fail("expected a table of keyword arguments");
  std::vector<render::PlotSeries> series;
  lua_getfield(L, 1, "series");
  if (!lua_istable(L, -1)) fail("missing required key 'series' (a list of {name, x, y})");
  const int st = lua_gettop(L);
  for (lua_Integer k = 1; k <= luaL_len(L, st); ++k) {
    lua_rawgeti(L, st, k);
    const int t = lua_gettop(L);
    if (!lua_istable(L, t)) fail("series[", k, "] must be a table");
    render::PlotSeries s;
    std::string what = message("series[", k, "]");
    checkKeys(L, t, what,
              {"name", "x", "y", "lo", "hi", "points", "err", "err_lo", "err_hi", "markers",
               "dashed", "color"});
    lua_getfield(L, t, "name");
    s.name = lua_isstring(L, -1) ? lua_tostring(L, -1) : what;
    lua_pop(L, 1);
    s.x = numberList(L, t, "x", what);
    s.y = numberList(L, t, "y", what);
    s.lo = numberList(L, t, "lo", what);
    s.hi = numberList(L, t, "hi", what);
    s.err = numberList(L, t, "err", what);
    s.errLo = numberList(L, t, "err_lo", what);
    s.errHi = numberList(L, t, "err_hi", what);
    s.points = booleanField(L, t, "points", false);
    s.markers = booleanField(L, t, "markers", false);
    s.dashed = booleanField(L, t, "dashed", false);
    s.color = colorField(L, t, what, s.color);
    lua_pop(L, 1);
    series.push_back(std::move(s));
  }
  lua_pop(L, 1);
  render::PlotOptions o;
  o.vLines = referenceLines(L, "vlines");
  o.hLines = referenceLines(L, "hlines");
  Params p = toParams(L, 1, "plot", {"series", "vlines", "hlines"});
  std::string path = p.string("path");
  o.title = p.string("title", "");
  o.xLabel = p.string("xlabel", "");
  o.yLabel = p.string("ylabel", "");
  o.width = static_cast<int>(p.integer("width", o.width));
  o.height = static_cast<int>(p.integer("height", o.height));
  o.legend = p.string("legend", o.legend);
  if (p.has("xrange")) o.xRange = p.numbers("xrange", 2);
  if (p.has("yrange")) o.yRange = p.numbers("yrange", 2);
  o.vector = p.boolean("vector", o.vector);
  p.checkAllUsed();
  // over several MPI ranks rank 0 draws and writes; every rank returns what it wrote
  render::PlotLayout layout;
  parallel::onRoot([&] { layout = render::plotXY(path, series, o); });
  parallel::broadcast(layout.svgPath);
  parallel::broadcast(layout.legend);
  if (layout.svgPath.empty())
    lua_pushnil(L);
  else
    lua_pushstring(L, layout.svgPath.c_str());
  lua_pushstring(L, layout.legend.c_str());
  return 2;
}

// hd.movie{ frames = "out/frames/frame_%04d.png", output = "out/movie.mp4", fps = 10 }
int movie(lua_State* L) {
  Params p = toParams(L, 1, "movie");
  std::string frames = p.string("frames"), output = p.string("output");
  long long fps = p.integer("fps", 10);
  p.checkAllUsed();
  parallel::onRoot([&] { render::movie(frames, output, static_cast<int>(fps)); });  // (rank 0)
  return 0;
}

}  // namespace

void openRender(lua_State* L) {
  static const Function methods[] = {
      {"frame", wrap<sceneFrame>}, {"set_title", wrap<sceneSetTitle>}, {nullptr, nullptr}};
  defineType<render::Scene>(L, methods, wrap<sceneToString>, nullptr, "Scene:");
  static const Function functions[] = {
      {"Scene", wrap<newScene>}, {"plot", wrap<plot>}, {"movie", wrap<movie>}, {nullptr, nullptr}};
  setFunctions(L, functions, "hemodpd.");
}

}  // namespace hemo::lua
