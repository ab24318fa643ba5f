-- hd.pack_cells from Lua: cells packed in a tube at a hematocrit, added with their packed shapes
-- by sim:add_cells{packing = ...}, and the errors of both.
local hd = require "hemodpd"

local units = hd.Units{ length_um = 1, model_length = 1, temperature = 310, model_kBT = 0.0945, time = 1e-2 }
local cell = hd.mesh.biconcave{ vertices = 200, relax = 100 }
local params = hd.rbc_parameters{ units = units, mesh = cell }
local D, L = 10, 16
local side = D + 4
local tube = hd.walls.cylinder{ axis = "x", center = { 0, side / 2, side / 2 }, radius = D / 2 }
local box = { L, side, side }
local packing = hd.pack_cells{ mesh = cell, parameters = params, shape = tube, box = box, hematocrit = 0.3, seed = 2,
                               threads = 2 }
local volume = math.pi * (D / 2) ^ 2 * L
assert(packing.complete, tostring(packing))
assert(packing.placed == packing.requested and packing.requested == math.floor(0.3 * volume / cell:volume() + 0.5),
       tostring(packing))
assert(math.abs(packing.fluid_volume - volume) < 0.002 * volume, packing.fluid_volume)
assert(math.abs(packing.hematocrit - 0.3) <= 0.5 * cell:volume() / volume, packing.hematocrit)
assert(packing.min_gap >= 0.49 and packing.min_wall_distance >= 0.49 and packing.vertices_inside_others == 0)
assert(#packing:centers() == packing.placed and #packing:vertices(1) == cell:vertex_count())
assert(tostring(packing):find("CellPacking: " .. packing.placed .. " of " .. packing.requested, 1, true))

-- the cells keep their packed shapes
local sim = hd.Simulation{ box = box, dt = 0.002, threads = 2, seed = 4 }
local membrane = sim:add_species{ name = "membrane" }
local cells = sim:add_cells{ name = "rbc", mesh = cell, species = membrane, parameters = params, packing = packing }
assert(cells:count() == packing.placed)
for c = 1, cells:count() do
  local a, b = cells:vertices(c), packing:vertices(c)
  for k = 1, #a, 37 do
    for i = 1, 3 do
      local d = (a[k][i] - b[k][i]) % box[i]
      assert(math.min(d, box[i] - d) < 1e-9, "cell " .. c .. " vertex " .. k)
    end
  end
  assert(math.abs(cells:volume(c) - cell:volume()) < 0.03 * cell:volume(), "cell " .. c .. " volume " .. cells:volume(c))
end

-- no membranes cross in the packing; two cells on top of each other do
assert(cells:crossings() == 0, "crossings " .. cells:crossings())
local overlap = hd.Simulation{ box = box, dt = 0.002, threads = 2, seed = 4 }
local m2 = overlap:add_species{ name = "membrane" }
local twins = overlap:add_cells{ name = "twins", mesh = cell, species = m2, parameters = params,
                                 centers = { { 8, 7, 7 }, { 8.5, 7, 7 } } }
assert(twins:crossings() > 0, "two overlapping cells")

local function expect(pattern, f)
  local ok, err = pcall(f)
  assert(not ok, "expected an error for " .. pattern)
  assert(tostring(err):find(pattern, 1, true), "expected '" .. pattern .. "' in: " .. tostring(err))
end
local function pack(changes)
  local t = { mesh = cell, parameters = params, shape = tube, box = box, hematocrit = 0.3 }
  for k, v in pairs(changes) do t[k] = v end
  return hd.pack_cells(t)
end
expect("hematocrit must be in (0, 1)", function() pack{ hematocrit = 1.5 } end)
expect("count must be >= 0", function() pack{ hematocrit = 0, count = -1 } end)
expect("not both", function() pack{ count = 3 } end)
expect("unknown key 'hematocrt'", function() pack{ hematocrit = 0, hematocrt = 0.3 } end)
expect("'shape' must be a WallShape, got a number", function() pack{ shape = 3 } end)
expect("'mesh' must be a Mesh, got a boolean", function() pack{ mesh = false } end)
expect("missing required key 'mesh'", function() hd.pack_cells{ parameters = params, box = box, hematocrit = 0.3 } end)
expect("missing required key 'parameters'", function() pack{ parameters = false } end)
expect("give packing or centers", function()
  sim:add_cells{ mesh = cell, species = membrane, parameters = params, packing = packing, centers = { { 1, 1, 1 } } } end)
expect("pack and add the same mesh", function()
  sim:add_cells{ mesh = hd.mesh.biconcave{ vertices = 100, relax = 10 }, species = membrane, parameters = params,
                 packing = packing } end)
print("pack_cells ok")
