-- Cells in fluid from Lua: the inner fluid split off, bounce-back on the membranes, and the
-- inside test; and their errors.
local hd = require "hemodpd"
local fluids = require "hemodpd.fluids"

local units = hd.Units{ length_um = 1, model_length = 1, temperature = 310, model_kBT = 0.0945, time = 1e-2 }
local cell = hd.mesh.biconcave{ vertices = 300, relax = 100 }
local params = hd.rbc_parameters{ units = units, mesh = cell }
local sim = hd.Simulation{ box = { 14, 14, 14 }, dt = 0.002, threads = 2, seed = 4 }
local plasma = sim:add_species{ name = "plasma" }
local cytosol = sim:add_species{ name = "cytosol" }
local membrane = sim:add_species{ name = "membrane" }
local cells = sim:add_cells{ name = "rbc", mesh = cell, species = membrane, parameters = params,
                             centers = { { 7, 7, 7 } } }
sim:fill{ species = plasma, density = 3, kBT = 0.0945 }
local moved = cells:split_inside{ from = plasma, to = cytosol }
-- about density x volume of the cell (Poisson noise about 17)
assert(math.abs(moved - 3 * cell:volume()) < 60, "inside: " .. moved .. " for volume " .. cell:volume())
assert(sim:count(cytosol) == moved)
-- eq. (1): the disc is 2 x 0.405 thick at its centre and 2 x 1.26 thick 2.5 from it
assert(cells:inside(1, { 7, 7, 7.3 }) and not cells:inside(1, { 7, 7, 7.5 }), "the dimple")
assert(cells:inside(1, { 9.5, 7, 8.15 }) and not cells:inside(1, { 9.5, 7, 8.35 }), "the rim")
assert(cells:inside(1, { 9.5 - 14, 7, 8.15 + 14 }), "any periodic image")

fluids.interact(sim, { plasma, cytosol }, fluids.blood_solvent)
for _, a in ipairs{ plasma, cytosol } do
  sim:add_interaction("dpd", a, membrane, { a = 0, gamma = 20, kBT = 0.0945, rc = 1.5, k = 0.25 })
end
local bounce = cells:bounce_back{ species = { plasma, cytosol } }
sim:set_body_force(plasma, { 0.01, 0, 0 })
sim:run(500)
assert(bounce:bounces() > 0, tostring(bounce))
-- a resting cell has no crease sharp enough to move a bounce off
assert(bounce:moved_off_creases() == 0 and tostring(bounce):find("0 moved off creases", 1, true), tostring(bounce))
-- no particle changed side
local wrong = 0
for _, x in ipairs(sim:positions(cytosol)) do if not cells:inside(1, x) then wrong = wrong + 1 end end
for _, x in ipairs(sim:positions(plasma)) do if cells:inside(1, x) then wrong = wrong + 1 end end
assert(wrong == 0, wrong .. " particles on the wrong side")
-- the count in core agrees: none now, every fluid particle with the two species swapped
assert(cells:wrong_side{ outer = plasma, inner = cytosol } == 0)
assert(cells:wrong_side{ outer = cytosol, inner = plasma } == sim:count(plasma) + sim:count(cytosol))
-- one by one: every fluid particle, in the order of the ids, each with its species and the cell
-- the inside test puts it in
local count, list = cells:wrong_side{ outer = cytosol, inner = plasma, list = true }
assert(count == #list and count == sim:count(plasma) + sim:count(cytosol))
local expected = {}
for _, s in ipairs{ plasma, cytosol } do
  local positions = sim:positions(s)
  for k, id in ipairs(sim:ids(s)) do expected[id] = { species = s.name, inside = cells:inside(1, positions[k]) } end
end
for k, w in ipairs(list) do
  assert(k == 1 or w.id > list[k - 1].id, "in the order of the ids")
  local e = assert(expected[w.id], "particle " .. w.id)
  assert(w.species == e.species and (w.cell == 1) == e.inside and (w.cell == nil) == not e.inside,
         w.id .. " " .. w.species .. " " .. tostring(w.cell))
end
local none, empty = cells:wrong_side{ outer = plasma, inner = cytosol, list = true }
assert(none == 0 and #empty == 0)
assert(sim:count(cytosol) == moved)

local function expect(pattern, f)
  local ok, err = pcall(f)
  assert(not ok, "expected an error for " .. pattern)
  assert(tostring(err):find(pattern, 1, true), "expected '" .. pattern .. "' in: " .. tostring(err))
end
expect("one bounce_back per population", function() cells:bounce_back{ species = { plasma } } end)
expect("missing required key 'to'", function() cells:split_inside{ from = plasma } end)
expect("expected a table of keyword arguments", function() cells:split_inside() end)
expect("the same species", function() cells:split_inside{ from = plasma, to = plasma } end)
expect("membrane's own species", function() cells:split_inside{ from = membrane, to = plasma } end)
expect("give the fluid species", function() cells:bounce_back{} end)
expect("unknown key 'speces'", function() cells:bounce_back{ species = { plasma }, speces = 1 } end)
expect("no cell 2", function() cells:inside(2, { 1, 1, 1 }) end)
expect("missing required key 'inner'", function() cells:wrong_side{ outer = plasma } end)
expect("the same species", function() cells:wrong_side{ outer = plasma, inner = plasma } end)
expect("unknown key 'iner'", function() cells:wrong_side{ outer = plasma, inner = cytosol, iner = 1 } end)
expect("list", function() cells:wrong_side{ outer = plasma, inner = cytosol, list = 1 } end)
-- the recipes of share/lua/hemodpd/fluids.lua
assert(fluids.blood_solvent.viscosity == 64.9 and fluids.blood_solvent.dpd.k == 0.25)
assert(fluids.dpd(fluids.blood_solvent, { kBT = 0.1 }).kBT == 0.1 and fluids.blood_solvent.dpd.kBT == 0.0945)
expect("cells_in_fluid: unknown key 'inenr'", function()
  fluids.cells_in_fluid{ sim = sim, cells = cells, outer = plasma, inenr = cytosol, membrane = membrane } end)
expect("cells_in_fluid: missing required key 'inner'", function()
  fluids.cells_in_fluid{ sim = sim, cells = cells, outer = plasma, membrane = membrane } end)
-- a bad choice is refused before the simulation is touched (no fill, no split)
local plasmaBefore, cytosolBefore = sim:count(plasma), sim:count(cytosol)
expect("cells_in_fluid: across must be \"membrane\" or \"fluid\"", function()
  fluids.cells_in_fluid{ sim = sim, cells = cells, outer = plasma, inner = cytosol, membrane = membrane,
                         across = "both" } end)
assert(sim:count(plasma) == plasmaBefore and sim:count(cytosol) == cytosolBefore, "a refused call filled the box")

-- across: with "membrane" (the default) the outer and inner fluids meet only through the
-- fluid's conservative force, so one step of a plasma-cytosol pair moving apart changes the
-- plasma particle's velocity by a (1 - r / rc) dt / m along the pair, whatever the seed and the
-- relative velocity; with "fluid" the dissipative and random forces act as well.
local function crossKick(across, seed, speed)
  local s = hd.Simulation{ box = { 14, 14, 14 }, dt = 1e-4, threads = 1, seed = seed }
  local outer, inner, mem = s:add_species{ name = "plasma" }, s:add_species{ name = "cytosol" },
                            s:add_species{ name = "membrane" }
  local c = s:add_cells{ name = "rbc", mesh = cell, species = mem, parameters = params, centers = { { 7, 7, 7 } } }
  -- a pair in the corner, more than a cutoff from the cell
  s:add_particles(outer, { { 1, 1, 1 } }, { { -speed, 0, 0 } })
  s:add_particles(inner, { { 1.6, 1, 1 } }, { { speed, 0, 0 } })
  fluids.interact(s, { outer, inner }, fluids.blood_solvent)
  fluids.cells_in_fluid{ sim = s, cells = c, outer = outer, inner = inner, membrane = mem, fill = false,
                         kBT = 0.0945, across = across }
  s:run(1)
  local px = s:momentum(outer)
  return px + speed  -- the plasma particle's change of velocity along x (mass 1)
end
local a, rc = fluids.blood_solvent.dpd.a, fluids.blood_solvent.dpd.rc
local expected = -a * (1 - 0.6 / rc) * 1e-4  -- pushed away from the cytosol particle, towards -x
for _, case in ipairs{ { 1, 0.5 }, { 2, 2.0 } } do
  local kick = crossKick(nil, case[1], case[2])
  assert(math.abs(kick - expected) < 1e-3 * math.abs(expected), "across membrane: " .. kick .. " against " .. expected)
end
local kick = crossKick("fluid", 1, 0.5)
assert(math.abs(kick - expected) > 0.5 * math.abs(expected), "across fluid: " .. kick .. " against " .. expected)

-- coupling_rc: the no-slip gamma ~ rc^-4 (core/cells/fluid_coupling.hpp), the pair at that cutoff
local function coupling(rcCoupling)
  local s = hd.Simulation{ box = { 14, 14, 14 }, dt = 0.002, threads = 1, seed = 3 }
  local outer, inner, mem = s:add_species{ name = "plasma" }, s:add_species{ name = "cytosol" },
                            s:add_species{ name = "membrane" }
  local c = s:add_cells{ name = "rbc", mesh = cell, species = mem, parameters = params, centers = { { 7, 7, 7 } } }
  return fluids.cells_in_fluid{ sim = s, cells = c, outer = outer, inner = inner, membrane = mem, fill = false,
                                coupling_rc = rcCoupling }
end
local wide, narrow = coupling(nil), coupling(0.75)
assert(wide.coupling_rc == rc and narrow.coupling_rc == 0.75)
assert(math.abs(narrow.gamma / wide.gamma - (rc / 0.75) ^ 4) < 1e-9, narrow.gamma / wide.gamma)
expect("cells_in_fluid: coupling_rc must be a positive number, got -1", function() coupling(-1) end)
expect("cells_in_fluid: coupling_rc must be a positive number, got near", function() coupling("near") end)
expect("cells_in_fluid: walls[1] is not a wall (sim:add_wall)", function()
  fluids.cells_in_fluid{ sim = sim, cells = cells, outer = plasma, inner = cytosol, membrane = membrane,
                         walls = { plasma } } end)
assert(sim:count(plasma) == plasmaBefore, "a refused call filled the box")
expect("cells_in_fluid: coupling_dissipation must be \"verlet\" or \"shardlow\", got implicit", function()
  fluids.cells_in_fluid{ sim = sim, cells = cells, outer = plasma, inner = cytosol, membrane = membrane,
                         coupling_dissipation = "implicit" } end)
assert(sim:count(plasma) == plasmaBefore, "a refused call filled the box")
expect("dpd: dissipation must be \"verlet\"", function()
  sim:add_interaction("dpd", plasma, plasma, { a = 25, gamma = 4.5, kBT = 1, dissipation = "exact" }) end)

-- coupling_dissipation: at a reach of 0.5 (gamma 1900) the velocity-Verlet force breaks the
-- membrane within 300 steps of dt 0.002; the Shardlow sweep runs them, with the membrane and
-- the fluid at kBT (the membrane's 300 vertices over 20 samples: a spread of about 3%)
local function shortReach(dissipation)
  local s = hd.Simulation{ box = { 12, 12, 12 }, dt = 0.002, threads = 1, seed = 3, blowup_checkpoint = "" }
  local outer, inner, mem = s:add_species{ name = "plasma" }, s:add_species{ name = "cytosol" },
                            s:add_species{ name = "membrane" }
  local c = s:add_cells{ name = "rbc", mesh = cell, species = mem, parameters = params, centers = { { 6, 6, 6 } } }
  fluids.interact(s, { outer, inner }, fluids.blood_solvent)
  fluids.cells_in_fluid{ sim = s, cells = c, outer = outer, inner = inner, membrane = mem, kBT = 0.0945,
                         coupling_rc = 0.5, coupling_dissipation = dissipation }
  local ok = pcall(function() s:run(300) end)
  if not ok then return false end
  local membraneT, fluidT = 0, 0
  for _ = 1, 20 do
    s:run(10)
    membraneT, fluidT = membraneT + s:temperature(mem) / 20, fluidT + s:temperature(outer) / 20
  end
  return true, membraneT / 0.0945, fluidT / 0.0945
end
assert(not shortReach("verlet"), "the velocity-Verlet coupling at a reach of 0.5 ran through")
local ok, membraneT, fluidT = shortReach("shardlow")
assert(ok, "the Shardlow coupling at a reach of 0.5 broke")
assert(math.abs(membraneT - 1) < 0.12 and math.abs(fluidT - 1) < 0.03, "kBT " .. membraneT .. ", " .. fluidT)
-- fluids.plasma_units: the time unit T that makes a model viscosity eta a physical one, by hand:
-- a viscosity unit is (kBT at 310 K / model kBT) T / L^3, so T = eta_phys L^3 kBT_model / (eta kBT)
local kB = 1.380649e-23
for _, c in ipairs{ { 64.9, 1, 1.2e-3 }, { 61.2, 1.5, 1.3e-3 } } do
  local eta, L, pa = c[1], c[2], c[3]
  local u, T = fluids.plasma_units{ viscosity = eta, kBT = 0.0945, length_um = L, plasma_Pa_s = pa }
  local expected = pa * (L * 1e-6) ^ 3 * 0.0945 / (eta * kB * 310)
  assert(math.abs(T / expected - 1) < 1e-9, "time unit " .. T .. " against " .. expected)
  assert(math.abs(u:to_physical(eta, "Pa s") / pa - 1) < 1e-9, "the viscosity in Pa s")
end
assert(not pcall(fluids.plasma_units, { viscosity = 64.9, kBT = 0.0945, lenght_um = 1 }), "an unknown key ran")
assert(not pcall(fluids.plasma_units, { viscosity = 0, kBT = 0.0945 }), "a viscosity of 0 ran")
print("cells in fluid ok")
