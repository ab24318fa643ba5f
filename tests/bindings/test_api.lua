-- The contract API of the foundation: build, fill, interact, call back, run, observe.
local hd = require "hemodpd"

local sim = hd.Simulation{ box = {8, 8, 8}, periodic = {true, true, true},
                           dt = 0.01, seed = 7, threads = 2 }
local water = sim:add_species{ name = "water", mass = 1 }
sim:fill{ species = water, density = 3, kBT = 1 }
sim:add_interaction("dpd", water, water, { a = 25, gamma = 4.5, kBT = 1, rc = 1, k = 1 })
assert(sim:count() == 1536 and sim:count(water) == 1536, "count")
assert(tostring(water):find("water"), "species tostring")
assert(water.name == "water" and water.mass == 1, "species fields")
assert(sim:species("water") == water, "species lookup")

local seen = {}
local h = sim:every(100, function(s)
  seen[#seen + 1] = s.step
  assert(s:temperature() > 0.5 and s:pressure() > 10)
end)
sim:run(300)
assert(#seen == 3 and seen[1] == 100 and seen[3] == 300, "every: " .. table.concat(seen, ","))
assert(sim.step == 300, "step")
assert(math.abs(sim.time - 3.0) < 1e-9, "time")
assert(h:remove() == true, "remove")
sim:run(100)
assert(#seen == 3, "a removed callback is not called")

local px, py, pz = sim:momentum()
assert(math.abs(px) < 1e-9 and math.abs(py) < 1e-9 and math.abs(pz) < 1e-9, "momentum")

-- positions and velocities by id, written back unchanged
local x, v = sim:positions(water), sim:velocities(water)
assert(#x == 1536 and #x[1] == 3, "positions shape")
for _, p in ipairs(x) do
  for a = 1, 3 do assert(p[a] >= 0 and p[a] < 8, "wrapped") end
end
local ids = sim:ids(water)
assert(ids[1] == 0 and ids[#ids] == 1535, "ordered by id")
sim:set_positions(water, x)
sim:set_velocities(water, v)
local x2 = sim:positions(water)
assert(x2[17][2] == x[17][2], "round trip")

-- a particle moved by hand moves
x[1] = {1.5, 2.5, 3.5}
sim:set_positions(water, x)
local x3 = sim:positions(water)
assert(x3[1][1] == 1.5 and x3[1][3] == 3.5, "set_positions")

-- observables
local T = sim:temperature()
assert(T > 0.9 and T < 1.1, "temperature " .. T)
assert(sim:kinetic_energy() > 0 and sim:potential_energy() > 0)
local g = sim:rdf{ a = water, rmax = 3, bins = 30 }
assert(#g.r == 30 and #g.g == 30)
assert(g.g[1] < 0.5 and math.abs(g.g[30] - 1) < 0.1, "rdf shape")
local msd = sim:track_msd(water)
sim:run(50)
assert(msd:value() > 0 and math.abs(msd:elapsed() - 0.5) < 1e-9, "msd")

-- body force per species and a second species
local oil = sim:add_species{ name = "oil", mass = 2 }
sim:add_particles(oil, {{1, 1, 1}, {2, 2, 2}}, {{0, 0, 0}, {0, 0, 0}})
sim:add_interaction("dpd", water, oil, { a = 40, gamma = 4.5, kBT = 1 })
sim:add_interaction("dpd", oil, oil, { a = 25, gamma = 4.5, kBT = 1 })
sim:set_body_force(oil, {0.5, 0, 0})
local fx, fy, fz = sim:body_force(oil)
assert(fx == 0.5 and fy == 0 and fz == 0)
sim:run(10)
assert(sim:count(oil) == 2 and sim:count() == 1538)

-- the registered pair forces, and the contact force from Lua
local kinds = {}
for _, f in ipairs(hd.pair_forces()) do kinds[f.name] = f.keys end
assert(kinds.dpd and kinds.contact and kinds.contact:find("sigma"), "pair_forces")
-- a bad contact call on a fresh simulation leaves no contact force behind
do
  local other = hd.Simulation{ box = { 4, 4, 4 }, threads = 1 }
  local w = other:add_species{ name = "w" }
  other:add_interaction("dpd", w, w, { a = 25, gamma = 4.5, kBT = 1 })
  other:add_particles(w, { { 1, 1, 1 }, { 1.5, 1, 1 } })
  assert(not pcall(other.add_interaction, other, "contact", w, w, { epsilon = -1, sigma = 0.3 }))
  other:run(1)
  for _, t in ipairs(other:timings()) do assert(t.name ~= "contact", "a failed add_interaction left a contact force") end
end
sim:add_interaction("contact", oil, oil, { epsilon = 1, sigma = 0.3 })
local ok, err = pcall(sim.add_interaction, sim, "contact", oil, oil, { epsilon = 1, sigam = 0.3 })
assert(not ok and tostring(err):find("unknown key 'sigam'"), tostring(err))
sim:run(2)

-- callbacks with an order and a name; timings per part of the step
local order = {}
local second = sim:every(1, function() order[#order + 1] = "second" end, { stage = "end_of_step", order = 600, name = "second" })
local first = sim:every(1, function() order[#order + 1] = "first" end, { order = 100, name = "first" })
sim:reset_timings()
sim:run(3)
assert(table.concat(order, ",") == "first,second,first,second,first,second", table.concat(order, ","))
assert(second:remove() and first:remove() and not first:remove())
local seen = {}
for _, t in ipairs(sim:timings()) do seen[t.name .. "@" .. t.stage] = t end
assert(seen["dpd@forces"] and seen["dpd@forces"].calls == 3 and seen["dpd@forces"].seconds > 0, "dpd timing")
assert(seen["integrator@integrate"].calls == 6, "integrator timing")
assert(seen["first@end_of_step"].calls == 3, "callback timing")
local t = sim:timings()
for k = 2, #t do assert(t[k - 1].seconds >= t[k].seconds, "timings sorted") end
ok, err = pcall(sim.every, sim, 1, function() end, { stage = "after_forces", ordr = 1 })
assert(not ok and tostring(err):find("unknown key 'ordr'"), tostring(err))
ok, err = pcall(sim.every, sim, 1, function() end, { stage = "later" })
assert(not ok and tostring(err):find("unknown stage 'later'"), tostring(err))
-- a writer attached with every = n detaches
local writer = hd.VtuWriter{ sim = sim, folder = "out_test_api/vtu", species = { oil }, every = 1 }
sim:run(2)
assert(writer:frames() == 2)
assert(writer:remove() and not writer:remove())
sim:run(2)
assert(writer:frames() == 2, "detached writer wrote")
-- a restarted series goes on after an earlier run's frames: numbered after them, all in the .pvd
do
  local earlier = writer:times()
  assert(#earlier == 2 and earlier[2] > earlier[1])
  local again = hd.VtuWriter{ sim = sim, folder = "out_test_api/vtu", species = { oil }, earlier_times = earlier }
  assert(again:write():find("particles_000002.vtu", 1, true), "the next frame's number")
  local f = assert(io.open(again:pvd()))
  local pvd = f:read("a")
  f:close()
  local listed = 0
  for _ in pvd:gmatch("<DataSet") do listed = listed + 1 end
  assert(listed == 3 and pvd:find("particles_000000.vtu", 1, true), pvd)
  local ok, err = pcall(hd.VtuWriter, { sim = sim, folder = "out_test_api/vtu", species = { oil }, earlier_times = { 1, "x" } })
  assert(not ok and tostring(err):find("earlier_times[2] must be a number", 1, true), tostring(err))
  ok, err = pcall(hd.VtuWriter, { sim = sim, folder = "out_test_api/vtu", species = { oil }, earlier_times = { 2, 1 } })
  assert(not ok and tostring(err):find("must be finite and in order", 1, true), tostring(err))
end

-- CSV output through a temporary file
hd.write_csv("out_test_api/table.csv", {"r", "g"}, {{0.5, 1.25}, {1.0, 0.75}})
local f = assert(io.open("out_test_api/table.csv"))
local text = f:read("a")
f:close()
assert(text == "r,g\n0.5,1.25\n1,0.75\n", "csv: " .. text)
assert(hd.versions():find("HDF5") and hd.versions():find("VTK"), "versions")
print("api ok")
