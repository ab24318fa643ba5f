-- The parachute experiment's outputs (a contract): one short run in smoke mode writes
-- shape.csv with its columns, the plot, a frame, a VTU file and the movie frames.
local here = debug.getinfo(1, "S").source:match("^@(.*)/tests/bindings/[^/]+$") or "."
local out = "out_test_parachute"
arg = { out, "smoke" }
dofile(here .. "/scripts/experiments/parachute.lua")
local file = assert(io.open(out .. "/shape.csv"))
local header = file:read("l")
local row = file:read("l")
file:close()
assert(header:find("^mean_velocity_um_s,bending_rigidity_J,excess_axial_eigenvalue"), header)
local v, kc, excess = row:match("^([^,]+),([^,]+),([^,]+)")
assert(tonumber(v) > 50 and tonumber(kc) == 2.4e-19 and tonumber(excess), row)
local column, k = {}, 0
for name in header:gmatch("[^,]+") do k = k + 1; column[name] = k end
local values, j = {}, 0
for v in row:gmatch("[^,]+") do j = j + 1; values[j] = v end
assert(column.wrong_side and tonumber(values[column.wrong_side]) == 0, "no fluid on the wrong side: " .. row)
assert(column.excess_error and tonumber(values[column.excess_error]) >= 0, "the excess's error: " .. row)
for _, path in ipairs{ "/shape.png", "/shape.svg", "/transition.csv", "/frames/cell_2.4e-19_130.png",
                       "/vtu/cell_2.4e-19_130_000000.vtu", "/movie_frames/frame_0000.png" } do
  assert(io.open(out .. path), "missing " .. out .. path):close()
end
-- the membrane viscosity: the chapter's form by default (run.json says so); the departure
-- without it (no_membrane_viscosity, the MPI smoke test's one-rank reference) gives another
-- shape; two of the words at once are refused
local function slurp(path)
  local f = assert(io.open(path))
  local text = f:read("a")
  f:close()
  return text
end
assert(slurp(out .. "/run.json"):find('"membrane_viscosity": "chapter"', 1, true), "run.json lacks the membrane viscosity's form")
local noViscosity = "out_test_parachute_no_membrane_viscosity"
arg = { noViscosity, "smoke", "no_membrane_viscosity" }
dofile(here .. "/scripts/experiments/parachute.lua")
assert(slurp(noViscosity .. "/run.json"):find('"membrane_viscosity": "none"', 1, true), "run.json of the departure")
local other = assert(io.open(noViscosity .. "/shape.csv"))
other:read("l")
local otherRow = other:read("l")
other:close()
local otherExcess = tonumber(otherRow:match("^[^,]+,[^,]+,([^,]+)"))
print(string.format("smoke: excess %.4f um^2 with the membrane viscosity, %.4f without", tonumber(excess), otherExcess))
assert(math.abs(tonumber(excess) - otherExcess) > 1e-4, "the membrane viscosity changed nothing")
arg = { out .. "_both", "smoke", "no_membrane_viscosity", "viscosity" }
local okBoth, errBoth = pcall(dofile, here .. "/scripts/experiments/parachute.lua")
assert(not okBoth and tostring(errBoth):find("give only one of viscosity and no_membrane_viscosity", 1, true),
       tostring(errBoth))
print("parachute outputs ok")
