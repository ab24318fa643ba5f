-- Restart from a checkpoint without rebuilding the particles: a simulation with the same
-- species and interactions takes its particles from the file, whatever it holds, and goes on
-- bitwise as the run that wrote it; cells and walls are rebuilt by their calls (a wall without
-- equilibrating), and a missing one is an error that names the call.
local hd = require "hemodpd"
local fluids = require "hemodpd.fluids"
os.execute("mkdir -p out_test_restart")

local function expect(pattern, f)
  local ok, err = pcall(f)
  assert(not ok, "expected an error for " .. pattern)
  assert(tostring(err):find(pattern, 1, true), "expected '" .. pattern .. "' in: " .. tostring(err))
end
-- the state as one string: positions and velocities of every species, by id, at full precision
local function fingerprint(sim, species)
  local parts = { tostring(sim.step) }
  for _, s in ipairs(species) do
    for _, list in ipairs({ sim:positions(s), sim:velocities(s) }) do
      for _, v in ipairs(list) do parts[#parts + 1] = string.format("%.17g %.17g %.17g", v[1], v[2], v[3]) end
    end
  end
  return table.concat(parts, "\n")
end

-- 1. a plain fluid: the restart script never fills the box
local function fluidSetUp(threads)
  local sim = hd.Simulation{ box = { 8, 8, 8 }, dt = 0.01, seed = 11, threads = threads }
  local water = sim:add_species{ name = "water" }
  sim:add_interaction("dpd", water, water, { a = 25, gamma = 4.5, kBT = 1 })
  return sim, water
end
do
  local sim, water = fluidSetUp(2)
  sim:fill{ species = water, density = 3, kBT = 1 }
  sim:run(40)
  sim:checkpoint("out_test_restart/fluid.h5")
  sim:run(40)
  local expected = fingerprint(sim, { water })
  for _, threads in ipairs({ 1, 2 }) do
    local again, water2 = fluidSetUp(threads)
    again:restore("out_test_restart/fluid.h5")
    assert(again:count() == sim:count() and again.step == 40, "restored " .. again:count())
    again:run(40)
    assert(fingerprint(again, { water2 }) == expected, "fluid restart on " .. threads .. " threads differs")
  end
  -- a simulation that holds other particles now: they are replaced
  local full, water3 = fluidSetUp(1)
  full:fill{ species = water3, density = 1, kBT = 2 }
  full:restore("out_test_restart/fluid.h5")
  full:run(40)
  assert(fingerprint(full, { water3 }) == expected, "restart over other particles differs")
  -- species by name: a missing or a different one is named with its call
  local bare = hd.Simulation{ box = { 8, 8, 8 }, seed = 11, threads = 1 }
  expect('species \'water\' (number 1) that the simulation lacks: add sim:add_species{name = "water", mass = 1}',
         function() bare:restore("out_test_restart/fluid.h5") end)
  bare:add_species{ name = "oil" }
  expect("species 1 of the checkpoint is 'water' (mass 1), the simulation's is 'oil'",
         function() bare:restore("out_test_restart/fluid.h5") end)
  local other = hd.Simulation{ box = { 8, 8, 8 }, seed = 12, threads = 1 }
  other:add_species{ name = "water" }
  expect("written with seed 11", function() other:restore("out_test_restart/fluid.h5") end)
end
print("fluid restart ok")

-- 2. a cell in fluid between walls: the restart adds the wall (no equilibration), the cell
-- and the bounce-back, and no fluid
local units = hd.Units{ length_um = 1, model_length = 1, temperature = 310, model_kBT = 0.0945, time = 1e-2 }
local mesh = hd.mesh.biconcave{ vertices = 200, relax = 50 }
local params = hd.rbc_parameters{ units = units, mesh = mesh }
local kBT = 0.0945
local function cellSetUp(equilibrate, withCells, withWall)
  local sim = hd.Simulation{ box = { 12, 12, 12 }, dt = 0.002, seed = 5, threads = 2 }
  local plasma = sim:add_species{ name = "plasma" }
  local cytosol = sim:add_species{ name = "cytosol" }
  local membrane = sim:add_species{ name = "membrane" }
  fluids.interact(sim, { plasma, cytosol }, fluids.blood_solvent)
  if withWall then
    sim:add_wall{ shape = hd.walls.channel{ axis = "z", lower = 1.5, upper = 10.5 }, fluid = plasma,
                  density = 3, equilibrate = equilibrate, viscosity = fluids.blood_solvent.viscosity }
  end
  local cells
  if withCells then
    cells = sim:add_cells{ name = "rbc", mesh = mesh, species = membrane, parameters = params,
                           centers = { { 6, 6, 6 } } }
    for _, f in ipairs({ plasma, cytosol }) do
      sim:add_interaction("dpd", f, membrane, { a = 0, gamma = 20, kBT = kBT, rc = 1.5, k = 0.25 })
    end
  end
  return sim, { plasma, cytosol, membrane }, cells
end
do
  local sim, species, cells = cellSetUp(200, true, true)
  sim:fill{ species = species[1], density = 3, kBT = kBT }
  cells:split_inside{ from = species[1], to = species[2] }
  cells:bounce_back{ species = { species[1], species[2] } }
  sim:set_body_force(species[1], { 0.02, 0, 0 })
  sim:run(30)
  sim:checkpoint("out_test_restart/cells.h5")
  sim:run(30)
  local expected = fingerprint(sim, species)
  local centre = { cells:center(1) }

  local again, species2, cells2 = cellSetUp(0, true, true)
  cells2:bounce_back{ species = { species2[1], species2[2] } }
  again:set_body_force(species2[1], { 0.02, 0, 0 })
  again:restore("out_test_restart/cells.h5")
  again:run(30)
  assert(fingerprint(again, species2) == expected, "cells-and-wall restart differs")
  local c2 = { cells2:center(1) }
  assert(c2[1] == centre[1] and c2[3] == centre[3], "the cell is where the first run left it")

  -- a force on vertices set up before the restore acts on those vertices afterwards (the
  -- restart's cell has other particle ids until the file renumbers it), and a population
  -- whose name has spaces restores
  local pulledA, speciesA, cellsA = cellSetUp(200, true, true)
  pulledA:fill{ species = speciesA[1], density = 3, kBT = kBT }
  cellsA:split_inside{ from = speciesA[1], to = speciesA[2] }
  cellsA:bounce_back{ species = { speciesA[1], speciesA[2] } }
  local ends = cellsA:select{ cell = 1, fraction = 0.05, axis = "x", side = "max" }
  cellsA:apply_force(1, ends, { 2, 0, 0 })
  pulledA:run(10)
  pulledA:checkpoint("out_test_restart/pulled.h5")
  pulledA:run(20)
  local pulledB, speciesB, cellsB = cellSetUp(0, true, true)
  cellsB:bounce_back{ species = { speciesB[1], speciesB[2] } }
  cellsB:apply_force(1, ends, { 2, 0, 0 })
  pulledB:restore("out_test_restart/pulled.h5")
  pulledB:run(20)
  assert(fingerprint(pulledB, speciesB) == fingerprint(pulledA, speciesA), "a force set before the restore moved")

  -- what is missing is named with its call
  local noCells = cellSetUp(0, false, true)
  expect('cell population \'rbc\' (1 cells of 200 vertices) that the simulation lacks: add it with sim:add_cells{name = "rbc"',
         function() noCells:restore("out_test_restart/cells.h5") end)
  local noWall, species4, cells4 = cellSetUp(0, true, false)
  cells4:bounce_back{ species = { species4[1], species4[2] } }
  expect("wall", function() noWall:restore("out_test_restart/cells.h5") end)
  local noBounce = cellSetUp(0, true, true)
  expect("add it with cells:bounce_back{...}", function() noBounce:restore("out_test_restart/cells.h5") end)
end
print("cells and walls restart ok")

-- 3. a population named with spaces, and a restore from inside a step is refused unchanged
do
  local sim = hd.Simulation{ box = { 12, 12, 12 }, dt = 0.002, seed = 5, threads = 1 }
  local m = sim:add_species{ name = "membrane" }
  sim:add_cells{ name = "red cells", mesh = mesh, species = m, parameters = params, centers = { { 6, 6, 6 } } }
  sim:run(5)
  sim:checkpoint("out_test_restart/spaced.h5")
  local again = hd.Simulation{ box = { 12, 12, 12 }, dt = 0.002, seed = 5, threads = 1 }
  local m2 = again:add_species{ name = "membrane" }
  local cells2 = again:add_cells{ name = "red cells", mesh = mesh, species = m2, parameters = params, centers = { { 6, 6, 6 } } }
  again:restore("out_test_restart/spaced.h5")
  assert(again.step == 5 and cells2:count() == 1)
  local other = hd.Simulation{ box = { 12, 12, 12 }, dt = 0.002, seed = 5, threads = 1 }
  local m3 = other:add_species{ name = "membrane" }
  other:add_cells{ name = "red", mesh = mesh, species = m3, parameters = params, centers = { { 6, 6, 6 } } }
  expect("cell population 1 of the checkpoint is 'red cells' (1 cells of 200 vertices), the simulation's is 'red'",
         function() other:restore("out_test_restart/spaced.h5") end)
  local before = fingerprint(again, { m2 })
  again:every(1, function(s) s:restore("out_test_restart/spaced.h5") end, "before_forces")
  expect("restore", function() again:run(1) end)
  assert(fingerprint(again, { m2 }) == before, "a refused restore changed the state")
end
print("named populations ok")
