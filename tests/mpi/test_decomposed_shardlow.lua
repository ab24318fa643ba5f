-- The Shardlow sweep (core/forces/pair/shardlow_sweep.hpp) under mpirun: refused over several
-- ranks, with a message that says why (the pairs of two ranks that share a particle would be
-- relaxed side by side, from the same velocities, and their changes added: at the large gamma dt /
-- m the sweep is for, a particle's relative velocity would flip or grow instead of decaying), and
-- nothing left half made; the same simulation whole on each rank (decompose = "none") runs, keeps
-- its momentum and sits at kBT.
local hd = require "hemodpd"
assert(hd.mpi.size() > 1, "run under mpirun -np 2 or more")

local function make(decompose)
  local sim = hd.Simulation{ box = { 12, 8, 8 }, dt = 0.01, seed = 3, threads = 1, decompose = decompose }
  local a, b = sim:add_species{ name = "a" }, sim:add_species{ name = "b" }
  sim:fill{ species = a, density = 1.5, kBT = 1 }
  sim:fill{ species = b, density = 1.5, kBT = 1 }
  sim:add_interaction("dpd", a, a, { a = 25, gamma = 4.5, kBT = 1 })
  sim:add_interaction("dpd", b, b, { a = 25, gamma = 4.5, kBT = 1 })
  return sim, a, b
end

local decomposed, a, b = make(nil)
local ok, err = pcall(function()
  decomposed:add_interaction("dpd", a, b, { a = 25, gamma = 200, kBT = 1, dissipation = "shardlow" })
end)
assert(not ok and tostring(err):find("runs on one rank only", 1, true), "not refused: " .. tostring(err))
-- the refused pair was not set: a, b keep no interaction, and the run goes on without the sweep
decomposed:run(10)

local whole, wa, wb = make("none")
whole:add_interaction("dpd", wa, wb, { a = 25, gamma = 200, kBT = 1, dissipation = "shardlow" })
whole:run(300)
local T = 0
for _ = 1, 100 do
  whole:run(10)
  T = T + whole:temperature() / 100
end
local px, py, pz = whole:momentum()
assert(math.max(math.abs(px), math.abs(py), math.abs(pz)) < 1e-9, "momentum not kept")
assert(math.abs(T - 1) < 0.02, "whole temperature " .. T)
if hd.mpi.rank() == 0 then print(string.format("refused over ranks; whole on each rank: T = %.4f", T)) end
print("decomposed shardlow ok")
