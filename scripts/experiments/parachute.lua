-- The parachute transition (section 2.5, figure 7 of the chapter): a single red blood cell in
-- Poiseuille flow through a tube of 9 um diameter. At low mean velocities it keeps its
-- biconcave shape; above a transition (about 65 um/s for a healthy cell in the chapter, moving
-- almost linearly to stronger flows with the bending rigidity) it folds into a parachute, which
-- the axial eigenvalue of its gyration tensor (eq. 10) shows as an excess over that of the
-- biconcave rest shape.
--
--   hemodpd scripts/experiments/parachute.lua [output folder] [quick | smoke | check | full] [options]
--
-- `help` as the first argument lists every parameter (the tube, the cell, the plasma, threads)
-- with its default and unit; each is key=value after the mode.
-- The membrane has the chapter's membrane viscosity (eq. 3-4, eta_m = 0.022 Pa s) integrated
-- exactly edge by edge, the default since 2026-12-24. Options (any order): `no_membrane_viscosity`
-- (the term left out, a departure: the default until 2026-12-24, the same steady shapes reached in
-- a third of the time; the only choice over several MPI ranks), `viscosity` (the term as a force,
-- at dt 0.0001), `central_membrane_viscosity` (its central form, a departure, integrated exactly),
-- `membrane_viscosity` (the default, kept so that older commands run), `per_edge_angles`
-- (bending with each edge's own angle as reference, a departure from the chapter's one theta0),
-- `seed=N` (the random seed, default 31: repeats of a run), `velocities=V1,V2,...` (the mean
-- velocities to run, um/s, instead of the mode's; include 0 for the excess to be measured from
-- the resting cell of the same run), `bending_rigidities_J=K1,K2,...` (instead of the mode's),
-- `settle_ms=T` and `sample_ms=T` (each run's time to settle and to sample, ms, instead of the
-- mode's). Each run is its own simulation with the same seed: a subset of a sweep's runs gives
-- the same shapes as the whole sweep (and the same excess when velocity 0 is among them).
--
-- Physical units in, model units inside: 1 model length = 1 um, kBT = 0.0945 at 310 K, and the
-- model time unit chosen so that the blood model's solvent (its viscosity in model units as the
-- viscosity experiment measured it: out/viscosity/viscosity.csv, else measured here) is plasma
-- of 1.2 mPa s. Inner fluid (cytosol) and outer fluid
-- (plasma) are that solvent, kept apart by bounce-back on the membrane, coupled to it by the
-- no-slip gamma over a reach of coupling_rc_um (1 um: the cell's hydrodynamic surface lies
-- about 0.39 of that reach outside its membrane), meeting each other only through the membrane
-- (their pair keeps the conservative force, no friction across); the tube is a frozen-particle wall; a body force on both fluids drives the flow.
-- The cell starts biconcave on the tube axis with its symmetry axis along the flow.
--
-- Writes to the output folder (default out/parachute):
--   shape.csv   mean_velocity_um_s,bending_rigidity_J,excess_axial_eigenvalue (a contract),
--               plus the target velocity, the axial eigenvalue, rest_axial_eigenvalue (the
--               reference of the excess: the mean of the resting cell's run in the same model,
--               "above that for a biconcave disk"), the eigenvalues, the axis alignment, the
--               mesh's own axial eigenvalue and the fluid particles on the wrong side of the
--               membrane at the end (wrong_side), and the excess's standard error (excess_error:
--               5 blocks of the sampling window, with the resting run's error)
--   shape.png   excess axial eigenvalue against mean velocity, one line per bending rigidity
--               (a marker per run, the transitions as dashed lines); shape.svg, its vector copy
--   frames/     a picture of the steady shape of each run; movie_frames/ and movie.mp4: the
--               cell at the fastest flow of the healthy cell turning into a parachute
--   vtu/        the steady shape of each run (cell_<kc>_<v>.vtu)
--   transition.csv  bending_rigidity_J,transition_velocity_um_s,onset_velocity_um_s (excess
--               0.1 and 0.05 um^2; -1: not reached within the velocities run)
-- smoke: one short run that writes every output (for the tests of the outputs).
-- check: the healthy cell at rest and at 200 um/s, short runs (about 4 minutes on 2 cores; 2
-- without the membrane viscosity): the validation test of the physics
-- (tests/validation/test_parachute.lua).
-- quick: the healthy cell at four velocities (about 30 minutes on 2 cores; 18 with the edge
-- sweep, 5 without the membrane viscosity); the full sweep (seven velocities for k_c and twice
-- and four times k_c: about 5 hours on 2 cores, 2.5 with the edge sweep, 45 minutes without the
-- membrane viscosity).
local hd = require "hemodpd"
local fluids = require "hemodpd.fluids"
local flow = require "hemodpd.flow"

local experiment = require "hemodpd.experiment"

local run = experiment.start{
  name = "parachute", script = "scripts/experiments/parachute.lua",
  summary = "a red cell in Poiseuille flow through a tube: biconcave to parachute (section 2.5, figure 7)",
  positional = { { "out", "out/parachute", "output folder" },
                 { "mode", "full", "quick, smoke, check or full", choices = { "quick", "smoke", "check", "full" } } },
  words = { viscosity = "the chapter's membrane-viscosity term as a force (dt = 0.0001: 20 times the steps)",
            membrane_viscosity = "the chapter's membrane-viscosity term of eq. (3)-(4) at the usual dt, each cell's network solved at once (add_cells' viscosity_integration = \"implicit\"; edge_sweep_membrane_viscosity integrates it edge by edge instead): the default since 2026-12-24 (solved at once since 2026-12-25), the word kept so that older commands run",
            no_membrane_viscosity = "leave the membrane-viscosity term out, a departure (the default until 2026-12-24: the same steady shapes, reached in a third of the time; the only choice over several MPI ranks)",
            implicit_membrane_viscosity = experiment.implicit_word,
            edge_sweep_membrane_viscosity = experiment.edge_sweep_word,
            central_membrane_viscosity = "the membrane-viscosity term in its central form, a departure (hd.rbc_parameters' viscosity_form = \"central\": gamma^T = 0, gamma^C = 4 eta_m / sqrt(3), forces along the edges only), integrated exactly as the chapter's is",
            per_edge_angles = "bending with each edge's own angle as reference (a departure from the chapter)",
            fluid_across_membranes = fluids.across_word },
  parameters = {
    { "velocities", {}, "um/s", "mean velocities to run (default: the mode's); include 0 for the excess", min = 0 },
    { "bending_rigidities_J", {}, "J", "bending rigidities k_c (default: the mode's; 2.4e-19 is healthy)", above = 0, max = 1e-16 },
    { "settle_ms", 0.0, "ms", "each run's time to settle (0: the mode's)", min = 0 },
    { "sample_ms", 0.0, "ms", "each run's time to sample (0: the mode's)", min = 0 },
    { "diameter_um", 9.0, "um", "tube diameter", above = 2 },
    { "length_um", 16.0, "um", "periodic length of the tube", above = 2 },
    { "vertices", 500, "", "membrane vertices", min = 12 },
    { "cell_diameter_um", 7.82, "um", "cell diameter at rest", above = 0 },
    { "shear_modulus_N_m", 6.3e-6, "N/m", "membrane shear modulus mu0", above = 0 },
    { "membrane_viscosity_Pa_s", 0.022, "Pa s", "membrane viscosity eta_m (used with the words viscosity, membrane_viscosity and central_membrane_viscosity)", min = 0 },
    { "plasma_viscosity_Pa_s", 1.2e-3, "Pa s", "plasma viscosity, which sets the time unit", above = 0 },
    fluids.coupling_rc_parameter,
  },
  seed = 31, threads = 0,
}
if not run then return end
local par = run.parameters
local out = run.out
local mode = run.mode
local options = { seed = par.seed, viscosity = run.words.viscosity, per_edge_angles = run.words.per_edge_angles,
                  velocities = #par.velocities > 0 and par.velocities or nil,
                  bending_rigidities_J = #par.bending_rigidities_J > 0 and par.bending_rigidities_J or nil,
                  settle_ms = par.settle_ms > 0 and par.settle_ms or nil,
                  sample_ms = par.sample_ms > 0 and par.sample_ms or nil }
local check = mode == "check"  -- the validation test's short runs
local smoke = mode == "smoke"  -- one short run: the test of the outputs, not of the physics
local quick = mode == "quick" or smoke or check
-- the membrane viscosity (the words; why the chapter's form settles longer: below)
local membraneViscosityForm = run:membrane_viscosity_form{ "viscosity" }
local withViscosity = membraneViscosityForm ~= "none"
local exactViscosity = withViscosity and not options.viscosity
local centralViscosity = membraneViscosityForm == "central"
if exactViscosity then run:exact_sweep_on_one_rank() end
local viscosityIntegration = exactViscosity and run:membrane_viscosity_integration() or "verlet"

-- ---------------------------------------------------------------- units and parameters
local kBT, rho = 0.0945, 3
local solvent = fluids.dpd(fluids.blood_solvent, { kBT = kBT })
local etaPlasma = par.plasma_viscosity_Pa_s  -- Pa s (1.2e-3)
-- The solvent's viscosity in model units, measured at the wall shear rate of the flows near the
-- transition (the solvent is shear-thinning): 4 v / R at 100 um/s in the 9 um tube, about 0.036
-- (smoke: the recipe's figure, not to wait for a measurement in a test of the outputs)
local etaModel, etaSource = fluids.blood_solvent.viscosity, "the recipe's figure (smoke run)"
if not smoke then
  local _, unitGuess = fluids.plasma_units{ viscosity = fluids.blood_solvent.viscosity, kBT = kBT, plasma_Pa_s = etaPlasma }
  local shearRate = 4 * (100e-6 * unitGuess / 1e-6) / (par.diameter_um / 2)
  etaModel, etaSource = fluids.viscosity(fluids.blood_solvent, { shear_rate = shearRate })
end
print(string.format("solvent viscosity %.2f (model units), %s", etaModel, etaSource))
local units, timeUnit = fluids.plasma_units{ viscosity = etaModel, kBT = kBT, plasma_Pa_s = etaPlasma }
print(string.format("model time unit %.3g s; 65 um/s = %.4f model units", timeUnit, units:to_model(65e-6, "m/s")))

local diameter = par.diameter_um  -- um: the tube (9)
local R = diameter / 2
local length = par.length_um      -- um: the periodic length of the tube (16)
local side = diameter + 2 * solvent.rc + 1
local dt = 0.002
local cell = hd.mesh.biconcave{ vertices = par.vertices, diameter = par.cell_diameter_um }

-- The membrane viscosity of eq. (3)-(4): the chapter's form by default (its section 2.2 sets
-- gamma^C = gamma^T / 3 "in all simulations"), integrated exactly edge by edge at dt = 0.002
-- (eta_m = 0.022 Pa s is 18 times the plasma's viscosity times 1 um: gamma^T = 634 here, and the
-- force needs dt = 0.0001, which the word viscosity gives). With it the shape settles about three
-- times more slowly than without (at 48 um/s the excess is 0.018 um^2 after 33 ms and 0.098
-- after 100 ms, where without the term it is 0.101 at 33 ms): the runs settle for 100 ms (quick)
-- and 150 ms (full) instead of 33 and 50. The steady shapes are the same with and without it
-- within 0.01-0.02 um^2 (the membrane of a steady shape moves little in the cell's frame, where the
-- term does little work), at a flow 2-7% slower for the same body force: no_membrane_viscosity,
-- the default until 2026-12-24, is a departure that reaches them sooner.
-- The fluid coupling thermostats the membrane as well.
local membraneTerms = withViscosity and "springs,bending,area_volume,viscosity" or "springs,bending,area_volume"
if options.viscosity then dt = 0.0001 end
print(not withViscosity and "membrane viscosity: left out (no_membrane_viscosity, a departure)" or
      string.format("membrane viscosity: eta_m %g Pa s, %s, %s", par.membrane_viscosity_Pa_s,
                    centralViscosity and "the central form, a departure" or "the chapter's form",
                    viscosityIntegration == "implicit" and "each cell's network solved at once" or
                    viscosityIntegration == "exact" and "integrated edge by edge (edge_sweep_membrane_viscosity: at this step it realises only part of eq. (3)'s friction)" or
                    "as a force at dt 0.0001"))

local healthy = 2.4e-19
local rigidities = quick and { healthy } or { healthy, 2 * healthy, 4 * healthy }
local velocities = quick and { 0, 65, 130, 250 } or { 0, 30, 60, 100, 150, 220, 320 }
-- near the transition the shape settles slowly: without the membrane viscosity at 130 um/s the
-- axial eigenvalue still grows between 12,000 and 40,000 steps (10 and 33 ms), at 65 um/s it is
-- flat from the start; with it integrated edge by edge three times as long, and with its whole
-- friction (each cell's network solved at once, the default) six times: at 50 um/s the excess was
-- 0.062 um^2 after 100 ms and 0.114 after 200 ms (2026-12-25). In model time: 80 or 120 units to
-- settle without it, 240 or 360 with the edge sweep, 480 or 720 with the whole friction, 10 or 20
-- to sample; 1 unit = 0.41 ms.
local settleUnits = quick and 80 or 120
if withViscosity then settleUnits = (viscosityIntegration == "exact" and 3 or 6) * settleUnits end
local relaxSteps = math.floor(settleUnits / dt + 0.5)
local sampleSteps = math.floor((quick and 10 or 20) / dt + 0.5)
if smoke then velocities, relaxSteps, sampleSteps = { 130 }, 1000, 200 end
if check then velocities, relaxSteps, sampleSteps = { 0, 200 }, withViscosity and 45000 or 15000, 2500 end
if options.velocities then velocities = options.velocities end
if options.bending_rigidities_J then rigidities = options.bending_rigidities_J end
local msPerStep = units:to_physical(dt, "ms")
if options.settle_ms then relaxSteps = math.floor(options.settle_ms / msPerStep + 0.5) end
if options.sample_ms then sampleSteps = math.max(50, math.floor(options.sample_ms / msPerStep + 0.5)) end
-- the transition: where the excess axial eigenvalue reaches 0.1 um^2 (between the sampled
-- velocities, linearly), and its onset, where it reaches 0.05; at rest it is 0.01 (thermal), a
-- parachute has 0.13 and more
local transitionExcess, onsetExcess = 0.1, 0.05
-- |cos| of the angle between the eigenvector taken as axial and the tube axis, below which a run
-- is left out of the plot and the transition (the cell tilted: at 390 um/s it is 0.73-0.81)
local minimumAlignment = 0.9
print(string.format("tube %g um, %d steps to relax and %d to sample per run", diameter, relaxSteps, sampleSteps))

-- the rest shape's axial eigenvalue: the disc's thin direction along the tube axis x
local function axialEigenvalue(cells)
  local value, alignment = cells:gyration(1, "x")
  return value, alignment
end

local restAxial, restError = {}, {}  -- by k_c: the resting cell's mean axial eigenvalue, its error
local modelParameters = {}  -- by k_c: the membrane's model parameters, for run.json
local function runOne(kc, velocityUm, movie)
  local params = hd.rbc_parameters{ units = units, mesh = cell, shear_modulus = par.shear_modulus_N_m, bending_rigidity = kc,
                                    membrane_viscosity = par.membrane_viscosity_Pa_s,
                                    viscosity_form = centralViscosity and "central" or "chapter" }
  modelParameters[string.format("kc_%.3g", kc)] = experiment.numbers(params)
  local sim = hd.Simulation{ box = { length, side, side }, periodic = { true, true, true }, dt = dt, seed = options.seed,
                             threads = run:threads(), skin = fluids.blood_solvent.skin }
  run:record(sim)
  local plasma = sim:add_species{ name = "plasma" }
  local cytosol = sim:add_species{ name = "cytosol" }
  local membrane = sim:add_species{ name = "membrane" }
  fluids.interact(sim, { plasma, cytosol }, solvent)
  local c = side / 2
  local tube = sim:add_wall{ shape = hd.walls.cylinder{ axis = "x", center = { 0, c, c }, radius = R },
                            fluid = plasma, density = rho }
  -- symmetry axis (z of the mesh) turned onto the tube axis x
  local cells = sim:add_cells{ name = "rbc", mesh = cell, species = membrane, parameters = params,
                               centers = { { length / 2, c, c } }, rotations = { { 0, 1, 0, math.pi / 2 } },
                               forces = membraneTerms, per_edge_angles = options.per_edge_angles,
                               viscosity_integration = viscosityIntegration }
  fluids.cells_in_fluid{ sim = sim, cells = cells, outer = plasma, inner = cytosol, membrane = membrane,
                         kBT = kBT, density = rho, viscosity = etaModel,
                         across = run.words.fluid_across_membranes and "fluid" or "membrane", walls = { tube },
                         coupling_rc = par.coupling_rc_um > 0 and par.coupling_rc_um or nil }
  local meshAxial = axialEigenvalue(cells)
  -- Poiseuille: mean velocity n f R^2 / (8 eta)
  local vModel = units:to_model(velocityUm * 1e-6, "m/s")
  local f = 8 * etaModel * vModel / (rho * R * R)
  sim:set_body_force(plasma, { f, 0, 0 })
  sim:set_body_force(cytosol, { f, 0, 0 })
  local scene = hd.Scene{ sim = sim, cells = cells, walls = { tube }, width = 640,
                          height = 360, view = "z", zoom = 1.5, color_by = "constant", color = { 0.8, 0.1, 0.1 },
                          follow = 1, length_unit_um = 1 }
  if movie then
    local frame = 0
    sim:every(smoke and 200 or 500, function()
      scene:set_title(string.format("mean velocity %g um/s, t = %.1f ms", velocityUm, units:to_physical(sim.time, "ms")))
      scene:frame(string.format("%s/movie_frames/frame_%04d.png", out, frame))
      frame = frame + 1
    end)
  end
  local started = os.clock()
  sim:run(relaxSteps)
  local sum, sum3, align, flowSum, n = 0, { 0, 0, 0 }, 0, 0, 0
  local samples = {}
  sim:every(50, function()
    local value, alignment = axialEigenvalue(cells)
    samples[#samples + 1] = value
    local g1, g2, g3 = cells:gyration(1)
    sum, align, n = sum + value, align + alignment, n + 1
    sum3[1], sum3[2], sum3[3] = sum3[1] + g1, sum3[2] + g2, sum3[3] + g3
    local px = sim:momentum(plasma) + sim:momentum(cytosol)
    flowSum = flowSum + px / (sim:count(plasma) + sim:count(cytosol))
  end)
  sim:run(sampleSteps)
  -- fluid on the wrong side of the membrane at the end (bounce-back keeps it at 0)
  local wrong = 0
  for _, x in ipairs(sim:positions(cytosol)) do if not cells:inside(1, x) then wrong = wrong + 1 end end
  for _, x in ipairs(sim:positions(plasma)) do if cells:inside(1, x) then wrong = wrong + 1 end end
  local axial = sum / n
  local measured = units:to_physical(flowSum / n, "um/s")
  scene:set_title(string.format("k_c = %.2g J, mean velocity %.0f um/s", kc, measured))
  local tag = string.format("%.1fe-19_%03d", kc * 1e19, velocityUm)
  scene:frame(string.format("%s/frames/cell_%s.png", out, tag))
  local vtu = hd.VtuWriter{ sim = sim, cells = cells, folder = out .. "/vtu", name = "cell_" .. tag }
  vtu:write()
  -- the excess is over the cell at rest in the same model (the first run of each k_c is at rest;
  -- without one, as in the smoke run, over the mesh's own shape)
  -- the standard error of the mean axial eigenvalue from 5 blocks of the sampling window (the
  -- shape's fluctuations are correlated over a few hundred steps), and that of the excess
  local axialError = #samples >= 10 and select(2, flow.block_mean_and_error(samples, 5)) or 0
  local rest, restErr = restAxial[kc] or meshAxial, restError[kc] or 0
  if velocityUm == 0 then restAxial[kc], restError[kc], rest, restErr = axial, axialError, axial, 0 end
  local excessError = math.sqrt(axialError ^ 2 + restErr ^ 2)
  print(string.format("k_c %.2g J, target %4g um/s, measured %6.1f um/s: axial eigenvalue %.4f (rest %.4f, mesh %.4f), excess %.4f um^2, alignment %.3f, %d particles on the wrong side (%.0f s)",
                      kc, velocityUm, measured, axial, rest, meshAxial, axial - rest, align / n, wrong,
                      os.clock() - started))
  return { measured, kc, axial - rest, velocityUm, axial, rest, sum3[1] / n, sum3[2] / n, sum3[3] / n, align / n,
           meshAxial, wrong, excessError }
end

local rows, series, transitions, marks = {}, {}, {}, {}
-- one colour per bending rigidity: its runs and its transition line
local colors = { { 0.80, 0.15, 0.15 }, { 0.15, 0.35, 0.80 }, { 0.10, 0.60, 0.25 }, { 0.85, 0.55, 0.10 },
                 { 0.50, 0.20, 0.65 }, { 0.10, 0.60, 0.65 } }
for i, kc in ipairs(rigidities) do
  local xs, ys, errs = {}, {}, {}
  for k, v in ipairs(velocities) do
    local row = runOne(kc, v, kc == rigidities[1] and k == #velocities and not check)
    rows[#rows + 1] = row
    -- a cell that tilted off the tube axis (fast flows) has no axial eigenvalue to speak of:
    -- kept in the CSV with its alignment, left out of the plot and the transition
    if row[10] >= minimumAlignment then xs[#xs + 1], ys[#ys + 1], errs[#errs + 1] = row[1], row[3], row[13] end
    hd.write_csv(out .. "/shape.csv", { "mean_velocity_um_s", "bending_rigidity_J", "excess_axial_eigenvalue",
                                        "target_velocity_um_s", "axial_eigenvalue", "rest_axial_eigenvalue",
                                        "eigenvalue_1", "eigenvalue_2", "eigenvalue_3", "axis_alignment",
                                        "mesh_axial_eigenvalue", "wrong_side", "excess_error" }, rows)
  end
  local color = colors[(i - 1) % #colors + 1]
  series[#series + 1] = { name = string.format("k_c = %.2g J", kc), x = xs, y = ys, points = #xs < 2,
                          markers = true, color = color, err = errs }
  -- where the excess first reaches a level, linearly between the sampled velocities (nil: never)
  local function crossing(level)
    for k = 2, #xs do
      if ys[k - 1] < level and ys[k] >= level then
        return xs[k - 1] + (level - ys[k - 1]) * (xs[k] - xs[k - 1]) / (ys[k] - ys[k - 1])
      end
    end
  end
  local at, onset = crossing(transitionExcess), crossing(onsetExcess)
  transitions[#transitions + 1] = { kc, at or -1, onset or -1 }
  if at then marks[#marks + 1] = { x = at, label = string.format("%.0f um/s", at), dashed = true, color = color } end
  print(string.format("k_c %.2g J: excess %.2g um^2 at %s um/s, %.2g um^2 at %s um/s", kc, onsetExcess,
                      onset and string.format("%.0f", onset) or "(not reached)", transitionExcess,
                      at and string.format("%.0f", at) or "(not reached)"))
  hd.write_csv(out .. "/transition.csv", { "bending_rigidity_J", "transition_velocity_um_s", "onset_velocity_um_s" },
               transitions)
end
local model = options.per_edge_angles and " (per-edge bending angles)" or ""
-- a marker on each run, the transition of each k_c as a dashed line in its colour, the level that
-- defines it as a grey one; a vector copy shape.svg beside the PNG
hd.plot{ path = out .. "/shape.png", series = series, title = string.format("Red cell in a %g um tube: biconcave to parachute", diameter) .. model,
         xlabel = "mean velocity (um/s)", ylabel = "excess axial eigenvalue (um^2)", vlines = marks,
         hlines = {{ y = transitionExcess, label = string.format("transition: excess %g um^2", transitionExcess),
                     dashed = true }} }
if not check then
  local ok, err = pcall(hd.movie, { frames = out .. "/movie_frames/frame_%04d.png", output = out .. "/movie.mp4", fps = 8 })
  print(ok and ("written: " .. out .. "/movie.mp4") or ("no movie: " .. tostring(err)))
end
print("written: " .. out .. "/shape.csv, " .. out .. "/shape.png")
local results = {}
for _, t in ipairs(transitions) do
  results[#results + 1] = { bending_rigidity_J = t[1], transition_velocity_um_s = t[2], onset_velocity_um_s = t[3] }
end
run:finish{ model_parameters = modelParameters, results = { transitions = results, solvent_viscosity_model = etaModel, viscosity_source = etaSource,
                        time_unit_s = timeUnit,
                        membrane_viscosity = membraneViscosityForm, membrane_viscosity_integration = exactViscosity and viscosityIntegration
                          or (withViscosity and "force" or "none") } }
