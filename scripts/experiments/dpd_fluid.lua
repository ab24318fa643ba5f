-- The Groot-Warren DPD fluid: equilibrate, then measure temperature, pressure, the radial
-- distribution function and the self-diffusion coefficient from the mean-squared displacement.
--
--   hemodpd scripts/experiments/dpd_fluid.lua [output folder] [steps] [key=value ...]
--
-- `help` as the first argument lists the parameters (seed, threads, density, a, gamma, kBT,
-- box) with their defaults.
--
-- Writes to the output folder (default out/dpd_fluid):
--   rdf.csv       r,g
--   msd.csv       time,msd
--   summary.csv   quantity,value,uncertainty
--   rdf.png       the RDF plotted
--   run.json      how the run was made (command, version, seed, threads, parameters)
local hd = require "hemodpd"
local flow = require "hemodpd.flow"
local experiment = require "hemodpd.experiment"

local run = experiment.start{
  name = "dpd_fluid", script = "scripts/experiments/dpd_fluid.lua",
  summary = "the Groot-Warren DPD fluid: temperature, pressure, g(r), self-diffusion",
  positional = { { "out", "out/dpd_fluid", "output folder" },
                 { "steps", 4000, "production steps after 1000 of equilibration" } },
  parameters = {
    { "density", 3.0, "model", "number density", above = 0 },
    { "a", 25.0, "model", "conservative coefficient a_ij" },
    { "gamma", 4.5, "model", "dissipative coefficient gamma", min = 0 },
    { "kBT", 1.0, "model", "temperature", above = 0 },
    { "box", 16.0, "model", "cubic box side", above = 2 },
  },
  seed = 7, threads = 0,
}
if not run then return end
local out, steps, par = run.out, run.steps, run.parameters
if steps < 1 then error("dpd_fluid: steps must be positive, got " .. steps) end

local sim = hd.Simulation{ box = { par.box, par.box, par.box }, periodic = {true, true, true},
                           dt = 0.01, seed = par.seed, threads = run:threads() }
run:record(sim)
local water = sim:add_species{ name = "water", mass = 1 }
sim:fill{ species = water, density = par.density, kBT = par.kBT }
sim:add_interaction("dpd", water, water, { a = par.a, gamma = par.gamma, kBT = par.kBT, rc = 1, k = 1 })
print(string.format("%d particles, %d threads", sim:count(), sim.threads))

print("equilibrating ...")
sim:run(1000)

-- production: sample temperature and pressure every 10 steps, the MSD every 50
local msd = sim:track_msd(water)
local temperatures, pressures, msdRows = {}, {}, {}
sim:every(10, function(s)
  temperatures[#temperatures + 1] = s:temperature()
  pressures[#pressures + 1] = s:pressure()
end)
sim:every(50, function(s)
  msdRows[#msdRows + 1] = { msd:elapsed(), msd:value() }
end)
sim:run(steps)

-- mean and the standard error from 10 blocks (samples are correlated over a few steps)
local function meanAndError(x) return flow.block_mean_and_error(x, 10) end
local T, dT = meanAndError(temperatures)
local P, dP = meanAndError(pressures)

-- D from a least-squares line through MSD(t) over the second half (diffusive regime)
local sx, sy, sxx, sxy, n = 0, 0, 0, 0, 0
for k = #msdRows // 2, #msdRows do
  local t, m = msdRows[k][1], msdRows[k][2]
  sx, sy, sxx, sxy, n = sx + t, sy + m, sxx + t * t, sxy + t * m, n + 1
end
local slope = (n * sxy - sx * sy) / (n * sxx - sx * sx)
local D = slope / 6

local g = sim:rdf{ a = water, b = water, rmax = 3, bins = 60 }
local rdfRows = {}
for k = 1, #g.r do rdfRows[k] = { g.r[k], g.g[k] } end
local peak, peakR = 0, 0
for k = 1, #g.r do
  if g.g[k] > peak then peak, peakR = g.g[k], g.r[k] end
end

hd.write_csv(out .. "/rdf.csv", {"r", "g"}, rdfRows)
local ok, err = pcall(hd.plot, { path = out .. "/rdf.png", title = "Groot-Warren DPD fluid",
                                 xlabel = "r (rc)", ylabel = "g(r)",
                                 series = {{ name = "g(r)", x = g.r, y = g.g }} })
if not ok then print("no plot: " .. tostring(err)) end
hd.write_csv(out .. "/msd.csv", {"time", "msd"}, msdRows)
hd.write_csv(out .. "/summary.csv", {"quantity", "value", "uncertainty"}, {
  {"temperature", T, dT},
  {"pressure", P, dP},
  {"diffusion_coefficient", D, 0},
  {"rdf_peak_r", peakR, 0},
  {"rdf_peak_g", peak, 0},
})
print(string.format("temperature          %.4f +- %.4f   (kBT = 1)", T, dT))
print(string.format("pressure             %.3f +- %.3f   (LAMMPS, same state: 23.69)", P, dP))
print(string.format("diffusion coeff.     %.4f", D))
print(string.format("rdf first peak       g = %.3f at r = %.3f", peak, peakR))
print("written: " .. out .. "/rdf.csv, rdf.png, msd.csv, summary.csv")
run:finish{ results = { temperature = T, temperature_error = dT, pressure = P, pressure_error = dP,
                        diffusion_coefficient = D, rdf_peak_r = peakR, rdf_peak_g = peak } }
