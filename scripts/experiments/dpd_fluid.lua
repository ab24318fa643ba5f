-- The Groot-Warren DPD fluid: equilibrate, then measure temperature, pressure, the radial
-- distribution function and the self-diffusion coefficient from the mean-squared displacement.
--
--   hemodpd scripts/experiments/dpd_fluid.lua [output folder] [steps]
--
-- Writes to the output folder (default out/dpd_fluid):
--   rdf.csv       r,g
--   msd.csv       time,msd
--   summary.csv   quantity,value,uncertainty
--   rdf.png       the RDF plotted
local hd = require "hemodpd"
local flow = require "hemodpd.flow"

local out = arg and arg[1] or "out/dpd_fluid"
local steps = tonumber(arg and arg[2]) or 4000

local sim = hd.Simulation{ box = {16, 16, 16}, periodic = {true, true, true},
                           dt = 0.01, seed = 7 }
local water = sim:add_species{ name = "water", mass = 1 }
sim:fill{ species = water, density = 3, kBT = 1 }
sim:add_interaction("dpd", water, water, { a = 25, gamma = 4.5, kBT = 1, rc = 1, k = 1 })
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
