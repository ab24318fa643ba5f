-- A checkpoint written on some number of ranks (test_decomposed_fluid.lua's decomposed_2.h5,
-- or the file given) restored on the ranks of this run: every particle once, the same state,
-- and a continuation that keeps the temperature and the momentum.
local hd = require "hemodpd"
local file = arg[1] or "decomposed_2.h5"
local sim = hd.Simulation{ box = { 12, 8, 8 }, dt = 0.01, seed = 3, threads = 1 }
local f = sim:add_species{ name = "fluid" }
sim:add_interaction("dpd", f, f, { a = 25, gamma = 4.5, kBT = 1, rc = 1 })
sim:fill{ species = f, density = 3, kBT = 1 }
local n = sim:count()
sim:restore(file)
assert(sim:count() == n, "restored " .. sim:count() .. " particles, the file has " .. n)
local ids = sim:ids()
for i = 1, n do assert(ids[i] == i - 1, "id " .. (i - 1) .. " missing or duplicated") end
-- the file read whole on one rank gives the same state
local whole = hd.Simulation{ box = { 12, 8, 8 }, dt = 0.01, seed = 3, threads = 1, decompose = "none" }
local fw = whole:add_species{ name = "fluid" }
whole:add_interaction("dpd", fw, fw, { a = 25, gamma = 4.5, kBT = 1, rc = 1 })
whole:fill{ species = fw, density = 3, kBT = 1 }
whole:restore(file)
local a, b = sim:positions(f), whole:positions(fw)
for i = 1, n do
  for k = 1, 3 do assert(a[i][k] == b[i][k], "particle " .. i .. " restored elsewhere") end
end
assert(math.abs(sim:potential_energy() - whole:potential_energy()) < 1e-9 * whole:potential_energy(),
       "potential energy over the ranks against whole")
local p0 = { sim:momentum() }
local T = 0
for _ = 1, 10 do
  sim:run(30)
  T = T + sim:temperature() / 10
end
local p1 = { sim:momentum() }
for k = 1, 3 do assert(math.abs(p1[k] - p0[k]) < 1e-9, "momentum drifted by " .. (p1[k] - p0[k])) end
-- 10 samples of 2304 particles: the mean is 1 within about 0.006 (and the integrator's 0.5%)
assert(math.abs(T - 1) < 0.04, "temperature " .. T .. " after the restore, kBT 1")
print(string.format("%s restored on %d ranks: %d particles, T %.4f over 300 steps", file,
                    hd.mpi.size(), n, T))
