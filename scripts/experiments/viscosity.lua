-- Shear viscosity from reverse-Poiseuille flow (Backer et al. 2005): in a periodic box a body
-- force +f along x acts on the lower half (z < L/2) and -f on the upper half; each half
-- develops a Poiseuille profile, and eta = 2 rho f / (v''_upper - v''_lower) from parabolas
-- fitted to the two halves. Measured for the Groot-Warren fluid and for the blood model's
-- solvent (Fedosov et al.), in model units, with the standard error from independent blocks.
--
--   hemodpd scripts/experiments/viscosity.lua [output folder] [quick] [key=value ...]
--
-- `help` as the first argument lists the parameters (seed, threads, blocks, block_steps).
--
-- Writes to the output folder (default out/viscosity):
--   viscosity.csv                 fluid,viscosity,uncertainty   (a contract: rows groot_warren
--                                 and blood_solvent)
--   profile_<fluid>.csv           position,density,velocity_x,... and the fitted parabola
--   profile_<fluid>.png           the profile with the fit
--   run.json                      how the run was made
local hd = require "hemodpd"
local flow = require "hemodpd.flow"
local recipes = require "hemodpd.fluids"
local experiment = require "hemodpd.experiment"

local run = experiment.start{
  name = "viscosity", script = "scripts/experiments/viscosity.lua",
  summary = "shear viscosity of the Groot-Warren fluid and the blood solvent (reverse Poiseuille)",
  positional = { { "out", "out/viscosity", "output folder" } },
  words = { quick = "a narrower box and 8 blocks of 1000 steps (about a minute)" },
  parameters = {
    { "blocks", 0, "", "independent blocks of the average (0: 10, quick 8)", min = 0 },
    { "block_steps", 0, "", "steps per block (0: 2000, quick 1000)", min = 0 },
  },
  seed = 11, threads = 0,
}
if not run then return end
local out, quick = run.out, run.words.quick

-- The flow needs about 5 relaxation times rho h^2 / (pi^2 eta) (h the half-width) to become
-- steady before the profile is sampled: 35 time units for the Groot-Warren fluid here, well
-- under one for the far more viscous blood solvent.
local fluids = {
  { name = "groot_warren", label = "Groot-Warren fluid",
    dpd = recipes.groot_warren.dpd, density = 3, dt = 0.01,
    box = { 10, 10, 20 }, force = 0.05, equilibrate = 20000, blocks = 10, block_steps = 2000 },
  { name = "blood_solvent", label = "blood model solvent",
    dpd = recipes.blood_solvent.dpd, density = 3, dt = 0.005,
    box = { 10, 10, 20 }, force = 0.3, equilibrate = 2000, blocks = 10, block_steps = 2000 },
}
if quick then
  -- a narrower box relaxes 3 times faster
  fluids[1].box, fluids[1].equilibrate = { 10, 10, 12 }, 8000
  for _, f in ipairs(fluids) do f.blocks, f.block_steps = 8, 1000 end
end
for _, f in ipairs(fluids) do
  if run.parameters.blocks > 0 then f.blocks = run.parameters.blocks end
  if run.parameters.block_steps > 0 then f.block_steps = run.parameters.block_steps end
end

local rows = {}
for _, f in ipairs(fluids) do
  local sim = hd.Simulation{ box = f.box, dt = f.dt, seed = run.parameters.seed, threads = run:threads() }
  run:record(sim)
  local solvent = sim:add_species{ name = "solvent" }
  sim:add_interaction("dpd", solvent, solvent, f.dpd)
  sim:fill{ species = solvent, density = f.density, kBT = f.dpd.kBT }
  hd.ReversePoiseuille{ sim = sim, species = solvent, force = f.force, flow = "x", across = "z" }
  local L = f.box[3]
  local skip = f.dpd.rc  -- the profile is smoothed over about one cutoff at the force jumps
  local started = os.clock()
  sim:run(f.equilibrate)
  local total = hd.Profile{ sim = sim, species = solvent, axis = "z", bins = 40, every = 5 }
  local block = hd.Profile{ sim = sim, species = solvent, axis = "z", bins = 40, every = 5 }
  local etas = {}
  for b = 1, f.blocks do
    block:reset()
    sim:run(f.block_steps)
    etas[b] = flow.reverse_poiseuille_viscosity(block:result(), "velocity_x", f.force, 1, L, skip)
  end
  local eta, err = flow.mean_and_error(etas)
  local result = total:result()
  local etaAll = flow.reverse_poiseuille_viscosity(result, "velocity_x", f.force, 1, L, skip)
  print(string.format("%-14s eta = %.4f +- %.4f (whole run %.4f), %d particles, %.0f s", f.name, eta,
                      err, etaAll, sim:count(), os.clock() - started))
  rows[#rows + 1] = { f.name, eta, err }

  -- the profile and the parabolas of the whole run
  local _, lowFit, lowMid = flow.curvature(result, "velocity_x", skip, L / 2 - skip)
  local _, upFit, upMid = flow.curvature(result, "velocity_x", L / 2 + skip, L - skip)
  local fit, csv = {}, {}
  for k, z in ipairs(result.position) do
    local c, m = lowFit, lowMid
    if z >= L / 2 then c, m = upFit, upMid end
    local u = z - m
    fit[k] = c[1] + c[2] * u + c[3] * u * u
    csv[k] = { z, result.density[k], result.velocity_x[k], fit[k] }
  end
  hd.write_csv(out .. "/profile_" .. f.name .. ".csv", { "position", "density", "velocity_x", "fit" }, csv)
  hd.plot{ path = out .. "/profile_" .. f.name .. ".png",
           title = string.format("%s: reverse Poiseuille, eta = %.3f +- %.3f", f.label, eta, err),
           xlabel = "z (model units)", ylabel = "v_x (model units)",
           series = { { name = "measured", x = result.position, y = result.velocity_x, points = true },
                      { name = "parabolas", x = result.position, y = fit } } }
end
hd.write_csv(out .. "/viscosity.csv", { "fluid", "viscosity", "uncertainty" }, rows)
print("wrote " .. out .. "/viscosity.csv")
local results = {}
for _, r in ipairs(rows) do results[r[1]] = { viscosity = r[2], uncertainty = r[3] } end
run:finish{ results = results }
