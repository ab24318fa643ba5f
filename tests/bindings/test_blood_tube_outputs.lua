-- The blood-in-tubes experiment's outputs (a contract): one short case in smoke mode writes
-- viscosity.csv with its columns, series.csv, profiles.csv, the plots, a frame of the tube, the
-- VTU series and the movie frames.
local here = debug.getinfo(1, "S").source:match("^@(.*)/tests/bindings/[^/]+$") or "."
local out = "out_test_blood_tube"
arg = { out, "smoke" }
dofile(here .. "/scripts/experiments/blood_tube.lua")
local readCsv = dofile(here .. "/tests/bindings/read_csv.lua")
local header, column, rows = readCsv(out .. "/viscosity.csv")
assert(header:find("^diameter_um,tube_hematocrit,discharge_hematocrit,relative_viscosity,relative_viscosity_error,pries_relative_viscosity,cell_free_layer_um,wrong_side"), header)
assert(#rows == 1, "one case")
local row = rows[1]
local function value(name) return tonumber(row[column[name]]) end
assert(value("diameter_um") == 10 and math.abs(value("tube_hematocrit") - 0.3) < 0.01, table.concat(row, ","))
assert(value("wrong_side") == 0, "no fluid on the wrong side: " .. table.concat(row, ","))
assert(value("crossed_vertices") == 0, "no membranes crossed: " .. table.concat(row, ","))
assert(value("relative_viscosity") > 0 and value("relative_viscosity_error") >= 0)
-- the Pries fit at the measured discharge hematocrit, by hand (share/reference: 1.30 at H_D 0.425)
local D, HD = 10, value("discharge_hematocrit")
local eta45 = 220 * math.exp(-1.3 * D) + 3.2 - 2.44 * math.exp(-0.06 * D ^ 0.645)
local C = (0.8 + math.exp(-0.075 * D)) * (-1 + 1 / (1 + 1e-11 * D ^ 12)) + 1 / (1 + 1e-11 * D ^ 12)
local fit = 1 + (eta45 - 1) * ((1 - HD) ^ C - 1) / ((1 - 0.45) ^ C - 1)
assert(math.abs(value("pries_relative_viscosity") - fit) < 1e-3, value("pries_relative_viscosity") .. " vs " .. fit)
local function pries(h)
  return 1 + (eta45 - 1) * ((1 - h) ^ C - 1) / ((1 - 0.45) ^ C - 1)
end
assert(math.abs(pries(0.425) - 1.30) < 0.01 and math.abs(pries(0.45) - 1.33) < 0.01, "the fit's published values")
assert(value("cell_free_layer_um") > 0 and value("cell_free_layer_um") < 5)
-- the uniform-core bound on H_T/H_D against tube flows integrated numerically: a core r < sqrt(x)
-- of viscosity k (the solvent's 1) inside a solvent layer, R = 1, du/dr = -r / (2 eta(r)); every
-- such flow's H_T/H_D (cells even in the core) lies on or above the bound at its relative
-- viscosity, and a nearly rigid core (k 1e6) reaches it
local flow = require "hemodpd.flow"
local function layered(x, k)
  local n, rc = 4000, math.sqrt(x)
  local u, q, qCore = 0, 0, 0
  for i = n, 1, -1 do  -- from the wall inwards, midpoint rule
    local r = (i - 0.5) / n
    local du = r / (2 * (r < rc and k or 1)) / n
    u = u + du / 2
    q, qCore = q + 2 * math.pi * r * u / n, qCore + (r < rc and 2 * math.pi * r * u / n or 0)
    u = u + du / 2
  end
  return (math.pi / 8) / q, x * q / qCore  -- relative viscosity, H_T/H_D
end
for _, x in ipairs{ 0.3, 0.5, 0.7, 0.9 } do
  for _, k in ipairs{ 1.5, 3, 10, 1e6 } do
    local eta, ratio = layered(x, k)
    local bound = flow.uniform_core_ht_over_hd(eta)
    assert(ratio >= bound - 5e-4, string.format("x %g, k %g: H_T/H_D %.5f below the bound %.5f", x, k, ratio, bound))
    if k == 1e6 then assert(math.abs(ratio - bound) < 1e-3, string.format("rigid core x %g: %.5f vs %.5f", x, ratio, bound)) end
  end
end
assert(flow.uniform_core_ht_over_hd(0.99) ~= flow.uniform_core_ht_over_hd(0.99), "no bound below a relative viscosity of 1")
local bound = row[column.uniform_core_ht_over_hd]  -- written "nan" below a relative viscosity of 1
local expected = flow.uniform_core_ht_over_hd(value("relative_viscosity"))
-- (the CSV's relative viscosity has 10 digits, and the bound's slope is large just above 1: 16 at 1.001)
assert(expected ~= expected and bound == "nan" or math.abs(tonumber(bound) - expected) < 1e-7,
       "uniform_core_ht_over_hd " .. tostring(bound) .. " against " .. expected)
local _, scol, srows = readCsv(out .. "/series.csv")
assert(#srows >= 2 and scol.relative_viscosity and scol.time_ms, "series")
-- the cells' centroids lie inside the 10 um tube, at least half a cell's thickness (1 um) from its wall
for _, r in ipairs(srows) do
  local radius = tonumber(r[scol.mean_cell_radius_um])
  assert(radius and radius > 0 and radius < 4, "mean cell radius " .. tostring(r[scol.mean_cell_radius_um]))
end
local pheader, _, prows = readCsv(out .. "/profiles.csv")
assert(pheader == "diameter_um,tube_hematocrit,r_um,velocity_um_s,hematocrit,solvent_velocity_um_s,plasma_velocity_um_s,"
       .. "cytosol_velocity_um_s,membrane_velocity_um_s", pheader)
assert(#prows == 20, "20 radial bins")
for _, path in ipairs{ "/viscosity.png", "/viscosity.svg", "/profiles.png", "/series.png", "/hematocrit.png", "/fahraeus.png",
                       "/frames/tube_10_0.30.png",
                       "/vtu/cells_000000.vtu", "/movie_frames/frame_0000.png", "/run.json" } do
  assert(io.open(out .. path), "missing " .. out .. path):close()
end
-- the case's record, and `resume`: the case read back, not run again, every table the same to the
-- byte; a record made with other settings is refused with the setting named
assert(io.open(out .. "/cases/10_0.3.lua"), "missing the case record"):close()
assert(io.open(out .. "/cases/10_0.3.json"), "missing the case summary"):close()
local function slurp(path)
  local f = assert(io.open(path, "rb"))
  local text = f:read("a")
  f:close()
  return text
end
local before = {}
for _, name in ipairs{ "viscosity.csv", "series.csv", "profiles.csv" } do before[name] = slurp(out .. "/" .. name) end
-- a case that runs draws its tube at the end; one read back does not
local framePath = out .. "/frames/tube_10_0.30.png"
local frame = slurp(framePath)
assert(os.remove(framePath))
arg = { out, "smoke", "resume" }
dofile(here .. "/scripts/experiments/blood_tube.lua")
for name, text in pairs(before) do assert(slurp(out .. "/" .. name) == text, name .. " changed on resume") end
assert(not io.open(framePath), "resume ran the case again")
local f = assert(io.open(framePath, "wb"))
f:write(frame)
f:close()
local info = slurp(out .. "/run.json")  -- the refused run below rewrites it
arg = { out, "smoke", "resume", "vertices=162" }
local ok, err = pcall(dofile, here .. "/scripts/experiments/blood_tube.lua")
assert(not ok and tostring(err):find("vertices=500", 1, true) and tostring(err):find("vertices=162", 1, true), tostring(err))
f = assert(io.open(out .. "/run.json", "wb"))
f:write(info)
f:close()
-- stop_after_minutes reached before the first case: nothing run, run.json says so
local stoppedOut = out .. "_stopped"
arg = { stoppedOut, "smoke", "stop_after_minutes=1e-9" }
dofile(here .. "/scripts/experiments/blood_tube.lua")
local stoppedInfo = slurp(stoppedOut .. "/run.json")
assert(stoppedInfo:find('"status": "stopped"', 1, true) and stoppedInfo:find('"cases_finished": 0', 1, true), stoppedInfo)
assert(not io.open(stoppedOut .. "/viscosity.csv") and not io.open(stoppedOut .. "/cases/10_0.3.lua"), "a stopped run ran a case")
-- checkpoints of a case in progress: a run stopped at its second checkpoint (in the settling),
-- resumed and stopped at the next (in the sampling), then resumed to the end, writes the same
-- tables to the byte, and the same VTU series, as the run that did not stop; the finished case's
-- checkpoints are gone
local whole, parted = out .. "_whole", out .. "_parted"
os.execute(string.format("rm -rf '%s' '%s' '%s_other'", whole, parted, parted))  -- an earlier run's
local common = { "smoke", "checkpoint_ms=0.05" }  -- every 60 steps of the 244
local function runWith(folder, ...)
  arg = { folder, table.unpack(common) }
  for _, a in ipairs{ ... } do arg[#arg + 1] = a end
  dofile(here .. "/scripts/experiments/blood_tube.lua")
end
runWith(whole)
runWith(parted, "stop_after_checkpoints=2")
assert(not io.open(parted .. "/viscosity.csv"), "a run stopped within its case wrote the case")
assert(io.open(parted .. "/checkpoints/10_0.3_120.h5"), "the checkpoint of step 120"):close()
assert(not io.open(parted .. "/checkpoints/10_0.3_60.h5"), "the older checkpoint left behind")
assert(slurp(parted .. "/run.json"):find('"cases_finished": 0', 1, true))
runWith(parted, "resume", "stop_after_checkpoints=1")
assert(io.open(parted .. "/checkpoints/10_0.3_180.h5"), "the checkpoint of step 180"):close()
runWith(parted, "resume")
for _, name in ipairs{ "viscosity.csv", "series.csv", "profiles.csv", "vtu/cells.pvd" } do
  assert(slurp(whole .. "/" .. name) == slurp(parted .. "/" .. name), name .. " differs after two stops")
end
assert(io.open(parted .. "/vtu/cells_000011.vtu"), "the VTU series went on after the stops"):close()
assert(not io.open(parted .. "/checkpoints/10_0.3_180.h5") and not io.open(parted .. "/checkpoints/10_0.3_state.lua"),
       "a finished case's checkpoint left behind")
-- a checkpoint made with other settings is refused, with the setting named
runWith(parted .. "_other", "stop_after_checkpoints=1")
local okOther, errOther = pcall(runWith, parted .. "_other", "resume", "gap_um=0.75")
assert(not okOther and tostring(errOther):find("gap_um=0.75", 1, true) and tostring(errOther):find("10_0.3_state.lua", 1, true),
       tostring(errOther))
-- a damaged state, or one whose checkpoint is gone, is refused before anything runs
local statePath = parted .. "_other/checkpoints/10_0.3_state.lua"
local experiment = require "hemodpd.experiment"
local state = assert(experiment.read_table(statePath))
local damaged = {}
for k, v in pairs(state) do damaged[k] = v end
damaged.cfl_values = nil
experiment.write_table(statePath, damaged)
local okDamaged, errDamaged = pcall(runWith, parted .. "_other", "resume")
assert(not okDamaged and tostring(errDamaged):find("its cfl_values is missing", 1, true), tostring(errDamaged))
damaged.cfl_values, damaged.checkpoint = state.cfl_values, "10_0.3_99.h5"
experiment.write_table(statePath, damaged)
okDamaged, errDamaged = pcall(runWith, parted .. "_other", "resume")
assert(not okDamaged and tostring(errDamaged):find("10_0.3_99.h5, which is not there", 1, true), tostring(errDamaged))
-- without 'resume' the case starts afresh and its old checkpoint goes (a run that went on from it
-- would have written step 120's, naming step 60's as the previous)
experiment.write_table(statePath, state)
runWith(parted .. "_other", "stop_after_checkpoints=1")
local fresh = assert(experiment.read_table(statePath))
assert(fresh.checkpoint == "10_0.3_60.h5" and fresh.previous == nil, "a run without 'resume' went on from the old state")
-- the membrane viscosity: the chapter's form by default (run.json says so); the departure without
-- it (no_membrane_viscosity, the MPI smoke test's one-rank reference) flows otherwise; two of
-- the words at once are refused; a record made before the default changed (no membrane_viscosity
-- line in its settings) is refused, with the line named
assert(info:find('"membrane_viscosity": "chapter"', 1, true), "run.json lacks the membrane viscosity's form")
local noViscosity = "out_test_blood_tube_no_membrane_viscosity"
arg = { noViscosity, "smoke", "no_membrane_viscosity" }
dofile(here .. "/scripts/experiments/blood_tube.lua")
assert(slurp(noViscosity .. "/run.json"):find('"membrane_viscosity": "none"', 1, true), "run.json of the departure")
local _, _, noRows = readCsv(noViscosity .. "/viscosity.csv")
local withTerm, withoutTerm = value("relative_viscosity"), tonumber(noRows[1][column.relative_viscosity])
print(string.format("smoke: relative viscosity %.4f with the membrane viscosity, %.4f without", withTerm, withoutTerm))
assert(math.abs(withTerm - withoutTerm) > 1e-3, "the membrane viscosity changed nothing")
local okBoth, errBoth = pcall(runWith, out .. "_both", "no_membrane_viscosity", "central_membrane_viscosity")
assert(not okBoth and tostring(errBoth):find("give only one of no_membrane_viscosity and central_membrane_viscosity", 1, true),
       tostring(errBoth))
local okWords, errWords = pcall(runWith, out .. "_words", "edge_sweep_membrane_viscosity", "implicit_membrane_viscosity")
assert(not okWords and tostring(errWords):find("give only one of edge_sweep_membrane_viscosity and implicit_membrane_viscosity", 1, true),
       tostring(errWords))
-- a sampling time that holds no sample is refused before anything runs, with the least it takes
local okShort, errShort = pcall(runWith, out .. "_short", "sample_ms=0.001")
assert(not okShort and tostring(errShort):find("sample_ms = 0.001 gives 10 steps to sample, fewer than two samples", 1, true),
       tostring(errShort))
local recordPath = out .. "/cases/10_0.3.lua"
local record = assert(experiment.read_table(recordPath))
-- a record of the edge sweep (the default until 2026-12-25: its settings line without
-- " implicit") is refused by the default, naming the word that goes on with it
local sweepRecord = assert(experiment.read_table(recordPath))
for k, line in ipairs(sweepRecord.settings) do
  if line == "membrane_viscosity=chapter implicit" then sweepRecord.settings[k] = "membrane_viscosity=chapter" end
end
experiment.write_table(recordPath, sweepRecord)
arg = { out, "smoke", "resume" }
local okSweep, errSweep = pcall(dofile, here .. "/scripts/experiments/blood_tube.lua")
assert(not okSweep and tostring(errSweep):find("give edge_sweep_membrane_viscosity to go on with it", 1, true),
       tostring(errSweep))
local older = {}
for _, line in ipairs(record.settings) do
  if not line:find("^membrane_viscosity=") then older[#older + 1] = line end
end
record.settings = older
experiment.write_table(recordPath, record)
arg = { out, "smoke", "resume" }
local okOld, errOld = pcall(dofile, here .. "/scripts/experiments/blood_tube.lua")
assert(not okOld and tostring(errOld):find("membrane_viscosity=chapter", 1, true), tostring(errOld))
print("blood tube outputs ok")
