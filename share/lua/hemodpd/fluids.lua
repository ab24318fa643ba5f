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
}

-- The blood model's solvent (plasma and cytosol; Fedosov, Caswell & Karniadakis): rho = 3, a = 4,
-- gamma = 30, kBT = 0.0945, rc = 1.5, weight exponent k = 0.25, dt = 0.005.
-- Viscosity 64.9 +- 0.3 measured by scripts/experiments/viscosity.lua (reverse Poiseuille, box
-- 10 x 10 x 20, force 0.3, 10 blocks of 2000 steps); kinetic theory's dissipative part alone
-- gives 63.4.
fluids.blood_solvent = {
  name = "blood_solvent",
  dpd = { a = 4, gamma = 30, kBT = 0.0945, rc = 1.5, k = 0.25 },
  density = 3,
  dt = 0.005,
  viscosity = 64.9,
  viscosity_error = 0.3,
  viscosity_source = "scripts/experiments/viscosity.lua (reverse Poiseuille, box 10 x 10 x 20)",
}

-- The dpd coefficients of `fluid` with some changed: fluids.dpd(fluids.blood_solvent, {kBT = 0.1}).
function fluids.dpd(fluid, changes) return with(fluid.dpd, changes) end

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
-- apart by bounce-back. The fluid-fluid interactions are not touched (fluids.interact).
--   fluids.cells_in_fluid{ sim = sim, cells = cells, outer = plasma, inner = cytosol,
--                          membrane = membrane, fluid = fluids.blood_solvent, kBT = 0.0945 }
-- returns { gamma = the fluid-membrane gamma, inside = particles moved, bounce = the handle }.
function fluids.cells_in_fluid(t)
  local known = { sim = 1, cells = 1, outer = 1, inner = 1, membrane = 1, fluid = 1, kBT = 1,
                  density = 1, gamma = 1, fill = 1, viscosity = 1 }
  for k in pairs(t) do
    if not known[k] then error("cells_in_fluid: unknown key '" .. tostring(k) .. "'", 2) end
  end
  for _, k in ipairs{ "sim", "cells", "outer", "inner", "membrane" } do
    if t[k] == nil then error("cells_in_fluid: missing required key '" .. k .. "'", 2) end
  end
  local fluid = t.fluid or fluids.blood_solvent
  local dpd = fluid.dpd
  local kBT = t.kBT or dpd.kBT
  local density = t.density or fluid.density
  local sim, cells = t.sim, t.cells
  if t.fill ~= false then sim:fill{ species = t.outer, density = density, kBT = kBT } end
  local inside = cells:split_inside{ from = t.outer, to = t.inner }
  local gamma = t.gamma
  if gamma == nil or gamma == "no_slip" then
    gamma = hd.no_slip_gamma{ viscosity = t.viscosity or fluid.viscosity, density = density, cells = cells,
                              rc = dpd.rc, k = dpd.k }
  end
  for _, f in ipairs{ t.outer, t.inner } do
    sim:add_interaction("dpd", f, t.membrane, { a = 0, gamma = gamma, kBT = kBT, rc = dpd.rc, k = dpd.k })
  end
  local bounce = cells:bounce_back{ species = { t.outer, t.inner } }
  return { gamma = gamma, inside = inside, bounce = bounce }
end

return fluids
