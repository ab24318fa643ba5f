-- Fingerprint of a trajectory with cells: blood in a 10 um tube at Ht 0.45 (the blood-tube
-- benchmark's set-up at D = 10) run for N steps, then every position and velocity written with
-- 17 digits, so that two builds (or thread counts) can be compared with cmp or md5sum:
--
--   hemodpd tests/benchmarks/fingerprint_blood.lua [threads] [steps] [file]   (1, 3000, state.txt)
--
-- A change that should not alter results must leave the file the same.
local hd = require "hemodpd"
local fluids = require "hemodpd.fluids"
local threads = tonumber(arg[1]) or 1
local steps = tonumber(arg[2]) or 3000
local out = arg[3] or "state.txt"
local kBT, rho = 0.0945, 3
local solvent = fluids.blood_solvent.dpd
local units = hd.Units{ length_um = 1, model_length = 1, temperature = 310, model_kBT = kBT, time = 1e-2 }
local cell = hd.mesh.biconcave{ vertices = 500, diameter = 7.82 }
local params = hd.rbc_parameters{ units = units, mesh = cell }
local D, Ht = 10, 0.45
local R = D / 2
local count = math.max(1, math.floor(Ht * math.pi * R * R * 20 / cell:volume() + 0.5))
local length = count * cell:volume() / (Ht * math.pi * R * R)
local side = D + 2 * 1.5 + 1
local c = side / 2
local shape = hd.walls.cylinder{ axis = "x", center = { 0, c, c }, radius = R }
local packing = hd.pack_cells{ mesh = cell, parameters = params, shape = shape, box = { length, side, side },
                               count = count, seed = 3, threads = threads }
local sim = hd.Simulation{ box = { length, side, side }, dt = 0.002, seed = 5, threads = threads }
local plasma = sim:add_species{ name = "plasma" }
local cytosol = sim:add_species{ name = "cytosol" }
local membrane = sim:add_species{ name = "membrane" }
fluids.interact(sim, { plasma, cytosol }, solvent)
local wall = sim:add_wall{ shape = shape, fluid = plasma, density = rho }
local cells = sim:add_cells{ name = "rbc", mesh = cell, species = membrane, parameters = params, packing = packing,
                             forces = "springs,bending,area_volume" }
fluids.cells_in_fluid{ sim = sim, cells = cells, outer = plasma, inner = cytosol, membrane = membrane,
                       walls = { wall }, coupling_rc = 1.0 }
local contact = { epsilon = 10 * kBT, sigma = 0.45 }
sim:add_interaction("contact", membrane, membrane, contact)
sim:add_interaction("contact", membrane, wall:species(), contact)
for _, f in ipairs{ plasma, cytosol } do sim:set_body_force(f, { 0.2, 0, 0 }) end
sim:run(steps)
local f = io.open(out, "w")
for _, s in ipairs{ plasma, cytosol, membrane } do
  for _, p in ipairs(sim:unwrapped_positions(s)) do f:write(string.format("%.17g %.17g %.17g\n", p[1], p[2], p[3])) end
  for _, v in ipairs(sim:velocities(s)) do f:write(string.format("%.17g %.17g %.17g\n", v[1], v[2], v[3])) end
end
f:close()
