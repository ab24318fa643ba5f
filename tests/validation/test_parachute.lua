-- The parachute physics (section 2.5, figure 7), short: the experiment in check mode, a healthy
-- cell in the chapter's model (with its membrane viscosity, each cell's network solved at once:
-- the experiment's default since 2026-12-25) in a 9 um tube at rest and at 200 um/s (target mean
-- velocity), 45,000 steps to settle and 2500 to sample each (15,000 to settle without the
-- membrane viscosity, which lets the shape change three times faster; the quick mode takes
-- 120,000 and 5000).
-- Checked against what the longer runs measured and the spread of seeds in check mode:
--   - at rest the cell relaxes from the mesh's shape (axial eigenvalue 0.856 um^2) to its own
--     flatter disc (0.792-0.800 in 40,000-120,000 steps);
--   - at 200 um/s it is turning into a parachute: its axial eigenvalue exceeds the resting one
--     by 0.09 or more (a biconcave disc: below 0.05; quick mode's settled parachutes: 0.27-0.33
--     at 196-200 um/s with the edge sweep), axis along the tube;
--   - the mean velocity the flow reaches is the one the body force was set for, less what the
--     cell's obstruction takes (the flow's viscosity is measured by the experiment itself);
--   - no plasma or cytosol particle on the wrong side of the membrane.
-- In check mode the parachute has not fully settled, and with the whole of eq. (3)'s friction it
-- settles more slowly than with the edge sweep's 0.57 of it (docs/cells.md). Seeds 31, 32, 33
-- gave (2026-12-25, implicit solve, before its speed-up changed the last bits): rest axial
-- eigenvalue 0.8127, 0.8032, 0.7946; excess at 200 um/s 0.131, 0.150, 0.152; mean velocity
-- 166.3, 160.7, 165.7 um/s; at rest -1.4 to -2.9 um/s (with the edge sweep, 2026-12-24: 0.7923,
-- 0.7921, 0.7946; 0.219, 0.234, 0.232; 163.6, 158.2, 168.6; without the term, at 15,000 steps:
-- 0.805, 0.795, 0.798; 0.223, 0.213, 0.201; 162.0, 158.1, 160.4). The limits are three to five of
-- the seeds' standard deviations about their mean; the per-edge bending model stays at the
-- mesh's 0.856 at rest and fails the first.
local here = debug.getinfo(1, "S").source:match("^@(.*)/tests/validation/[^/]+$") or "."
local out = "out_test_parachute_physics"
arg = { out, "check", "seed=" .. (arg and arg[1] or "31") }
dofile(here .. "/scripts/experiments/parachute.lua")

local function check(ok, ...)
  if not ok then error(string.format(...), 2) end
  print("ok: " .. string.format(...))
end

local file = assert(io.open(out .. "/shape.csv"))
local header = {}
for name in file:read("l"):gmatch("[^,]+") do header[#header + 1] = name end
local rows = {}
for line in file:lines() do
  local row, k = {}, 0
  for value in line:gmatch("[^,]+") do
    k = k + 1
    row[header[k]] = tonumber(value)
  end
  rows[#rows + 1] = row
end
file:close()
check(#rows == 2, "two runs in shape.csv (%d)", #rows)
local rest, flow = rows[1], rows[2]
check(rest.target_velocity_um_s == 0 and flow.target_velocity_um_s == 200, "the runs are at rest and at 200 um/s")

check(rest.axial_eigenvalue > 0.775 and rest.axial_eigenvalue < 0.835,
      "at rest the cell relaxes to its own disc: axial eigenvalue %.4f um^2 (mesh %.4f; 0.80 after 60,000 steps)",
      rest.axial_eigenvalue, rest.mesh_axial_eigenvalue)
check(math.abs(rest.mean_velocity_um_s) < 10, "at rest the fluid does not flow: %.2f um/s", rest.mean_velocity_um_s)
check(flow.excess_axial_eigenvalue > 0.09 and flow.excess_axial_eigenvalue < 0.21,
      "at %.0f um/s turning into a parachute: excess axial eigenvalue %.4f um^2 (a biconcave disc: below 0.05)",
      flow.mean_velocity_um_s, flow.excess_axial_eigenvalue)
check(flow.axis_alignment > 0.95, "its axis along the tube: alignment %.3f", flow.axis_alignment)
check(flow.mean_velocity_um_s > 145 and flow.mean_velocity_um_s < 182,
      "the flow reaches %.1f um/s for a target of 200 (less the cell's obstruction; 200 for 250 in quick mode)",
      flow.mean_velocity_um_s)
check(rest.wrong_side == 0 and flow.wrong_side == 0, "no fluid particle on the wrong side of the membrane")
print("parachute physics ok")
