-- add_cells{viscosity_integration = "exact"} from Lua (core/forces/membrane/membrane_viscosity_sweep.hpp):
-- a red cell with the chapter's membrane viscosity (eta_m = 0.022 Pa s) runs at dt = 0.002, where
-- the force breaks down, and keeps kBT; a wrong value and vertices glued to a rigid body are
-- refused with messages that name them.
local hd = require "hemodpd"

local here = debug.getinfo(1, "S").source:match("^@(.*)/tests/bindings/[^/]+$") or "."
local expect = dofile(here .. "/tests/bindings/expect_error.lua")

-- the parachute experiment's units: 1 model length = 1 um, kBT = 0.0945 at 310 K
local units = hd.Units{ length_um = 1, model_length = 1, temperature = 310, model_kBT = 0.0945, time = 4.08e-4 }
local mesh = hd.mesh.biconcave{ vertices = 300, diameter = 7.82 }
local params = hd.rbc_parameters{ units = units, mesh = mesh, membrane_viscosity = 0.022 }
print(string.format("gammaT = %.1f, gammaC = %.1f (model units)", params.gamma_T, params.gamma_C))

local function cell(integration)
  local sim = hd.Simulation{ box = { 20, 20, 20 }, dt = 0.002, seed = 8, threads = 2, blowup_checkpoint = "" }
  local membrane = sim:add_species{ name = "membrane", mass = 1 }
  local cells = sim:add_cells{ name = "rbc", mesh = mesh, species = membrane, centers = { { 10, 10, 10 } },
                               parameters = params, viscosity_integration = integration }
  return sim, membrane, cells
end

-- the force, as the chapter writes it, diverges at this step (gammaT M dt of order 1)
local force = cell("verlet")
expect("runaway", function() force:run(2000) end)

-- the exact sweep runs, and the membrane keeps kBT (with 900 degrees of freedom, 5% a sample)
local sim, membrane = cell("exact")
sim:run(500)
local T = 0
for _ = 1, 200 do
  sim:run(5)
  T = T + sim:temperature(membrane) / 200
end
print(string.format("exact membrane viscosity at dt 0.002: T = %.5f for kBT 0.0945", T))
assert(math.abs(T / 0.0945 - 1) < 0.03, "membrane temperature " .. T)

expect("viscosity_integration must be \"verlet\" (the force), \"exact\" (the sweep) or \"implicit\" (each cell's network solved at once), got \"gjf\"",
       function() cell("gjf") end)

-- the implicit solve of each cell's network (the Gronbech-Jensen-Farago scheme) keeps kBT too, at
-- this step and at twice it, and the cell's momentum (the solve's remainder removed)
for _, dt in ipairs{ 0.002, 0.004 } do
  local s = hd.Simulation{ box = { 20, 20, 20 }, dt = dt, seed = 8, threads = 2, blowup_checkpoint = "" }
  local m = s:add_species{ name = "membrane", mass = 1 }
  s:add_cells{ name = "rbc", mesh = mesh, species = m, centers = { { 10, 10, 10 } }, parameters = params,
               viscosity_integration = "implicit" }
  s:run(math.floor(1 / dt))
  local Ti = 0
  for _ = 1, 200 do
    s:run(math.floor(0.01 / dt))
    Ti = Ti + s:temperature(m) / 200
  end
  local px, py, pz = s:momentum(m)
  print(string.format("implicit membrane viscosity at dt %g: T = %.5f for kBT 0.0945, momentum %.1e %.1e %.1e", dt, Ti,
                      px, py, pz))
  assert(math.abs(Ti / 0.0945 - 1) < 0.03, "membrane temperature (implicit) " .. Ti)
  assert(math.abs(px) + math.abs(py) + math.abs(pz) < 1e-9, "the implicit solve changed the cell's momentum")
end

-- vertices glued to a rigid body are refused at the first step, and the step is undone
for _, integration in ipairs{ "exact", "implicit" } do
  local s2, _, cells2 = cell(integration)
  local top = cells2:select{ cell = 1, fraction = 0.04, axis = "z", side = "max" }
  s2:add_rigid_body{ name = "glue", attach = { cells = cells2, vertices = top } }
  expect("vertices of cell 1 belong to a rigid body", function() s2:run(1) end)
  assert(s2.step == 0, "the refused step was not undone")
end
-- the central form (a departure): gamma^T = 0, the same eta_m = sqrt(3) (gamma^T + gamma^C / 4)
local central = hd.rbc_parameters{ units = units, mesh = mesh, membrane_viscosity = 0.022, viscosity_form = "central" }
assert(params.viscosity_form == "chapter" and central.viscosity_form == "central")
assert(central.gamma_T == 0, "central gamma_T " .. central.gamma_T)
local etaChapter = math.sqrt(3) * (params.gamma_T + params.gamma_C / 4)
local etaCentral = math.sqrt(3) * (central.gamma_T + central.gamma_C / 4)
assert(math.abs(etaCentral / etaChapter - 1) < 1e-12, etaCentral .. " against " .. etaChapter)
expect("viscosity_form must be 'chapter' (gamma^C = gamma^T / 3) or 'central' (gamma^T = 0), got 'radial'",
       function() hd.rbc_parameters{ units = units, mesh = mesh, viscosity_form = "radial" } end)
-- in fluid, beside the explicit no-slip coupling: the sweep runs before the step's forces, so the
-- coupling's dissipative forces see the velocities it left. Run after them (until 2026-12-24),
-- this cell in the parachute's tube (300 vertices, seed 31, at rest) ran away at step 12.
local parachuteOut = "out_test_membrane_viscosity_parachute"
arg = { parachuteOut, "quick", "edge_sweep_membrane_viscosity", "velocities=0", "settle_ms=0.2", "sample_ms=0.01", "vertices=300",
        "threads=1" }
dofile(here .. "/scripts/experiments/parachute.lua")
local shape = assert(io.open(parachuteOut .. "/shape.csv"), "the parachute run with the exact sweep did not finish")
shape:close()
-- the implicit solve in the same tube, at 200 um/s for 2000 steps: it moves the vertices before
-- the membrane's bounce-back, which then keeps every fluid particle on its side (a first version
-- that moved them after it let about one particle through every 400 steps)
local implicitOut = "out_test_membrane_viscosity_implicit"
arg = { implicitOut, "quick", "implicit_membrane_viscosity", "velocities=200", "settle_ms=1.6", "sample_ms=0.04",
        "vertices=300", "threads=2" }
dofile(here .. "/scripts/experiments/parachute.lua")
local csv = assert(io.open(implicitOut .. "/shape.csv"), "the parachute run with the implicit solve did not finish")
local header = csv:read("l")
local row = csv:read("l")
csv:close()
local column = {}
for name in header:gmatch("[^,]+") do column[#column + 1] = name end
local values = {}
for v in row:gmatch("[^,]+") do values[#values + 1] = v end
local wrong
for k, name in ipairs(column) do if name == "wrong_side" then wrong = tonumber(values[k]) end end
print(string.format("implicit solve in the parachute's tube: %s particles on the wrong side", tostring(wrong)))
assert(wrong == 0, "the implicit solve let fluid through the membrane: " .. tostring(wrong))
print("membrane viscosity sweep ok")
