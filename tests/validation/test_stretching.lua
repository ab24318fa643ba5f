-- The stretching experiment in quick mode, in the chapter's model: D_A inside the measured spread
-- of Mills et al. (2004) at every force; D_T inside it or, for the coarser N_v = 500 cell, at
-- most 0.15 um above its upper side (the full sweep puts it 0.03-0.11 um above at 19-109 pN, the
-- N_v = 1000 cell inside everywhere); N_v = 500 and 1000 within 3% of each other in D_A and 4% in
-- D_T (in the chapter's model the coarser cell relaxes to a disc 2% wider, 7.99 against 7.83 um
-- across, and its D_T stays up to 3.3% larger under load, at 47 pN).
local dir = os.tmpname()
os.remove(dir)
local here = debug.getinfo(1, "S").source:match("^@(.*/)")
arg = { dir, "quick" }
dofile(here .. "../../scripts/experiments/stretching.lua")
local rows, header = {}, nil
for line in io.lines(dir .. "/diameters.csv") do
  local cells = {}
  for x in line:gmatch("[^,]+") do cells[#cells + 1] = x end
  if not header then
    header = {}
    for k, name in ipairs(cells) do header[name] = k end
  else
    rows[#rows + 1] = cells
  end
end
for _, column in ipairs{"n_vertices", "force_pN", "axial_um", "transverse_um"} do
  assert(header[column], "diameters.csv lacks the column " .. column)
end
local byForce = {}
for _, r in ipairs(rows) do
  local nv, f = tonumber(r[header.n_vertices]), tonumber(r[header.force_pN])
  local a, t = tonumber(r[header.axial_um]), tonumber(r[header.transverse_um])
  assert(a >= tonumber(r[header.measured_axial_lo_um]) and a <= tonumber(r[header.measured_axial_hi_um]),
         string.format("N_v %d, %g pN: D_A %.3f outside the measured spread", nv, f, a))
  local above = nv == 500 and 0.15 or 0
  assert(t >= tonumber(r[header.measured_transverse_lo_um]) and t <= tonumber(r[header.measured_transverse_hi_um]) + above,
         string.format("N_v %d, %g pN: D_T %.3f outside the measured spread", nv, f, t))
  byForce[f] = byForce[f] or {}
  byForce[f][nv] = { a, t }
end
for f, m in pairs(byForce) do
  assert(math.abs(m[500][1] / m[1000][1] - 1) < 0.03, "N_v 500 and 1000 differ in D_A at " .. f)
  assert(math.abs(m[500][2] / m[1000][2] - 1) < 0.04, "N_v 500 and 1000 differ in D_T at " .. f)
end
print("stretching ok: " .. #rows .. " rows")
