-- No slip for the blood model's solvent (rho = 3, a = 4, gamma = 30, kBT = 0.0945, rc = 1.5,
-- k = 0.25): the fluid of every cell experiment. Plane Poiseuille flow between frozen-particle
-- walls with image velocities: the bulk parabola (fitted a cutoff or more from the walls) must
-- meet zero within 0.1 rc of the surfaces (a plain frozen layer at rest gives 0.2 rc), and its
-- curvature gives the viscosity. Then Poiseuille flow in a tube of diameter 10 (6.7 cutoffs)
-- must match v(r) = n f (R^2 - r^2) / (4 eta) with the true R and that eta within 5% of the peak.
-- The plates' eta is checked against the same solvent measured without walls (reverse Poiseuille
-- at the same wall shear rate, fluids.viscosity): 64.86 against 65.13 (seed 5), checked at 3%
-- (each measure has an error of about 0.5%; the solvent's viscosity changes by 5% between shear
-- rates of 0.013 and 0.11).
-- Measured (seed 5, 16 units between the plates, 60,000 steps): the parabola meets zero 0.02-0.04
-- units beyond the surfaces with image velocities, 0.29-0.34 without.
local hd = require "hemodpd"
local flow = require "hemodpd.flow"
local fluids = require "hemodpd.fluids"
local seed = tonumber(arg and arg[1]) or 5
local solvent = fluids.blood_solvent.dpd
local rc, rho, dt = solvent.rc, 3, 0.005

local function check(ok, ...)
  if not ok then error(string.format(...), 2) end
  print("ok: " .. string.format(...))
end

local function fluidSim(box)
  local sim = hd.Simulation{ box = box, dt = dt, seed = seed }
  sim:add_species{ name = "fluid" }
  sim:add_interaction("dpd", "fluid", "fluid", solvent)
  return sim
end

-- adds u(x) to the thermal velocities: the flows start near their steady state
local function startFlow(sim, u)
  local x, v = sim:positions("fluid"), sim:velocities("fluid")
  for k = 1, #x do v[k][1] = v[k][1] + u(x[k]) end
  sim:set_velocities("fluid", v)
end

-- ---------------------------------------------------------------- plane Poiseuille
local lo, hi, f, guess = 3, 15, 0.3, 65
local sim = fluidSim{ 9, 9, hi + lo }
local wall = sim:add_wall{ shape = hd.walls.channel{ axis = "z", lower = lo, upper = hi }, fluid = "fluid", density = rho }
sim:fill{ species = "fluid", density = rho, kBT = solvent.kBT }
sim:set_body_force("fluid", { f, 0, 0 })
startFlow(sim, function(x) return rho * f / (2 * guess) * (x[3] - lo) * (hi - x[3]) end)
sim:run(2000)
local profile = hd.Profile{ sim = sim, species = "fluid", axis = "z", lower = lo, upper = hi, bins = 48, every = 5 }
wall:reset_force()
sim:run(30000)
local r = profile:result()
local curvature, c, mid = flow.curvature(r, "velocity_x", lo + rc, hi - rc)
local n = flow.mean_density(r, lo + rc, hi - rc)
local eta = -n * f / curvature
local disc = math.sqrt(c[2] ^ 2 - 4 * c[1] * c[3])
local z1, z2 = mid + (-c[2] + disc) / (2 * c[3]), mid + (-c[2] - disc) / (2 * c[3])
if z1 > z2 then z1, z2 = z2, z1 end
local slipLow, slipHigh = lo - z1, z2 - hi
-- the same solvent's viscosity measured without walls: reverse Poiseuille (periodic box, opposite
-- forces in two halves, from the flow rate of each half) at the plates' wall shear rate
-- rho f h / (2 eta), h the half-width (the solvent is shear-thinning)
local wallShear = rho * f * (hi - lo) / 2 / (2 * eta)
local etaFree, etaSource = fluids.viscosity(fluids.blood_solvent, { shear_rate = wallShear })
print(string.format("plane Poiseuille: eta = %.2f at a wall shear rate of %.4f; %s: %.2f; the bulk parabola meets zero %.3f and %.3f beyond the walls",
                    eta, wallShear, etaSource, etaFree, slipLow, slipHigh))
check(math.abs(eta / etaFree - 1) < 0.03, "eta from plane Poiseuille between walls %.2f within 3%% of the wall-free reverse Poiseuille's %.2f", eta, etaFree)
check(math.abs(0.5 * (slipLow + slipHigh)) < 0.1 * rc and math.abs(slipLow) < 0.15 * rc and math.abs(slipHigh) < 0.15 * rc,
      "no slip: the bulk parabola meets zero within 0.1 rc of the walls on average (%.3f and %.3f; rc = %g)", slipLow, slipHigh, rc)
local fx = wall:force()
local body = f * sim:count("fluid")
check(math.abs(fx - body) < 0.02 * body, "momentum balance: walls take %.3f of the %.3f put in", fx, body)

-- ---------------------------------------------------------------- tube Poiseuille
local R, tf = 5, 1.0
local side = 2 * R + 2 * rc + 1
local cc = side / 2
local tube = fluidSim{ 8, side, side }
local tw = tube:add_wall{ shape = hd.walls.cylinder{ axis = "x", center = { 0, cc, cc }, radius = R }, fluid = "fluid", density = rho }
tube:fill{ species = "fluid", density = rho, kBT = solvent.kBT }
tube:set_body_force("fluid", { tf, 0, 0 })
startFlow(tube, function(x)
  local r2 = (x[2] - cc) ^ 2 + (x[3] - cc) ^ 2
  return rho * tf * (R * R - r2) / (4 * guess)
end)
tube:run(2000)
local tprofile = hd.Profile{ sim = tube, species = "fluid", radial = "x", center = { 0, cc, cc }, upper = R, bins = 20, every = 5 }
local tinside = 0
tube:every(10, function() tinside = tinside + tw:inside() end)
tube:run(16000)
local tr = tprofile:result()
local nt = flow.mean_density(tr, 0.5, R - rc)
local vmax = nt * tf * R * R / (4 * eta)
local worst, at = 0, 0
for k, radius in ipairs(tr.r) do
  if radius < R - 0.5 * rc then
    local analytic = nt * tf * (R * R - radius * radius) / (4 * eta)
    local d = math.abs(tr.velocity_x[k] - analytic) / vmax
    if d > worst then worst, at = d, radius end
  end
end
print(string.format("tube: centre velocity %.4f, analytic peak %.4f", tr.velocity_x[1], vmax))
check(worst < 0.05, "tube profile within 5%% of the analytic one with the true radius and the plates' eta (worst %.1f%% at r = %.2f)", 100 * worst, at)
check(tinside == 0, "no fluid particle inside the tube wall")
