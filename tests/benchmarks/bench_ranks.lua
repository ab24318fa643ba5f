-- Benchmark: a Groot-Warren fluid (rho 3, a 25, gamma 4.5, kBT 1, rc 1, dt 0.01) on the ranks of
-- this run; the same command under mpirun with other rank and thread counts gives the scaling.
--
--   hemodpd tests/benchmarks/bench_ranks.lua [particles] [threads] [steps]
--   mpirun --bind-to none -np 2 hemodpd tests/benchmarks/bench_ranks.lua 32000 1
--
-- Prints particle-steps per second over the whole system (best of 3 repeats) and rank 0's
-- component timings per particle-step of the whole system.
local hd = require "hemodpd"
local n = tonumber(arg and arg[1]) or 32000
local threads = tonumber(arg and arg[2]) or 1
local steps = tonumber(arg and arg[3]) or 300
local L = (n / 3) ^ (1 / 3)
local sim = hd.Simulation{ box = { L, L, L }, dt = 0.01, seed = 5, threads = threads }
local f = sim:add_species{ name = "fluid" }
sim:add_interaction("dpd", f, f, { a = 25, gamma = 4.5, kBT = 1, rc = 1 })
sim:fill{ species = f, count = n, kBT = 1 }
sim:run(100)
local best, timings = 0, nil
for _ = 1, 3 do
  sim:reset_timings()
  hd.mpi.barrier()
  local t0 = hd.wall_clock()
  sim:run(steps)
  hd.mpi.barrier()
  local rate = n * steps / (hd.wall_clock() - t0)
  if rate > best then best, timings = rate, sim:timings() end
end
local d = sim:domain()
print(string.format("%d particles, %d ranks x %d threads: %.3g particle-steps/s (best of 3)%s", n,
                    hd.mpi.size(), threads, best,
                    d and string.format("; rank 0 owns %d and holds %d ghosts", d.owned, d.ghosts) or ""))
for _, v in ipairs(timings) do
  print(string.format("  %-10s %-14s %6.1f ns per particle-step", v.stage, v.name,
                      v.seconds / (n * steps) * 1e9))
end
