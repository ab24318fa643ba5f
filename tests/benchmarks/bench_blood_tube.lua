-- Benchmark: blood in a tube (the blood-in-tubes experiment's set-up) against the plain solvent
-- of the same particle count, alternately in the same run; medians of the repeats.
--
--   hemodpd tests/benchmarks/bench_blood_tube.lua [threads] [steps] [repeats] [diameter_um] [hematocrit]
--                                               [no_membrane_viscosity | edge_sweep_membrane_viscosity]
--
-- Blood: red cells of 500 vertices packed by hd.pack_cells at the hematocrit (default 0.45) in a
-- tube of the diameter (default 20 um; 1 model length = 1 um) with inner and outer fluid (the
-- blood model's solvent), bounce-back, the no-slip coupling, the springs, bending and area/volume
-- terms, the experiment's default membrane viscosity (each cell's network solved at once; the
-- words no_membrane_viscosity and edge_sweep_membrane_viscosity leave it out and integrate it edge
-- by edge, as the experiment's departures of those names do), the
-- contact force between cells and with the wall, and a body force; the plain solvent:
-- alone in a periodic box holding as many particles as the tube's fluid and vertices together.
-- Prints particle-steps per second (membrane vertices counted as particles, wall particles not)
-- and the ratio.
local hd = require "hemodpd"
local here = (arg and arg[0] or ""):match("^(.*/)") or "./"  -- this folder
local bench = dofile(here .. "bench_common.lua")
local fluids = require "hemodpd.fluids"
local threads, steps, repeats, D, Ht = bench.arguments(2, 200, 3, 20, 0.45)

local kBT = 0.0945
local solvent = fluids.blood_solvent.dpd
local bloodSetUp = dofile(here .. "blood_in_tube.lua")
local integration = "implicit"
for _, a in ipairs(arg or {}) do
  if a == "no_membrane_viscosity" then integration = nil end
  if a == "edge_sweep_membrane_viscosity" then integration = "exact" end
end

local function bloodInTube()
  local b = bloodSetUp(D, Ht, threads, integration)
  local sim = b.sim
  return sim, sim:count(b.plasma) + sim:count(b.cytosol) + sim:count(b.membrane), b.placed, sim:count(b.membrane)
end

local a, na, ncells, nvertices = bloodInTube()
local ma, mb = bench.against_plain_solvent(a, na, threads, solvent, kBT, steps, repeats)
print(string.format("threads %d, %d steps x %d repeats, %s", threads, steps, repeats,
                    integration == "implicit" and "with the membrane viscosity (each cell's network solved at once)" or
                    integration == "exact" and "with the membrane viscosity (edge sweep)" or "no membrane viscosity"))
print(string.format("blood, D = %g um, Ht = %.2f: %d cells, %d particles (fluid and %d vertices): %.3g particle-steps/s, %.2f ms per step",
                    D, Ht, ncells, na, nvertices, ma, 1e3 * na / ma))
print(string.format("plain solvent (%d particles): %.3g particle-steps/s", na, mb))
print(string.format("ratio %.2f (target >= 0.5)", ma / mb))
