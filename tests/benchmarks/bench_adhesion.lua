-- Benchmark: the adhesion experiment's set-up (a white cell with receptors in shear flow over a
-- wall of ligands) against the plain solvent of the same particle count, alternately in the
-- same run; medians of the repeats.
--
--   hemodpd tests/benchmarks/bench_adhesion.lua [threads] [steps] [repeats]
--
-- The channel, cell, fluids, walls, contact and kinetics are scripts/experiments/adhesion.lua's
-- at its defaults (16 um high, 24 x 24 um periodic, a cell of 8 um with 162 vertices and 90
-- receptors in 30 patches, ligands every 0.5 um on the lower wall, 1 model length = 1.5 um),
-- at the point k_on/shear 100, k_off/shear 1 (stop-and-go: bonds form and break all the time).
-- Particle-steps per second count the fluid and the membrane vertices, not the walls' frozen
-- particles.
local hd = require "hemodpd"
local here = (arg and arg[0] or ""):match("^(.*/)") or "./"  -- this folder
local bench = dofile(here .. "bench_common.lua")
local fluids = require "hemodpd.fluids"
local threads, steps, repeats = bench.arguments(2, 200, 3)

local kBT, rho, dt, lengthUnit = 0.0945, 3, 0.002, 1.5
local solvent = fluids.dpd(fluids.blood_solvent, { kBT = kBT })
local eta = fluids.blood_solvent.viscosity
local units = fluids.plasma_units{ viscosity = eta, kBT = kBT, length_um = lengthUnit }
local function um(x) return x / lengthUnit end
local H, L, R, rc = um(16), um(24), um(4), solvent.rc
local Vm = units:to_model(1.5e-3, "m/s")
local shear = 4 * Vm / H

local function whiteCell()
  local sim = hd.Simulation{ box = { L, L, H + 2 * rc }, dt = dt, seed = 7, threads = threads,
                             skin = fluids.blood_solvent.skin }
  local plasma, cytosol = sim:add_species{ name = "plasma" }, sim:add_species{ name = "cytosol" }
  fluids.interact(sim, { plasma, cytosol }, solvent)
  local wall = sim:add_wall{ shape = hd.walls.channel{ axis = "z", lower = rc, upper = rc + H }, fluid = plasma, density = rho }
  local membrane = sim:add_species{ name = "membrane" }
  local mesh = hd.mesh.icosphere{ subdivisions = 2, radius = R }
  local cells = sim:add_cells{ name = "wbc", mesh = mesh, species = membrane,
                               parameters = hd.rbc_parameters{ units = units, mesh = mesh, model = "wbc" },
                               centers = { { L / 2, L / 2, rc + R + um(0.4) } }, forces = "springs,bending,area_volume" }
  fluids.cells_in_fluid{ sim = sim, cells = cells, outer = plasma, inner = cytosol, membrane = membrane, kBT = kBT,
                         density = rho, viscosity = eta, walls = { wall } }
  wall:add_contact{ species = membrane, epsilon = 10 * kBT, sigma = um(0.3) }
  local force = 8 * eta * Vm / (rho * H * H)
  sim:set_body_force(plasma, { force, 0, 0 })
  sim:set_body_force(cytosol, { force, 0, 0 })
  local reach = um(0.6) - um(0.3)
  sim:add_adhesion{ cells = cells, receptors = { count = 90, patches = 30 },
                    ligands = { wall = wall, spacing = um(0.5), region = { upper = { L, L, rc + H / 2 } } },
                    k_on = 100 * shear, k_off = 1 * shear, sigma_on = 2 * kBT / reach ^ 2, sigma_off = 2 * kBT / reach ^ 2,
                    l0 = um(0.3), k_s = units:to_model(2e-4, "N/m"), d_on = um(0.6), d_off = um(0.9), kBT = kBT }
  return sim, sim:count(plasma) + sim:count(cytosol) + sim:count(membrane), sim:count(membrane)
end

local a, na, nvertices = whiteCell()
local ma, mb = bench.against_plain_solvent(a, na, threads, solvent, kBT, steps, repeats)
print(string.format("threads %d, %d steps x %d repeats", threads, steps, repeats))
print(string.format("white cell rolling in a channel: %d particles (fluid and %d vertices): %.3g particle-steps/s, %.2f ms per step",
                    na, nvertices, ma, 1e3 * na / ma))
print(string.format("plain solvent (%d particles): %.3g particle-steps/s", na, mb))
print(string.format("ratio %.2f", ma / mb))
