-- add_cells warns, on stderr, when the exact sweep of the membrane viscosity runs at a step where
-- it realises less of eq. (3)'s friction than asked (tests/validation/test_membrane_viscosity_realised.lua
-- measures it); tests/CMakeLists.txt checks the message. At a small step it stays silent.
local hd = require "hemodpd"
local units = hd.Units{ length_um = 1, model_length = 1, temperature = 310, model_kBT = 0.0945, time = 4.08e-4 }
local mesh = hd.mesh.biconcave{ vertices = 100, diameter = 7.82 }
local params = hd.rbc_parameters{ units = units, mesh = mesh, membrane_viscosity = 0.022 }
for _, dt in ipairs{ 0.0001, 0.002 } do
  local sim = hd.Simulation{ box = { 20, 20, 20 }, dt = dt }
  local membrane = sim:add_species{ name = "membrane" }
  sim:add_cells{ name = string.format("cells at dt %g", dt), mesh = mesh, species = membrane, centers = { { 10, 10, 10 } },
                 parameters = params, viscosity_integration = "exact" }
end
print("added")
