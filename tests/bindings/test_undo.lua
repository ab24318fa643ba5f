-- hd.Simulation{undo = false}: the integrator works in place (no copy of the step's starting
-- state), so the trajectory is the undoing run's bitwise, with walls, cells and bounce-back too,
-- on 1 and 2 threads; a step that fails part-way is then not undone: the simulation names the
-- step and refuses to run or evaluate until a restore, after which it goes on as the
-- checkpoint's run; rigid bodies, which need the step's starting forces, are refused.
local hd = require "hemodpd"
local fluids = require "hemodpd.fluids"

local function expect(pattern, f)
  local ok, err = pcall(f)
  assert(not ok, "expected an error for " .. pattern)
  assert(tostring(err):find(pattern, 1, true), "expected '" .. pattern .. "' in: " .. tostring(err))
end

local units = hd.Units{ length_um = 1, model_length = 1, temperature = 310, model_kBT = 0.0945, time = 1e-2 }
local mesh = hd.mesh.biconcave{ vertices = 200, relax = 50 }
local params = hd.rbc_parameters{ units = units, mesh = mesh }

-- a cell in a channel: walls, bounce-back on the membrane and the wall, a body force
local function channel(undo, threads)
  local sim = hd.Simulation{ box = { 12, 10, 10 }, dt = 0.002, threads = threads, seed = 5, undo = undo,
                             blowup_checkpoint = "" }
  local plasma = sim:add_species{ name = "plasma" }
  local cytosol = sim:add_species{ name = "cytosol" }
  local membrane = sim:add_species{ name = "membrane" }
  fluids.interact(sim, { plasma, cytosol }, fluids.blood_solvent)
  local wall = sim:add_wall{ shape = hd.walls.channel{ axis = "z", lower = 1.5, upper = 8.5 }, fluid = plasma,
                             density = 3, equilibrate = 100 }
  local cells = sim:add_cells{ name = "rbc", mesh = mesh, species = membrane, parameters = params,
                               centers = { { 6, 5, 5 } }, forces = "springs,bending,area_volume" }
  fluids.cells_in_fluid{ sim = sim, cells = cells, outer = plasma, inner = cytosol, membrane = membrane,
                         kBT = 0.0945, density = 3, walls = { wall } }
  sim:set_body_force(plasma, { 0.02, 0, 0 })
  sim:set_body_force(cytosol, { 0.02, 0, 0 })
  return sim, plasma
end

-- a plain fluid (no boundary: nothing of the step's start is kept)
local function fluid(undo, threads, blowupCheckpoint)
  local sim = hd.Simulation{ box = { 6, 6, 6 }, dt = 0.01, threads = threads, seed = 9, undo = undo,
                             blowup_checkpoint = blowupCheckpoint or "" }
  local w = sim:add_species{ name = "water" }
  sim:fill{ species = w, density = 3, kBT = 1 }
  sim:add_interaction("dpd", w, w, { a = 25, gamma = 4.5, kBT = 1, rc = 1 })
  return sim
end

local function same(a, b, what)
  local xa, xb = a:positions(), b:positions()
  local va, vb = a:velocities(), b:velocities()
  assert(#xa == #xb and #xa > 0, what .. ": counts")
  for i = 1, #xa do
    for k = 1, 3 do
      assert(xa[i][k] == xb[i][k], string.format("%s: position %d differs", what, i))
      assert(va[i][k] == vb[i][k], string.format("%s: velocity %d differs", what, i))
    end
  end
end

for _, threads in ipairs{ 1, 2 } do
  local a, b = fluid(true, threads), fluid(false, threads)
  a:run(150)
  b:run(150)
  same(a, b, "plain fluid on " .. threads .. " threads")
  local c, d = channel(true, threads), channel(false, threads)
  c:run(300)
  d:run(300)
  same(c, d, "cell in a channel on " .. threads .. " threads")
end

-- a step that fails part-way: not undone, refused until a restore
local reference = fluid(false, 2)
reference:run(20)
reference:checkpoint("out_test_undo/step20.h5")
local sim = fluid(false, 2)
sim:run(20)
local hook = sim:every(1, function(s) if s.step == 24 then error("callback failed on purpose") end end, "after_forces")
expect("callback failed on purpose", function() sim:run(10) end)
hook:remove()
expect("step 25 failed part-way and the simulation was made with undo = false", function() sim:run(1) end)
expect("step 25 failed part-way", function() sim:pressure() end)
expect("step 25 failed part-way", function() sim:checkpoint("out_test_undo/broken.h5") end)
sim:restore("out_test_undo/step20.h5")
sim:run(30)
reference:run(30)
same(sim, reference, "restored after the failed step")

-- a blow-up says that nothing was undone, and writes no checkpoint
local hot = fluid(false, 1, "out_test_undo/blowup.h5")
hot:run(2)
local hv = hot:velocities()
hv[7] = { 1e6, 0, 0 }
hot:set_velocities("water", hv)
os.remove("out_test_undo/blowup.h5")
expect("With undo = false the step is not undone: restore a checkpoint", function() hot:run(10) end)
assert(io.open("out_test_undo/blowup.h5") == nil, "no blow-up checkpoint of a state part-way through a step")
expect("step 3 failed part-way", function() hot:run(1) end)

-- rigid bodies need the step's starting forces
local bodySim = fluid(false, 1)
expect("undo = false", function() bodySim:add_rigid_body{ particles = { 1, 2, 3 } } end)
expect("undo", function() hd.Simulation{ box = { 6, 6, 6 }, undo = "no" } end)
print("undo: ok (in place bitwise on 1 and 2 threads, with walls and cells; a failed step refused until a restore)")
