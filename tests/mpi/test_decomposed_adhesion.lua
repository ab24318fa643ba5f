-- A white cell bonding to the lower plate of a channel (the receptor-ligand kinetics of eq. (12)-(13)
-- of the seed) in a flow, cut over the ranks of mpirun, against the same system run whole on
-- every rank (decompose = "none"), in one script. Fails by raising an error (which ends every
-- rank). Every rank keeps the same bonds: the receptors' positions are gathered from the rank
-- of their cell, the kinetics run alike on every rank (their random numbers are a function of
-- the seed, the step, the receptor and the ligand), and each rank applies the bond forces on its
-- own receptors (core/adhesion/bond_kinetics.hpp).
--
--   mpirun -np 2 hemodpd tests/mpi/test_decomposed_adhesion.lua
--
-- - the cell straddles the cut; 300 steps: positions within 1e-7 of the whole run, the same bond
--   count, formed and ruptured counts, the same bonds, the ligands' force and the bonds' energy
--   within 1e-9 relative, and the wall's force with the ligands' share in it;
-- - switching the rates during the run (adhesion:set) acts on every rank alike;
-- - a checkpoint of these ranks restores whole and on the same ranks with its bonds (bitwise on
--   the same ranks).
local hd = require "hemodpd"
local here = debug.getinfo(1, "S").source:match("^@(.*)/[^/]+$") or "."
local compare = dofile(here .. "/compare.lua")
local largestDifference, runBoth = compare.largestDifference, compare.runBoth
local ranks = hd.mpi.size()
assert(ranks > 1, "run under mpirun -np 2 or more")

local function make(decompose)
  local sim = hd.Simulation{ box = { 12, 12, 10 }, dt = 0.005, seed = 3, threads = 1, decompose = decompose or "x" }
  local f = sim:add_species{ name = "fluid" }
  local m = sim:add_species{ name = "membrane" }
  sim:add_interaction("dpd", f, f, { a = 25, gamma = 4.5, kBT = 1, rc = 1 })
  local wall = sim:add_wall{ shape = hd.walls.channel{ axis = "z", lower = 1.5, upper = 8.5 }, fluid = f, density = 3,
                             equilibrate = 50 }
  sim:fill{ species = f, density = 3, kBT = 1 }
  local units = hd.Units{ length_um = 1, model_length = 1, temperature = 310, model_kBT = 1, time = 1e-3 }
  local mesh = hd.mesh.icosphere{ subdivisions = 2, radius = 2 }
  -- on the cut at x = 6 (2 ranks) and near the one at 4 (3 ranks)
  local cells = sim:add_cells{ name = "wbc", mesh = mesh, species = m, centers = { { 5.9, 6, 3.9 } },
                               parameters = hd.rbc_parameters{ units = units, mesh = mesh, shear_modulus = 2e-7,
                                                               bending_rigidity = 1e-19 },
                               forces = "springs,bending,area_volume" }
  sim:add_interaction("dpd", f, m, { a = 0, gamma = 4.5, kBT = 1, rc = 1 })
  sim:set_body_force(f, { 0.05, 0, 0 })
  local adhesion = sim:add_adhesion{ cells = cells, receptors = { count = 60, patches = 12 },
                                     ligands = { wall = wall, spacing = 0.5, region = { upper = { 12, 12, 4 } } },
                                     k_on = 50, k_off = 2, k_s = 2, l0 = 0.3, d_on = 0.8, d_off = 1.2, kBT = 1 }
  return sim, adhesion, wall
end


local function sameBonds(a, b, tolerance, what)
  assert(a:bond_count() == b:bond_count() and a:formed() == b:formed() and a:ruptured() == b:ruptured(),
         string.format("%s: %d bonds (%d formed, %d ruptured) over the ranks, %d (%d, %d) whole", what,
                       a:bond_count(), a:formed(), a:ruptured(), b:bond_count(), b:formed(), b:ruptured()))
  local la, lb = a:bonds(), b:bonds()
  for n = 1, #lb do
    assert(la[n][1] == lb[n][1] and la[n][2] == lb[n][2] and math.abs(la[n][3] - lb[n][3]) <= tolerance,
           what .. ": bond " .. n .. " differs")
  end
  local fa, fb = { a:ligand_force() }, { b:ligand_force() }
  for k = 1, 3 do
    assert(math.abs(fa[k] - fb[k]) <= tolerance * (1 + math.abs(fb[k])), what .. ": the ligands' force " .. k)
  end
  assert(math.abs(a:energy() - b:energy()) <= tolerance * (1 + b:energy()), what .. ": the bonds' energy")
end

local whole, aw, ww = make("none")
local cut, ac, wc = make()
local worst = runBoth(whole, cut, 300)
assert(worst < 1e-7, "positions after 300 steps differ by " .. worst)
sameBonds(ac, aw, 1e-9, "300 steps")
assert(aw:bond_count() > 0, "no bond formed")
local fw, fc = { ww:force() }, { wc:force() }
for k = 1, 3 do
  assert(math.abs(fw[k] - fc[k]) < 1e-9 * (1 + math.abs(fw[k])), "the wall's force " .. k)
end
print(string.format("%d ranks: 300 steps within %.2g of the whole run, %d bonds (%d formed, %d ruptured) as whole",
                    ranks, worst, ac:bond_count(), ac:formed(), ac:ruptured()))

-- the rates switched during the run: off, then on again
for _, a in ipairs{ aw, ac } do a:set{ k_on = 0 } end
whole:run(100)
cut:run(100)
sameBonds(ac, aw, 1e-9, "k_on = 0")
for _, a in ipairs{ aw, ac } do a:set{ k_on = 50 } end
whole:run(100)
cut:run(100)
sameBonds(ac, aw, 1e-8, "k_on = 50 again")

local file = "decomposed_adhesion_" .. ranks .. ".h5"
cut:checkpoint(file)
local restoredWhole, ar = make("none")
restoredWhole:restore(file)
local again, aa = make()
again:restore(file)
sameBonds(ar, ac, 0, "restored whole")
sameBonds(aa, ac, 0, "restored here")
cut:run(200)
again:run(200)
restoredWhole:run(200)
assert(largestDifference(again:positions(), cut:positions()) == 0, "the restored run on these ranks differs")
sameBonds(aa, ac, 0, "continued here")
local close = largestDifference(restoredWhole:positions(), cut:positions())
assert(close < 1e-7, "the restored run on one rank differs by " .. close)
print(string.format("%d ranks: checkpoint with %d bonds restored here (bitwise) and whole (within %.2g)",
                    ranks, ac:bond_count(), close))
