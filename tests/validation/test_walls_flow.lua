-- Walls and flows, against analytic profiles: reverse Poiseuille (no walls), plane Poiseuille
-- between frozen-particle walls, Couette flow between moving walls (viscosity from the wall
-- shear stress), and Poiseuille flow in a tube. The three viscosities agree within 5%, the fluid
-- does not slip at the wall surfaces (the bulk parabola and the profile next to each wall reach
-- the wall's velocity within 0.1 rc of it), the walls take out the momentum the body force puts
-- in, and the tube profile lies within 5% of v(r) = rho f (R^2 - r^2) / (4 eta) with the
-- reverse-Poiseuille eta.
-- The walls have image velocities and are given the fluid's viscosity (from reverse
-- Poiseuille, measured first), which raises their dissipation to eta / eta_D = 5.3 times the
-- fluid's: this gas-like fluid's viscosity is mostly kinetic and conservative, which the images'
-- dissipative stress does not carry. With the fluid's own gamma the bulk parabola meets zero
-- 0.10-0.13 rc beyond the surfaces and the tube is 7-11% too fast.
-- The Groot-Warren fluid throughout; the flows start from a guessed profile so that they reach
-- their steady state in a few thousand steps. Profiles are fitted at least one cutoff from the
-- walls: within a cutoff of a frozen-particle wall the fluid is layered (density and a small
-- extra drag) and the profile bends away from the bulk parabola by a few % of its peak.
local hd = require "hemodpd"
local flow = require "hemodpd.flow"
local seed = tonumber(arg and arg[1]) or 5
local GW = { a = 25, gamma = 4.5, kBT = 1, rc = 1 }
local rho, guess = 3, 0.85
local steps = 24000  -- of sampling per flow: the viscosities have about 2% noise then

local function fluidSim(box)
  local sim = hd.Simulation{ box = box, dt = 0.01, seed = seed }
  sim:add_species{ name = "fluid" }
  sim:add_interaction("dpd", "fluid", "fluid", GW)
  return sim
end

-- adds u(x) to the thermal velocities of the fluid
local function startFlow(sim, u)
  local x, v = sim:positions("fluid"), sim:velocities("fluid")
  for k = 1, #x do
    local d = u(x[k])
    for a = 1, 3 do v[k][a] = v[k][a] + d[a] end
  end
  sim:set_velocities("fluid", v)
end

local function check(ok, ...)
  if not ok then error(string.format(...), 2) end
  print("ok: " .. string.format(...))
end

-- ---------------------------------------------------------------- reverse Poiseuille
local f, L = 0.05, 12
local rp = fluidSim{ 10, 10, L }
rp:fill{ species = "fluid", density = rho, kBT = 1 }
hd.ReversePoiseuille{ sim = rp, species = "fluid", force = f, flow = "x", across = "z" }
startFlow(rp, function(x)
  local z = x[3] % L
  local s = z < L / 2 and 1 or -1
  local zz = z < L / 2 and z or z - L / 2
  return { s * rho * f / (2 * guess) * zz * (L / 2 - zz), 0, 0 }
end)
rp:run(3000)
local rprofile = hd.Profile{ sim = rp, species = "fluid", axis = "z", bins = 40, every = 5 }
rp:run(steps)
local etaReverse = flow.reverse_poiseuille_viscosity(rprofile:result(), "velocity_x", f, 1, L, 1)
print(string.format("reverse Poiseuille: eta = %.4f", etaReverse))

-- ---------------------------------------------------------------- plane Poiseuille
-- 12 cutoffs between the plates: in a channel of 8 the fit between 1 cutoff from the walls
-- reaches into the near-wall layer and eta comes out 2-5% low
local lo, hi = 2, 14
local sim = fluidSim{ 8, 8, 16 }
local wall = sim:add_wall{ shape = hd.walls.channel{ axis = "z", lower = lo, upper = hi }, fluid = "fluid", density = rho,
                           viscosity = etaReverse }
sim:fill{ species = "fluid", density = rho, kBT = 1 }
sim:set_body_force("fluid", { f, 0, 0 })
startFlow(sim, function(x) return { rho * f / (2 * guess) * (x[3] - lo) * (hi - x[3]), 0, 0 } end)
sim:run(5000)
local profile = hd.Profile{ sim = sim, species = "fluid", axis = "z", lower = lo, upper = hi, bins = 48, every = 5 }
wall:reset_force()
local inside = 0
sim:every(1, function() inside = inside + wall:inside() end)
sim:run(steps)
local r = profile:result()
local skip = 1  -- one cutoff
local curvature, c, mid = flow.curvature(r, "velocity_x", lo + skip, hi - skip)
local n = flow.mean_density(r, lo + 1, hi - 1)
local etaPlane = -n * f / curvature
-- where the measured profile next to each wall (a line through the bins within 0.75 cutoff)
-- reaches the wall's velocity, as an offset from the wall surface
local function wallOffset(result, surface, towards, wallVelocity)
  local xs, ys = {}, {}
  for k, z in ipairs(result.position) do
    local d = (z - surface) * towards
    if d > 0 and d < 0.75 then xs[#xs + 1], ys[#ys + 1] = d, result.velocity_x[k] end
  end
  local line = flow.polyfit(xs, ys, 1)
  return (wallVelocity - line[1]) / line[2]
end
-- and where the bulk parabola would meet it (the apparent slip of the bulk profile)
local disc = math.sqrt(c[2] ^ 2 - 4 * c[1] * c[3])
local z1, z2 = mid + (-c[2] + disc) / (2 * c[3]), mid + (-c[2] - disc) / (2 * c[3])
if z1 > z2 then z1, z2 = z2, z1 end
local dLow, dHigh = wallOffset(r, lo, 1, 0), wallOffset(r, hi, -1, 0)
local slip = 0.5 * ((lo - z1) + (z2 - hi))
print(string.format("plane Poiseuille: eta = %.4f; the bulk parabola reaches zero %.3f and %.3f beyond the walls (wall gamma factor %.2f)",
                    etaPlane, lo - z1, z2 - hi, wall:gamma_factor()))
-- measured 0.02-0.06 for seeds 5-8 (0.10-0.13 with the fluid's own gamma at the walls)
check(math.abs(slip) < 0.1, "no slip: the bulk parabola reaches zero within 0.1 rc of the walls on average (%.3f)", slip)
check(math.abs(dLow) < 0.1 and math.abs(dHigh) < 0.1,
      "no slip: the velocity next to the walls extrapolates to zero within 0.1 rc of them (%.3f, %.3f)", dLow, dHigh)
local worstDensity = 0
for k, z in ipairs(r.position) do
  if z - lo > 0.2 and hi - z > 0.2 then worstDensity = math.max(worstDensity, math.abs(r.density[k] / n - 1)) end
end
check(worstDensity < 0.10, "near-wall density within 10%% of the bulk beyond 0.2 rc of the walls (worst %.1f%%)", 100 * worstDensity)
local fx = wall:force()
local body = f * sim:count("fluid")
check(math.abs(fx - body) < 0.02 * body, "momentum balance: walls take %.3f of the %.3f put in", fx, body)
check(inside == 0, "no fluid particle inside the wall after any of the steps")

-- ---------------------------------------------------------------- Couette
local U = 1
lo, hi = 2, 10
local couette = fluidSim{ 8, 8, 12 }
local lower = couette:add_wall{ shape = hd.walls.plane{ point = { 0, 0, lo }, normal = { 0, 0, 1 } },
                                fluid = "fluid", density = rho, velocity = { -U, 0, 0 }, viscosity = etaReverse }
local upper = couette:add_wall{ shape = hd.walls.plane{ point = { 0, 0, hi }, normal = { 0, 0, -1 } },
                                fluid = "fluid", density = rho, velocity = { U, 0, 0 }, viscosity = etaReverse }
couette:fill{ species = "fluid", density = rho, kBT = 1 }
startFlow(couette, function(x) return { -U + 2 * U * (x[3] - lo) / (hi - lo), 0, 0 } end)
couette:run(3000)
local cprofile = hd.Profile{ sim = couette, species = "fluid", axis = "z", lower = lo, upper = hi, bins = 32, every = 5 }
lower:reset_force()
upper:reset_force()
couette:run(steps)
local cr = cprofile:result()
local xs, ys = {}, {}
for k, z in ipairs(cr.position) do
  if z > lo + skip and z < hi - skip then xs[#xs + 1], ys[#ys + 1] = z - 6, cr.velocity_x[k] end
end
local line = flow.polyfit(xs, ys, 1)
local shearRate = line[2]
local Fl, Fu = lower:force(), upper:force()
local stress = 0.5 * (Fl - Fu) / (8 * 8)  -- the fluid drags the lower wall forward, the upper back
local etaCouette = stress / shearRate
local cLow, cHigh = wallOffset(cr, lo, 1, -U), wallOffset(cr, hi, -1, U)
print(string.format("Couette: bulk shear rate %.4f (the walls' %.4f), stress %.4f (walls %.3f, %.3f), eta = %.4f",
                    shearRate, 2 * U / (hi - lo), stress, Fl, Fu, etaCouette))
-- the velocity difference next to a moving wall is small, so its offset is noisy: the two
-- walls are mirror images, and their mean is the measurement
check(math.abs(0.5 * (cLow + cHigh)) < 0.1,
      "no slip at moving walls: the fluid reaches the wall velocity within 0.1 rc of them (%.3f, %.3f; mean %.3f)",
      cLow, cHigh, 0.5 * (cLow + cHigh))

for _, pair in ipairs{ { "plane Poiseuille", etaPlane, "reverse Poiseuille", etaReverse },
                       { "Couette", etaCouette, "reverse Poiseuille", etaReverse },
                       { "plane Poiseuille", etaPlane, "Couette", etaCouette } } do
  local d = math.abs(pair[2] / pair[4] - 1)
  check(d < 0.05, "eta from %s (%.4f) and %s (%.4f) agree within 5%% (%.1f%%)", pair[1], pair[2], pair[3], pair[4], 100 * d)
end

-- ---------------------------------------------------------------- tube Poiseuille
-- a tube of radius 6 cutoffs (in one of 4 the near-wall layer is a larger part of the flow: the
-- bulk runs 3.4% above the analytic profile on average over seeds 5-10, 7.7% with the fluid's
-- own gamma at the wall)
local R, tf, C = 6, 0.05, 7.5
local tube = fluidSim{ 8, 2 * C, 2 * C }
local tw = tube:add_wall{ shape = hd.walls.cylinder{ axis = "x", center = { 0, C, C }, radius = R },
                          fluid = "fluid", density = rho, viscosity = etaReverse }
tube:fill{ species = "fluid", density = rho, kBT = 1 }
tube:set_body_force("fluid", { tf, 0, 0 })
startFlow(tube, function(x)
  local r2 = (x[2] - C) ^ 2 + (x[3] - C) ^ 2
  return { rho * tf * (R * R - r2) / (4 * guess), 0, 0 }
end)
tube:run(3000)
local tprofile = hd.Profile{ sim = tube, species = "fluid", radial = "x", center = { 0, C, C }, upper = R, bins = 24, every = 5 }
local tinside = 0
tube:every(1, function() tinside = tinside + tw:inside() end)
tube:run(steps)
local tr = tprofile:result()
local nt = flow.mean_density(tr, 0.5, R - 1)
-- eta from the bulk of the tube (v = A - B r^2 for r < R - 1): eta = rho f / (4 B)
-- (bins weighted by their particle count: the inner rings are small)
local r2s, vs, ws = {}, {}, {}
for k, radius in ipairs(tr.r) do
  if radius < R - 1 then r2s[#r2s + 1], vs[#vs + 1], ws[#ws + 1] = radius * radius, tr.velocity_x[k], tr.count[k] end
end
local tline = flow.polyfit(r2s, vs, 1, ws)
local etaTube = -nt * tf / (4 * tline[2])
-- the profile against v(r) = rho f (R^2 - r^2) / (4 eta), in units of its peak: the mean
-- offset over the particles within R - 0.5 (systematic), and the worst bin (with the noise of a
-- bin, about 1.5% of the peak, and of the whole tube's flow)
local vmax = nt * tf * R * R / (4 * etaReverse)
local worst, offset, weight = 0, 0, 0
for k, radius in ipairs(tr.r) do
  if radius < R - 0.5 then
    local analytic = nt * tf * (R * R - radius * radius) / (4 * etaReverse)
    local d = (tr.velocity_x[k] - analytic) / vmax
    worst = math.max(worst, math.abs(d))
    offset, weight = offset + d * tr.count[k], weight + tr.count[k]
  end
end
offset = offset / weight
print(string.format("tube: eta from the bulk profile %.4f; the profile lies %.1f%% of v_max above the analytic one on average, %.1f%% in the worst bin",
                    etaTube, 100 * offset, 100 * worst))
check(math.abs(etaTube / etaReverse - 1) < 0.05, "tube eta %.4f within 5%% of %.4f", etaTube, etaReverse)
check(math.abs(offset) < 0.05, "tube profile within 5%% of the analytic one on average (%.1f%%)", 100 * offset)
check(worst < 0.08, "tube profile within 8%% of the analytic one in every bin (%.1f%%)", 100 * worst)
check(tinside == 0, "no fluid particle inside the tube wall after any step")
