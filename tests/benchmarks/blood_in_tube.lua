-- The blood-in-tubes set-up the benchmark (bench_blood_tube.lua) and the fingerprint
-- (fingerprint_blood.lua) share: red cells of 500 vertices packed by hd.pack_cells at a tube
-- hematocrit in a tube of diameter D (1 model length = 1 um) with inner and outer fluid (the
-- blood model's solvent), bounce-back, the no-slip coupling at the experiment's reach (1 um),
-- the springs, bending and area/volume terms, the contact force between cells, within a cell
-- beyond its edges and with the wall, and a body force. Loaded with dofile; returns
-- function(D, Ht, threads, membraneViscosity) -> a table {sim, plasma, cytosol, membrane, cells,
-- placed}. With membraneViscosity, an add_cells viscosity_integration ("implicit", the
-- experiment's default since 2026-12-25, or "exact", the edge sweep), the cells also have the
-- experiment's membrane viscosity (eta_m = 0.022 Pa s in the experiment's time unit); without it
-- they have not.
local hd = require "hemodpd"
local fluids = require "hemodpd.fluids"

local kBT, rho = 0.0945, 3
local solvent = fluids.blood_solvent.dpd
local units = hd.Units{ length_um = 1, model_length = 1, temperature = 310, model_kBT = kBT, time = 1e-2 }
local cell = hd.mesh.biconcave{ vertices = 500, diameter = 7.82 }
local params = hd.rbc_parameters{ units = units, mesh = cell }
-- the experiment's time unit (its solvent is plasma of 1.2 mPa s), for the membrane viscosity's gammas
local flowUnits = fluids.plasma_units{ viscosity = fluids.blood_solvent.viscosity, kBT = kBT }
local viscousParams = hd.rbc_parameters{ units = flowUnits, mesh = cell, membrane_viscosity = 0.022 }

return function(D, Ht, threads, membraneViscosity)
  local R = D / 2
  local count = math.max(1, math.floor(Ht * math.pi * R * R * math.max(20, D) / cell:volume() + 0.5))
  local length = count * cell:volume() / (Ht * math.pi * R * R)
  local side = D + 2 * 1.5 + 1
  local c = side / 2
  local shape = hd.walls.cylinder{ axis = "x", center = { 0, c, c }, radius = R }
  local packing = hd.pack_cells{ mesh = cell, parameters = params, shape = shape, box = { length, side, side },
                                 count = count, seed = 3, threads = threads }
  assert(packing.complete, tostring(packing))
  local sim = hd.Simulation{ box = { length, side, side }, dt = 0.002, seed = 5, threads = threads,
                             skin = fluids.blood_solvent.skin }  -- as the experiment
  local plasma = sim:add_species{ name = "plasma" }
  local cytosol = sim:add_species{ name = "cytosol" }
  local membrane = sim:add_species{ name = "membrane" }
  fluids.interact(sim, { plasma, cytosol }, solvent)
  local wall = sim:add_wall{ shape = shape, fluid = plasma, density = rho }
  local cells = sim:add_cells{ name = "rbc", mesh = cell, species = membrane, packing = packing,
                               parameters = membraneViscosity and viscousParams or params,
                               forces = "springs,bending,area_volume" .. (membraneViscosity and ",viscosity" or ""),
                               viscosity_integration = membraneViscosity or "verlet" }
  fluids.cells_in_fluid{ sim = sim, cells = cells, outer = plasma, inner = cytosol, membrane = membrane,
                         walls = { wall }, coupling_rc = 1.0 }  -- the experiment's (1 um)
  local contact = { epsilon = 10 * kBT, sigma = 0.45 }
  -- as the experiment: also between the faces of one cell (vertices that share no edge)
  sim:add_interaction("contact", membrane, membrane, { epsilon = contact.epsilon, sigma = contact.sigma,
                                                      same_cell_beyond_edges = true })
  sim:add_interaction("contact", membrane, wall:species(), contact)
  for _, f in ipairs{ plasma, cytosol } do sim:set_body_force(f, { 0.2, 0, 0 }) end
  return { sim = sim, plasma = plasma, cytosol = cytosol, membrane = membrane, cells = cells, placed = packing.placed }
end
