-- Blood in a tube (section 2.5, figure 8), short: the experiment in check mode, red cells at tube
-- hematocrit 0.30 in a 10 um tube for 3 ms to settle and 3 ms to sample. Checked against the
-- signatures of blood flow that show within that time, with limits from what the longer runs
-- measured (12 + 12 ms, and 40 + 20 ms; docs/experiments.md):
--   - the Fahraeus effect: the discharge hematocrit exceeds the tube hematocrit (0.37-0.38
--     against 0.30 in those runs);
--   - a core of cells with a cell-free layer: the velocity profile is blunter than the
--     solvent's parabola (the centre velocity over the mean velocity is 1.5 against 2.0);
--   - the suspension is more viscous than its solvent (relative viscosity 1.45-1.65 in those
--     runs, against the in-vitro fit's 1.24 at their discharge hematocrit);
--   - no plasma or cytosol particle on the wrong side of a membrane;
--   - the discharge hematocrit from the cytosol's velocity (the flux of cell volume) agrees with
--     the one from the membranes' velocity within 0.04 (0.026 measured in this run, 0.003 in the
--     12 + 12 ms run: the cells' shapes still change in the first milliseconds).
local here = debug.getinfo(1, "S").source:match("^@(.*)/tests/validation/[^/]+$") or "."
local out = "out_test_blood_tube_physics"
arg = { out, "check" }
dofile(here .. "/scripts/experiments/blood_tube.lua")

local function check(ok, ...)
  if not ok then error(string.format(...), 2) end
  print("ok: " .. string.format(...))
end
local function readCsv(path)
  local file = assert(io.open(path))
  local names = {}
  for name in file:read("l"):gmatch("[^,]+") do names[#names + 1] = name end
  local rows = {}
  for line in file:lines() do
    local row, k = {}, 0
    for v in line:gmatch("[^,]+") do k = k + 1; row[names[k]] = tonumber(v) end
    rows[#rows + 1] = row
  end
  file:close()
  return rows
end
local row = readCsv(out .. "/viscosity.csv")[1]
check(row.wrong_side == 0, "%d particles on the wrong side of a membrane", row.wrong_side)
check(row.discharge_hematocrit > row.tube_hematocrit + 0.03, "Fahraeus effect: H_D %.3f against H_T %.3f",
      row.discharge_hematocrit, row.tube_hematocrit)
check(math.abs(row.discharge_hematocrit - row.discharge_hematocrit_membranes) < 0.04,
      "H_D from the cytosol %.3f against %.3f from the membranes", row.discharge_hematocrit,
      row.discharge_hematocrit_membranes)
check(row.relative_viscosity > 1.15 and row.relative_viscosity < 2.2, "relative viscosity %.3f +- %.3f (Pries at H_D: %.3f)",
      row.relative_viscosity, row.relative_viscosity_error, row.pries_relative_viscosity)
check(row.cell_free_layer_um > 0.3 and row.cell_free_layer_um < 3, "cell-free layer %.2f um", row.cell_free_layer_um)
-- bluntness: the three innermost bins' mean velocity over the mean velocity, blood against solvent
local profile = readCsv(out .. "/profiles.csv")
local blood, solvent = 0, 0
for k = 1, 3 do blood, solvent = blood + profile[k].velocity_um_s / 3, solvent + profile[k].solvent_velocity_um_s / 3 end
local bloodRatio, solventRatio = blood / row.blood_velocity_um_s, solvent / row.solvent_velocity_um_s
check(solventRatio > 1.8 and solventRatio < 2.2, "the solvent's parabola: centre over mean velocity %.2f", solventRatio)
check(bloodRatio < 0.85 * solventRatio, "blunter than a parabola: centre over mean velocity %.2f against the solvent's %.2f",
      bloodRatio, solventRatio)
print("blood tube physics ok")
