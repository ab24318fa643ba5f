-- No slip at a membrane: a spherical cell (the red-cell membrane model on an icosphere of radius
-- 3, inner and outer fluid of the blood model's solvent, bounce-back on the membrane and the
-- membrane-fluid gamma of hd.no_slip_gamma) held midway between two walls moving in opposite
-- directions. A sphere in simple shear turns at half the shear rate; its membrane does so when
-- the fluid does not slip on it. Measured over 12,000 steps (seeds 8 and 9): 0.997 and 0.995 of
-- half the fluid's shear rate, blocks of 1500 steps scattering by 0.028 (so 0.010 on the mean);
-- over 3000 steps the seeds scatter by 0.02 (0.974, 1.007, 0.974 for seeds 8-10). The window is
-- 0.96-1.03 (3.5 standard errors each side).
-- The rotation is set by bounce-back: with a tenth of the no-slip gamma the membrane turns at
-- 1.014 of half the shear rate over 12,000 steps (seed 8), the same within the noise, so this
-- test does not resolve the gamma's value (an earlier 0.92 for a tenth was a 3000-step run still
-- in its start-up transient, 0.92-0.95 over the first 1500 steps for either gamma). The gamma is
-- checked where it is defined: tests/core/test_membrane_bounce.cpp compares hd.no_slip_gamma's
-- closed form with the planar dissipation integral it comes from, and
-- tests/validation/test_solvent_temperature.lua the membrane's temperature with it. Without any
-- dissipative coupling the bounces heat a membrane that has no thermostat of its own.
-- The membrane-viscosity term is left out of that check: its gamma^T part (eq. 3) damps any
-- relative velocity of the two ends of an edge, rigid rotation included, and slows the membrane
-- by itself. With eta_m = 0.022 Pa s in the blood experiments' time unit (4.08e-4 s: gamma^T =
-- 634, each cell's network solved at once, viscosity_integration = "implicit"), over 4000 steps
-- (seed 8): 0.266 of half the shear rate with the chapter's form, 0.983 with its central form
-- (gamma^T = 0, the same eta_m; 1.007 without the term over the same steps). The edge-by-edge
-- sweep, which realises only part of the friction at this step
-- (test_membrane_viscosity_realised.lua), gave 0.435 and 0.984. A sphere turning rigidly deforms nothing, so a membrane viscosity
-- should not slow it: checked below 0.6 for the chapter's form and within 0.93-1.05 for the
-- central one (3000-step runs scatter by 0.02).
local hd = require "hemodpd"
local flow = require "hemodpd.flow"
local fluids = require "hemodpd.fluids"
local seed = tonumber(arg and arg[1]) or 8

local kBT, eta, rho = 0.0945, fluids.blood_solvent.viscosity, 3
local solvent = fluids.blood_solvent.dpd
local units = hd.Units{ length_um = 1, model_length = 1, temperature = 310, model_kBT = kBT, time = 1e-2 }
local sphere = hd.mesh.icosphere{ subdivisions = 3, radius = 3 }
local params = hd.rbc_parameters{ units = units, mesh = sphere }
-- the blood experiments' time unit (their solvent is plasma of 1.2 mPa s), for the membrane
-- viscosity's gammas
local flowUnits = fluids.plasma_units{ viscosity = eta, kBT = kBT }
local L, lo, hi, U = 14, 2, 16, 2

-- returns the membrane's mean angular velocity over half the measured shear rate
local function rotation(gamma, steps, viscosityForm)
  local sim = hd.Simulation{ box = { L, L, 18 }, periodic = { true, true, false }, dt = 0.002, seed = seed }
  local plasma = sim:add_species{ name = "plasma" }
  local cytosol = sim:add_species{ name = "cytosol" }
  local membrane = sim:add_species{ name = "membrane" }
  fluids.interact(sim, { plasma, cytosol }, solvent)
  sim:add_wall{ shape = hd.walls.plane{ point = { 0, 0, lo }, normal = { 0, 0, 1 } }, fluid = plasma,
                density = rho, velocity = { -U, 0, 0 } }
  sim:add_wall{ shape = hd.walls.plane{ point = { 0, 0, hi }, normal = { 0, 0, -1 } }, fluid = plasma,
                density = rho, velocity = { U, 0, 0 } }
  local cellParams = viscosityForm and hd.rbc_parameters{ units = flowUnits, mesh = sphere, viscosity_form = viscosityForm }
                     or params
  local cells = sim:add_cells{ name = "cell", mesh = sphere, species = membrane, parameters = cellParams,
                               centers = { { L / 2, L / 2, (lo + hi) / 2 } },
                               forces = "springs,bending,area_volume" .. (viscosityForm and ",viscosity" or ""),
                               viscosity_integration = viscosityForm and "implicit" or "verlet" }
  gamma = fluids.cells_in_fluid{ sim = sim, cells = cells, outer = plasma, inner = cytosol, membrane = membrane,
                                 gamma = gamma }.gamma
  local x, v = sim:positions(plasma), sim:velocities(plasma)
  for k = 1, #x do v[k][1] = v[k][1] - U + 2 * U * (x[k][3] - lo) / (hi - lo) end
  sim:set_velocities(plasma, v)
  sim:run(1000)
  local profile = hd.Profile{ sim = sim, species = plasma, axis = "z", lower = lo, upper = hi, bins = 28, every = 10 }
  local sum, n = 0, 0
  sim:every(10, function()
    local cx, _, cz = cells:center(1)
    local xs, vs = cells:vertices(1), sim:velocities(membrane)
    local num, den = 0, 0
    for k = 1, #xs do
      local dx, dz = xs[k][1] - cx, xs[k][3] - cz
      num = num + dz * vs[k][1] - dx * vs[k][3]  -- (r x v)_y
      den = den + dx * dx + dz * dz
    end
    sum, n = sum + num / den, n + 1
  end)
  sim:run(steps)
  -- the shear rate of the fluid itself, between the walls and the cell
  local r = profile:result()
  local zs, us = {}, {}
  for k, z in ipairs(r.position) do
    if (z > lo + 1.5 and z < 5.5) or (z > 12.5 and z < hi - 1.5) then zs[#zs + 1], us[#us + 1] = z, r.velocity_x[k] end
  end
  local shear = flow.polyfit(zs, us, 1)[2]
  print(string.format("gamma %.3f: membrane angular velocity %.4f, fluid shear rate %.4f (walls %.4f): ratio %.3f",
                      gamma, sum / n, shear, 2 * U / (hi - lo), (sum / n) / (shear / 2)))
  return (sum / n) / (shear / 2)
end

local noSlip = rotation("no_slip", 12000)
assert(noSlip > 0.96 and noSlip < 1.03, string.format("with the no-slip gamma the membrane turns at %.3f of half the shear rate", noSlip))
print("no slip at the membrane: ok")
local chapter = rotation("no_slip", 4000, "chapter")
assert(chapter < 0.6, string.format("the chapter's membrane viscosity: %.3f of half the shear rate", chapter))
local central = rotation("no_slip", 4000, "central")
assert(central > 0.93 and central < 1.05, string.format("the central membrane viscosity: %.3f of half the shear rate", central))
print(string.format("membrane viscosity in shear: the chapter's form turns the sphere at %.3f, the central form at %.3f: ok",
                    chapter, central))
