-- The fluids the experiments use, with their measured viscosities, and the cells-in-fluid
-- recipe (inner and outer fluid, no-slip membrane coupling, bounce-back):
--   local fluids = require "hemodpd.fluids"
--   sim:add_interaction("dpd", a, b, fluids.blood_solvent.dpd)
local hd = require "hemodpd"
local fluids = {}

-- A copy of a table (one level), with `changes` applied.
local function with(t, changes)
  local out = {}
  for k, v in pairs(t) do out[k] = v end
  for k, v in pairs(changes or {}) do out[k] = v end
  return out
end

-- Groot & Warren's fluid (J. Chem. Phys. 107, 4423, 1997): rho = 3, a = 25, gamma = 4.5, kBT = 1.
-- Viscosity 0.844 +- 0.007 measured by scripts/experiments/viscosity.lua (reverse Poiseuille,
-- box 10 x 10 x 20, force 0.05, 10 blocks of 2000 steps); the literature value is 0.855 +- 0.003.
fluids.groot_warren = {
  name = "groot_warren",
  dpd = { a = 25, gamma = 4.5, kBT = 1, rc = 1, k = 1 },
  density = 3,
  dt = 0.01,
  viscosity = 0.844,
  viscosity_error = 0.007,
  viscosity_source = "scripts/experiments/viscosity.lua (reverse Poiseuille, box 10 x 10 x 20)",
  reverse_poiseuille = { box = { 10, 10, 12 }, force = 0.05, equilibrate = 8000, sample = 16000 },
}

-- The blood model's solvent (plasma and cytosol; Fedosov, Caswell & Karniadakis): rho = 3, a = 4,
-- gamma = 30, kBT = 0.0945, rc = 1.5, weight exponent k = 0.25, dt = 0.005.
-- Viscosity 64.9 +- 0.3 measured by scripts/experiments/viscosity.lua (reverse Poiseuille, box
-- 10 x 10 x 20, force 0.3, 10 blocks of 2000 steps); kinetic theory's dissipative part alone
-- gives 63.4. The fluid is shear-thinning (overdamped: its structure relaxes over about 100 time
-- units), so that figure holds at its wall shear rate of 0.07: from the flow rate, 68.2 at 0.013,
-- 66.6 at 0.023, 64.2 at 0.07, 63.9 at 0.11, and LAMMPS (pair_style dpd/ext, same geometry and
-- force) gives the same to 0.1%. An experiment should use the value at its own shear rate
-- (fluids.viscosity(fluid, {shear_rate = ...})).
-- `skin` is the neighbour-list skin the cell experiments run it with (hd.Simulation{skin = ...};
-- their step, dt = 0.002): its particles move slowly, so the list built with the default skin
-- (0.35) lasts about 200 steps and holds 1.9 pairs for each within reach; with 0.2 it lasts about
-- 65 steps and holds 1.6. Blood in a 20 um tube then runs 7-9% faster, the plain solvent 5-9%
-- (docs/speed.md). The forces are the same pairs' either way.
fluids.blood_solvent = {
  name = "blood_solvent",
  dpd = { a = 4, gamma = 30, kBT = 0.0945, rc = 1.5, k = 0.25 },
  density = 3,
  dt = 0.005,
  skin = 0.2,
  viscosity = 64.9,
  viscosity_error = 0.3,
  viscosity_source = "scripts/experiments/viscosity.lua (reverse Poiseuille, box 10 x 10 x 20)",
  reverse_poiseuille = { box = { 10, 10, 20 }, force = 0.3, equilibrate = 8000, sample = 16000 },
}

-- The dpd coefficients of `fluid` with some changed: fluids.dpd(fluids.blood_solvent, {kBT = 0.1}).
function fluids.dpd(fluid, changes) return with(fluid.dpd, changes) end

-- The units of the cell experiments: 1 model length = `length_um` um (default 1), the model's
-- kBT at 310 K, and the model time unit that makes a solvent of model viscosity `viscosity` a
-- fluid of `plasma_Pa_s` (default 1.2e-3, plasma): a model viscosity of 1 Pa s with a time unit of
-- 1 s is probe:to_model(1, "Pa s"), with a time unit T that over T. Returns the hd.Units and T (s).
--   local units, timeUnit = fluids.plasma_units{ viscosity = eta, kBT = 0.0945 }
function fluids.plasma_units(t)
  if type(t) ~= "table" then error("plasma_units: expected a table {viscosity, kBT, plasma_Pa_s, length_um}", 2) end
  for k in pairs(t) do
    if k ~= "viscosity" and k ~= "kBT" and k ~= "plasma_Pa_s" and k ~= "length_um" then
      error("plasma_units: unknown key '" .. tostring(k) .. "'", 2)
    end
  end
  for _, k in ipairs{ "viscosity", "kBT" } do
    if type(t[k]) ~= "number" or not (t[k] > 0) then error("plasma_units: " .. k .. " must be a number > 0", 2) end
  end
  local lengthUm, pascalSeconds = t.length_um or 1, t.plasma_Pa_s or 1.2e-3
  local probe = hd.Units{ length_um = lengthUm, model_length = 1, temperature = 310, model_kBT = t.kBT, time = 1 }
  local timeUnit = pascalSeconds * probe:to_model(1, "Pa s") / t.viscosity
  return hd.Units{ length_um = lengthUm, model_length = 1, temperature = 310, model_kBT = t.kBT, time = timeUnit },
         timeUnit
end

-- The viscosity of `fluid` (model units) as measured. Without options: its row in the viscosity
-- experiment's CSV (`file`, default out/viscosity/viscosity.csv, written by
-- scripts/experiments/viscosity.lua), else a short reverse-Poiseuille run here in that
-- experiment's geometry (seed 21). With `shear_rate`: measured here at that wall shear rate (the
-- blood solvent is shear-thinning: 68 at a shear rate of 0.013, 64.9 at 0.07, 64 at 0.11), from
-- the flow rate of each half (no fit region to choose). Returns the viscosity and a sentence
-- saying where it came from, so that an experiment records the value it used.
function fluids.viscosity(fluid, options)
  options = options or {}
  local path = options.file or "out/viscosity/viscosity.csv"
  local file = not options.shear_rate and io.open(path)
  if file then
    for line in file:lines() do
      local name, value = line:match("^([%w_]+),([%d%.eE%+%-]+)")
      if name == fluid.name and tonumber(value) then
        file:close()
        return tonumber(value), "read from " .. path
      end
    end
    file:close()
  end
  local flow = require "hemodpd.flow"
  local rp = fluid.reverse_poiseuille
  local force = rp.force
  if options.shear_rate then
    -- the force whose wall shear rate rho f L / (4 eta) is the one asked for
    force = 4 * fluid.viscosity * options.shear_rate / (fluid.density * rp.box[3])
  end
  local sim = hd.Simulation{ box = rp.box, dt = fluid.dt, seed = 21 }
  sim:add_species{ name = "fluid" }
  sim:add_interaction("dpd", "fluid", "fluid", fluid.dpd)
  sim:fill{ species = "fluid", density = fluid.density, kBT = fluid.dpd.kBT }
  hd.ReversePoiseuille{ sim = sim, species = "fluid", force = force }
  sim:run(rp.equilibrate)
  local profile = hd.Profile{ sim = sim, species = "fluid", axis = "z", bins = 40, every = 5 }
  sim:run(rp.sample)
  if options.shear_rate then
    local eta = flow.reverse_poiseuille_flow_viscosity(profile:result(), "velocity_x", force, 1, rp.box[3])
    return eta, string.format("measured by reverse Poiseuille at a wall shear rate of %.3g (box %g x %g x %g, " ..
                              "force %.3g, from the flow rate of each half)", options.shear_rate, rp.box[1],
                              rp.box[2], rp.box[3], force)
  end
  local eta = flow.reverse_poiseuille_viscosity(profile:result(), "velocity_x", force, 1, rp.box[3],
                                                fluid.dpd.rc)
  return eta, string.format("measured by reverse Poiseuille (box %g x %g x %g, force %g; no %s row in %s)",
                            rp.box[1], rp.box[2], rp.box[3], force, fluid.name, path)
end

-- Every pair of the listed species interacts as `fluid` (a table of dpd coefficients or a fluid).
function fluids.interact(sim, species, fluid)
  local dpd = fluid.dpd or fluid
  for _, a in ipairs(species) do
    for _, b in ipairs(species) do sim:add_interaction("dpd", a, b, dpd) end
  end
end

-- Cells in fluid (section 2.2): fills the box with the outer fluid (fill = false: it is filled
-- already), moves the particles inside the cells to the inner species, couples both to the
-- membrane's vertices with the no-slip gamma (gamma = a number to give your own), and keeps them
-- apart by bounce-back.
--   fluids.cells_in_fluid{ sim = sim, cells = cells, outer = plasma, inner = cytosol,
--                          membrane = membrane, fluid = fluids.blood_solvent, kBT = 0.0945,
--                          across = "membrane", coupling_rc = 0.75, coupling_dissipation = "verlet" }
-- `coupling_rc` is the cutoff of the fluid-membrane coupling (default the fluid's own rc); the
-- no-slip gamma follows it (gamma ~ rc^-4). The coupling spreads the membrane's drag over a layer
-- of that reach, so a cell's hydrodynamic surface lies about 0.39 coupling_rc outside its
-- membrane (the drag's centroid, for k = 0.25); a shorter reach puts it nearer the membrane, at a
-- larger gamma, and the explicit step limits it (with the blood solvent at dt 0.002: 1.0 is
-- stable, 0.75 broke a spring in 2 of 3 tube runs, 0.5 within a few hundred steps).
-- `coupling_dissipation` says how the coupling's dissipative and random forces are integrated:
--   "verlet" (the default, the chapter's form): as forces of the velocity-Verlet step;
--   "shardlow": pair by pair after the forces, each pair relaxed exactly (the Shardlow sweep of
--     core/forces/pair/shardlow_sweep.hpp: the same model, stable at any gamma), so that a short
--     reach, 0.5 or less, runs at the usual dt.
-- `across` says how the outer and inner fluids meet through a membrane:
--   "membrane" (the default, the chapter's form): they exchange momentum only through the
--     membrane. Their pair keeps the fluid's conservative force (so the density stays even at the
--     membrane) but has no dissipative or random force: the no-slip gamma is derived for the
--     membrane alone to carry the fluid's shear stress, and a friction between the two fluids
--     across it would carry that stress a second time, dragging the fluid within the cutoff with
--     the cell (a cell's hydrodynamic surface then lies outside its membrane).
--     `walls = { wall, ... }` treats each wall's particles so too: a wall copies the outer
--     fluid's pairs when it is added, that with the inner fluid included, so without this the
--     inner fluid of a cell near the wall would feel the wall's friction through the membrane.
--   "fluid": the outer-inner pair is left as fluids.interact set it (the full fluid DPD across the
--     membrane; the behaviour before this option), and the walls' pairs are not touched.
-- returns { gamma = the fluid-membrane gamma, coupling_rc = its cutoff, inside = particles moved,
-- bounce = the handle }.
-- What the experiments with cells in fluid share (experiment.start's words and parameters): the
-- word that gives back the full fluid DPD across the membranes, and the coupling's reach in um.
fluids.across_word = "plasma and cytosol interact by the full DPD across the membranes (fluids.cells_in_fluid across = \"fluid\"; the default lets them meet only through the membrane)"
fluids.coupling_rc_parameter = { "coupling_rc_um", 1.0, "um", "reach of the fluid-membrane coupling (the no-slip gamma follows it): a cell's hydrodynamic surface lies about 0.39 of it outside its membrane (0: the solvent's cutoff, 1.5; 0.75 is unstable at dt 0.002 unless the word shardlow_coupling is given)", min = 0 }
fluids.shardlow_word = "the fluid-membrane coupling's dissipation integrated pair by pair, exactly (fluids.cells_in_fluid coupling_dissipation = \"shardlow\"): stable at a short coupling_rc_um"

function fluids.cells_in_fluid(t)
  local known = { sim = 1, cells = 1, outer = 1, inner = 1, membrane = 1, fluid = 1, kBT = 1,
                  density = 1, gamma = 1, fill = 1, viscosity = 1, across = 1, coupling_rc = 1, walls = 1,
                  coupling_dissipation = 1 }
  for k in pairs(t) do
    if not known[k] then error("cells_in_fluid: unknown key '" .. tostring(k) .. "'", 2) end
  end
  for _, k in ipairs{ "sim", "cells", "outer", "inner", "membrane" } do
    if t[k] == nil then error("cells_in_fluid: missing required key '" .. k .. "'", 2) end
  end
  local fluid = t.fluid or fluids.blood_solvent
  local dpd = fluid.dpd
  -- every choice is checked before the simulation is touched
  local rc = t.coupling_rc or dpd.rc
  if type(rc) ~= "number" or not (rc > 0) then
    error("cells_in_fluid: coupling_rc must be a positive number, got " .. tostring(t.coupling_rc), 2)
  end
  local across = t.across or "membrane"
  if across ~= "membrane" and across ~= "fluid" then
    error("cells_in_fluid: across must be \"membrane\" or \"fluid\", got " .. tostring(across), 2)
  end
  local dissipation = t.coupling_dissipation or "verlet"
  if dissipation ~= "verlet" and dissipation ~= "shardlow" then
    error("cells_in_fluid: coupling_dissipation must be \"verlet\" or \"shardlow\", got " .. tostring(dissipation), 2)
  end
  local wallSpecies = {}
  for i, wall in ipairs(t.walls or {}) do
    local ok, species = pcall(function() return wall:species() end)
    if type(wall) ~= "userdata" or not ok or type(species) ~= "string" then
      error("cells_in_fluid: walls[" .. i .. "] is not a wall (sim:add_wall)", 2)
    end
    wallSpecies[#wallSpecies + 1] = species
  end
  local kBT = t.kBT or dpd.kBT
  local density = t.density or fluid.density
  local sim, cells = t.sim, t.cells
  if t.fill ~= false then sim:fill{ species = t.outer, density = density, kBT = kBT } end
  local inside = cells:split_inside{ from = t.outer, to = t.inner }
  local gamma = t.gamma
  if gamma == nil or gamma == "no_slip" then
    gamma = hd.no_slip_gamma{ viscosity = t.viscosity or fluid.viscosity, density = density, cells = cells,
                              rc = rc, k = dpd.k }
  end
  for _, f in ipairs{ t.outer, t.inner } do
    sim:add_interaction("dpd", f, t.membrane, { a = 0, gamma = gamma, kBT = kBT, rc = rc, k = dpd.k,
                                                dissipation = dissipation })
  end
  if across == "membrane" then
    local conservative = { a = dpd.a, gamma = 0, kBT = kBT, rc = dpd.rc, k = dpd.k }
    sim:add_interaction("dpd", t.outer, t.inner, conservative)
    for _, species in ipairs(wallSpecies) do sim:add_interaction("dpd", species, t.inner, conservative) end
  end
  local bounce = cells:bounce_back{ species = { t.outer, t.inner } }
  return { gamma = gamma, coupling_rc = rc, inside = inside, bounce = bounce }
end

return fluids
