-- Poiseuille flow in a tube (a cylindrical wall of frozen particles with bounce-back and image
-- velocities, given the fluid's viscosity so that its dissipation carries the whole viscous
-- stress) driven by a body force, against the analytic profile
-- v(r) = n f (R^2 - r^2) / (4 eta) with eta from the viscosity experiment.
--
--   hemodpd scripts/experiments/tube_flow.lua [output folder] [diameter] [viscosity.csv] [fluid]
--                                             [key=value ...]
--
-- The positional arguments may also be given as diameter=, viscosity_file=, fluid=; `help` as
-- the first argument lists every parameter (also force, length, seed, threads, steps).
--
-- fluid: blood_solvent (the blood model's solvent, the default) or groot_warren; diameter in
-- model units (default 10); eta is read from that fluid's row of viscosity.csv (default
-- out/viscosity/viscosity.csv), or measured here by reverse Poiseuille when the file or the row
-- is missing. Writes to the output folder (default out/tube_flow):
--   profile.csv   r,velocity,analytic (a contract), plus density and count
--   profile.png   the measured profile and the analytic one
--   summary.csv   quantity,value
local hd = require "hemodpd"
local flow = require "hemodpd.flow"
local recipes = require "hemodpd.fluids"

local experiment = require "hemodpd.experiment"

local run = experiment.start{
  name = "tube_flow", script = "scripts/experiments/tube_flow.lua",
  summary = "Poiseuille flow in a tube of frozen wall particles against the analytic profile",
  positional = { { "out", "out/tube_flow", "output folder" }, { "diameter", parameter = true },
                 { "viscosity_file", parameter = true }, { "fluid", parameter = true } },
  parameters = {
    { "diameter", 10.0, "model", "tube diameter (model length; 1 um in the blood model)", above = 0 },
    { "viscosity_file", "out/viscosity/viscosity.csv", "", "eta from this CSV (measured here when missing)" },
    { "fluid", "blood_solvent", "", "the fluid", choices = { "blood_solvent", "groot_warren" } },
    { "force", 0.0, "model", "body force per particle (0: the fluid's own, peak velocity about the thermal one)", min = 0 },
    { "length", 10.0, "model", "tube length (periodic)", above = 2 },
    { "steps", 0, "", "sampling steps (0: the script's default)", min = 0 },
  },
  seed = 22, threads = 0,
}
if not run then return end
local par = run.parameters
local out = run.out
local diameter, viscosityFile, fluidName = par.diameter, par.viscosity_file, par.fluid
-- the fluids of scripts/experiments/viscosity.lua; f gives a peak velocity about the thermal one
local fluids = {
  groot_warren = { dpd = recipes.groot_warren.dpd, dt = 0.01, force = 0.04 },
  blood_solvent = { dpd = recipes.blood_solvent.dpd, dt = 0.005, force = 1.0 },
}
local fluid = fluids[fluidName]
local dpd, rho, f, dt = fluid.dpd, 3, par.force > 0 and par.force or fluid.force, fluid.dt
par.force = f

-- eta: from the viscosity experiment's CSV, else measured now
local eta, etaSource = recipes.viscosity(recipes[fluidName], { file = viscosityFile })
print(string.format("eta = %.4f %s", eta, etaSource))

local R = diameter / 2
local side = diameter + 2 * dpd.rc + 1
local c = side / 2
local sim = hd.Simulation{ box = { par.length, side, side }, dt = dt, seed = par.seed, threads = run:threads() }
run:record(sim)
sim:add_species{ name = "fluid" }
sim:add_interaction("dpd", "fluid", "fluid", dpd)
local wall = sim:add_wall{ shape = hd.walls.cylinder{ axis = "x", center = { 0, c, c }, radius = R },
                           fluid = "fluid", density = rho, viscosity = eta }
sim:fill{ species = "fluid", density = rho, kBT = dpd.kBT }
sim:set_body_force("fluid", { f, 0, 0 })
print(string.format("%s in a tube of diameter %g: %d fluid and %d wall particles (wall gamma factor %.3f)", fluidName,
                    diameter, sim:count("fluid"), wall:count(), wall:gamma_factor()))
-- from rest to steady flow: about 6 relaxation times rho R^2 / (5.78 eta)
local relax = rho * R * R / (5.78 * eta)
local started = os.clock()
sim:run(math.max(2000, math.ceil(6 * relax / dt)))
local profile = hd.Profile{ sim = sim, species = "fluid", radial = "x", center = { 0, c, c }, upper = R, bins = 20, every = 5 }
wall:reset_force()
sim:run(par.steps > 0 and par.steps or 20000)
local r = profile:result()
local n = flow.mean_density(r, 0.5, R - dpd.rc)
local rows, analytic = {}, {}
for k, radius in ipairs(r.r) do
  analytic[k] = n * f * (R * R - radius * radius) / (4 * eta)
  rows[k] = { radius, r.velocity_x[k], analytic[k], r.density[k], r.count[k] }
end
hd.write_csv(out .. "/profile.csv", { "r", "velocity", "analytic", "density", "count" }, rows)
local vmax = n * f * R * R / (4 * eta)
-- the worst bin, and the mean offset over the particles (in units of the analytic peak)
local worst, offset, weight = 0, 0, 0
for k, radius in ipairs(r.r) do
  if radius < R - 0.5 * dpd.rc then
    local d = (r.velocity_x[k] - analytic[k]) / vmax
    worst = math.max(worst, math.abs(d))
    offset, weight = offset + d * r.count[k], weight + r.count[k]
  end
end
offset = offset / weight
local fx = wall:force()
hd.write_csv(out .. "/summary.csv", { "quantity", "value" }, {
  { "fluid", fluidName }, { "diameter", diameter }, { "viscosity", eta }, { "body_force", f }, { "number_density", n },
  { "analytic_peak_velocity", vmax }, { "measured_centre_velocity", r.velocity_x[1] },
  { "largest_deviation_of_vmax", worst }, { "mean_deviation_of_vmax", offset },
  { "wall_gamma_factor", wall:gamma_factor() },
  { "wall_force_over_body_force", fx / (f * sim:count("fluid")) },
})
hd.plot{ path = out .. "/profile.png", title = string.format("%s: Poiseuille flow in a tube of diameter %g", fluidName, diameter),
         xlabel = "r (model units)", ylabel = "v_x (model units)",
         series = { { name = "measured", x = r.r, y = r.velocity_x, points = true },
                    { name = "n f (R^2 - r^2) / (4 eta)", x = r.r, y = analytic } } }
print(string.format("centre velocity %.4f (analytic %.4f), largest deviation %.1f%% of it, %.1f%% on average; walls take %.3f of the body force; %.0f s",
                    r.velocity_x[1], vmax, 100 * worst, 100 * offset, fx / (f * sim:count("fluid")), os.clock() - started))
print("wrote " .. out .. "/profile.csv")
run:finish{ results = { viscosity = eta, viscosity_source = etaSource, analytic_peak_velocity = vmax,
                        measured_centre_velocity = r.velocity_x[1], largest_deviation_of_vmax = worst,
                        mean_deviation_of_vmax = offset } }
