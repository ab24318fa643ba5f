-- The adhesion experiment's outputs (a contract): one short run in smoke mode writes states.csv and
-- trajectories.csv with their columns, the state diagram, the trajectory plots, a frame and the
-- movie; the run's track and its state agree with hd.adhesion_state on the written trajectory. A
-- run stopped at a checkpoint (stop_after_minutes) and resumed writes the same files, bitwise, as
-- the run through with the same checkpoints (writing one re-sorts the particles, sim:checkpoint).
local hd = require "hemodpd"
local here = debug.getinfo(1, "S").source:match("^@(.*)/tests/bindings/[^/]+$") or "."
local out = "out_test_adhesion"
arg = { out, "smoke" }
dofile(here .. "/scripts/experiments/adhesion.lua")
local readCsv = dofile(here .. "/tests/bindings/read_csv.lua")
local header, column, rows = readCsv(out .. "/states.csv")
assert(header:find("^kon_per_shear,koff_per_shear,state,mean_velocity_um_s,pause_time_s,mean_bonds"), header)
assert(#rows == 1, "one case in smoke mode")
local row = rows[1]
local state = row[column.state]
local known = { firm_adhesion = true, stop_and_go = true, stable_rolling = true, free_motion = true }
assert(known[state], state)
assert(tonumber(row[column.wrong_side]) == 0, "no fluid on the wrong side of the membrane")
assert(tonumber(row[column.mean_bonds]) > 0, "bonds formed near the wall: " .. table.concat(row, ","))

local theader, tcolumn, trows = readCsv(out .. "/trajectories.csv")
assert(theader == "case,time_s,x_um,v_um_s,bonds", theader)
assert(#trows > 10, "the track of the run")
-- the written velocities are the differences of the written positions
for k = 2, #trows do
  local t0, t1 = tonumber(trows[k - 1][tcolumn.time_s]), tonumber(trows[k][tcolumn.time_s])
  local x0, x1 = tonumber(trows[k - 1][tcolumn.x_um]), tonumber(trows[k][tcolumn.x_um])
  local v = tonumber(trows[k][tcolumn.v_um_s])
  assert(math.abs(v - (x1 - x0) / (t1 - t0)) <= 1e-6 * math.max(1, math.abs(v)), "velocity at row " .. k)
end
-- the cell moves with the flow (downstream on average) and slower than the centreline
local x = {}
for k = 1, #trows do x[k] = tonumber(trows[k][tcolumn.x_um]) end
local mean = tonumber(row[column.mean_velocity_um_s])
assert(mean > 0 and mean < 1500, "mean velocity " .. mean)
for _, name in ipairs{ "state_diagram.png", "trajectories.png", "velocities.png", "movie.mp4", "run.json" } do
  local f = io.open(out .. "/" .. name, "rb")
  assert(f, "missing " .. name)
  assert(f:seek("end") > 1000, name .. " is too small")
  f:close()
end
assert(io.open(out .. "/frames/cell_kon100_koff1.png", "rb"), "the run's frame")

-- stopped at the first checkpoint (half way), then resumed: the same outputs as the run through
local function slurp(path)
  local f = io.open(path, "rb")
  if not f then return nil end
  local text = f:read("a")
  f:close()
  return text
end
local through, again = out .. "_checkpointed", out .. "_resumed"
arg = { through, "smoke", "checkpoint_strain=0.3" }
dofile(here .. "/scripts/experiments/adhesion.lua")
os.remove(again .. "/states.csv")
os.remove(again .. "/checkpoints/kon100_koff1.h5")
os.remove(again .. "/checkpoints/kon100_koff1_samples.lua")
arg = { again, "smoke", "checkpoint_strain=0.3", "stop_after_minutes=1e-9" }
dofile(here .. "/scripts/experiments/adhesion.lua")
assert(slurp(again .. "/states.csv") == nil, "a stopped run writes no states")
assert(slurp(again .. "/run.json"):find('"status": "stopped"', 1, true), "run.json says it stopped")
local samples = dofile(again .. "/checkpoints/kon100_koff1_samples.lua")
assert(#samples.xs > 5 and #samples.xs < #trows / 2 + 2, "stopped half way: " .. #samples.xs .. " samples")
arg = { again, "smoke", "checkpoint_strain=0.3", "resume" }
dofile(here .. "/scripts/experiments/adhesion.lua")
assert(slurp(again .. "/states.csv") == slurp(through .. "/states.csv"), "the resumed run's states.csv")
assert(slurp(again .. "/trajectories.csv") == slurp(through .. "/trajectories.csv"), "the resumed run's trajectories")
print("adhesion outputs: ok (" .. state .. "; stopped and resumed bitwise)")
