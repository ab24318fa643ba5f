-- Blood in tubes (section 2.5, eq. (9) and (11), figure 8 of the chapter): red cells at a chosen
-- tube hematocrit in Poiseuille flow through a tube of 10-40 um, the relative apparent viscosity
-- against the in-vitro fit of Pries et al. (1992) at the measured discharge hematocrit, the
-- Fahraeus effect (tube hematocrit below discharge hematocrit) and the cell-free layer.
--
--   hemodpd scripts/experiments/blood_tube.lua [output folder] [quick | full | smoke] [diameter_um hematocrit]
--
-- With a diameter and a hematocrit, that one case only. `help` as the first argument lists every
-- parameter with its default and unit (key=value after the mode).
--
-- Physical units in, model units inside, as in the parachute experiment: 1 model length = 1 um,
-- kBT = 0.0945 at 310 K, the time unit chosen so that the blood model's solvent is plasma of
-- 1.2 mPa s. The cells: the healthy red cell (500 vertices, mu0 = 6.3e-6 N/m, k_c = 2.4e-19 J),
-- springs, bending and area/volume terms and the chapter's membrane viscosity (eq. 3-4, eta_m
-- 0.022 Pa s, integrated exactly edge by edge; since 2026-12-24: the chapter sets gamma^C =
-- gamma^T / 3 "in all simulations"). The words no_membrane_viscosity (the term left out, the
-- default before; over several MPI ranks the only choice) and central_membrane_viscosity (its
-- central form) are departures. Each case:
--   1. hd.pack_cells places N cells (N = Ht x tube volume / cell volume, the tube length chosen
--      so that N is whole) at random positions and orientations, started at half size and grown
--      to full size with the vertices of different cells and the wall kept `gap` apart;
--   2. plasma fills the tube, the particles inside the cells become cytosol, bounce-back keeps
--      each on its side, the no-slip gamma couples both to the membranes (over a reach of
--      coupling_rc_um, 1 um: a cell's hydrodynamic surface lies about 0.39 of that reach
--      outside its membrane), and plasma and cytosol meet only through the membrane (their pair
--      keeps the solvent's conservative force, no friction across it); the WCA contact force
--      of core/forces/pair/contact.hpp (sigma 0.45 um, epsilon 10 kBT) acts between the vertices
--      of different cells and between vertices and the wall particles;
--   3. a body force f on every fluid particle drives the flow (the pressure gradient n f of
--      eq. 11, n the fluid's number density), the same f as a run of the solvent alone in the
--      same tube: the relative apparent viscosity of eq. (11) is then u_solvent / u_blood, with
--      u the bulk velocity of eq. (9) (the mean axial velocity of the fluid, plasma and cytosol,
--      whose density is uniform) and eta_o the solvent's viscosity measured in that tube at the
--      same wall shear stress (the solvent is shear-thinning; wall slip cancels in the ratio).
-- The bulk velocity of eq. (9) is the volume flux over the tube's volume: the cells' share of the
-- volume at their cytosol's mean velocity, the rest at the plasma's. The discharge hematocrit is
-- the flux of cell volume over the total volume flux (the volume integral of the velocity inside a
-- closed cell is its volume times its centroid's velocity, which the cytosol's mean velocity
-- samples). Both weight by volumes, not by particle counts. The cell-free layer is R minus the largest
-- radial distance of a membrane vertex in each of 12 angular sectors of each 1 um axial slice
-- (slices and sectors with no vertex left out), averaged over the slices, sectors and samples; its
-- spread is their standard deviation.
--
-- Writes to the output folder (default out/blood_tube):
--   viscosity.csv  diameter_um,tube_hematocrit,discharge_hematocrit,relative_viscosity,
--                  relative_viscosity_error,pries_relative_viscosity,cell_free_layer_um,wrong_side
--                  (a contract), plus the cell-free layer's spread, H_T/H_D with the Fahraeus
--                  relation's, the cells, the tube length, the mean velocities of the solvent and the
--                  blood (um/s), the pseudo-shear rate u / D (1/s), the packing's smallest gaps,
--                  crossed_vertices: the vertices inside another cell at the end (0 while no
--                  two membranes cross), and discharge_hematocrit_membranes: H_D from the
--                  membranes' mean velocity instead of the cytosol's (a check), and
--                  uniform_core_ht_over_hd: the lowest H_T/H_D that any flow of this relative
--                  viscosity allows with its cells spread evenly (or thinner at the axis) over a
--                  core inside a layer of solvent, (1 + sqrt(1 - 1/relative_viscosity)) / 2
--   series.csv     diameter_um,tube_hematocrit,time_ms,relative_viscosity,discharge_hematocrit,
--                  cell_free_layer_um,mean_cell_radius_um: the relative viscosity over time (each
--                  sample's mean over its interval), the transient first; the last column is the
--                  cells' centroids' mean distance from the axis (how far they have migrated;
--                  NaN in the rows of records made before it existed)
--   profiles.csv   diameter_um,tube_hematocrit,r_um,velocity_um_s,hematocrit,solvent_velocity_um_s:
--                  radial profiles of the fluid's axial velocity and of the local hematocrit (the
--                  cytosol's share of the fluid), and of the solvent alone; then plasma_velocity_um_s,
--                  cytosol_velocity_um_s, membrane_velocity_um_s: each species' own mean axial
--                  velocity in the ring (NaN where it has none), to see whether the cells keep pace
--                  with the plasma beside them
--   viscosity.png  relative apparent viscosity against diameter: ours with error bars, the Pries
--                  fit at our discharge hematocrit, the fit's curves (figure 8); viscosity.svg
--   profiles.png   the velocity profiles against the solvent's parabola
--   series.png     the relative viscosity over time, with each case's steady value
--   hematocrit.png the local hematocrit against r / R
--   fahraeus.png   H_T/H_D against diameter: ours, the Fahraeus relation at our discharge
--                  hematocrit, and the uniform-core bound at our viscosity and at Pries'
--   frames/        each tube at the end (side view: the cell core and the plasma layer)
--   movie.mp4      the first case from the packing on; vtu/ its VTU series (cells)
-- smoke: one small, short case that writes every output (the test of the outputs); check: D = 10 um
-- at Ht 0.30 for 3 + 3 ms (tests/validation/test_blood_tube.lua, about 2 minutes on 2 cores).
-- quick: D = 10 and 20 um at Ht = 0.30 and 0.45; full adds D = 40 um and Ht = 0.15; both 30 + 30 ms.
-- Each finished case is also written to out/cases/ (its row, series and profiles, with the
-- settings that made it); the word `resume` reads those back instead of running them again, so
-- that full mode (hours) goes on over several sittings: stop_after_minutes=M stops after M
-- minutes, and the same command with `resume` runs the rest. A case in progress writes a
-- checkpoint every checkpoint_ms of flow (full mode: every 5 ms; quick mode: none) to
-- out/checkpoints/ (the simulation, and what the case has sampled so far): with checkpoints, the
-- run stops at the first one after M minutes and `resume` goes on from it, bitwise as if it had
-- not stopped (a run cut short by the end of a session goes on from its last one too); without
-- them, it starts no case after M minutes.
local hd = require "hemodpd"
local fluids = require "hemodpd.fluids"
local flow = require "hemodpd.flow"
local experiment = require "hemodpd.experiment"

local run = experiment.start{
  name = "blood_tube", script = "scripts/experiments/blood_tube.lua",
  summary = "red cells in tube flow: apparent viscosity, discharge hematocrit, cell-free layer (section 2.5, figure 8)",
  positional = { { "out", "out/blood_tube", "output folder" },
                 { "mode", "quick", "quick, full, smoke or check", choices = { "quick", "full", "smoke", "check" } },
                 { "diameter_um", parameter = true }, { "hematocrit", parameter = true } },
  words = { no_wall_contact = "no contact force between membranes and wall particles (bounce-back alone keeps the cells inside)",
            surface_wall_contact = "the contact force with the wall acts on each vertex's distance from its surface (wall:add_contact) instead of between vertices and the wall's frozen particles, of which about 0.8 lie within its reach of a point of the surface",
            no_contact_within_cells = "no contact force between vertices of one cell that share no edge (same_cell_beyond_edges = false): a crowded cell's faces may then be pressed through each other, leaving fluid on the wrong side",
            fluid_across_membranes = fluids.across_word,
            shardlow_coupling = fluids.shardlow_word,
            resume = "read the cases already finished in out/cases (made with the same settings) instead of running them again, and go on from the checkpoint of a case in progress in out/checkpoints; the rest are run",
            membrane_viscosity = "the chapter's membrane-viscosity term of eq. (3)-(4) at membrane_viscosity_Pa_s, each cell's network solved at once (add_cells' viscosity_integration = \"implicit\"; edge_sweep_membrane_viscosity integrates it edge by edge instead): the default since 2026-12-24 (solved at once since 2026-12-25), the word kept so that older commands run",
            no_membrane_viscosity = "leave the membrane-viscosity term out, a departure (the default until 2026-12-24; the only choice over several MPI ranks, where the membrane viscosity's integration cell by cell does not run)",
            implicit_membrane_viscosity = experiment.implicit_word,
            edge_sweep_membrane_viscosity = experiment.edge_sweep_word,
            central_membrane_viscosity = "the membrane-viscosity term in its central form, a departure (hd.rbc_parameters' viscosity_form = \"central\": gamma^T = 0 and gamma^C = 4 eta_m / sqrt(3), the same shear viscosity from forces along the edges, which do not brake a cell's rigid rotation as eq. (3)'s gamma^T does), integrated as the chapter's is" },
  parameters = {
    { "diameter_um", 0.0, "um", "tube diameter of the one case to run (0: the mode's cases)", min = 0 },
    { "hematocrit", 0.0, "", "tube hematocrit of the one case (with diameter_um)", min = 0, max = 0.6 },
    { "length_um", 0.0, "um", "least periodic tube length (0: the larger of 20 um and the diameter)", min = 0 },
    { "pseudo_shear_rate_per_s", 100.0, "1/s", "the solvent's mean velocity over the diameter at the chosen force", above = 0 },
    { "settle_ms", 0.0, "ms", "time before sampling (0: the mode's)", min = 0 },
    { "sample_ms", 0.0, "ms", "sampling time (0: the mode's)", min = 0 },
    { "vertices", 500, "", "membrane vertices per cell", min = 12 },
    { "gap_um", 0.5, "um", "least distance between the vertices of different cells when packed", above = 0 },
    { "wall_gap_um", 0.8, "um", "least distance from a vertex to the wall when packed (the cell-free layer the run starts from)", above = 0 },
    { "fluid_mass", 1.0, "", "mass of a plasma and cytosol particle in model units: the Reynolds number scales with it, and a lighter particle needs a proportionally smaller dt (0.25 ran at dt 0.0005)", above = 0 },
    { "vertex_mass", 1.0, "", "mass of a membrane vertex in model units (a real membrane weighs little against the cell's cytosol); at 0.25 the coupling's explicit step broke at dt 0.002 (shardlow_coupling or a smaller dt holds it)", above = 0 },
    { "dt", 0.002, "", "time step in model units (run lengths are in ms, so a smaller dt takes more steps)", above = 0, max = 0.01 },
    fluids.coupling_rc_parameter,
    { "contact_sigma_um", 0.45, "um", "sigma of the WCA contact force between cells and with the wall (its reach is 1.12 sigma)", above = 0 },
    { "contact_epsilon_kBT", 10.0, "kBT", "epsilon of the contact force", above = 0 },
    { "shear_modulus_N_m", 6.3e-6, "N/m", "membrane shear modulus mu0", above = 0 },
    { "bending_rigidity_J", 2.4e-19, "J", "bending rigidity k_c", above = 0 },
    { "membrane_viscosity_Pa_s", 0.022, "Pa s", "membrane viscosity eta_m (unless no_membrane_viscosity)", min = 0 },
    { "plasma_viscosity_Pa_s", 1.2e-3, "Pa s", "plasma viscosity, which sets the time unit", above = 0 },
    { "stop_after_minutes", 0.0, "min", "stop at the first checkpoint (or the start of a case) after this much wall-clock time, to go on later with the word 'resume' (0: run every case)", min = 0 },
    { "checkpoint_ms", 0.0, "ms", "flow time between two checkpoints of a case in progress, from which 'resume' goes on (0: 5 ms in full mode on one MPI rank, none in the other modes or over several ranks)", min = 0 },
    { "stop_after_checkpoints", 0, "", "stop at this run's n-th checkpoint, as stop_after_minutes does at the first after its time (0: never)", min = 0 },
    { "length_unit_um", 1.0, "um", "the model's unit of length (the solvent's cutoff is 1.5 of it): smaller resolves the plasma layer finer, at more particles", above = 0 },
  },
  seed = 41, threads = 0,
}
if not run then return end
local par, out, mode = run.parameters, run.out, run.mode
local smoke = mode == "smoke"
local check = mode == "check"  -- the validation test's short case

-- ---------------------------------------------------------------- units and parameters
local kBT, rho = 0.0945, 3
local solvent = fluids.dpd(fluids.blood_solvent, { kBT = kBT })
local etaModel = fluids.blood_solvent.viscosity  -- for the time unit only (the viscosity ratio is measured)
local lengthUnit = par.length_unit_um  -- um per model length; lengths below are in model units
local units, timeUnit = fluids.plasma_units{ viscosity = etaModel, kBT = kBT, length_um = lengthUnit,
                                             plasma_Pa_s = par.plasma_viscosity_Pa_s }
local dt = par.dt
local msPerStep = units:to_physical(dt, "ms")
print(string.format("model time unit %.3g s, dt = %.3g ms", timeUnit, msPerStep))

local cell = hd.mesh.biconcave{ vertices = par.vertices, diameter = 7.82 / lengthUnit }
-- The membrane viscosity: the chapter's form (the default), its central form, or none
local membraneViscosityForm = run:membrane_viscosity_form()
local withMembraneViscosity = membraneViscosityForm ~= "none"
if withMembraneViscosity then run:exact_sweep_on_one_rank() end
local viscosityIntegration = run:membrane_viscosity_integration()
local params = hd.rbc_parameters{ units = units, mesh = cell, shear_modulus = par.shear_modulus_N_m,
                                  bending_rigidity = par.bending_rigidity_J, membrane_viscosity = par.membrane_viscosity_Pa_s,
                                  viscosity_form = membraneViscosityForm == "central" and "central" or "chapter" }
print(membraneViscosityForm == "none" and "membrane viscosity: left out (no_membrane_viscosity, a departure)" or
      string.format("membrane viscosity: eta_m %g Pa s, %s (gamma^T %.4g, gamma^C %.4g), %s", par.membrane_viscosity_Pa_s,
                    membraneViscosityForm == "central" and "the central form, a departure" or "the chapter's form", params.gamma_T, params.gamma_C,
                    viscosityIntegration == "implicit" and "each cell's network solved at once"
                    or "integrated edge by edge (edge_sweep_membrane_viscosity: at this step it realises only part of eq. (3)'s friction)"))
local cellVolume = cell:volume()

-- the cases: {diameter um, tube hematocrit}
local cases
if par.diameter_um > 0 or par.hematocrit > 0 then
  if not (par.diameter_um > 0 and par.hematocrit > 0) then error("give both a diameter_um and a hematocrit", 0) end
  cases = { { par.diameter_um, par.hematocrit } }
elseif smoke or check then
  cases = { { 10, 0.3 } }
elseif mode == "quick" then
  cases = { { 10, 0.30 }, { 10, 0.45 }, { 20, 0.30 }, { 20, 0.45 } }
else
  cases = { { 10, 0.15 }, { 10, 0.30 }, { 10, 0.45 }, { 20, 0.15 }, { 20, 0.30 }, { 20, 0.45 },
            { 40, 0.15 }, { 40, 0.30 }, { 40, 0.45 } }
end
-- time to settle and to sample (ms), 30 + 30 in quick and full mode: the flow carries the blood
-- 6 tube diameters at the default pseudo-shear rate, short against the 25-50 diameters a dispersed
-- start takes to converge (Chien, Gompper & Fedosov 2020; docs/blood_tube.md)
local settleMs = smoke and 0.1 or check and 3 or 30
local sampleMs = smoke and 0.1 or check and 3 or 30
if par.settle_ms > 0 then settleMs = par.settle_ms end
if par.sample_ms > 0 then sampleMs = par.sample_ms end
local settleSteps = math.max(1, math.floor(settleMs / msPerStep + 0.5))
local sampleSteps = math.max(10, math.floor(sampleMs / msPerStep + 0.5))
local sampleEvery = smoke and 10 or 200
-- the block averages need samples: at least two in the sampling time
if sampleSteps < 2 * sampleEvery then
  error(string.format("sample_ms = %g gives %d steps to sample, fewer than two samples (one every %d steps, %.3g ms): give sample_ms >= %.3g",
                      sampleMs, sampleSteps, sampleEvery, sampleEvery * msPerStep, 2 * sampleEvery * msPerStep), 0)
end
-- steps between two checkpoints of a case in progress: a whole number of sample intervals, so
-- that a checkpoint follows a sample (0: none)
-- One MPI rank only: the profiles' running sums are each rank's own there.
if par.checkpoint_ms > 0 and hd.mpi.size() > 1 then
  error("checkpoint_ms works on one MPI rank only (over several, each holds only its own particles' profile sums)", 0)
end
local checkpointMs = par.checkpoint_ms > 0 and par.checkpoint_ms or ((mode == "full" and hd.mpi.size() == 1) and 5 or 0)
local checkpointSteps = 0
if checkpointMs > 0 then
  checkpointSteps = sampleEvery * math.max(1, math.floor(checkpointMs / msPerStep / sampleEvery + 0.5))
end
local progressEvery = 10  -- a line of progress every 10 samples

-- ---------------------------------------------------------------- the reference fits
-- Pries, Neuhaus & Gaehtgens (1992), in vitro, at discharge hematocrit hd (share/reference)
local function pries(D, hd_)
  local eta45 = 220 * math.exp(-1.3 * D) + 3.2 - 2.44 * math.exp(-0.06 * D ^ 0.645)
  local C = (0.8 + math.exp(-0.075 * D)) * (-1 + 1 / (1 + 1e-11 * D ^ 12)) + 1 / (1 + 1e-11 * D ^ 12)
  return 1 + (eta45 - 1) * ((1 - hd_) ^ C - 1) / ((1 - 0.45) ^ C - 1)
end
-- the Fahraeus relation (Pries, Secomb, Gaehtgens et al. 1990): H_T / H_D at discharge hematocrit hd
local function fahraeus(D, hd_)
  return hd_ + (1 - hd_) * (1 + 1.7 * math.exp(-0.415 * D) - 0.6 * math.exp(-0.011 * D))
end

-- the lowest H_T/H_D a flow of this relative viscosity allows with an even (or hollow) core of
-- cells inside a layer of solvent (hemodpd.flow)
local uniformCoreBound = flow.uniform_core_ht_over_hd

-- ---------------------------------------------------------------- one tube
local function makeTube(D, length)
  local R = D / 2
  local side = D + 2 * solvent.rc + 1
  local c = side / 2
  local shape = hd.walls.cylinder{ axis = "x", center = { 0, c, c }, radius = R }
  return { R = R, side = side, c = c, shape = shape, length = length }
end

local function newSimulation(tube, restarting)
  local sim = hd.Simulation{ box = { tube.length, tube.side, tube.side }, periodic = { true, true, true }, dt = dt,
                             seed = par.seed, threads = run:threads(), skin = fluids.blood_solvent.skin }
  run:record(sim)
  local plasma = sim:add_species{ name = "plasma", mass = par.fluid_mass }
  local cytosol = sim:add_species{ name = "cytosol", mass = par.fluid_mass }
  fluids.interact(sim, { plasma, cytosol }, solvent)
  -- a restart takes the wall's particles from its checkpoint
  local wall = sim:add_wall{ shape = tube.shape, fluid = plasma, density = rho, equilibrate = restarting and 0 or nil }
  return sim, plasma, cytosol, wall
end

-- the body force that gives the solvent a mean velocity of the pseudo-shear rate times D
local function solventVelocity(tube) return units:to_model(par.pseudo_shear_rate_per_s * 2 * tube.R * lengthUnit * 1e-6, "m/s") end
local function bodyForce(tube) return 8 * etaModel * solventVelocity(tube) / (rho * tube.R * tube.R) end
-- the solvent's Reynolds number in the tube, rho u D / eta with its mass density (about 0.03 for
-- plasma at 2000 um/s in a 20 um tube; the model's is larger: its density is not plasma's)
local function reynolds(tube) return rho * par.fluid_mass * solventVelocity(tube) * 2 * tube.R / etaModel end

local profileBins = 20
local function radialProfile(sim, species, tube)
  return hd.Profile{ sim = sim, species = species, radial = "x", center = { 0, tube.c, tube.c }, lower = 0,
                     upper = tube.R, bins = profileBins }
end

-- the solvent alone in the tube at force f: its bulk velocity (model units) and radial profile
local solventCache = {}
local function solventRun(tube, f)
  local key = string.format("%g_%g", 2 * tube.R, tube.length)
  if solventCache[key] then return solventCache[key] end
  local sim, plasma = newSimulation(tube)
  sim:fill{ species = plasma, density = rho, kBT = kBT }
  sim:set_body_force(plasma, { f, 0, 0 })
  sim:run(math.floor(settleSteps / 2))
  local profile = radialProfile(sim, plasma, tube)
  local samples = {}
  sim:every(sampleEvery, function()
    samples[#samples + 1] = sim:momentum(plasma) / (sim:count(plasma) * plasma.mass)
    profile:sample()
  end)
  sim:run(math.max(sampleEvery, math.floor(sampleSteps / 2)))
  local u, uError = flow.block_mean_and_error(samples, math.min(5, #samples))
  solventCache[key] = { u = u, error = uError, profile = profile:result() }
  return solventCache[key]
end

-- the cell-free layer of one configuration: R minus the outermost vertex radius per (axial slice,
-- sector); appends every value to `values`
local function cellFreeLayer(sim, membrane, tube, values)
  local slices = math.max(1, math.floor(tube.length * lengthUnit + 0.5))
  local sectors = 12
  local outer = {}
  for _, x in ipairs(sim:positions(membrane)) do
    local dy, dz = x[2] - tube.c, x[3] - tube.c
    local r = math.sqrt(dy * dy + dz * dz)
    local s = math.floor((x[1] % tube.length) / tube.length * slices)
    local a = math.floor((math.atan(dz, dy) + math.pi) / (2 * math.pi) * sectors) % sectors
    local k = s * sectors + a + 1
    if not outer[k] or r > outer[k] then outer[k] = r end
  end
  for _, r in pairs(outer) do values[#values + 1] = (tube.R - r) * lengthUnit end
end

local rows, seriesRows, profileRows, plotCases = {}, {}, {}, {}
local profileColumns = { "diameter_um", "tube_hematocrit", "r_um", "velocity_um_s", "hematocrit", "solvent_velocity_um_s",
                         "plasma_velocity_um_s", "cytosol_velocity_um_s", "membrane_velocity_um_s" }
local nan = math.abs(0 / 0)  -- a bin with none of a species: no velocity (abs: written "nan", not "-nan")
-- row r with NaN in the columns after its own up to `columns` (a row read back from a record or a
-- checkpoint written before those columns existed)
local function padded(r, columns)
  for c = #r + 1, columns do r[c] = nan end
  return r
end
local viscosityColumns = { "diameter_um", "tube_hematocrit", "discharge_hematocrit", "relative_viscosity",
                           "relative_viscosity_error", "pries_relative_viscosity", "cell_free_layer_um", "wrong_side",
                           "cell_free_layer_spread_um", "ht_over_hd", "fahraeus_ht_over_hd", "particle_tube_hematocrit",
                           "cells", "length_um", "solvent_velocity_um_s", "blood_velocity_um_s", "pseudo_shear_rate_per_s",
                           "packing_min_gap_um", "packing_min_wall_distance_um", "crossed_vertices",
                           "discharge_hematocrit_membranes", "uniform_core_ht_over_hd" }
local function writeTables()
  hd.write_csv(out .. "/viscosity.csv", viscosityColumns, rows)
  hd.write_csv(out .. "/series.csv", { "diameter_um", "tube_hematocrit", "time_ms", "relative_viscosity",
                                        "discharge_hematocrit", "cell_free_layer_um", "mean_cell_radius_um" }, seriesRows)
  hd.write_csv(out .. "/profiles.csv", profileColumns, profileRows)
end

-- The record of a finished case (out/cases/<D>_<Ht>.lua, a Lua table written with every digit,
-- and a summary beside it in .json): what `resume` reads back. Its settings are every parameter
-- and word that changes the case's result (not the threads: a run is the same on any count) and
-- the case's place in the list (the packing's seed is seed + place), and the MPI ranks (a run
-- over several follows one rank's to round-off only). The build is not part of them: a record
-- made before a rebuild is read back as it is. Nor is checkpoint_ms: writing a checkpoint
-- re-sorts the particles, which changes a run's round-off, not its statistics (the records of full
-- mode's first six cases were made before checkpoints existed).
local function caseName(D, Ht) return string.format("%.10g_%.10g", D, Ht) end
local function caseSettings(index, D, Ht)
  local parts = { string.format("case=%d", index), string.format("diameter_um=%.17g", D),
                  string.format("hematocrit=%.17g", Ht), "settle_steps=" .. settleSteps, "sample_steps=" .. sampleSteps,
                  "sample_every=" .. sampleEvery, "ranks=" .. hd.mpi.size() }
  local keys = {}
  for k in pairs(par) do
    if k ~= "threads" and k ~= "diameter_um" and k ~= "hematocrit" and k ~= "stop_after_minutes" and k ~= "checkpoint_ms"
       and k ~= "stop_after_checkpoints" then
      keys[#keys + 1] = k
    end
  end
  table.sort(keys)
  for _, k in ipairs(keys) do
    local v = par[k]
    parts[#parts + 1] = k .. "=" .. (type(v) == "number" and string.format("%.17g", v) or tostring(v))
  end
  local words = {}
  for w, on in pairs(run.words) do
    -- resume changes nothing; the membrane viscosity's words are the form below
    if on and w ~= "resume" and not w:find("membrane_viscosity", 1, true) then words[#words + 1] = w end
  end
  table.sort(words)
  parts[#parts + 1] = "words=" .. table.concat(words, ",")
  -- the default changed on 2026-12-24 (none before): a record without this line is refused
  -- and the integration, where it is not the edge-by-edge sweep (whose records keep the line as it was)
  parts[#parts + 1] = "membrane_viscosity=" .. membraneViscosityForm ..
                      ((withMembraneViscosity and viscosityIntegration == "implicit") and " implicit" or "")
  return parts
end
local function writeCase(index, D, Ht, record)
  local base = out .. "/cases/" .. caseName(D, Ht)
  record.settings = caseSettings(index, D, Ht)
  local summary = { settings = record.settings, seconds = record.seconds }
  for k, name in ipairs(viscosityColumns) do summary[name] = record.row[k] end
  hd.write_json(base .. ".json", summary)  -- also makes the folder
  experiment.write_table(base .. ".lua", record)  -- every digit (over several ranks, rank 0)
end
-- an error naming the first setting of `saved` (read from `path`) that differs from `want`
local function checkSettings(path, saved, want, advice)
  for k = 1, math.max(#want, #saved) do
    if want[k] ~= saved[k] then
      -- a record of the edge sweep, the default of 2026-12-24, goes on with the word of its departure
      if tostring(saved[k]):match("^membrane_viscosity=%a+$") and want[k] == saved[k] .. " implicit" then
        advice = "it integrated the membrane viscosity edge by edge (the default until 2026-12-25): give " ..
                 "edge_sweep_membrane_viscosity to go on with it, or " .. advice
      end
      error(string.format("%s was made with %s, this run has %s: %s", path, tostring(saved[k]), tostring(want[k]), advice), 0)
    end
  end
end
-- the record of case `index` if `resume` is on and one was written with the same settings; an
-- error names the first setting that differs
local function readCase(index, D, Ht)
  if not run.words.resume then return nil end
  local path = out .. "/cases/" .. caseName(D, Ht) .. ".lua"
  if not experiment.file_exists(path) then return nil end
  local record, err = experiment.read_table(path)
  local whole = record ~= nil
  for _, k in ipairs{ "settings", "row", "series", "profiles", "plot" } do
    whole = whole and type(record[k]) == "table"
  end
  if not whole then
    error(string.format("%s is not a case record (%s): remove it to run the case again", path,
                        tostring(err or "a part is missing")), 0)
  end
  checkSettings(path, record.settings, caseSettings(index, D, Ht), "give another output folder or leave out 'resume'")
  return record, path
end

-- The checkpoint of a case in progress: the simulation (out/checkpoints/<case>_<step>.h5) and a
-- Lua table of what the case has sampled so far, with the settings and the checkpoint's name
-- (<case>_state.lua). The table is written after the simulation and names it, and the older
-- checkpoint goes only then, so a run killed between the two writes leaves a pair that agrees.
local function statePath(D, Ht) return out .. "/checkpoints/" .. caseName(D, Ht) .. "_state.lua" end
local function readState(index, D, Ht)
  if not run.words.resume then return nil end
  local path = statePath(D, Ht)
  if not experiment.file_exists(path) then return nil end
  local state, err = experiment.read_table(path)
  local missing = state == nil and tostring(err) or nil
  -- every part of the state, with its type, in the order it is checked
  local parts = { { "settings", "table" }, { "checkpoint", "string" }, { "step", "number" }, { "elapsed_s", "number" },
                  { "series", "table" }, { "samples", "table" }, { "hd_samples", "table" },
                  { "hd_membrane_samples", "table" }, { "cfl_samples", "table" }, { "cfl_values", "table" },
                  { "plasma_profile", "table" }, { "cytosol_profile", "table" }, { "membrane_profile", "table" },
                  { "solvent", "table" }, { "frame", "number" }, { "packing", "table" } }
  for _, part in ipairs(parts) do
    if not missing and type(state[part[1]]) ~= part[2] then missing = "its " .. part[1] .. " is missing" end
  end
  if missing then
    error(string.format("%s is not a case checkpoint (%s): remove it to run the case afresh", path, missing), 0)
  end
  checkSettings(path, state.settings, caseSettings(index, D, Ht),
                "give another output folder, or remove it to run the case afresh")
  if not experiment.file_exists(out .. "/checkpoints/" .. state.checkpoint) then
    error(string.format("%s names the checkpoint %s, which is not there: remove it to run the case afresh", path,
                        state.checkpoint), 0)
  end
  return state, path
end
-- removes the state of a case and the checkpoints it names (a case finished, or started afresh)
local function removeState(D, Ht)
  local path = statePath(D, Ht)
  if not experiment.file_exists(path) then return end
  local state = experiment.read_table(path)
  if type(state) == "table" then
    for _, k in ipairs{ "checkpoint", "previous" } do
      if type(state[k]) == "string" then os.remove(out .. "/checkpoints/" .. state[k]) end
    end
  end
  os.remove(path)
end
local function timeIsUp(clockStarted)
  return par.stop_after_minutes > 0 and hd.wall_clock() - clockStarted >= 60 * par.stop_after_minutes
end

local clockStarted = hd.wall_clock()
local checkpointsWritten = 0  -- by this run (stop_after_checkpoints)
if par.stop_after_minutes > 0 and hd.mpi.size() > 1 then
  -- each rank reads its own clock: they could part at a case's start
  error("stop_after_minutes works on one MPI rank only (over several, each would read its own clock)", 0)
end
local function runCase(index, D, Ht)
  local record, recordPath = readCase(index, D, Ht)
  if record then
    -- (a record made before the last columns existed: NaN in those, the floor computed)
    rows[#rows + 1] = padded(record.row, #viscosityColumns - 1)
    record.row[#viscosityColumns] = uniformCoreBound(record.row[4])
    for _, r in ipairs(record.series) do seriesRows[#seriesRows + 1] = padded(r, 7) end
    -- (a record written before the per-species profiles or the cells' radius existed: those NaN)
    for _, r in ipairs(record.profiles) do profileRows[#profileRows + 1] = padded(r, #profileColumns) end
    plotCases[#plotCases + 1] = record.plot
    removeState(D, Ht)  -- a checkpoint left by a run killed as it finished the case
    writeTables()
    print(string.format("D = %g um, Ht %.2f: read from %s (run in %d s): relative viscosity %.3f +- %.3f, H_D %.3f",
                        D, Ht, recordPath, record.seconds or 0, record.row[4], record.row[5], record.row[3]))
    return true
  end
  if timeIsUp(clockStarted) then
    print(string.format("D = %g um, Ht %.2f: not started (stop_after_minutes=%g reached): go on with the word 'resume'",
                        D, Ht, par.stop_after_minutes))
    return false
  end
  local state, stateFile = readState(index, D, Ht)
  if not state then removeState(D, Ht) end  -- a checkpoint of an earlier run, without 'resume': the case starts afresh
  local started, before = os.time(), state and state.elapsed_s or 0  -- before: seconds run before the checkpoint
  local seriesFirst, profilesFirst = #seriesRows + 1, #profileRows + 1
  -- the tube length that holds a whole number of cells at Ht
  local least = (par.length_um > 0 and par.length_um or math.max(20, D)) / lengthUnit
  local R = D / 2 / lengthUnit
  local count = math.max(1, math.floor(Ht * math.pi * R * R * least / cellVolume + 0.5))
  local length = count * cellVolume / (Ht * math.pi * R * R)
  local tube = makeTube(D / lengthUnit, length)
  -- the packing (a restart takes the cells' vertices from its checkpoint, and the packing's
  -- measures from its state)
  local packing, packed = nil, state and state.packing or nil
  if not state then
    packing = hd.pack_cells{ mesh = cell, parameters = params, shape = tube.shape,
                             box = { tube.length, tube.side, tube.side }, count = count, gap = par.gap_um / lengthUnit,
                             wall_gap = par.wall_gap_um / lengthUnit, seed = par.seed + index, threads = run:threads() }
    if not packing.complete then error("the cells could not be packed: " .. packing.message, 0) end
    packed = { hematocrit = packing.hematocrit, min_gap = packing.min_gap, min_wall_distance = packing.min_wall_distance,
               description = tostring(packing) }
  end
  print(string.format("D = %g um, Ht = %.2f: tube %.2f um long, Reynolds number %.2f, %s", D, Ht, tube.length * lengthUnit,
                      reynolds(tube), packed.description))
  -- a restart's cells start anywhere (the checkpoint holds their vertices): all at the axis
  local restartCenters = nil
  if state then
    restartCenters = {}
    for k = 1, count do restartCenters[k] = { tube.length / 2, tube.c, tube.c } end
  end
  local sim, plasma, cytosol, wall = newSimulation(tube, state ~= nil)
  local membrane = sim:add_species{ name = "membrane", mass = par.vertex_mass }
  local cells = sim:add_cells{ name = "rbc", mesh = cell, species = membrane, parameters = params, packing = packing,
                               centers = restartCenters,
                               forces = "springs,bending,area_volume" .. (withMembraneViscosity and ",viscosity" or ""),
                               viscosity_integration = withMembraneViscosity and viscosityIntegration or "verlet" }
  local coupling = fluids.cells_in_fluid{ sim = sim, cells = cells, outer = plasma, inner = cytosol, membrane = membrane,
                                          kBT = kBT, density = rho, viscosity = etaModel, fill = state == nil,
                                          across = run.words.fluid_across_membranes and "fluid" or "membrane", walls = { wall },
                                          coupling_rc = par.coupling_rc_um > 0 and par.coupling_rc_um / lengthUnit or nil,
                                          coupling_dissipation = run.words.shardlow_coupling and "shardlow" or "verlet" }
  -- the contact force between the membranes of different cells, between the faces of one cell
  -- (vertices that share no edge) and between membranes and wall
  local contact = { epsilon = par.contact_epsilon_kBT * kBT, sigma = par.contact_sigma_um / lengthUnit }
  sim:add_interaction("contact", membrane, membrane,
                      { epsilon = contact.epsilon, sigma = contact.sigma,
                        same_cell_beyond_edges = not run.words.no_contact_within_cells })
  if run.words.surface_wall_contact then
    wall:add_contact{ species = membrane, epsilon = contact.epsilon, sigma = contact.sigma }
  elseif not run.words.no_wall_contact then
    sim:add_interaction("contact", membrane, wall:species(), contact)
  end
  local f = bodyForce(tube)
  sim:set_body_force(plasma, { f, 0, 0 })
  sim:set_body_force(cytosol, { f, 0, 0 })
  if state then
    sim:restore(out .. "/checkpoints/" .. state.checkpoint)
    if sim.step ~= state.step then
      error(string.format("%s is at step %d, %s at %d: remove both to run the case afresh", state.checkpoint, sim.step,
                          stateFile, state.step), 0)
    end
    print(string.format("  resumed at %.2f of %.2f ms from %s", units:to_physical(sim.time, "ms"),
                        (settleSteps + sampleSteps) * msPerStep, state.checkpoint))
    -- the checkpoint before it, if a run was killed before it could remove that one
    if state.previous then os.remove(out .. "/checkpoints/" .. state.previous) end
  end

  local scene = hd.Scene{ sim = sim, cells = cells, walls = { wall }, width = 960, height = 420, view = "z",
                          color_by = "cell", length_unit_um = lengthUnit }
  local first = index == 1
  local frame, vtu = state and state.frame or 0, nil
  if first then
    vtu = hd.VtuWriter{ sim = sim, cells = cells, folder = out .. "/vtu", name = "cells",
                        earlier_times = state and state.vtu_times or nil }
    sim:every(smoke and 20 or 1000, function()
      scene:set_title(string.format("D = %g um, Ht = %.2f, t = %.1f ms", D, Ht, units:to_physical(sim.time, "ms")))
      scene:frame(string.format("%s/movie_frames/frame_%04d.png", out, frame))
      vtu:write()
      frame = frame + 1
    end)
  end
  -- bulk velocities over each sample interval, the transient included; profiles and the
  -- cell-free layer after it. Eq. (9) is the volume flux over the tube's volume: the cells (their
  -- share of the volume, cellShare, from their meshes) move at the mean velocity of their cytosol,
  -- which samples their volume evenly, and the plasma fills the rest at its own mean velocity.
  -- Weighting by volumes, not by particle counts, keeps the fill's noise out: the cytosol's share
  -- of the particles is the cells' share of the volume only within its Poisson error (0.441
  -- against 0.450 in the 10 um tube at Ht 0.45).
  local plasmaCount, cytosolCount = sim:count(plasma), sim:count(cytosol)
  local fluidCount = plasmaCount + cytosolCount
  local cellShare = packed.hematocrit
  local samples, hdSamples, hdMembraneSamples, cflSamples, cflValues = {}, {}, {}, {}, {}
  local sampling = false
  local vProfile, cProfile = radialProfile(sim, plasma, tube), radialProfile(sim, cytosol, tube)
  local mProfile = radialProfile(sim, membrane, tube)
  if state then
    -- what the case had sampled, and its solvent run, as the checkpoint left them
    for _, r in ipairs(state.series) do seriesRows[#seriesRows + 1] = padded(r, 7) end
    samples, hdSamples, hdMembraneSamples = state.samples, state.hd_samples, state.hd_membrane_samples
    cflSamples, cflValues = state.cfl_samples, state.cfl_values
    vProfile:set_sums(state.plasma_profile)
    cProfile:set_sums(state.cytosol_profile)
    mProfile:set_sums(state.membrane_profile)
    solventCache[string.format("%g_%g", 2 * tube.R, tube.length)] = state.solvent
  end
  local solventRef = solventRun(tube, f)
  local membraneMass = sim:count(membrane) * membrane.mass
  sim:every(sampleEvery, function()
    local uCells = sim:momentum(cytosol) / (cytosolCount * cytosol.mass)
    local uPlasma = sim:momentum(plasma) / (plasmaCount * plasma.mass)
    local u = cellShare * uCells + (1 - cellShare) * uPlasma
    local hdNow = cellShare * uCells / u  -- the flux of cell volume over the whole flux
    -- the same from the membranes' mean velocity (a check: the cells' centroids move with it)
    local hdMembrane = cellShare * (sim:momentum(membrane) / membraneMass) / u
    local layer = {}
    cellFreeLayer(sim, membrane, tube, layer)
    local mean = flow.mean_and_error(layer)
    -- where the cells are: the mean distance of their centroids from the axis (migration)
    local radius = 0
    for i = 1, count do
      local _, cy, cz = cells:center(i)
      radius = radius + math.sqrt((cy - tube.c) ^ 2 + (cz - tube.c) ^ 2)
    end
    seriesRows[#seriesRows + 1] = { D, Ht, units:to_physical(sim.time, "ms"), solventRef.u / u, hdNow, mean,
                                    radius / count * lengthUnit }
    if #seriesRows % progressEvery == 0 then
      print(string.format("  t = %5.2f ms: relative viscosity %.3f, H_D %.3f, cell-free layer %.2f um (%.0f s so far)",
                          units:to_physical(sim.time, "ms"), solventRef.u / u, hdNow, mean, before + os.time() - started))
    end
    if sampling then
      samples[#samples + 1], hdSamples[#hdSamples + 1], cflSamples[#cflSamples + 1] = u, hdNow, mean
      hdMembraneSamples[#hdMembraneSamples + 1] = hdMembrane
      for _, v in ipairs(layer) do cflValues[#cflValues + 1] = v end
      vProfile:sample()
      cProfile:sample()
      mProfile:sample()
    end
  end)
  -- checkpoints (after the sample of their step) and the stop of stop_after_minutes at one
  local stopped, checkpointName = false, state and state.checkpoint or nil
  local function checkpoint()
    local name = string.format("%s_%d.h5", caseName(D, Ht), sim.step)
    sim:checkpoint(out .. "/checkpoints/" .. name)
    local caseSeries = {}
    for k = seriesFirst, #seriesRows do caseSeries[#caseSeries + 1] = seriesRows[k] end
    experiment.write_table(statePath(D, Ht), {
      settings = caseSettings(index, D, Ht), checkpoint = name, step = sim.step, elapsed_s = before + os.time() - started,
      series = caseSeries, samples = samples, hd_samples = hdSamples, hd_membrane_samples = hdMembraneSamples,
      cfl_samples = cflSamples, cfl_values = cflValues, plasma_profile = vProfile:sums(),
      cytosol_profile = cProfile:sums(), membrane_profile = mProfile:sums(), solvent = solventRef, frame = frame,
      vtu_times = vtu and vtu:times() or nil, packing = packed, previous = checkpointName })
    if checkpointName and checkpointName ~= name then os.remove(out .. "/checkpoints/" .. checkpointName) end
    checkpointName = name
    checkpointsWritten = checkpointsWritten + 1
    -- (not at the case's last step: what is left there is its analysis)
    if sim.step < settleSteps + sampleSteps and (timeIsUp(clockStarted) or checkpointsWritten == par.stop_after_checkpoints) then
      stopped = true
      error("stopped at a checkpoint", 0)  -- after a complete step: sim:run stops there
    end
  end
  if checkpointSteps > 0 then
    sim:every(checkpointSteps, checkpoint, { stage = "end_of_step", order = 900, name = "blood_tube checkpoint" })
  end
  local function runTo(step)
    if sim.step >= step then return true end
    local ok, err = pcall(sim.run, sim, step - sim.step)
    if ok then return true end
    if not stopped then error(err, 0) end
    print(string.format("D = %g um, Ht %.2f: stopped after %.1f minutes at %.2f of %.2f ms (checkpoint %s): go on with the word 'resume'",
                        D, Ht, (hd.wall_clock() - clockStarted) / 60, units:to_physical(sim.time, "ms"),
                        (settleSteps + sampleSteps) * msPerStep, checkpointName))
    return false
  end
  if not runTo(settleSteps) then return false end
  sampling = true
  if not runTo(settleSteps + sampleSteps) then return false end
  local wrong, wrongParticles = cells:wrong_side{ outer = plasma, inner = cytosol, list = true }
  local crossed = cells:crossings()  -- vertices inside another cell: 0 while membranes do not cross
  local blocks = math.min(5, #samples)
  local u, uError = flow.block_mean_and_error(samples, blocks)
  local lambda = solventRef.u / u
  local lambdaError = lambda * math.sqrt((uError / u) ^ 2 + (solventRef.error / solventRef.u) ^ 2)
  local HD = flow.block_mean_and_error(hdSamples, blocks)
  local HDMembrane = flow.block_mean_and_error(hdMembraneSamples, blocks)
  local HT = sim:count(cytosol) / fluidCount  -- the tube hematocrit from the particles (cells' share of the fluid)
  local cfl = flow.mean_and_error(cflValues)
  local spread = 0
  for _, v in ipairs(cflValues) do spread = spread + (v - cfl) ^ 2 end
  spread = math.sqrt(spread / math.max(1, #cflValues - 1))
  local pseudoShear = units:to_physical(u, "m/s") / (D * 1e-6)
  local row = { D, packed.hematocrit, HD, lambda, lambdaError, pries(D, HD), cfl, wrong, spread,
                packed.hematocrit / HD, fahraeus(D, HD), HT, count, tube.length * lengthUnit,
                units:to_physical(solventRef.u, "um/s"), units:to_physical(u, "um/s"), pseudoShear,
                packed.min_gap * lengthUnit, packed.min_wall_distance * lengthUnit, crossed, HDMembrane,
                uniformCoreBound(lambda) }
  rows[#rows + 1] = row
  -- radial profiles: the fluid's velocity (both species, weighted by their densities), the local
  -- hematocrit, the solvent's
  local vp, cp, sp, mp = vProfile:result(), cProfile:result(), solventRef.profile, mProfile:result()
  local caseProfile = { r = {}, v = {}, s = {}, h = {} }
  for k = 1, #vp.r do
    local np, nc = vp.density[k], cp.density[k]
    local total = np + nc
    local v = total > 0 and (np * vp.velocity_x[k] + nc * cp.velocity_x[k]) / total or 0
    profileRows[#profileRows + 1] = { D, Ht, vp.r[k] * lengthUnit, units:to_physical(v, "um/s"), total > 0 and nc / total or 0,
                                      units:to_physical(sp.velocity_x[k], "um/s"),
                                      np > 0 and units:to_physical(vp.velocity_x[k], "um/s") or nan,
                                      nc > 0 and units:to_physical(cp.velocity_x[k], "um/s") or nan,
                                      mp.density[k] > 0 and units:to_physical(mp.velocity_x[k], "um/s") or nan }
    caseProfile.r[k], caseProfile.v[k], caseProfile.s[k] = vp.r[k] / tube.R, v / solventRef.u, sp.velocity_x[k] / solventRef.u
    caseProfile.h[k] = total > 0 and nc / total or 0
  end
  writeTables()
  plotCases[#plotCases + 1] = { D = D, Ht = Ht, profile = caseProfile }
  scene:set_title(string.format("D = %g um, Ht = %.2f: relative viscosity %.2f, cell-free layer %.2f um", D, Ht, lambda, cfl))
  scene:frame(string.format("%s/frames/tube_%g_%.2f.png", out, D, Ht))
  print(string.format("D = %g um, Ht %.3f (particles %.3f), H_D %.3f (H_T/H_D %.3f, Fahraeus %.3f, uniform core >= %.3f): relative viscosity %.3f +- %.3f (Pries at H_D %.3f, at H_T %.3f), cell-free layer %.2f +- %.2f um, %d on the wrong side, %d vertices inside other cells, %d s",
                      D, packed.hematocrit, HT, HD, packed.hematocrit / HD, fahraeus(D, HD), uniformCoreBound(lambda),
                      lambda, lambdaError,
                      pries(D, HD), pries(D, packed.hematocrit), cfl, spread, wrong, crossed, before + os.time() - started))
  print(string.format("  bounce-back in this run: %d bounces, %d moved off sharp creases of the membranes", coupling.bounce:bounces(),
                      coupling.bounce:moved_off_creases()))
  for _, w in ipairs(wrongParticles) do
    print(string.format("  on the wrong side: %s particle %d, %s", w.species, w.id,
                        w.cell and ("inside cell " .. w.cell) or "inside no cell"))
  end
  local caseSeries, caseProfiles = {}, {}
  for k = seriesFirst, #seriesRows do caseSeries[#caseSeries + 1] = seriesRows[k] end
  for k = profilesFirst, #profileRows do caseProfiles[#caseProfiles + 1] = profileRows[k] end
  writeCase(index, D, Ht, { row = row, series = caseSeries, profiles = caseProfiles, plot = plotCases[#plotCases],
                            seconds = before + os.time() - started })
  removeState(D, Ht)  -- the record holds the case now: its checkpoint goes
  return true
end

local finished = 0
for k, case in ipairs(cases) do
  if not runCase(k, case[1], case[2]) then break end
  finished = finished + 1
end
-- a run stopped by stop_after_minutes draws the figures of the cases finished so far
local stoppedEarly = finished < #cases
if finished == 0 then
  run:write_info("stopped", { results = { cases_finished = 0, cases = #cases } })
  return
end

-- ---------------------------------------------------------------- figures
local palette = { [0.15] = { 0.15, 0.55, 0.25 }, [0.30] = { 0.15, 0.35, 0.80 }, [0.45] = { 0.80, 0.15, 0.15 } }
local function colorFor(Ht)
  local best, color = 1, { 0.3, 0.3, 0.3 }
  for h, c in pairs(palette) do if math.abs(h - Ht) < best then best, color = math.abs(h - Ht), c end end
  return color
end
local series = {}
for _, h in ipairs{ 0.15, 0.30, 0.45 } do
  local xs, ys = {}, {}
  for D = 6, 50, 1 do xs[#xs + 1], ys[#ys + 1] = D, pries(D, h) end
  series[#series + 1] = { name = string.format("Pries 1992, H_D = %.2f", h), x = xs, y = ys, dashed = true, color = colorFor(h) }
end
local byHt = {}
for _, r in ipairs(rows) do
  local key = string.format("%.2f", r[2])
  byHt[key] = byHt[key] or { Ht = r[2], x = {}, y = {}, err = {}, px = {}, py = {} }
  local g = byHt[key]
  g.x[#g.x + 1], g.y[#g.y + 1], g.err[#g.err + 1] = r[1], r[4], r[5]
  g.px[#g.px + 1], g.py[#g.py + 1] = r[1], r[6]
end
local htKeys = {}
for key in pairs(byHt) do htKeys[#htKeys + 1] = key end
table.sort(htKeys)  -- (the legend in the order of the hematocrit, the same every run)
for _, key in ipairs(htKeys) do
  local g = byHt[key]
  series[#series + 1] = { name = "hemodpd, H_T = " .. key, x = g.x, y = g.y, err = g.err, points = true,
                          markers = true, color = colorFor(g.Ht) }
  series[#series + 1] = { name = "Pries 1992 at our H_D (H_T = " .. key .. ")", x = g.px, y = g.py, points = true,
                          color = { 0.45, 0.45, 0.45 } }
end
hd.plot{ path = out .. "/viscosity.png", series = series, title = "Blood in glass tubes: relative apparent viscosity",
         xlabel = "tube diameter (um)", ylabel = "relative apparent viscosity", xrange = { 0, 50 }, vector = true }
local profileSeries = {}
for _, c in ipairs(plotCases) do
  profileSeries[#profileSeries + 1] = { name = string.format("D = %g um, H_T = %.2f", c.D, c.Ht), x = c.profile.r,
                                        y = c.profile.v, markers = true, color = colorFor(c.Ht) }
end
if #plotCases > 0 then
  profileSeries[#profileSeries + 1] = { name = "solvent alone", x = plotCases[1].profile.r, y = plotCases[1].profile.s,
                                        dashed = true, color = { 0.3, 0.3, 0.3 } }
end
hd.plot{ path = out .. "/profiles.png", series = profileSeries, title = "Velocity profiles over the solvent's mean velocity",
         xlabel = "r / R", ylabel = "axial velocity / solvent mean velocity" }
-- the relative viscosity over time, one line per case, the sampling window's mean as a marker
local timeSeries, steady = {}, {}
for _, r in ipairs(rows) do
  local xs, ys = {}, {}
  for _, s in ipairs(seriesRows) do
    if s[1] == r[1] and math.abs(s[2] - r[2]) < 0.02 then xs[#xs + 1], ys[#ys + 1] = s[3], s[4] end
  end
  local color = colorFor(r[2])
  timeSeries[#timeSeries + 1] = { name = string.format("D = %g um, H_T = %.2f", r[1], r[2]), x = xs, y = ys,
                                  color = color, dashed = r[1] > 15 }
  steady[#steady + 1] = { y = r[4], label = string.format("%.2f", r[4]), dashed = true, color = color }
end
hd.plot{ path = out .. "/series.png", series = timeSeries, hlines = steady, title = "Relative apparent viscosity over time",
         xlabel = "time (ms)", ylabel = "relative apparent viscosity" }
local hematocritSeries = {}
for _, c in ipairs(plotCases) do
  hematocritSeries[#hematocritSeries + 1] = { name = string.format("D = %g um, H_T = %.2f", c.D, c.Ht), x = c.profile.r,
                                              y = c.profile.h, markers = true, color = colorFor(c.Ht), dashed = c.D > 15 }
end
hd.plot{ path = out .. "/hematocrit.png", series = hematocritSeries, title = "Local hematocrit (the cytosol's share of the fluid)",
         xlabel = "r / R", ylabel = "local hematocrit", yrange = { 0, 1 } }
-- the Fahraeus effect: H_T/H_D against the diameter, with the relation and the uniform-core bound
local fahraeusSeries = {}
for _, h in ipairs{ 0.15, 0.30, 0.45 } do
  local xs, ys = {}, {}
  for D = 6, 50, 1 do xs[#xs + 1], ys[#ys + 1] = D, fahraeus(D, h) end
  fahraeusSeries[#fahraeusSeries + 1] = { name = string.format("Fahraeus relation, H_D = %.2f", h), x = xs, y = ys,
                                          dashed = true, color = colorFor(h) }
end
for _, key in ipairs(htKeys) do
  local xs, ys = {}, {}
  for _, r in ipairs(rows) do
    if string.format("%.2f", r[2]) == key then xs[#xs + 1], ys[#ys + 1] = r[1], r[10] end
  end
  fahraeusSeries[#fahraeusSeries + 1] = { name = "hemodpd, H_T = " .. key, x = xs, y = ys, points = true, markers = true,
                                          color = colorFor(byHt[key].Ht) }
end
local references = { { "Fahraeus relation at our H_D", function(r) return r[11] end, { 0.45, 0.45, 0.45 } },
                     { "uniform core at our viscosity", function(r) return r[#viscosityColumns] end, { 0.75, 0.6, 0.2 } },
                     { "uniform core at Pries' viscosity", function(r) return uniformCoreBound(r[6]) end, { 0, 0, 0 } } }
for k, ref in ipairs(references) do  -- (each drawn 0.7 um right of the last, to be told apart)
  local xs, ys = {}, {}
  for _, r in ipairs(rows) do
    local y = ref[2](r)
    if y == y then xs[#xs + 1], ys[#ys + 1] = r[1] + 0.7 * k, y end  -- (no bound below a relative viscosity of 1)
  end
  if #xs > 0 then fahraeusSeries[#fahraeusSeries + 1] = { name = ref[1], x = xs, y = ys, points = true, color = ref[3] } end
end
hd.plot{ path = out .. "/fahraeus.png", series = fahraeusSeries, title = "The Fahraeus effect: tube over discharge hematocrit",
         xlabel = "tube diameter (um)", ylabel = "H_T / H_D", xrange = { 0, 50 }, yrange = { 0.5, 1 }, vector = true }
local ok, err = pcall(hd.movie, { frames = out .. "/movie_frames/frame_%04d.png", output = out .. "/movie.mp4", fps = 8 })
print(ok and ("written: " .. out .. "/movie.mp4") or ("no movie: " .. tostring(err)))
print("written: " .. out .. "/viscosity.csv, " .. out .. "/viscosity.png, " .. out .. "/profiles.csv")
local results = {}
for _, r in ipairs(rows) do
  results[#results + 1] = { diameter_um = r[1], tube_hematocrit = r[2], discharge_hematocrit = r[3], relative_viscosity = r[4],
                            relative_viscosity_error = r[5], pries_relative_viscosity = r[6], cell_free_layer_um = r[7],
                            wrong_side = r[8] }
end
if stoppedEarly then
  run:write_info("stopped", { model_parameters = experiment.numbers(params),
                              results = { cases_finished = finished, cases = #cases, finished = results, time_unit_s = timeUnit } })
  print(string.format("stopped after %d of %d cases: the figures hold those; go on with the word 'resume'", finished, #cases))
else
  run:finish{ model_parameters = experiment.numbers(params),
              results = { cases = results, time_unit_s = timeUnit, membrane_viscosity = membraneViscosityForm,
                          membrane_viscosity_integration = withMembraneViscosity and viscosityIntegration or nil } }
end
