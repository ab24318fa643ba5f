-- The Shardlow sweep (core/forces/pair/shardlow_sweep.hpp) over the ranks of mpirun: two species
-- whose mutual pair (gamma = 200, gamma dt / m = 2: the velocity-Verlet force breaks down there)
-- is swept, cut over the ranks, against the same fluid whole on every rank (decompose = "none").
-- Each rank sweeps its own pairs and sends the ghosts' changes to their owners, so the pairs of
-- two ranks that share a particle are swept side by side: not the whole run's trajectory, but the
-- same physics. Checked: the total momentum kept to round-off, and the mean temperature of each
-- run at kBT within 2% (measured 2026-12-22 on 2 ranks: 0.996 decomposed, 0.991 whole, for 1000
-- steps after 300; four seeds of a like fluid scattered by 0.6%).
local hd = require "hemodpd"
assert(hd.mpi.size() > 1, "run under mpirun -np 2 or more")

local function run(decompose)
  local sim = hd.Simulation{ box = { 12, 8, 8 }, dt = 0.01, seed = 3, threads = 1, decompose = decompose }
  local a, b = sim:add_species{ name = "a" }, sim:add_species{ name = "b" }
  sim:fill{ species = a, density = 1.5, kBT = 1 }
  sim:fill{ species = b, density = 1.5, kBT = 1 }
  sim:add_interaction("dpd", a, a, { a = 25, gamma = 4.5, kBT = 1 })
  sim:add_interaction("dpd", b, b, { a = 25, gamma = 4.5, kBT = 1 })
  sim:add_interaction("dpd", a, b, { a = 25, gamma = 200, kBT = 1, dissipation = "shardlow" })
  sim:run(300)
  local T = 0
  for _ = 1, 100 do
    sim:run(10)
    T = T + sim:temperature() / 100
  end
  local px, py, pz = sim:momentum()
  return T, math.max(math.abs(px), math.abs(py), math.abs(pz))
end

local decomposedT, decomposedP = run(nil)
local wholeT, wholeP = run("none")
if hd.mpi.rank() == 0 then
  print(string.format("temperature %.4f decomposed, %.4f whole; momentum %.2g, %.2g", decomposedT, wholeT,
                      decomposedP, wholeP))
end
assert(decomposedP < 1e-9 and wholeP < 1e-9, "momentum not kept: " .. decomposedP .. ", " .. wholeP)
assert(math.abs(decomposedT - 1) < 0.02, "decomposed temperature " .. decomposedT)
assert(math.abs(wholeT - 1) < 0.02, "whole temperature " .. wholeT)
print("decomposed shardlow ok")
