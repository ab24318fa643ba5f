-- Every misuse raises a Lua error whose message names the function and the problem.
local hd = require "hemodpd"

local function expect(pattern, f, ...)
  local ok, err = pcall(f, ...)
  assert(not ok, "expected an error matching '" .. pattern .. "', got none")
  err = tostring(err)
  assert(err:find(pattern, 1, true), "expected '" .. pattern .. "' in: " .. err)
end

local sim = hd.Simulation{ box = {6, 6, 6}, threads = 1 }
local water = sim:add_species{ name = "water" }
sim:fill{ species = water, count = 100, kBT = 1 }
local other = hd.Simulation{ box = {6, 6, 6}, threads = 1 }
local foreign = other:add_species{ name = "water" }

local cases = {
  { "Simulation: expected a table", function() return hd.Simulation(5) end },
  { "missing required key 'box'", function() return hd.Simulation{} end },
  { "unknown key 'sede' (accepted:", function() return hd.Simulation{ box = {5, 5, 5}, sede = 1 } end },
  { "key 'box' must be a list of 3 numbers", function() return hd.Simulation{ box = {5, 5} } end },
  { "box length along y must be a positive", function() return hd.Simulation{ box = {5, -5, 5} } end },
  { "dt must be a positive", function() return hd.Simulation{ box = {5, 5, 5}, dt = -1 } end },
  { "threads must be between", function() return hd.Simulation{ box = {5, 5, 5}, threads = 0 } end },
  { "key 'seed' must be an integer", function() return hd.Simulation{ box = {5, 5, 5}, seed = 1.5 } end },
  { "key 'dt' must be a number", function() return hd.Simulation{ box = {5, 5, 5}, dt = "x" } end },
  { 'decompose must be "auto", "x", "y", "z" or "none", got "w"',
    function() return hd.Simulation{ box = {5, 5, 5}, decompose = "w" } end },
  { "grid must be 3 whole numbers of ranks per axis, >= 1, got 0",
    function() return hd.Simulation{ box = {5, 5, 5}, grid = {2, 0, 1} } end },
  { "give either decompose = \"x\" or grid, not both",
    function() return hd.Simulation{ box = {5, 5, 5}, decompose = "x", grid = {1, 1, 1} } end },
  { "Simulation:add_species: missing required key 'name'", function() return sim:add_species{} end },
  { "exists already", function() return sim:add_species{ name = "water" } end },
  { "mass must be > 0", function() return sim:add_species{ name = "x", mass = -1 } end },
  { "Simulation:fill: unknown key 'densty'", function() sim:fill{ species = water, densty = 3, kBT = 1 } end },
  { "give exactly one of 'density' or 'count'", function() sim:fill{ species = water, kBT = 1 } end },
  { "count must not be negative", function() sim:fill{ species = water, count = -5, kBT = 1 } end },
  { "missing required key 'kBT'", function() sim:fill{ species = water, count = 5 } end },
  { "missing required key 'species'", function() sim:fill{ count = 5, kBT = 1 } end },
  { "belongs to another simulation", function() sim:fill{ species = foreign, count = 5, kBT = 1 } end },
  { "no species named 'air'", function() sim:count("air") end },
  { "must be a species", function() sim:count(42) end },
  { "unknown interaction 'lj' (known: dpd, contact)", function() sim:add_interaction("lj", water, water, {}) end },
  { "dpd: missing required key 'gamma'", function() sim:add_interaction("dpd", water, water, { a = 25, kBT = 1 }) end },
  { "unknown key 'gama'", function() sim:add_interaction("dpd", water, water, { a = 25, gama = 4.5, gamma = 4.5, kBT = 1 }) end },
  { "gamma must be >= 0", function() sim:add_interaction("dpd", water, water, { a = 25, gamma = -4.5, kBT = 1 }) end },
  { "Simulation:run: the number of steps must not be negative", function() sim:run(-10) end },
  { "must be an integer", function() sim:run(2.5) end },
  { "must be an integer, got string", function() sim:run("ten") end },
  { "unknown key 'progres'", function() sim:run(1, { progres = true }) end },
  { "Simulation:every: the period must be a positive", function() sim:every(0, function() end) end },
  { "argument #3 must be a function", function() sim:every(10, 5) end },
  { "unknown stage 'before_force'", function() sim:every(10, function() end, "before_force") end },
  { "expected 100 positions, got 2", function() sim:set_positions(water, {{1, 1, 1}, {2, 2, 2}}) end },
  { "positions[1] must be a table", function() sim:set_positions(water, {5}) end },
  { "positions[2][3] must be a number", function() sim:add_particles(water, {{1, 1, 1}, {1, 1, "z"}}) end },
  { "add_particles: particle 2 has x = 1e+300, more than 1e+06 box lengths outside the periodic box",
    function() sim:add_particles(water, {{1, 1, 1}, {1e300, 1, 1}}) end },
  { "add_particles: particle 1 has a position that is not finite (y = inf)",
    function() sim:add_particles(water, {{1, math.huge, 1}}) end },
  { "must be a Simulation", function() sim.run(water, 5) end },
  { "rdf: rmax 4 exceeds half the box length", function() sim:rdf{ rmax = 4 } end },
  { "missing required key 'rmax'", function() sim:rdf{} end },
  { "the force must be a table of 3 numbers", function() sim:set_body_force(water, {1, 2}) end },
  { "write_csv: row 1 has 1 cells, the header has 2", function() hd.write_csv("out_misuse/x.csv", {"a", "b"}, {{1}}) end },
  { "hemodpd.VtuWriter: missing required key 'sim'", function() hd.VtuWriter{ folder = "out_misuse/vtu" } end },
  { "hemodpd.Trajectory: 'sim' must be a Simulation, got a number", function() hd.Trajectory{ sim = 5 } end },
  { "hemodpd.Scene: 'sim' must be a Simulation, got a Species", function() hd.Scene{ sim = water } end },
  { "hemodpd.VtuWriter: expected a table of keyword arguments", function() hd.VtuWriter(5) end },
  { "hemodpd.plot: series[1]: unknown key 'colour' (accepted: name, x, y, lo, hi, points, err",
    function() hd.plot{ path = "out_misuse/p.png", series = {{ x = {1}, y = {1}, colour = {1, 0, 0} }} } end },
  { "hemodpd.plot: vlines[1]: unknown key 'at' (accepted: x, label, dashed, color)",
    function() hd.plot{ path = "out_misuse/p.png", series = {{ x = {1}, y = {1} }}, vlines = {{ at = 1 }} } end },
  { "hemodpd.plot: hlines[1].y must be a number",
    function() hd.plot{ path = "out_misuse/p.png", series = {{ x = {1}, y = {1} }}, hlines = {{ y = "high" }} } end },
  { "plot: unknown key 'x_range'",
    function() hd.plot{ path = "out_misuse/p.png", series = {{ x = {1}, y = {1} }}, x_range = {0, 1} } end },
  { "plot: legend must be 'auto', 'upper right'",
    function() hd.plot{ path = "out_misuse/p.png", series = {{ x = {1}, y = {1} }}, legend = "middle" } end },
  { "plot: xrange must be {min, max} with min < max",
    function() hd.plot{ path = "out_misuse/p.png", series = {{ x = {1}, y = {1} }}, xrange = {1, 0} } end },
  { "plot: series 'a': err must have as many values as x",
    function() hd.plot{ path = "out_misuse/p.png", series = {{ name = "a", x = {1, 2}, y = {1, 2}, err = {1} }} } end },
  { "hemodpd.Scene: length_unit_um must be the micrometres of one model length (> 0)",
    function() hd.Scene{ sim = sim, species = { water }, length_unit_um = 0 } end },
  { "scene: scale_bar must be 'lower right'",
    function() hd.Scene{ sim = sim, species = { water }, length_unit_um = 1, scale_bar = "middle" } end },
  { "Scene: unknown key 'scalebar'", function() hd.Scene{ sim = sim, species = { water }, scalebar = 1 } end },
}
for _, case in ipairs(cases) do expect(case[1], case[2]) end

-- the failed calls left the simulation usable and unchanged
assert(sim:count() == 100)
sim:add_interaction("dpd", water, water, { a = 25, gamma = 4.5, kBT = 1 })
sim:run(5)

-- a periodic box too small for the cutoff is reported when the run starts
local tiny = hd.Simulation{ box = {1.5, 5, 5}, threads = 1 }
local t = tiny:add_species{ name = "t" }
tiny:fill{ species = t, count = 10, kBT = 1 }
tiny:add_interaction("dpd", t, t, { a = 25, gamma = 4.5, kBT = 1 })
expect("shorter than twice the interaction cutoff", function() tiny:run(1) end)

-- a refused set_positions changes nothing: the bad value is the last one, the others stay
local before = sim:positions(water)
local moved = {}
for k, x in ipairs(before) do moved[k] = { x[1] + 0.25, x[2], x[3] } end
moved[#moved] = { 1, -1e300, 1 }
expect("set_positions: position " .. #moved .. " has y = -1e+300", function() sim:set_positions(water, moved) end)
for k, x in ipairs(sim:positions(water)) do
  assert(x[1] == before[k][1] and x[2] == before[k][2] and x[3] == before[k][3], "position " .. k .. " changed")
end

-- a blow-up: the run stops at the last good step and writes it where it was told
local hot = hd.Simulation{ box = {5, 5, 5}, threads = 1, blowup_checkpoint = "out_misuse/blowup.h5" }
local hw = hot:add_species{ name = "w" }
hot:fill{ species = hw, density = 3, kBT = 1 }
hot:add_interaction("dpd", hw, hw, { a = 25, gamma = 4.5, kBT = 1 })
hot:run(2)
local hv = hot:velocities(hw)
hv[7] = { 1e6, 0, 0 }
hot:set_velocities(hw, hv)
local hx = hot:positions(hw)
expect("the last good one, written to 'out_misuse/blowup.h5'", function() hot:run(10) end)
assert(hot.step == 2, "back at the last good step, got " .. hot.step)
assert(hot:positions(hw)[7][1] == hx[7][1], "positions as they were")
hot:restore("out_misuse/blowup.h5")
assert(hot.step == 2 and hot:velocities(hw)[7][1] == 1e6)

-- an error inside a callback ends run with the callback's file:line
local h = sim:every(2, function(s)
  if s.step >= 10 then error("callback gave up") end
end)
local ok, err = pcall(sim.run, sim, 100)
assert(not ok)
assert(err:find("test_misuse.lua:%d+: callback gave up"), "callback position: " .. err)
assert(sim.step == 10, "the run stopped at the failing step, got " .. sim.step)
h:remove()
-- a misuse inside a callback names the callback's line too
sim:every(1, function(s) s:fill{ species = water, count = 1 } end)
ok, err = pcall(sim.run, sim, 3)
assert(not ok and err:find("test_misuse.lua:%d+: Simulation:fill: missing required key 'kBT'"), err)
-- one rank without mpirun: no decomposition, whatever decompose says
assert(hd.mpi.size() == 1 and hd.mpi.rank() == 0, "one rank without mpirun")
assert(sim:domain() == nil and hd.Simulation{ box = {5, 5, 5}, decompose = "y" }:domain() == nil,
       "no domain on one rank")
print(#cases .. " misuse cases ok")
