-- White-cell adhesive dynamics (section 3.2 of the chapter, eq. 12-15, figures 10 and 11): a white
-- cell near the lower wall of a channel in Poiseuille flow with centreline velocity V_m, bonding to
-- ligands on that wall, over a grid of unstressed on and off rates normalised by the wall shear
-- rate; each run's centre-of-mass track is classified by eq. (14)-(15) as firm adhesion,
-- stop-and-go, stable rolling or free motion (the on-off state diagram).
--
--   hemodpd scripts/experiments/adhesion.lua [out] [quick | full | smoke] [key=value ...]
--
-- The cell: the `wbc` model (a sphere of cell_diameter_um, docs/adhesion.md) with springs, bending
-- and area/volume terms (the membrane-viscosity term is left out, as in the other flow
-- experiments), its own inner fluid, bounce-back and the no-slip coupling; a WCA contact force
-- keeps its vertices off the wall particles. The fluid: the blood solvent.
--
-- The reduced protocol. The chapter runs 10 s per point (analysis after 1 s, positions every
-- 0.01 s); at the chapter's flow (V_m = 1500 um/s over a 16 um channel: a wall shear rate of
-- 375 1/s) that is 3750 strain units, hours per point here. Time is measured in strain units
-- (wall shear rate x time) and the run is `strain` units long; the chapter's times scale by
-- f = strain / (10 s x shear rate): the pause thresholds 0.5 s and 0.1 s become 0.5 f and 0.1 f
-- seconds, the analysis starts at 0.1 of the run, and positions are taken every `sample_strain`
-- units. What this changes: at the same k_off^0 / shear rate, a run holds f times fewer bond
-- lifetimes, so the pause-time boundaries (firm adhesion / stop-and-go / rolling) sit at k_off^0
-- larger by 1/f than in the chapter's diagram; the rolling / free-motion boundary, a balance of
-- bond forces against the flow, does not move. The fluid is resolved at 1.5 um (the cell is 8 um
-- across; length_unit_um=1 for 1 um, at about ten times the time).
--   quick: k_on^0/shear 10, 100, 1000 x k_off^0/shear 0.01, 1, 100; 100 strain units (f = 0.027), ~20 min
--   full:  k_on^0/shear 1-1000 x k_off^0/shear 0.01-1000, a point a decade (24); 400 strain units
--          (f = 0.107), some 10 minutes a point (4 hours); a checkpoint every quarter of a point, so
--          that stop_after_minutes=M and the word 'resume' spread the sweep over several sittings
--
-- Outputs (a contract):
--   states.csv        kon_per_shear,koff_per_shear,state,mean_velocity_um_s,pause_time_s,mean_bonds,
--                     then pause_time_chapter_s (pause / f), arrest_fraction, pauses, wrong_side
--   trajectories.csv  case,time_s,x_um,v_um_s,bonds for one run of each state found
--   state_diagram.png the states over log10(k_on^0 / shear rate) and log10(k_off^0 / shear rate) (figure 11)
--   trajectories.png  displacement and velocity over time, one run of each state (figure 10)
--   frames/           the cell at the end of each run; movie.mp4 of a rolling run (else the first)
local hd = require "hemodpd"
local fluids = require "hemodpd.fluids"
local experiment = require "hemodpd.experiment"

local run = experiment.start{
  name = "adhesion", script = "scripts/experiments/adhesion.lua",
  summary = "white-cell adhesive dynamics in shear flow: the on-off state diagram (section 3.2, figures 10 and 11)",
  positional = { { "out", "out/adhesion", "output folder" },
                 { "mode", "quick", "quick, full or smoke", choices = { "quick", "full", "smoke" } } },
  words = { fluid_across_membranes = fluids.across_word,
            resume = "go on from each point's checkpoint in out/checkpoints (a run cut short, e.g. by the end of a session, continues bitwise; a point without one starts afresh, a finished one is only analysed)",
            particle_wall_contact = "the contact force acts between the membrane and the wall's frozen particles (sim:add_interaction \"contact\"), not the wall's surface (wall:add_contact): the set-up before 2026-12-23, under which a cell pulled onto the wall by its bonds rested on the bounce-back and could blow up" },
  parameters = {
    { "centerline_velocity_um_s", 1500.0, "um/s", "V_m, the flow velocity at the channel centre", above = 0 },
    { "channel_height_um", 16.0, "um", "distance between the walls", above = 0 },
    { "length_um", 24.0, "um", "periodic length along the flow", above = 0 },
    { "width_um", 24.0, "um", "periodic width (the cell must span less than half of it and of the length)", above = 0 },
    { "cell_diameter_um", 8.0, "um", "the white cell's diameter", above = 0 },
    { "subdivisions", 2, "", "icosphere subdivisions of the cell's mesh (2: 162 vertices, 3: 642)", min = 0, max = 5 },
    { "length_unit_um", 0.0, "um", "the model's length unit (0: 1.5; 1 resolves the fluid finer at 3.4 times the particles and about 10 times the time)", min = 0 },
    { "strain", 0.0, "", "run length in strain units (0: the mode's: 100 quick, 400 full)", min = 0 },
    { "kon_per_shear", 0.0, "", "k_on^0 over the wall shear rate of the one point to run (0: the mode's grid)", min = 0 },
    { "koff_per_shear", 0.0, "", "k_off^0 over the wall shear rate of the one point (with kon_per_shear)", min = 0 },
    { "sample_strain", 0.25, "", "strain between two centre-of-mass positions", above = 0 },
    { "stop_after_minutes", 0.0, "min", "stop at the first checkpoint after this much wall-clock time, to go on later with the word 'resume' (0: run to the end)", min = 0 },
    { "checkpoint_strain", 0.0, "", "strain between two checkpoints of a point (0: every twentieth of a run of 1000 strain units or more, every quarter of a point in full mode, none for shorter runs)", min = 0 },
    { "receptors", 90, "", "receptors on the cell", min = 1 },
    { "patches", 30, "", "receptor patches (microvilli tips; 0: uniform)", min = 0 },
    { "ligand_spacing_um", 0.5, "um", "lattice spacing of the ligands on the lower wall", above = 0 },
    { "k_s_N_m", 2e-4, "N/m", "bond spring constant k_s (eq. 13)", above = 0 },
    { "l0_um", 0.3, "um", "bond rest length l0", min = 0 },
    { "d_on_um", 0.6, "um", "reactive distance d_on", above = 0 },
    { "d_off_um", 0.9, "um", "rupture distance d_off", above = 0 },
    { "sigma_kBT", 2.0, "kBT", "sigma_on = sigma_off = sigma_kBT kBT / (d_on - l0)^2: the rates change e-fold over the reach", min = 0 },
    { "contact_sigma_um", 0.3, "um", "sigma of the WCA contact force between the cell and the wall", above = 0 },
    { "contact_epsilon_kBT", 10.0, "kBT", "epsilon of the contact force", above = 0 },
    { "plasma_viscosity_Pa_s", 1.2e-3, "Pa s", "plasma viscosity, which sets the time unit", above = 0 },
  },
  seed = 7, threads = 0,
}
if not run then return end
local par, out, mode = run.parameters, run.out, run.mode
local smoke = mode == "smoke"

-- ---------------------------------------------------------------- units
local kBT, rho = 0.0945, 3
local solvent = fluids.dpd(fluids.blood_solvent, { kBT = kBT })
local etaModel = fluids.blood_solvent.viscosity
local lengthUnit = par.length_unit_um > 0 and par.length_unit_um or 1.5
local units, timeUnit = fluids.plasma_units{ viscosity = etaModel, kBT = kBT, length_um = lengthUnit,
                                             plasma_Pa_s = par.plasma_viscosity_Pa_s }
local dt = 0.002
local function um(x) return x / lengthUnit end  -- um to model lengths

local H, Lx, Ly = um(par.channel_height_um), um(par.length_um), um(par.width_um)
local R = um(par.cell_diameter_um / 2)
-- a cell's vertices are gathered by the minimum image from one of them: the cell, deformed as it
-- rolls, must span less than half the periodic length and width (a quarter to spare)
if 2.5 * R > math.min(Lx, Ly) / 2 then
  error(string.format("length_um and width_um must be at least 2.5 cell diameters (%g um), got %g and %g",
                      2.5 * par.cell_diameter_um, par.length_um, par.width_um), 0)
end
local wallThickness = solvent.rc
local zLow, zHigh = wallThickness, wallThickness + H
local Vm = units:to_model(par.centerline_velocity_um_s * 1e-6, "m/s")
local shearRate = 4 * Vm / H  -- at the wall, plane Poiseuille flow
local shearRatePerS = units:to_physical(shearRate, "1/s")
local force = 8 * etaModel * Vm / (rho * H * H)  -- the body force whose centreline velocity is V_m
local strain = par.strain > 0 and par.strain or (smoke and 0.6 or mode == "full" and 400 or 100)
local steps = math.floor(strain / shearRate / dt + 0.5)
local sampleSteps = math.max(1, math.floor(par.sample_strain / shearRate / dt + 0.5))
if smoke then sampleSteps = 10 end
local sampleSeconds = units:to_physical(sampleSteps * dt, "s")
local f = strain / (10 * shearRatePerS)  -- this run's length over the chapter's, in strain units
-- eq. (14)-(15) take a position every 0.01 s in the chapter: scaled by f like its other times, in
-- whole samples and never finer than the sampling (quick mode's 0.25 strain units are 2.5 times
-- the scaled interval; a run of the chapter's length analyses every 15th sample, 0.01 s)
local analysisStride = math.max(1, math.floor(0.01 * f / sampleSeconds + 0.5))
print(string.format("length unit %.3g um, time unit %.3g s, dt %.3g us; wall shear rate %.4g 1/s (%.4g model), " ..
                    "V_m %.4g model; %d steps (%g strain units, f = %.4g of the chapter's 10 s), a position every %d steps, " ..
                    "eq. (14)-(15) on every %d (%.3g ms apart)",
                    lengthUnit, timeUnit, units:to_physical(dt, "s") * 1e6, shearRatePerS, shearRate, Vm, steps,
                    strain, f, sampleSteps, analysisStride, 1e3 * analysisStride * sampleSeconds))

-- the grid of k_on^0 and k_off^0 over the wall shear rate
local konGrid, koffGrid
if par.kon_per_shear > 0 or par.koff_per_shear > 0 then
  if not (par.kon_per_shear > 0 and par.koff_per_shear > 0) then error("give both kon_per_shear and koff_per_shear", 0) end
  konGrid, koffGrid = { par.kon_per_shear }, { par.koff_per_shear }
elseif smoke then
  konGrid, koffGrid = { 100 }, { 1 }
elseif mode == "quick" then
  konGrid, koffGrid = { 10, 100, 1000 }, { 0.01, 1, 100 }
else
  konGrid, koffGrid = { 1, 10, 100, 1000 }, { 0.01, 0.1, 1, 10, 100, 1000 }
end

-- ---------------------------------------------------------------- one run
local mesh = hd.mesh.icosphere{ subdivisions = par.subdivisions, radius = R }
local params = hd.rbc_parameters{ units = units, mesh = mesh, model = "wbc" }
local sigma = par.sigma_kBT * kBT / (um(par.d_on_um) - um(par.l0_um)) ^ 2

-- Checkpoints of a point: the simulation (sim:checkpoint) and the centre-of-mass samples taken so
-- far, a Lua table written with every digit; the samples go first, so that after a crash between
-- the two files the samples reach at least as far as the checkpoint (those beyond it are dropped).
local checkpointSteps = 0
if par.checkpoint_strain > 0 then
  checkpointSteps = math.max(sampleSteps, math.floor(par.checkpoint_strain / shearRate / dt + 0.5))
elseif strain >= 1000 then
  checkpointSteps = math.max(sampleSteps, math.floor(steps / 20))
elseif mode == "full" then  -- 24 points of some 10 minutes: a sweep that goes on over several sittings
  checkpointSteps = math.max(sampleSteps, math.floor(steps / 4))
end
local function checkpointPaths(name)
  return out .. "/checkpoints/" .. name .. ".h5", out .. "/checkpoints/" .. name .. "_samples.lua"
end
local clockStarted = hd.wall_clock()
local stopped = false  -- set by the checkpoint that stops the run (stop_after_minutes)

local function runCase(kon, koff, record)
  local checkpointPath, samplesPath = checkpointPaths(record)
  local resuming = run.words.resume and experiment.file_exists(checkpointPath)
                   and experiment.file_exists(samplesPath)
  local sim = hd.Simulation{ box = { Lx, Ly, H + 2 * wallThickness }, periodic = { true, true, true }, dt = dt,
                             seed = par.seed, threads = run:threads(), skin = fluids.blood_solvent.skin }
  run:record(sim)
  local plasma = sim:add_species{ name = "plasma" }
  local cytosol = sim:add_species{ name = "cytosol" }
  fluids.interact(sim, { plasma, cytosol }, solvent)
  local wall = sim:add_wall{ shape = hd.walls.channel{ axis = "z", lower = zLow, upper = zHigh }, fluid = plasma,
                             density = rho, equilibrate = resuming and 0 or nil }  -- a restart takes them from the file
  local membrane = sim:add_species{ name = "membrane" }
  local gap = um(0.4)  -- the cell starts 0.4 um above the lower wall
  local cells = sim:add_cells{ name = "wbc", mesh = mesh, species = membrane, parameters = params,
                               centers = { { Lx / 2, Ly / 2, zLow + R + gap } }, forces = "springs,bending,area_volume" }
  fluids.cells_in_fluid{ sim = sim, cells = cells, outer = plasma, inner = cytosol, membrane = membrane, kBT = kBT,
                         density = rho, viscosity = etaModel, fill = not resuming,
                         across = run.words.fluid_across_membranes and "fluid" or "membrane", walls = { wall } }
  -- the membrane kept off the wall's surface: its frozen particles lie too sparse (density 3) to
  -- keep a membrane that bonds pull onto the wall off it (core/walls/wall_contact.hpp)
  if run.words.particle_wall_contact then
    sim:add_interaction("contact", membrane, wall:species(),
                        { epsilon = par.contact_epsilon_kBT * kBT, sigma = um(par.contact_sigma_um) })
  else
    wall:add_contact{ species = membrane, epsilon = par.contact_epsilon_kBT * kBT, sigma = um(par.contact_sigma_um) }
  end
  sim:set_body_force(plasma, { force, 0, 0 })
  sim:set_body_force(cytosol, { force, 0, 0 })
  local adhesion = sim:add_adhesion{
    cells = cells, receptors = { count = par.receptors, patches = par.patches },
    ligands = { wall = wall, spacing = um(par.ligand_spacing_um), region = { upper = { Lx, Ly, zLow + H / 2 } } },
    k_on = kon * shearRate, k_off = koff * shearRate, sigma_on = sigma, sigma_off = sigma,
    l0 = um(par.l0_um), k_s = units:to_model(par.k_s_N_m, "N/m"), d_on = um(par.d_on_um), d_off = um(par.d_off_um),
    kBT = kBT }

  local scene = hd.Scene{ sim = sim, cells = cells, walls = { wall }, width = 640, height = 400, view = "y",
                          color_by = "force", length_unit_um = lengthUnit }
  -- per sample: its step, time (s), unwrapped position (um), bond count, and the position as
  -- cells:center gave it (model units) with the shift that unwrapped it
  local times, xs, bonds, sampleStep, raw, shifts = {}, {}, {}, {}, {}, {}
  local last, shift = nil, 0
  local frame = 0
  local framesEvery = math.max(1, math.floor(steps / sampleSteps / 40))  -- about 40 frames a run
  local samplesTotal = math.floor(steps / sampleSteps)
  local progressEvery = math.max(1, math.floor(samplesTotal / 10))  -- a line every tenth of a long run
  local started, before = os.time(), 0  -- before: seconds run before the checkpoint resumed from
  if resuming then
    local saved, err = experiment.read_table(samplesPath)
    if not saved then error(string.format("%s: %s (remove it and its checkpoint to run the point again)", samplesPath, err), 0) end
    if saved.steps ~= steps or saved.sample_steps ~= sampleSteps or saved.kon ~= kon or saved.koff ~= koff then
      error(string.format("%s was written by another protocol (%d steps, a position every %d, k_on/shear %g, " ..
                          "k_off/shear %g; this run: %d, %d, %g, %g): give another out folder or leave out 'resume'",
                          samplesPath, saved.steps, saved.sample_steps, saved.kon, saved.koff, steps, sampleSteps,
                          kon, koff), 0)
    end
    sim:restore(checkpointPath)
    for k, s in ipairs(saved.step) do
      if s <= sim.step then
        sampleStep[k], times[k], xs[k], bonds[k] = s, saved.times[k], saved.xs[k], saved.bonds[k]
        raw[k], shifts[k] = saved.raw[k], saved.shifts[k]
      end
    end
    if #xs > 0 then last, shift = raw[#raw], shifts[#shifts] end
    frame, before = math.floor(#xs / framesEvery), saved.elapsed_s
    print(string.format("  resumed %s at step %d of %d (strain %.4g) from %s", record, sim.step, steps,
                        sim.step * dt * shearRate, checkpointPath))
  end
  local startStep = sim.step
  if startStep > steps then
    error(string.format("%s is at step %d, beyond this run's %d", checkpointPath, startStep, steps), 0)
  end
  sim:every(sampleSteps, function()
    local x = cells:center(1)
    if last and x - last > Lx / 2 then shift = shift - Lx elseif last and last - x > Lx / 2 then shift = shift + Lx end
    last = x
    sampleStep[#sampleStep + 1], raw[#raw + 1], shifts[#shifts + 1] = sim.step, x, shift
    times[#times + 1] = units:to_physical(sim.time, "s")
    xs[#xs + 1] = (x + shift) * lengthUnit
    bonds[#bonds + 1] = adhesion:bond_count()
    if samplesTotal >= 4000 and #xs % progressEvery == 0 then  -- runs of 1000 strain units and more
      print(string.format("  strain %.0f of %g: x %.1f um, %d bonds (%d s so far)", #xs * par.sample_strain, strain,
                          xs[#xs] - xs[1], bonds[#bonds], before + os.time() - started))
    end
    if record and #xs % framesEvery == 0 then
      scene:set_title(string.format("k_on/shear %g, k_off/shear %g: t = %.1f ms, %d bonds", kon, koff,
                                    units:to_physical(sim.time, "ms"), adhesion:bond_count()))
      scene:frame(string.format("%s/movie_frames/%s/frame_%04d.png", out, record, frame))
      frame = frame + 1
    end
  end)
  local function checkpoint()
    experiment.write_table(samplesPath, { steps = steps, sample_steps = sampleSteps, kon = kon, koff = koff,
                                elapsed_s = before + os.time() - started, step = sampleStep, times = times, xs = xs,
                                bonds = bonds, raw = raw, shifts = shifts })
    sim:checkpoint(checkpointPath)
    if par.stop_after_minutes > 0 and hd.wall_clock() - clockStarted >= 60 * par.stop_after_minutes then
      stopped = true
      error("stop_after_minutes reached", 0)  -- after a complete step: sim:run stops there
    end
  end
  if checkpointSteps > 0 then
    -- what the checkpoints hold (and the folder made for them)
    hd.write_json(out .. "/checkpoints/" .. record .. "_protocol.json",
                  { steps = steps, sample_steps = sampleSteps, checkpoint_steps = checkpointSteps,
                    analysis_stride = analysisStride,
                    kon_per_shear = kon, koff_per_shear = koff, strain = strain, dt = dt })
    sim:every(checkpointSteps, checkpoint, { stage = "end_of_step", order = 900, name = "adhesion checkpoint" })
  end
  local ok, err = pcall(sim.run, sim, steps - startStep)
  if not ok and stopped then
    print(string.format("  stopped after %g minutes at step %d of %d (checkpoint %s): go on with the word 'resume'",
                        par.stop_after_minutes, sim.step, steps, checkpointPath))
    return nil
  elseif not ok then
    error(err, 0)
  end
  if checkpointSteps > 0 and sim.step % checkpointSteps ~= 0 and sim.step > startStep then
    checkpoint()  -- the finished point, so that a resumed grid only analyses it
  end
  -- the cost of the adhesion (kinetics and bond forces) against the whole step
  local total, bondsTime = 0, 0
  for _, t in ipairs(sim:timings()) do
    total = total + t.seconds
    if t.name:find("^adhesion") then bondsTime = bondsTime + t.seconds end
  end
  local shares = {}
  for k, t in ipairs(sim:timings()) do
    if k <= 4 then shares[#shares + 1] = string.format("%s %.0f%%", t.name, 100 * t.seconds / total) end
  end
  print(string.format("  %d particles, %.1f steps/s; adhesion %.2f%% of the step (%s)", sim:count(),
                      (steps - startStep) / math.max(1e-9, total),
                      100 * bondsTime / math.max(1e-9, total), table.concat(shares, ", ")))
  local wrong = cells:wrong_side{ outer = plasma, inner = cytosol }
  -- eq. (14)-(15) after the first tenth of the run, the chapter's thresholds scaled by f, on
  -- every analysisStride-th position (the mean bond count over every sample)
  local first = math.max(1, math.floor(#xs / 10))
  local xa, ba = {}, 0
  for k = first, #xs do ba = ba + bonds[k] end
  local meanBonds = ba / math.max(1, #xs - first + 1)
  for k = first, #xs, analysisStride do xa[#xa + 1] = xs[k] end
  local state = #xa >= 2 and hd.adhesion_state{ x = xa, dt = analysisStride * sampleSeconds,
                                                V_m = par.centerline_velocity_um_s, firm_pause = 0.5 * f,
                                                rolling_pause = 0.1 * f }
                or { state = "free_motion", pause_time = 0, mean_velocity = 0, pauses = 0, arrest_fraction = 0 }
  scene:set_title(string.format("k_on/shear %g, k_off/shear %g: %s, %d bonds", kon, koff, state.state,
                                adhesion:bond_count()))
  scene:frame(string.format("%s/frames/cell_kon%g_koff%g.png", out, kon, koff))
  print(string.format("k_on/shear %-6g k_off/shear %-6g: %-14s mean velocity %7.1f um/s, pause %.3g s " ..
                      "(chapter-equivalent %.3g s), %.1f bonds, %d formed, %d ruptured, %d on the wrong side, %d s",
                      kon, koff, state.state, state.mean_velocity, state.pause_time, state.pause_time / f,
                      meanBonds, adhesion:formed(), adhesion:ruptured(), wrong,
                      before + os.time() - started))
  return { state = state, mean_bonds = meanBonds, times = times, xs = xs, bonds = bonds, wrong = wrong,
           frames = frame }
end

-- ---------------------------------------------------------------- the grid
local rows, tracks, byState = {}, {}, {}
local halted = false  -- stop_after_minutes reached: the rest waits for 'resume'
for _, kon in ipairs(konGrid) do
  for _, koff in ipairs(koffGrid) do
    local name = string.format("kon%g_koff%g", kon, koff)
    local r = not halted and runCase(kon, koff, name)
    if not r then halted = true; break end
    rows[#rows + 1] = { kon, koff, r.state.state, r.state.mean_velocity, r.state.pause_time, r.mean_bonds,
                        r.state.pause_time / f, r.state.arrest_fraction, r.state.pauses, r.wrong }
    if not byState[r.state.state] then
      byState[r.state.state] = { name = name, kon = kon, koff = koff, run = r }
    end
    hd.write_csv(out .. "/states.csv", { "kon_per_shear", "koff_per_shear", "state", "mean_velocity_um_s", "pause_time_s",
                                         "mean_bonds", "pause_time_chapter_s", "arrest_fraction", "pauses", "wrong_side" },
                 rows)
  end
end

if halted then
  run:write_info("stopped", { results = { points_finished = #rows } })
  return
end

-- trajectories of one run of each state found
local order = { "firm_adhesion", "stop_and_go", "stable_rolling", "free_motion" }
local trajRows, caseNumber = {}, 0
local xSeries, vSeries = {}, {}
local colors = { firm_adhesion = { 0.8, 0.15, 0.15 }, stop_and_go = { 0.9, 0.55, 0.1 },
                 stable_rolling = { 0.15, 0.35, 0.8 }, free_motion = { 0.2, 0.6, 0.25 } }
for _, s in ipairs(order) do
  local e = byState[s]
  if e then
    caseNumber = caseNumber + 1
    local t, x = e.run.times, e.run.xs
    local tx, xx, tv, vv = {}, {}, {}, {}
    for k = 1, #t do
      local v = k > 1 and (x[k] - x[k - 1]) / (t[k] - t[k - 1]) or 0
      trajRows[#trajRows + 1] = { caseNumber, t[k], x[k] - x[1], v, e.run.bonds[k] }
      tx[#tx + 1], xx[#xx + 1] = t[k] * 1e3, x[k] - x[1]
      if k > 1 then tv[#tv + 1], vv[#vv + 1] = t[k] * 1e3, v end
    end
    local label = string.format("%s (k_on/shear %g, k_off/shear %g)", s, e.kon, e.koff)
    xSeries[#xSeries + 1] = { name = label, x = tx, y = xx, color = colors[s] }
    vSeries[#vSeries + 1] = { name = label, x = tv, y = vv, color = colors[s] }
  end
end
hd.write_csv(out .. "/trajectories.csv", { "case", "time_s", "x_um", "v_um_s", "bonds" }, trajRows)
if #xSeries > 0 then
  hd.plot{ path = out .. "/trajectories.png", series = xSeries, title = "Centre-of-mass displacement (figure 10)",
           xlabel = "time (ms)", ylabel = "x_c (um)" }
  hd.plot{ path = out .. "/velocities.png", series = vSeries, title = "Centre-of-mass velocity (figure 10)",
           xlabel = "time (ms)", ylabel = "v_c (um/s)" }
end

-- the on-off state diagram (figure 11)
local diagram = {}
for _, s in ipairs(order) do
  local xsd, ysd = {}, {}
  for _, r in ipairs(rows) do
    if r[3] == s then xsd[#xsd + 1], ysd[#ysd + 1] = math.log(r[1], 10), math.log(r[2], 10) end
  end
  if #xsd > 0 then diagram[#diagram + 1] = { name = s, x = xsd, y = ysd, points = true, color = colors[s] } end
end
-- half a decade around the grid, so that no point sits on the frame
local function range(grid)
  local lo, hi = math.huge, -math.huge
  for _, v in ipairs(grid) do lo, hi = math.min(lo, math.log(v, 10)), math.max(hi, math.log(v, 10)) end
  return { lo - 0.5, hi + 0.5 }
end
hd.plot{ path = out .. "/state_diagram.png", series = diagram, title = "On-off state diagram (figure 11)",
         xlabel = "log10(k_on^0 / shear rate)", ylabel = "log10(k_off^0 / shear rate)", legend = "outside",
         xrange = range(konGrid), yrange = range(koffGrid) }

-- the movie: a rolling run, else the first
local movieRun = byState.stable_rolling or byState.stop_and_go or byState[rows[1][3]]
local ok, err = pcall(hd.movie, { frames = out .. "/movie_frames/" .. movieRun.name .. "/frame_%04d.png",
                                  output = out .. "/movie.mp4", fps = 10 })
print(ok and ("written: " .. out .. "/movie.mp4 (" .. movieRun.name .. ")") or ("no movie: " .. tostring(err)))
print("written: " .. out .. "/states.csv, " .. out .. "/trajectories.csv, " .. out .. "/state_diagram.png")

local results = {}
for _, r in ipairs(rows) do
  results[#results + 1] = { kon_per_shear = r[1], koff_per_shear = r[2], state = r[3], mean_velocity_um_s = r[4],
                            pause_time_s = r[5], mean_bonds = r[6] }
end
run:finish{ model_parameters = experiment.numbers(params),
            results = { cases = results, shear_rate_per_s = shearRatePerS, protocol_fraction = f,
                        analysis_interval_s = analysisStride * sampleSeconds,
                        time_unit_s = timeUnit, length_unit_um = lengthUnit } }
