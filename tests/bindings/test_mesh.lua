-- The mesh API (contract names): generate, save, load, measure; and its misuse.
local hd = require "hemodpd"

local cell = hd.mesh.biconcave{ vertices = 500, diameter = 7.82 }
assert(cell:vertex_count() == 500, "vertex count")
assert(cell:triangle_count() == 996, "triangle count " .. cell:triangle_count())
assert(cell:edge_count() == 1494)
assert(math.abs(cell:area() - 134.1) < 2.0, "area " .. cell:area())
assert(math.abs(cell:volume() - 94.1) < 2.5, "volume " .. cell:volume())
local e = cell:edge_lengths()
assert(e.stddev / e.mean < 0.15)
-- in micrometres by default; a diameter in other units scales everything
local small = hd.mesh.biconcave{ vertices = 500, diameter = 1 }
assert(math.abs(small:area() / cell:area() - 1 / 7.82 ^ 2) < 1e-3)

for _, name in ipairs{"out_test_mesh/cell.off", "out_test_mesh/cell.ply"} do
  cell:save(name)
  local back = hd.mesh.load(name)
  assert(back:vertex_count() == 500 and back:triangle_count() == 996)
  assert(math.abs(back:volume() - cell:volume()) < 1e-9)
end

local ball = hd.mesh.icosphere{ subdivisions = 2, radius = 2 }
assert(ball:vertex_count() == 162)
local s = hd.mesh.sphere{ vertices = 300, radius = 1 }
assert(s:vertex_count() == 300)
local v, t = s:vertices(), s:triangles()
assert(#v == 300 and #t == 596 and t[1][1] >= 1)
local copy = hd.mesh.new(v, t)
assert(math.abs(copy:area() - s:area()) < 1e-12)
assert(tostring(cell):find("500 vertices"))

local function expect(pattern, f)
  local ok, err = pcall(f)
  assert(not ok, "expected an error for " .. pattern)
  assert(tostring(err):find(pattern, 1, true), "expected '" .. pattern .. "' in: " .. tostring(err))
end
expect("mesh.biconcave: unknown key 'vertice'", function() hd.mesh.biconcave{ vertice = 500 } end)
expect("vertices must be between 4 and 200000, got -5", function() hd.mesh.biconcave{ vertices = -5 } end)
expect("diameter must be positive", function() hd.mesh.biconcave{ vertices = 100, diameter = -1 } end)
expect("subdivisions must be 0 to 7", function() hd.mesh.icosphere{ subdivisions = 9 } end)
expect("cannot open mesh file", function() hd.mesh.load("no/such/file.off") end)
expect("unknown extension 'obj'", function() hd.mesh.load("cell.obj") end)
expect("the path (argument #1) must be a string", function() hd.mesh.load(5) end)
local f = io.open("out_test_mesh/broken.off", "w")
f:write("OFF\n4 4 6\n0 0 0\n1 0 0\n")
f:close()
expect("broken.off: unexpected end of file", function() hd.mesh.load("out_test_mesh/broken.off") end)
expect("not closed", function() hd.mesh.new({{0,0,0},{1,0,0},{1,1,0},{0,1,0},{0.5,0.5,1}}, {{1,2,5},{2,3,5},{3,4,5},{4,1,5}}) end)
expect("must be a Mesh", function() cell.area(5) end)
print("mesh ok")
