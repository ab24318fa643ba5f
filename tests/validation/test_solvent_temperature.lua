-- The temperature of the fluid the cell experiments use (the blood model's solvent: rho = 3,
-- a = 4, gamma = 30, kBT = 0.0945, rc = 1.5, k = 0.25), at the time steps the experiments run
-- it (0.005 in the viscosity and tube experiments, 0.002 in the parachute experiment), alone and
-- with a red cell in it (plasma outside, cytosol inside, bounce-back, no-slip coupling, as the
-- parachute experiment sets it up). The mean kinetic temperature of each species must be kBT
-- within 0.5% for the fluids and 1% for the cell's 500 vertices and 280 cytosol particles: a
-- time step too large for gamma = 30, or a coupling that heats or cools the cell, shows here.
-- Measured (block standard errors 0.04-0.08% for the fluids, 0.15% for the cell): solvent
-- -0.11% at dt 0.005 and +0.11% at 0.002, plasma around the cell +0.19%, cytosol -0.37%,
-- membrane +0.40%: the integrator's own small error at finite dt and the noise.
local hd = require "hemodpd"
local flow = require "hemodpd.flow"
local fluids = require "hemodpd.fluids"
local kBT = 0.0945

local function meanAndError(values) return flow.block_mean_and_error(values, 5) end

local function check(label, samples, limit)
  local m, e = meanAndError(samples)
  print(string.format("%-34s T = %.5f +- %.5f (kBT %.4f, %+.2f%%)", label, m, e, kBT, 100 * (m / kBT - 1)))
  assert(math.abs(m / kBT - 1) < (limit or 0.005),
         label .. ": temperature " .. m .. " +- " .. e .. ", not kBT = " .. kBT)
end

-- the solvent alone
for _, dt in ipairs{ 0.005, 0.002 } do
  local sim = hd.Simulation{ box = { 9, 9, 9 }, dt = dt, seed = 5, threads = 2 }
  local s = sim:add_species{ name = "solvent" }
  fluids.interact(sim, { s }, fluids.blood_solvent)
  sim:fill{ species = s, density = 3, kBT = kBT }
  sim:run(500)
  local t = {}
  sim:every(10, function() t[#t + 1] = sim:temperature(s) end)
  sim:run(3000)
  check(string.format("solvent, dt = %g:", dt), t)
end

-- a cell in it, set up as the parachute experiment does (a periodic box, no tube)
local units = hd.Units{ length_um = 1, model_length = 1, temperature = 310, model_kBT = kBT, time = 4.04e-4 }
local cell = hd.mesh.biconcave{ vertices = 500, diameter = 7.82 }
local params = hd.rbc_parameters{ units = units, mesh = cell }
local sim = hd.Simulation{ box = { 12, 12, 12 }, dt = 0.002, seed = 6, threads = 2 }
local plasma = sim:add_species{ name = "plasma" }
local cytosol = sim:add_species{ name = "cytosol" }
local membrane = sim:add_species{ name = "membrane" }
fluids.interact(sim, { plasma, cytosol }, fluids.blood_solvent)
local cells = sim:add_cells{ name = "rbc", mesh = cell, species = membrane, parameters = params,
                             centers = { { 6, 6, 6 } }, forces = "springs,bending,area_volume" }
fluids.cells_in_fluid{ sim = sim, cells = cells, outer = plasma, inner = cytosol, membrane = membrane, kBT = kBT }
sim:run(1000)
local t = { plasma = {}, cytosol = {}, membrane = {} }
sim:every(10, function()
  for name, list in pairs(t) do list[#list + 1] = sim:temperature(name) end
end)
sim:run(4000)
check("plasma around a cell, dt = 0.002:", t.plasma)
check("cytosol inside it:", t.cytosol, 0.01)
check("its membrane (the coupling alone):", t.membrane, 0.01)
