// Lua bindings of meshes: hd.mesh.biconcave, hd.mesh.icosphere, hd.mesh.sphere, hd.mesh.load.
#include "bindings/lua_helpers.hpp"
#include "core/mesh/generators.hpp"
#include "core/mesh/mesh_io.hpp"

namespace hemo::lua {

using mesh::TriangleMesh;

template <>
const char* typeName<TriangleMesh>() { return "hemodpd.Mesh"; }

namespace {

TriangleMesh& self(lua_State* L) { return *check<TriangleMesh>(L, 1); }

void pushMesh(lua_State* L, TriangleMesh m) { push(L, std::make_shared<TriangleMesh>(std::move(m))); }

int vertexCountOf(Params& p, const char* what, long long fallback) {
  long long n = p.integer("vertices", fallback);
  if (n < 4 || n > 200000) fail(what, ": vertices must be between 4 and 200000, got ", n);
  return static_cast<int>(n);
}

// hd.mesh.biconcave{ vertices = 500, diameter = 7.82, relax = 300 }
int biconcave(lua_State* L) {
  Params p = lua_isnoneornil(L, 1) ? Params("biconcave") : toParams(L, 1, "biconcave");
  mesh::BiconcaveShape shape;
  int n = vertexCountOf(p, "biconcave", 500);
  shape.diameter = p.number("diameter", 7.82);
  shape.a0 = p.number("a0", shape.a0);
  shape.a1 = p.number("a1", shape.a1);
  shape.a2 = p.number("a2", shape.a2);
  long long relax = p.integer("relax", 300);
  p.checkAllUsed();
  if (relax < 0) fail("relax must not be negative, got ", relax);
  if (n < 12) fail("vertices must be at least 12, got ", n);
  pushMesh(L, mesh::biconcave(n, shape, static_cast<int>(relax)));
  return 1;
}

// hd.mesh.icosphere{ subdivisions = 3, radius = 1 }
int icosphere(lua_State* L) {
  Params p = lua_isnoneornil(L, 1) ? Params("icosphere") : toParams(L, 1, "icosphere");
  long long k = p.integer("subdivisions", 3);
  double r = p.number("radius", 1.0);
  p.checkAllUsed();
  pushMesh(L, mesh::icosphere(static_cast<int>(k), r));
  return 1;
}

// hd.mesh.sphere{ vertices = 500, radius = 1 }
int sphere(lua_State* L) {
  Params p = lua_isnoneornil(L, 1) ? Params("sphere") : toParams(L, 1, "sphere");
  int n = vertexCountOf(p, "sphere", 500);
  double r = p.number("radius", 1.0);
  long long relax = p.integer("relax", 200);
  p.checkAllUsed();
  if (relax < 0) fail("relax must not be negative, got ", relax);
  pushMesh(L, mesh::sphere(n, r, static_cast<int>(relax)));
  return 1;
}

int load(lua_State* L) {
  pushMesh(L, mesh::loadMesh(checkString(L, 1, "the path (argument #1)")));
  return 1;
}

// hd.mesh.new(vertices, triangles): triangles as 1-based index triples
int fromTables(lua_State* L) {
  std::vector<double> x = toPoints(L, 1, "vertices");
  std::vector<double> t = toPoints(L, 2, "triangles");
  std::vector<mesh::Vec3> v(x.size() / 3);
  for (size_t i = 0; i < v.size(); ++i) v[i] = mesh::Vec3(x[3 * i], x[3 * i + 1], x[3 * i + 2]);
  std::vector<std::array<int, 3>> tris(t.size() / 3);
  for (size_t i = 0; i < tris.size(); ++i)
    for (int a = 0; a < 3; ++a) {
      double idx = t[3 * i + a];
      if (idx != static_cast<int>(idx)) fail("triangles[", i + 1, "] must hold integer vertex numbers");
      tris[i][a] = static_cast<int>(idx) - 1;
    }
  pushMesh(L, TriangleMesh(std::move(v), std::move(tris)));
  return 1;
}

int save(lua_State* L) {
  mesh::saveMesh(self(L), checkString(L, 2, "the path (argument #2)"));
  return 0;
}

int area(lua_State* L) {
  lua_pushnumber(L, self(L).area());
  return 1;
}

int volume(lua_State* L) {
  lua_pushnumber(L, self(L).volume());
  return 1;
}

int vertexCount(lua_State* L) {
  lua_pushinteger(L, self(L).vertexCount());
  return 1;
}

int triangleCount(lua_State* L) {
  lua_pushinteger(L, self(L).triangleCount());
  return 1;
}

int edgeCount(lua_State* L) {
  lua_pushinteger(L, self(L).edgeCount());
  return 1;
}

int vertices(lua_State* L) {
  const auto& v = self(L).vertices();
  std::vector<double> xyz;
  xyz.reserve(3 * v.size());
  for (const auto& x : v) xyz.insert(xyz.end(), {x.x(), x.y(), x.z()});
  pushPoints(L, xyz);
  return 1;
}

int triangles(lua_State* L) {
  const auto& t = self(L).triangles();
  std::vector<double> idx;
  for (const auto& tri : t) idx.insert(idx.end(), {tri[0] + 1.0, tri[1] + 1.0, tri[2] + 1.0});
  pushPoints(L, idx);
  return 1;
}

int edgeLengths(lua_State* L) {
  auto s = self(L).edgeLengths();
  lua_createtable(L, 0, 4);
  for (auto [name, value] : {std::pair{"mean", s.mean}, {"stddev", s.stddev}, {"min", s.min}, {"max", s.max}}) {
    lua_pushnumber(L, value);
    lua_setfield(L, -2, name);
  }
  return 1;
}

int scaled(lua_State* L) {
  double f = checkNumber(L, 2, "the factor (argument #2)");
  if (!(f > 0)) fail("the factor must be positive, got ", f);
  pushMesh(L, self(L).scaled(f));
  return 1;
}

int toString(lua_State* L) {
  const TriangleMesh& m = self(L);
  lua_pushstring(L, message("Mesh: ", m.vertexCount(), " vertices, ", m.triangleCount(),
                            " triangles, area ", m.area(), ", volume ", m.volume())
                        .c_str());
  return 1;
}

}  // namespace

void openMesh(lua_State* L) {
  static const Function methods[] = {{"save", wrap<save>},
                                     {"area", wrap<area>},
                                     {"volume", wrap<volume>},
                                     {"vertex_count", wrap<vertexCount>},
                                     {"triangle_count", wrap<triangleCount>},
                                     {"edge_count", wrap<edgeCount>},
                                     {"vertices", wrap<vertices>},
                                     {"triangles", wrap<triangles>},
                                     {"edge_lengths", wrap<edgeLengths>},
                                     {"scaled", wrap<scaled>},
                                     {nullptr, nullptr}};
  defineType<TriangleMesh>(L, methods, wrap<toString>, nullptr, "Mesh:");
  static const Function functions[] = {{"biconcave", wrap<biconcave>},
                                       {"icosphere", wrap<icosphere>},
                                       {"sphere", wrap<sphere>},
                                       {"load", wrap<load>},
                                       {"new", wrap<fromTables>},
                                       {nullptr, nullptr}};
  lua_newtable(L);
  setFunctions(L, functions, "hemodpd.mesh.");
  lua_setfield(L, -2, "mesh");
}

}  // namespace hemo::lua
