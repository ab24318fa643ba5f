-- Red cells in a flowing fluid, with bounce-back on their membranes, cut over the ranks of
-- mpirun, against the same system run whole on every rank (decompose = "none"), in one script.
-- Fails by raising an error (which ends every rank). Each cell is kept whole on the rank that
-- owns its centre; its vertices in other boxes are sent there as ghosts and pair with the fluid
-- there, and the whole cell goes to every rank near it, whose fluid bounces off its triangles
-- (domain.hpp).
--
--   hemodpd tests/mpi/test_decomposed_cells.lua [AXIS [CHECKPOINT]]   (slabs along x by default)
--
-- - three cells placed across the cuts (a slab is thinner than a cell), one of them with its
--   centre just short of a cut: the inner fluid split off on every rank's own particles (the
--   same count as whole);
-- - 300 steps with the membrane forces of eq. (2)-(6), the membrane viscosity with its noise of
--   eq. (3)-(4), the contact force between membranes and bounce-back: positions within 1e-7 of
--   the whole run, every cell's centre, area, volume and gyration eigenvalues too, the same
--   bounce count, no membrane crossing another;
-- - 1500 steps more (that cell's centre crosses the cut; its vertices go to the new rank, and
--   a cell kept on two ranks, or split, would count its membrane forces twice or miss them):
--   every id once, no fluid particle on the wrong side of a membrane, the cells' centres,
--   areas, volumes and shapes within 1e-5 of the whole run's. (Bounce-back departs from the
--   one-rank run by more than round-off now and then: a bounce decided by a hair goes the other
--   way after round-off differences, and two particles on different ranks that bounce off
--   triangles sharing a vertex in one step each use the vertex's velocity without the other's
--   impulse, which one rank applies in particle order. 1.8e-9 and 7e-7 measured on 2 and 3
--   ranks.)
-- - a checkpoint of these ranks restores whole (the same state to the last bit) and on the same
--   ranks (the continuation bitwise the same);
-- - the writers (hd.Trajectory, hd.VtuWriter, hd.Scene) gather on rank 0, which writes what one
--   rank would: the trajectories of the cells and of the cytosol read back equal the whole run's.
--   It is kept as decomposed_cells_<ranks>.h5; with CHECKPOINT (a file of another rank count),
--   only that file is restored, on these ranks (one included) and whole, and the two continue
--   within round-off of each other.
local hd = require "hemodpd"
local here = debug.getinfo(1, "S").source:match("^@(.*)/[^/]+$") or "."
local compare = dofile(here .. "/compare.lua")
local largestDifference, runBoth = compare.largestDifference, compare.runBoth
local fluids = require "hemodpd.fluids"
local ranks = hd.mpi.size()
local axis = arg and arg[1] or "x"
local restoreFrom = arg and arg[2]
assert(ranks > 1 or restoreFrom, "run under mpirun -np 2 or more (or give a checkpoint to restore)")

local units = hd.Units{ length_um = 1, model_length = 1, temperature = 310, model_kBT = 0.0945, time = 1e-2 }
local mesh = hd.mesh.biconcave{ vertices = 200, relax = 50 }
local params = hd.rbc_parameters{ units = units, mesh = mesh }
local kBT = 0.0945

local function make(decompose)
  local sim = hd.Simulation{ box = { 18, 12, 12 }, dt = 0.002, seed = 5, threads = 1, decompose = decompose }
  local plasma = sim:add_species{ name = "plasma" }
  local cytosol = sim:add_species{ name = "cytosol" }
  local membrane = sim:add_species{ name = "membrane" }
  -- three discs 7.8 across, stacked along z, across the cuts at x = 9 (2 ranks) or 6 and 12
  -- (3 ranks) and across the periodic ends
  local cells = sim:add_cells{ name = "rbc", mesh = mesh, species = membrane, parameters = params,
                               centers = { { 8.97, 6, 2.5 }, { 5.97, 5.5, 6.5 }, { 15.2, 6.5, 10.5 } },
                               rotations = { { 0, 1, 0, 0.1 }, { 1, 0, 0, -0.1 }, { 1, 1, 0, 0.08 } } }
  sim:fill{ species = plasma, density = 3, kBT = kBT }
  local moved = cells:split_inside{ from = plasma, to = cytosol }
  fluids.interact(sim, { plasma, cytosol }, fluids.blood_solvent)
  for _, a in ipairs{ plasma, cytosol } do
    sim:add_interaction("dpd", a, membrane, { a = 0, gamma = 20, kBT = kBT, rc = 1.5, k = 0.25 })
  end
  -- the contact force of dense suspensions (a pair force that knows each vertex's cell and the
  -- cell's mesh edges), between cells and within a cell beyond its edges
  sim:add_interaction("contact", membrane, membrane, { epsilon = kBT, sigma = 0.3, same_cell_beyond_edges = true })
  sim:set_body_force(plasma, { 0.02, 0, 0 })
  local bounce = cells:bounce_back{ species = { plasma, cytosol } }
  return sim, cells, moved, bounce
end


-- every cell's centre, area, volume and gyration eigenvalues against the whole run's
local function sameCells(a, b, tolerance, what)
  for c = 1, a:count() do
    local ca, cb = { a:center(c) }, { b:center(c) }
    for k = 1, 3 do
      assert(math.abs(ca[k] - cb[k]) <= tolerance, string.format("%s: cell %d centre %d %.12g against %.12g",
                                                                 what, c, k, ca[k], cb[k]))
    end
    local ga, gb = { a:gyration(c) }, { b:gyration(c) }
    for k = 1, 3 do assert(math.abs(ga[k] - gb[k]) <= tolerance, what .. ": gyration of cell " .. c) end
    assert(math.abs(a:area(c) - b:area(c)) <= tolerance, what .. ": area of cell " .. c)
    assert(math.abs(a:volume(c) - b:volume(c)) <= tolerance, what .. ": volume of cell " .. c)
  end
end

if restoreFrom then
  -- a checkpoint of another rank count: restored here and whole, the two continue together
  local here, ch = make(axis)
  local whole, cw = make("none")
  here:restore(restoreFrom)
  whole:restore(restoreFrom)
  assert(largestDifference(here:positions(), whole:positions()) == 0, "restored elsewhere")
  sameCells(ch, cw, 0, "restored")
  local d = runBoth(here, whole, 300)
  assert(d < 1e-7, "the continuations differ by " .. d)
  sameCells(ch, cw, 1e-7, "continued")
  print(string.format("%s restored on %d ranks (slabs along %s): %d particles, continued within %.2g",
                      restoreFrom, ranks, axis, here:count(), d))
  return
end

local whole, cw, movedWhole, bw = make("none")
local cut, cc, movedCut, bc = make(axis)
assert(movedCut == movedWhole and movedCut > 300,
       string.format("split_inside moved %d over the ranks, %d whole", movedCut, movedWhole))
assert(cut:count() == whole:count() and cut:count("cytosol") == whole:count("cytosol"), "counts")
sameCells(cc, cw, 1e-12, "as placed")

local worst = runBoth(whole, cut, 300)
assert(worst < 1e-7, "positions after 300 steps differ from the whole run's by " .. worst)
sameCells(cc, cw, 1e-7, "300 steps")
assert(bc:bounces() == bw:bounces() and bw:bounces() > 100,
       string.format("%d bounces off the membranes over the ranks, %d whole", bc:bounces(), bw:bounces()))
assert(cc:crossings() == cw:crossings() and cw:crossings() == 0,
       string.format("%d vertices inside other cells over the ranks, %d whole", cc:crossings(), cw:crossings()))
-- the cell whose centre starts just short of a cut (cell 1 at x = 8.97 for 2 ranks, cell 2 at
-- 5.97 for 3) is carried across it by the flow
local crossing = (axis == "x" and ranks == 3) and 2 or 1
local cutAt = (axis == "x" and ranks == 3) and 6 or 9
local moving = { cc:center(crossing) }
print(string.format("%d ranks, slabs along %s: 3 cells of %d vertices, %d particles; 300 steps within %.2g of the whole run",
                    ranks, axis, cc:vertex_count(), cut:count(), worst))

whole:run(1500)
cut:run(1500)
local ids = cut:ids()
assert(#ids == whole:count(), "ids over the ranks")
for i = 1, #ids do assert(ids[i] == i - 1, "id " .. (i - 1) .. " missing or duplicated") end
sameCells(cc, cw, 1e-5, "1800 steps")
local wrongCut = cc:wrong_side{ outer = "plasma", inner = "cytosol" }
local wrongWhole = cw:wrong_side{ outer = "plasma", inner = "cytosol" }
assert(wrongCut == 0 and wrongWhole == 0,
       string.format("%d fluid particles on the wrong side of a membrane over the ranks, %d whole", wrongCut, wrongWhole))
print(string.format("1800 steps: %d bounces over the ranks, %d whole; none on the wrong side", bc:bounces(), bw:bounces()))
local now = { cc:center(crossing) }
assert(now[1] - moving[1] > 0.05, "the flow carries the cells along x: " .. (now[1] - moving[1]))
if axis == "x" and ranks <= 3 then
  assert(moving[1] < cutAt and now[1] > cutAt,
         string.format("cell %d from x = %.3f to %.3f, not across the cut at %g", crossing, moving[1], now[1], cutAt))
end
local d = cut:domain()
assert(d.owned > 0 and d.ghosts > 0, "this rank owns " .. d.owned .. " and holds " .. d.ghosts .. " ghosts")
print(string.format("1800 steps: ids whole, cells within %.2g of the whole run's positions; cell %d from x = %.3f to %.3f",
                    largestDifference(whole:positions("membrane"), cut:positions("membrane")),
                    crossing, moving[1], now[1]))

-- a checkpoint: whole and on these ranks again
local file = "decomposed_cells_" .. ranks .. ".h5"
cut:checkpoint(file)
local restoredWhole, cr = make("none")
restoredWhole:restore(file)
local again, ca = make(axis)
again:restore(file)
assert(largestDifference(restoredWhole:positions(), cut:positions()) == 0, "restored whole: other positions")
assert(largestDifference(again:positions(), cut:positions()) == 0, "restored here: other positions")
sameCells(cr, cc, 0, "restored whole")
cut:run(200)
again:run(200)
restoredWhole:run(200)
local same = largestDifference(again:positions(), cut:positions())
assert(same == 0, "the restored run on these ranks differs by " .. same)
local close = largestDifference(restoredWhole:positions(), cut:positions())
assert(close < 1e-7, "the restored run on one rank differs by " .. close)
print(string.format("%d ranks: checkpoint with cells restored here (bitwise) and whole (within %.2g)",
                    ranks, close))

-- the writers gather on rank 0, which writes the files one rank would: a trajectory of the
-- cells and one of the cytosol read back against the whole run's (written by each rank to a
-- file of its own), VTU series of the cells and of the plasma, a picture
local rank = hd.mpi.rank()
local function trajectories(sim, cells, tag)
  return hd.Trajectory{ sim = sim, cells = cells, path = "cells_traj_" .. tag .. ".h5", fields = { "velocity" } },
         hd.Trajectory{ sim = sim, species = { "cytosol" }, path = "cytosol_traj_" .. tag .. ".h5", fields = { "id" } }
end
local tc1, tc2 = trajectories(cut, cc, ranks .. "_ranks")
local tw1, tw2 = trajectories(restoredWhole, cr, "whole_" .. ranks .. "_" .. rank)
for _, t in ipairs{ tc1, tc2, tw1, tw2 } do t:write() end
local vtuCells = hd.VtuWriter{ sim = cut, cells = cc, folder = "vtu_cells_" .. ranks, name = "cells" }
local vtuPlasma = hd.VtuWriter{ sim = cut, species = { "plasma" }, folder = "vtu_cells_" .. ranks, name = "plasma" }
vtuCells:write()
vtuPlasma:write()
local picture = "cells_" .. ranks .. ".png"
hd.Scene{ sim = cut, cells = cc, view = "z", width = 320, height = 240 }:frame(picture)
local function framesAgree(a, b, what)
  local fa, fb = hd.read_trajectory(a:path()):frame(1), hd.read_trajectory(b:path()):frame(1)
  assert(fa.count == fb.count and fa.count > 0, what .. ": " .. fa.count .. " rows over the ranks, " .. fb.count .. " whole")
  local d = largestDifference(fa.position, fb.position)
  assert(d < 1e-7, what .. ": positions differ by " .. d)
  return fa.count, d
end
local rowsCells, dCells = framesAgree(tc1, tw1, "the cells' trajectory")
local rowsFluid, dFluid = framesAgree(tc2, tw2, "the cytosol's trajectory")
local function exists(path)
  local f = io.open(path, "rb")
  if not f then return false end
  local size = f:seek("end")
  f:close()
  return size > 0
end
for _, path in ipairs{ vtuCells:pvd(), vtuPlasma:pvd(), "vtu_cells_" .. ranks .. "/cells_000000.vtu",
                       "vtu_cells_" .. ranks .. "/plasma_000000.vtu", picture } do
  assert(exists(path), path .. " was not written")
end
assert(vtuCells:frames() == 1 and tc1:frames() == 1, "frames counted on every rank")
print(string.format("writers on rank 0: trajectories of %d vertices and %d cytosol particles (within %.2g and %.2g of the whole run's), VTU and a picture",
                    rowsCells, rowsFluid, dCells, dFluid))

