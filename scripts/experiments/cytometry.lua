-- Twisting-torque cytometry (section 2.4 of the chapter, eq. 8, figures 5 and 6): a rigid bead
-- glued to the top of a red cell is twisted by an oscillating torque T(t) = dT sin(w t) about an
-- axis parallel to the membrane; the bead centre's displacement along the twisting direction
-- follows with amplitude dd and lag phi, and the membrane's complex modulus is
-- g' = (dT~/dd) cos phi, g'' = (dT~/dd) sin phi, with dT~ the specific torque (torque per bead
-- volume), the convention of the measurements (Puig-de-Morales-Marinkovic et al. 2007).
--
--   hemodpd scripts/experiments/cytometry.lua [out] [quick | full | smoke] [key=value ...]
--
-- The set-up (membrane only, no solvent, as the stretching test; docs/cytometry.md says why):
--   the cell: a biconcave membrane (eq. 1) lying flat, its underside within hold_um of its lowest
--     point held still (a fixed rigid body: the cell stuck to the dish);
--   the bead: 162 vertices on a rigid sphere of bead_diameter_um resting on the cell's top centre;
--     the membrane vertices under it, within contact_diameter_um / 2 of the axis, are glued to it
--     (part of the rigid body). The torque acts on the body (bead and patch), about y; the
--     displacement is the bead centre's (the mean of its particles) along x.
--   The vertex mass is numerical: 0.2 model units, shrinking as 1/f^2 above 50 Hz with dt, so
--     that the membrane's own inertia stays out of the response (docs/cytometry.md).
--   Each run relaxes, then drives; after the transient, a sinusoid with a linear drift is
--   fitted to whole periods; amplitude and phase come from that fit, their errors from fits of
--   each period alone (the spread of repeats) or the fit's own error, whichever is larger.
--
-- Outputs (a contract):
--   moduli.csv   frequency_Hz,g_storage,g_loss,g_storage_error,g_loss_error,phase_rad,displacement_nm,
--                bending_rigidity_J,membrane_viscosity_Pa_s (g in Pa/nm), then torque_pN_um, bead_mass_kg,
--                periods, case (healthy, soft, viscous, linearity, heavy_bead), vertex_mass, dt_us
--   moduli.png   g' and g'' against frequency (log axes) for each parameter set (figure 6), with the
--                fitted power law of g''; moduli_inertia.png: g' with a light and a heavy bead (its inset)
--   response.csv, response.png   torque and displacement over time of one run (figure 5, right)
--   frames/cell_with_bead.png (figure 5, left), movie.mp4 of a few periods
local hd = require "hemodpd"
local flow = require "hemodpd.flow"
local experiment = require "hemodpd.experiment"

local run = experiment.start{
  name = "cytometry", script = "scripts/experiments/cytometry.lua",
  summary = "twisting-torque cytometry of a red cell: the complex modulus g'(w), g''(w) (section 2.4, figures 5 and 6)",
  positional = { { "out", "out/cytometry", "output folder" },
                 { "mode", "quick", "quick, full or smoke", choices = { "quick", "full", "smoke" } } },
  words = { central_membrane_viscosity = "the membrane viscosity in its central form, a departure (hd.rbc_parameters' viscosity_form = \"central\": gamma^T = 0 and gamma^C = 4 eta_m / sqrt(3), the same shear viscosity from forces along the edges, which do not resist the edges' rotations as eq. (3)'s gamma^T does); its gamma^C is 3.25 times the chapter's gamma^T + gamma^C along an edge, so give a dt_us below 5" },
  parameters = {
    { "vertices", 500, "", "mesh vertices of the cell", min = 100 },
    { "diameter_um", 7.82, "um", "cell diameter at rest", above = 0 },
    { "shear_modulus_N_m", 6.3e-6, "N/m", "membrane shear modulus mu0", above = 0 },
    { "bead_diameter_um", 4.5, "um", "bead diameter (a common OMTC bead)", above = 0 },
    { "contact_diameter_um", 2.0, "um", "diameter of the glued patch (the seed's bead contact, section 2.3)", above = 0 },
    { "hold_um", 0.2, "um", "the underside within this of the lowest point is held", above = 0 },
    { "torque_pN_um", 0.5, "pN um", "torque amplitude dT at 1 Hz", above = 0 },
    { "torque_exponent", 0.5, "", "dT grows as f^this (the response shrinks with f: keeps it above the noise)", min = 0 },
    { "vertex_mass", 0.2, "", "a membrane vertex's mass in model units (lighter needs a shorter dt_us)", above = 0 },
    { "bead_mass", 0.03, "", "the bead's mass in model units (0.03: 1.4e-13 kg, a 4.5 um bead of 3 g/cm^3)", above = 0 },
    { "heavy_bead_mass", 1.0, "", "the heavy bead of the inertia runs (model units)", above = 0 },
    { "dt_us", 5.0, "us", "time step (at vertex_mass; it shrinks with the mass)", above = 0 },
    { "inertia_frequency_Hz", 50.0, "Hz", "above it the vertex mass (and dt) shrink as 1/f^2 (0: never)", min = 0 },
    { "frequency_Hz", 0.0, "Hz", "run this one frequency only, healthy parameters (0: the mode's)", min = 0 },
    { "relax_ms", 40.0, "ms", "relaxation before the torque starts", min = 0 },
    { "periods", 0, "", "measured periods per run (0: the mode's, at least 3 and 0.1 s)", min = 0 },
  },
  seed = 13, threads = 1,
}
if not run then return end
local par, out, mode = run.parameters, run.out, run.mode
local smoke = mode == "smoke"

-- units: 1 model length = 1 um, kBT = 0.0945 at 310 K, 1 model time = 10 ms (the stretching test's)
local units = hd.Units{ length_um = 1, model_length = 1, temperature = 310, model_kBT = 0.0945, time = 1e-2 }
local a = par.bead_diameter_um / 2
local beadVolume = 4 / 3 * math.pi * (a * 1e-6) ^ 3  -- m^3
local massKg = units:to_physical(1, "kg")

-- the parameter sets of figure 6 and the frequencies of each mode
local sets = {
  { name = "healthy", kc = 4.8e-19, eta = 0.022 },  -- the chapter's best fit
  { name = "soft", kc = 2.4e-19, eta = 0.022 },     -- the widely used k_c
  { name = "viscous", kc = 4.8e-19, eta = 0.044 },  -- twice the membrane viscosity
}
local frequencies = ({ smoke = { 30, 100 }, quick = { 1, 4.64, 21.5, 100 },
                       full = { 0.316, 1, 3.16, 10, 31.6, 100 } })[mode]
local heavyFrequencies = ({ smoke = {}, quick = { 21.5, 100 }, full = { 10, 31.6, 100 } })[mode]
local linearFrequency = ({ smoke = nil, quick = 4.64, full = 3.16 })[mode]
if par.frequency_Hz > 0 then
  sets, frequencies, heavyFrequencies, linearFrequency = { sets[1] }, { par.frequency_Hz }, {}, nil
elseif smoke then
  sets = { sets[1] }
end

local cellMesh = hd.mesh.biconcave{ vertices = par.vertices, diameter = par.diameter_um }
local beadMesh = hd.mesh.icosphere{ subdivisions = 2, radius = a }
local zLow, zTop = math.huge, -math.huge  -- the cell's lowest point, its top on the axis
for _, v in ipairs(cellMesh:vertices()) do
  zLow = math.min(zLow, v[3])
  if v[1] ^ 2 + v[2] ^ 2 < 0.25 and v[3] > 0 then zTop = math.max(zTop, v[3]) end
end
local patch, held = {}, {}
for k, v in ipairs(cellMesh:vertices()) do
  if v[3] > 0 and v[1] ^ 2 + v[2] ^ 2 < (par.contact_diameter_um / 2) ^ 2 then patch[#patch + 1] = k end
  if v[3] < zLow + par.hold_um then held[#held + 1] = k end
end
print(string.format("cell %d vertices, %d glued under the bead (contact %.2g um), %d held; bead %.2g um, dt %.3g us",
                    par.vertices, #patch, par.contact_diameter_um, #held, par.bead_diameter_um, par.dt_us))

local modelParameters = {}
local side, center = 30, 15
-- One run: relax, drive at frequency f with torque amplitude torque (pN um), fit the response.
-- `record`: keep the samples; `film`: frames of a few periods for the movie.
-- The membrane vertices' mass is numerical (a real membrane is lighter by orders of magnitude):
-- above inertia_frequency_Hz it shrinks as 1/f^2, and dt with it (the membrane viscosity's
-- dissipative forces need gamma dt / m below 1), so that m w^2, the vertices' inertia against
-- the membrane's stiffness, stays what it is at that frequency.
local function vertexMass(f)
  local fi = par.inertia_frequency_Hz
  return par.vertex_mass * ((fi > 0 and f > fi) and (fi / f) ^ 2 or 1)
end
local function runOne(set, f, torque, beadMass, record, film)
  local mass = vertexMass(f)
  local dtSeconds = par.dt_us * 1e-6 * mass / par.vertex_mass
  local dt = units:to_model(dtSeconds, "s")
  local params = hd.rbc_parameters{ units = units, mesh = cellMesh, shear_modulus = par.shear_modulus_N_m,
                                    bending_rigidity = set.kc, membrane_viscosity = set.eta,
                                    viscosity_form = run.words.central_membrane_viscosity and "central" or "chapter" }
  modelParameters[set.name] = modelParameters[set.name] or experiment.numbers(params)
  local sim = hd.Simulation{ box = { side, side, side }, dt = dt, seed = par.seed, threads = run:threads() }
  run:record(sim)
  local membrane = sim:add_species{ name = "membrane", mass = mass }
  local beadSpecies = sim:add_species{ name = "bead", mass = beadMass / beadMesh:vertex_count() }
  local cells = sim:add_cells{ name = "rbc", mesh = cellMesh, species = membrane, parameters = params,
                               centers = { { center, center, center } } }
  local beadCenter = center + zTop + a
  local bead = sim:add_cells{ name = "bead", mesh = beadMesh, species = beadSpecies, parameters = params,
                              centers = { { center, center, beadCenter } }, forces = "" }
  local body = sim:add_rigid_body{ name = "bead", species = beadSpecies, attach = { cells = cells, vertices = patch } }
  sim:add_rigid_body{ name = "dish", fixed = true, attach = { cells = cells, vertices = held } }
  sim:run(math.floor(units:to_model(par.relax_ms * 1e-3, "s") / dt + 0.5))

  local omega = 2 * math.pi * units:to_physical(1, "s") * f  -- per model time
  local period = 1 / (f * dtSeconds)                         -- steps
  local transient = math.max(1, math.ceil(0.03 * f))         -- at least a period and 30 ms
  local periods = par.periods > 0 and par.periods or smoke and 1 or math.max(3, math.ceil(0.3 * f))
  local stride = math.max(1, math.floor(period / 100))
  local dT = units:to_model(torque * 1e-18, "J")
  local t0 = sim.time
  body:set{ oscillating_torque = { amplitude = { 0, dT, 0 }, omega = omega, phase = -omega * t0 } }
  -- the bead's centre: the mean of its particles (the body's centre of mass includes the patch)
  local function beadX()
    local sum, p = 0, sim:unwrapped_positions(beadSpecies)
    for _, q in ipairs(p) do sum = sum + q[1] end
    return sum / #p
  end
  local x0 = beadX()
  local t, x = {}, {}
  local transientTime = transient / f / units:to_physical(1, "s")  -- model time
  sim:every(stride, function()
    if sim.time - t0 < transientTime - 1e-9 then return end
    t[#t + 1], x[#x + 1] = sim.time - t0, beadX() - x0
  end)
  if film then  -- 12 frames a period over the first three measured periods
    -- seen along the torque's axis: the bead rolls by a few hundred nm (thermal speeds would
    -- drown a colouring by speed)
    local scene = hd.Scene{ sim = sim, cells = { cells, bead }, width = 640, height = 420, view = "y",
                            color_by = "cell", length_unit_um = 1 }
    local frame = 0
    sim:every(math.max(1, math.floor(period / 12)), function()
      if sim.time - t0 < transientTime - 1e-9 or frame >= 36 then return end
      scene:set_title(string.format("twisting at %.3g Hz, t = %.1f ms", f, units:to_physical(sim.time - t0, "ms")))
      scene:frame(string.format("%s/movie_frames/frame_%04d.png", out, frame))
      frame = frame + 1
    end)
  end
  sim:run(math.floor((transient + periods) * period + 0.5))
  if film then
    local still = hd.Scene{ sim = sim, cells = { cells, bead }, width = 800, height = 500, view = "y",
                            color_by = "cell", length_unit_um = 1 }
    still:set_title("a bead glued to the top of a red cell (twisting about y)")
    still:frame(out .. "/frames/cell_with_bead.png")
  end
  -- the whole fit, then each period alone
  local fit = hd.fit_sinusoid{ t = t, y = x, omega = omega }
  local per = math.floor(#t / periods)
  local gs, gl = {}, {}
  local function moduli(amplitude, phase)
    local g = (torque * 1e-18 / beadVolume) / (amplitude * 1e3)  -- Pa / nm (amplitude in um)
    return g * math.cos(phase), g * math.sin(phase)
  end
  if periods > 1 then
    for p = 1, periods do
      local tp, xp = {}, {}
      for k = (p - 1) * per + 1, p * per do tp[#tp + 1], xp[#xp + 1] = t[k], x[k] end
      local one = hd.fit_sinusoid{ t = tp, y = xp, omega = omega }
      gs[#gs + 1], gl[#gl + 1] = moduli(one.amplitude, one.phase)
    end
  end
  local gStorage, gLoss = moduli(fit.amplitude, fit.phase)
  -- the fit's own error, propagated: g = c / amplitude, so dg/g = d(amplitude)/amplitude
  local g = math.sqrt(gStorage ^ 2 + gLoss ^ 2)
  local fitStorage = g * math.sqrt((fit.amplitude_error / fit.amplitude * math.cos(fit.phase)) ^ 2 +
                                   (fit.phase_error * math.sin(fit.phase)) ^ 2)
  local fitLoss = g * math.sqrt((fit.amplitude_error / fit.amplitude * math.sin(fit.phase)) ^ 2 +
                                (fit.phase_error * math.cos(fit.phase)) ^ 2)
  print(string.format("%-8s f %7.3g Hz  dT %4.2g pN um  bead %5.3g  vertex %5.3g  dd %7.2f nm  phi %6.3f  g' %9.3e  g'' %9.3e Pa/nm  (noise %.1f nm, %d periods)",
                      set.name, f, torque, beadMass, mass, fit.amplitude * 1e3, fit.phase, gStorage, gLoss, fit.residual_rms * 1e3, periods))
  return { f = f, gStorage = gStorage, gLoss = gLoss,
           gStorageError = math.max(select(2, flow.mean_and_error(gs)), fitStorage),
           gLossError = math.max(select(2, flow.mean_and_error(gl)), fitLoss),
           phase = fit.phase, displacement = fit.amplitude * 1e3, kc = set.kc, eta = set.eta, torque = torque,
           beadMass = beadMass, vertexMass = mass, periods = periods, t = record and t, x = record and x, omega = omega,
           dtSeconds = dtSeconds }
end

-- ---------------------------------------------------------------- the runs
local rows, csvRows, recorded = {}, {}, nil
local function add(case, r)
  rows[#rows + 1] = { case = case, r = r }
  csvRows[#csvRows + 1] = { r.f, r.gStorage, r.gLoss, r.gStorageError, r.gLossError, r.phase, r.displacement, r.kc,
                            r.eta, r.torque, r.beadMass * massKg, r.periods, case, r.vertexMass, r.dtSeconds * 1e6 }
  hd.write_csv(out .. "/moduli.csv", { "frequency_Hz", "g_storage", "g_loss", "g_storage_error", "g_loss_error",
                                       "phase_rad", "displacement_nm", "bending_rigidity_J", "membrane_viscosity_Pa_s",
                                       "torque_pN_um", "bead_mass_kg", "periods", "case", "vertex_mass", "dt_us" }, csvRows,
               { "g_storage and g_loss (and their errors) in Pa/nm: the specific torque (torque per bead volume in Pa)",
                 "over the bead centre's displacement amplitude (nm) as in eq. (8) of the chapter; phase_rad: the lag",
                 "of the displacement behind the torque; bead_mass_kg: the bead's mass; vertex_mass: a membrane vertex's",
                 "mass in model units; dt_us: the time step" })
end
local filmAt = frequencies[math.min(#frequencies, 3)]
local function torqueAt(f) return par.torque_pN_um * f ^ par.torque_exponent end
for _, set in ipairs(sets) do
  for _, f in ipairs(frequencies) do
    local first = set == sets[1]
    local chosen = first and (f == filmAt or par.frequency_Hz > 0)
    local r = runOne(set, f, torqueAt(f), par.bead_mass, chosen, chosen and not smoke)
    if r.t then recorded = r end
    add(set.name, r)
  end
end
local linear
if linearFrequency then
  local single
  for _, row in ipairs(rows) do if row.case == "healthy" and row.r.f == linearFrequency then single = row.r end end
  local double = runOne(sets[1], linearFrequency, 2 * torqueAt(linearFrequency), par.bead_mass)
  add("linearity", double)
  linear = { frequency_Hz = linearFrequency, displacement_nm = single.displacement, doubled_displacement_nm = double.displacement,
             ratio = double.displacement / single.displacement }
  print(string.format("linearity at %.3g Hz: doubling the torque moves the bead %.3f times as far", linearFrequency, linear.ratio))
end
for _, f in ipairs(heavyFrequencies) do add("heavy_bead", runOne(sets[1], f, torqueAt(f), par.heavy_bead_mass)) end
print("written: " .. out .. "/moduli.csv")

-- figure 5, right: the torque and the displacement over time in one run
if recorded then
  local resp, times, torques, shifts = {}, {}, {}, {}
  local dTmax = recorded.torque
  for k, tk in ipairs(recorded.t) do
    local ts = units:to_physical(tk, "s")
    local torqueNow = dTmax * math.sin(recorded.omega * tk)
    resp[#resp + 1] = { ts, torqueNow, recorded.x[k] * 1e3 }
    times[#times + 1], torques[#torques + 1], shifts[#shifts + 1] = ts * 1e3, torqueNow, recorded.x[k] * 1e3
  end
  hd.write_csv(out .. "/response.csv", { "time_s", "torque_pN_um", "displacement_nm" }, resp,
               { string.format("healthy cell at %.3g Hz: torque on the bead and its centre's displacement along x", recorded.f) })
  local scale = 0
  for _, v in ipairs(shifts) do scale = math.max(scale, math.abs(v)) end
  local scaled = {}
  for k, v in ipairs(torques) do scaled[k] = v / dTmax * scale end
  hd.plot{ path = out .. "/response.png", title = string.format("bead response at %.3g Hz (healthy cell)", recorded.f),
           xlabel = "time (ms)", ylabel = "displacement (nm)",
           series = { { name = "displacement", x = times, y = shifts },
                      { name = string.format("torque (scaled: %.3g pN um = %.3g nm)", dTmax, scale), x = times, y = scaled, dashed = true } } }
end

-- ---------------------------------------------------------------- figure 6: g' and g'' on log axes
local function log10(v) return math.log(v, 10) end
-- the power law g'' ~ f^alpha: least squares of log g'' on log f, the slope's standard error
local function powerLaw(fs, gs)
  local n, mx, my = 0, 0, 0
  for k = 1, #fs do if gs[k] > 0 then n, mx, my = n + 1, mx + log10(fs[k]), my + log10(gs[k]) end end
  if n < 3 then return nil end
  mx, my = mx / n, my / n
  local sxx, sxy = 0, 0
  for k = 1, #fs do
    if gs[k] > 0 then
      sxx, sxy = sxx + (log10(fs[k]) - mx) ^ 2, sxy + (log10(fs[k]) - mx) * (log10(gs[k]) - my)
    end
  end
  local slope, rss = sxy / sxx, 0
  for k = 1, #fs do if gs[k] > 0 then rss = rss + (log10(gs[k]) - my - slope * (log10(fs[k]) - mx)) ^ 2 end end
  return slope, math.sqrt(rss / (n - 2) / sxx), my - slope * mx
end
local series, results = {}, { sets = {} }
local colors = { healthy = { 0.8, 0.1, 0.1 }, soft = { 0.1, 0.3, 0.8 }, viscous = { 0.1, 0.6, 0.2 } }
for _, set in ipairs(sets) do
  local fs, gsAll, glAll = {}, {}, {}
  for _, row in ipairs(rows) do
    local r = row.r
    if row.case == set.name then fs[#fs + 1], gsAll[#gsAll + 1], glAll[#glAll + 1] = r.f, r.gStorage, r.gLoss end
  end
  local function logSeries(which, errKey)
    local x, y, lo, hi = {}, {}, {}, {}
    for _, row in ipairs(rows) do
      local r = row.r
      if row.case == set.name and r[which] > 0 then
        x[#x + 1], y[#y + 1] = log10(r.f), log10(r[which])
        lo[#lo + 1] = log10(math.max(r[which] - r[errKey], r[which] * 0.1))
        hi[#hi + 1] = log10(r[which] + r[errKey])
      end
    end
    return x, y, lo, hi
  end
  local label = string.format("k_c %.2g J, eta_m %.3g Pa s", set.kc, set.eta)
  local x1, y1, lo1, hi1 = logSeries("gStorage", "gStorageError")
  local x2, y2, lo2, hi2 = logSeries("gLoss", "gLossError")
  -- (a series of one point is drawn as a point: a line needs two)
  if #x1 > 0 then
    series[#series + 1] = { name = "g' " .. label, x = x1, y = y1, err_lo = lo1, err_hi = hi1, markers = #x1 > 1,
                            points = #x1 < 2, color = colors[set.name] }
  end
  if #x2 > 0 then
    series[#series + 1] = { name = "g'' " .. label, x = x2, y = y2, err_lo = lo2, err_hi = hi2, markers = #x2 > 1,
                            points = #x2 < 2, dashed = #x2 > 1, color = colors[set.name] }
  end
  local alpha, alphaError = powerLaw(fs, glAll)
  local gmin, gmax = math.huge, 0
  for _, v in ipairs(gsAll) do if v > 0 then gmin, gmax = math.min(gmin, v), math.max(gmax, v) end end
  results.sets[set.name] = { bending_rigidity_J = set.kc, membrane_viscosity_Pa_s = set.eta, loss_exponent = alpha,
                             loss_exponent_error = alphaError, storage_max_over_min = gmax > 0 and gmax / gmin or nil }
  if alpha then
    print(string.format("%-8s g'' ~ f^%.3f +- %.3f; g' from %.3g to %.3g Pa/nm (a factor %.2f)", set.name, alpha,
                        alphaError, gmin, gmax, gmax / gmin))
  end
end
if #series > 0 then
  hd.plot{ path = out .. "/moduli.png", series = series, legend = "outside",
           title = "Twisting-torque cytometry: storage g' (solid) and loss g'' (dashed) moduli",
           xlabel = "log10(frequency / Hz)", ylabel = "log10(g / (Pa/nm))" }
end

-- the inset of figure 6: g' with a light and a heavy bead
local inertia = {}
if #heavyFrequencies > 0 then
  local light, heavy = { x = {}, y = {} }, { x = {}, y = {} }
  for _, row in ipairs(rows) do
    local r = row.r
    local target = (row.case == "healthy" and light) or (row.case == "heavy_bead" and heavy) or nil
    if target then target.x[#target.x + 1], target.y[#target.y + 1] = log10(r.f), r.gStorage end
    if row.case == "heavy_bead" then inertia[#inertia + 1] = { frequency_Hz = r.f, g_storage = r.gStorage } end
  end
  hd.plot{ path = out .. "/moduli_inertia.png", title = "Bead inertia: g' with a light and a heavy bead",
           xlabel = "log10(frequency / Hz)", ylabel = "g' (Pa/nm)",
           series = { { name = string.format("bead %.3g kg", par.bead_mass * massKg), x = light.x, y = light.y, markers = true },
                      { name = string.format("bead %.3g kg", par.heavy_bead_mass * massKg), x = heavy.x, y = heavy.y,
                        markers = true, dashed = true } } }
end

if not smoke then
  local ok, err = pcall(hd.movie, { frames = out .. "/movie_frames/frame_%04d.png", output = out .. "/movie.mp4", fps = 12 })
  print(ok and ("written: " .. out .. "/movie.mp4") or ("no movie: " .. tostring(err)))
end
results.linearity = linear
results.heavy_bead = inertia
results.bead_mass_kg = par.bead_mass * massKg
results.heavy_bead_mass_kg = par.heavy_bead_mass * massKg
run:finish{ model_parameters = modelParameters, results = results }
