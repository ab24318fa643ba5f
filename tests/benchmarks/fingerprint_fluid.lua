-- Fingerprint of fluid trajectories without cells, the companion of fingerprint_blood.lua:
-- the Groot-Warren fluid in a periodic box, the blood solvent (rc 1.5, k 0.25) and the blood
-- solvent in a tube with walls under a body force, each run for N steps, then every position
-- and velocity written with 17 digits, so that two builds (or thread counts) can be compared
-- with cmp or md5sum:
--
--   hemodpd tests/benchmarks/fingerprint_fluid.lua [threads] [steps] [file]   (1, 1000, fluid.txt)
--
-- A change that should not alter results must leave the file the same.
local hd = require "hemodpd"
local fluids = require "hemodpd.fluids"
local threads = tonumber(arg[1]) or 1
local steps = tonumber(arg[2]) or 1000
local out = arg[3] or "fluid.txt"

local function write(f, sim, species)
  for _, p in ipairs(sim:unwrapped_positions(species)) do f:write(string.format("%.17g %.17g %.17g\n", p[1], p[2], p[3])) end
  for _, v in ipairs(sim:velocities(species)) do f:write(string.format("%.17g %.17g %.17g\n", v[1], v[2], v[3])) end
end

local f = io.open(out, "w")
do -- Groot-Warren: density 3, a 25, gamma 4.5, kBT 1, dt 0.01
  local sim = hd.Simulation{ box = { 10, 10, 10 }, dt = 0.01, seed = 3, threads = threads }
  local fluid = sim:add_species{ name = "fluid" }
  sim:add_interaction("dpd", fluid, fluid, { a = 25, gamma = 4.5, kBT = 1 })
  sim:fill{ species = fluid, count = 3000, kBT = 1 }
  sim:run(steps)
  write(f, sim, fluid)
end
do -- the blood solvent, periodic
  local sim = hd.Simulation{ box = { 12, 12, 12 }, dt = 0.002, seed = 4, threads = threads }
  local fluid = sim:add_species{ name = "fluid" }
  sim:add_interaction("dpd", fluid, fluid, fluids.blood_solvent.dpd)
  sim:fill{ species = fluid, count = 5184, kBT = 0.0945 }
  sim:run(steps)
  write(f, sim, fluid)
end
do -- the blood solvent in a tube of radius 5 under a body force
  local side = 14
  local sim = hd.Simulation{ box = { 16, side, side }, dt = 0.002, seed = 5, threads = threads }
  local plasma = sim:add_species{ name = "plasma" }
  sim:add_interaction("dpd", plasma, plasma, fluids.blood_solvent.dpd)
  sim:add_wall{ shape = hd.walls.cylinder{ axis = "x", center = { 0, side / 2, side / 2 }, radius = 5 }, fluid = plasma,
                density = 3 }
  sim:fill{ species = plasma, density = 3, kBT = 0.0945 }
  sim:set_body_force(plasma, { 0.05, 0, 0 })
  sim:run(steps)
  write(f, sim, plasma)
end
f:close()
