-- Optical-tweezers stretching of a red blood cell (section 2.3 of the chapter):
-- forces from 0 to 200 pN on the eps = 0.02 fraction of vertices at each end, in opposite
-- directions; after relaxing, the axial diameter D_A and the transverse diameter D_T are
-- averaged and compared with the measurements of Mills et al. (2004).
--
--   hemodpd scripts/experiments/stretching.lua [output folder] [quick] [per_edge_angles]
--                                              [key=value ...]
--
-- `help` as the first argument lists the physical parameters (vertices, shear_modulus_N_m,
-- bending_rigidity_J, membrane_viscosity_Pa_s, diameter_um, seed, threads) with their defaults.
--
-- Writes diameters.csv to the output folder (default out/stretching) with the columns
--   n_vertices,force_pN,axial_um,transverse_um            (the simulation)
--   measured_axial_um,measured_axial_lo_um,measured_axial_hi_um,
--   measured_transverse_um,measured_transverse_lo_um,measured_transverse_hi_um   (Mills 2004)
--   inside_spread                                          (1 if both diameters lie in the spread)
--   axial_error_um,transverse_error_um     the simulated means' standard errors (5 blocks)
--   vtu/cell_nv500.pvd, vtu/cell_nv1000.pvd   the cell at each force (ParaView)
--   frames/frame_NNNN.png, movie.mp4            the N_v = 500 cell being stretched
--   diameters.png, diameters.svg                D_A and D_T against force with the measured data
--   run.json                                    how the run was made, every parameter used
-- `quick` runs four forces with shorter relaxation; `per_edge_angles` gives bending each edge's
-- own angle as reference (a departure from the chapter's one theta0 = 0, for comparison).
local hd = require "hemodpd"
local flow = require "hemodpd.flow"

local experiment = require "hemodpd.experiment"

local run = experiment.start{
  name = "stretching", script = "scripts/experiments/stretching.lua",
  summary = "optical-tweezers stretching of a red blood cell (section 2.3, figure 4)",
  positional = { { "out", "out/stretching", "output folder" } },
  words = { quick = "four forces, shorter relaxation (about a minute)",
            per_edge_angles = "bending with each edge's own angle as reference (a departure from the chapter)" },
  parameters = {
    { "vertices", { 500, 1000 }, "", "mesh vertex counts, one simulation each (the first is filmed)", min = 12 },
    { "shear_modulus_N_m", 6.3e-6, "N/m", "membrane shear modulus mu0", above = 0 },
    { "bending_rigidity_J", 2.4e-19, "J", "bending rigidity k_c", above = 0 },
    { "membrane_viscosity_Pa_s", 0.022, "Pa s", "membrane viscosity eta_m", min = 0 },
    { "diameter_um", 7.82, "um", "cell diameter at rest", above = 0 },
  },
  seed = 11, threads = 1,
}
if not run then return end
local out, quick, perEdgeAngles = run.out, run.words.quick, run.words.per_edge_angles
local par = run.parameters
for _, nv in ipairs(par.vertices) do
  if math.type(nv) ~= "integer" then error("stretching: vertices must be whole numbers, got " .. nv) end
end
local filmed = par.vertices[1]
local modelParameters = {}  -- each mesh's model parameters, for run.json
local measuredPath = hd.share_dir .. "/reference/mills2004_optical_tweezers.csv"

-- measured data: force_pN,transverse_um,axial_um,...
local measured = {}
for line in io.lines(measuredPath) do
  if not line:match("^#") and not line:match("^force") then
    local v = {}
    for x in line:gmatch("[^,]+") do v[#v + 1] = tonumber(x) end
    measured[#measured + 1] = { force = v[1], transverse = v[2], axial = v[3], transverse_lo = v[4],
                                transverse_hi = v[5], axial_lo = v[6], axial_hi = v[7] }
  end
end

-- units: 1 model length = 1 um, kBT = 0.0945 at 310 K, 1 model time = 10 ms
local units = hd.Units{ length_um = 1, model_length = 1, temperature = 310, model_kBT = 0.0945, time = 1e-2 }

-- One simulation per mesh; the force is raised step by step (quasi-static loading), the cell
-- relaxes at each force, then D_A and D_T are averaged.
local function stretch(vertices, forces)
  local cell = hd.mesh.biconcave{ vertices = vertices, diameter = par.diameter_um }   -- model length = 1 um
  local params = hd.rbc_parameters{ units = units, mesh = cell, shear_modulus = par.shear_modulus_N_m,
                                    bending_rigidity = par.bending_rigidity_J,
                                    membrane_viscosity = par.membrane_viscosity_Pa_s }
  if vertices == filmed then print(params.description) end
  modelParameters["nv" .. vertices] = experiment.numbers(params)
  local sim = hd.Simulation{ box = {40, 40, 40}, dt = 0.002, seed = par.seed, threads = run:threads() }
  run:record(sim)
  local membrane = sim:add_species{ name = "membrane", mass = 1 }
  local cells = sim:add_cells{ name = "rbc", mesh = cell, species = membrane,
                               centers = {{20, 20, 20}}, parameters = params, per_edge_angles = perEdgeAngles }
  local plus = cells:select{ cell = 1, fraction = 0.02, axis = "x", side = "max" }
  local minus = cells:select{ cell = 1, fraction = 0.02, axis = "x", side = "min" }
  local pullPlus = cells:apply_force(1, plus, {0, 0, 0})
  local pullMinus = cells:apply_force(1, minus, {0, 0, 0})
  local vtu = hd.VtuWriter{ sim = sim, cells = cells, folder = out .. "/vtu", name = "cell_nv" .. vertices }
  local scene, frame = nil, 0
  if vertices == filmed then
    -- the camera fits the cell with a margin at each force; 1 model length = 1 um for the scale bar
    scene = hd.Scene{ sim = sim, cells = cells, width = 640, height = 400, view = "z", length_unit_um = 1 }
    sim:every(quick and 2000 or 1000, function()
      scene:frame(string.format("%s/frames/frame_%04d.png", out, frame))
      frame = frame + 1
    end)
  end
  local samplesA, samplesT, sampling = {}, {}, false
  sim:every(50, function()
    if not sampling then return end
    local dA, dT = cells:stretch_diameters(1, plus, minus, "x")
    samplesA[#samplesA + 1], samplesT[#samplesT + 1] = dA, dT
  end)
  local rows = {}
  local relax, sample = quick and 4000 or 8000, quick and 2000 or 4000
  for _, fpN in ipairs(forces) do
    local F = units:to_model(fpN * 1e-12, "N")
    pullPlus:set{F, 0, 0}
    pullMinus:set{-F, 0, 0}
    if scene then scene:set_title(string.format("N_v = %d, stretching force %.0f pN", vertices, fpN)) end
    sampling = false
    sim:run(relax)
    samplesA, samplesT, sampling = {}, {}, true
    sim:run(sample)
    -- the means, and their standard errors from 5 blocks of the sampling window
    local dA, dT = flow.mean_and_error(samplesA), flow.mean_and_error(samplesT)
    local errA = select(2, flow.block_mean_and_error(samplesA, 5))
    local errT = select(2, flow.block_mean_and_error(samplesT, 5))
    vtu:write()
    print(string.format("N_v %5d  F %6.1f pN  D_A %6.3f um  D_T %6.3f um", vertices, fpN, dA, dT))
    rows[#rows + 1] = { vertices, fpN, dA, dT, errA, errT }
  end
  return rows
end

local forces = {}
for _, m in ipairs(measured) do forces[#forces + 1] = m.force end
if quick then forces = { 0, 47.245, 108.949, 192.688 } end
local all, inside, total = {}, 0, 0
for _, nv in ipairs(par.vertices) do
  for _, row in ipairs(stretch(nv, forces)) do
    local m
    for _, x in ipairs(measured) do if x.force == row[2] then m = x end end
    local ok = row[3] >= m.axial_lo and row[3] <= m.axial_hi and
               row[4] >= m.transverse_lo and row[4] <= m.transverse_hi
    inside, total = inside + (ok and 1 or 0), total + 1
    all[#all + 1] = { row[1], row[2], row[3], row[4], m.axial, m.axial_lo, m.axial_hi,
                      m.transverse, m.transverse_lo, m.transverse_hi, ok and 1 or 0, row[5], row[6] }
  end
end
hd.write_csv(out .. "/diameters.csv",
  {"n_vertices", "force_pN", "axial_um", "transverse_um", "measured_axial_um", "measured_axial_lo_um",
   "measured_axial_hi_um", "measured_transverse_um", "measured_transverse_lo_um",
   "measured_transverse_hi_um", "inside_spread", "axial_error_um", "transverse_error_um"}, all)
print(string.format("%d of %d (N_v, force) points inside the measured spread", inside, total))

-- the plot: simulated diameters against force (lines with a marker at each force run), the
-- measurements as points with their spread as error bars; a vector copy diameters.svg beside it
local series = {}
local mf, ma, malo, mahi, mt, mtlo, mthi = {}, {}, {}, {}, {}, {}, {}
for _, m in ipairs(measured) do
  mf[#mf + 1], ma[#ma + 1], malo[#malo + 1], mahi[#mahi + 1] = m.force, m.axial, m.axial_lo, m.axial_hi
  mt[#mt + 1], mtlo[#mtlo + 1], mthi[#mthi + 1] = m.transverse, m.transverse_lo, m.transverse_hi
end
series[#series + 1] = { name = "D_A measured (Mills 2004)", x = mf, y = ma, err_lo = malo, err_hi = mahi, points = true }
series[#series + 1] = { name = "D_T measured (Mills 2004)", x = mf, y = mt, err_lo = mtlo, err_hi = mthi, points = true }
for _, nv in ipairs(par.vertices) do
  local f, a, t, ea, et = {}, {}, {}, {}, {}
  for _, row in ipairs(all) do
    if row[1] == nv then
      f[#f + 1], a[#a + 1], t[#t + 1], ea[#ea + 1], et[#et + 1] = row[2], row[3], row[4], row[12], row[13]
    end
  end
  series[#series + 1] = { name = "D_A, N_v = " .. nv, x = f, y = a, err = ea, markers = true, dashed = nv ~= par.vertices[1] }
  series[#series + 1] = { name = "D_T, N_v = " .. nv, x = f, y = t, err = et, markers = true, dashed = nv ~= par.vertices[1] }
end
hd.plot{ path = out .. "/diameters.png", series = series, title = "Optical-tweezers stretching of a red blood cell",
         xlabel = "stretching force (pN)", ylabel = "diameter (um)" }
local ok, err = pcall(hd.movie, { frames = out .. "/frames/frame_%04d.png", output = out .. "/movie.mp4", fps = 8 })
print(ok and ("written: " .. out .. "/movie.mp4") or ("no movie: " .. tostring(err)))
print("written: " .. out .. "/diameters.csv")
local at193 = {}
for _, row in ipairs(all) do
  if row[2] == forces[#forces] then at193["nv" .. row[1]] = { axial_um = row[3], transverse_um = row[4] } end
end
run:finish{ model_parameters = modelParameters, results = { points_inside_spread = inside, points = total, largest_force_pN = forces[#forces],
                        at_largest_force = at193 } }
