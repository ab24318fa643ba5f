-- A rigid bead glued to a cell in a fluid, twisted by an oscillating torque (the twisting-torque
-- cytometry of section 2.4), cut over the ranks of mpirun, against the same system run whole on
-- every rank (decompose = "none"), in one script. Fails by raising an error (which ends every
-- rank). The body's state is the same on every rank: each rank moves its own members, and the
-- members' forces and torques are summed over the ranks (core/bodies/rigid_body.hpp).
--
--   mpirun -np 2 hemodpd tests/mpi/test_decomposed_body.lua
--
-- - the cell and the bead placed across the cut: the body's mass, centre and frame as the whole run's;
-- - 400 steps: positions within 1e-7 of the whole run, the bead's centre, velocity, angular
--   velocity and orientation within 1e-8, and the force and torque on it within 1e-6;
-- - a checkpoint of these ranks restores whole and on the same ranks (the body's state to the
--   last bit, the continuation on the same ranks bitwise).
local hd = require "hemodpd"
local here = debug.getinfo(1, "S").source:match("^@(.*)/[^/]+$") or "."
local compare = dofile(here .. "/compare.lua")
local largestDifference, runBoth = compare.largestDifference, compare.runBoth
local ranks = hd.mpi.size()
assert(ranks > 1, "run under mpirun -np 2 or more")

local units = hd.Units{ length_um = 1, model_length = 1, temperature = 310, model_kBT = 0.0945, time = 1e-2 }
local mesh = hd.mesh.sphere{ vertices = 162, radius = 3 }
local params = hd.rbc_parameters{ units = units, mesh = mesh }

local function make(decompose)
  local sim = hd.Simulation{ box = { 16, 14, 14 }, dt = 0.002, seed = 9, threads = 1, decompose = decompose }
  local fluid = sim:add_species{ name = "fluid" }
  local membrane = sim:add_species{ name = "membrane" }
  local beadSpecies = sim:add_species{ name = "bead" }
  -- the cell across the cut at x = 8 (2 ranks), the bead on its top, across it too
  local cells = sim:add_cells{ name = "cell", mesh = mesh, species = membrane, centers = { { 7.8, 7, 6 } },
                               parameters = params, forces = "springs,bending,area_volume" }
  local top = cells:select{ cell = 1, fraction = 0.04, axis = "z", side = "max" }
  local beadPoints = {}
  for _, p in ipairs(hd.mesh.sphere{ vertices = 42, radius = 1 }:vertices()) do
    beadPoints[#beadPoints + 1] = { p[1] + 7.8, p[2] + 7, p[3] + 10 }
  end
  sim:add_particles(beadSpecies, beadPoints)
  local bead = sim:add_rigid_body{ species = beadSpecies, name = "bead", attach = { cells = cells, vertices = top },
                                   oscillating_torque = { amplitude = { 0, 0.5, 0 }, omega = 2 } }
  sim:fill{ species = fluid, density = 3, kBT = 0.0945 }
  sim:add_interaction("dpd", fluid, fluid, { a = 4, gamma = 20, kBT = 0.0945, rc = 1.5, k = 0.25 })
  for _, other in ipairs{ membrane, beadSpecies } do
    sim:add_interaction("dpd", fluid, other, { a = 4, gamma = 20, kBT = 0.0945, rc = 1.5, k = 0.25 })
  end
  return sim, bead
end


local function sameBody(a, b, tolerance, what)
  for _, q in ipairs{ "center", "velocity", "angular_velocity", "orientation" } do
    local va, vb = { a[q](a) }, { b[q](b) }
    for k = 1, #vb do
      assert(math.abs(va[k] - vb[k]) <= tolerance,
             string.format("%s: the body's %s %d: %.15g over the ranks, %.15g whole", what, q, k, va[k], vb[k]))
    end
  end
end

local whole, bw = make("none")
local cut, bc = make(nil)
assert(math.abs(bc:mass() - bw:mass()) < 1e-12 and #bc:particles() == #bw:particles(), "the body's members")
sameBody(bc, bw, 1e-12, "as made")
local worst = runBoth(whole, cut, 400)
assert(worst < 1e-7, "positions after 400 steps differ by " .. worst)
sameBody(bc, bw, 1e-8, "400 steps")
local fw, fc = { bw:force() }, { bc:force() }
local tw, tc = { bw:torque() }, { bc:torque() }
for k = 1, 3 do
  assert(math.abs(fw[k] - fc[k]) < 1e-6 and math.abs(tw[k] - tc[k]) < 1e-6, "the force and torque on the body")
end
local w = { bc:angular_velocity() }
assert(math.abs(w[2]) > 1e-4, "the torque turns the bead: angular velocity " .. w[2])
print(string.format("%d ranks: a bead of %d members turned by the torque (w_y %.4g), 400 steps within %.2g of the whole run",
                    ranks, #bc:particles(), w[2], worst))

local file = "decomposed_body_" .. ranks .. ".h5"
cut:checkpoint(file)
local restoredWhole, br = make("none")
restoredWhole:restore(file)
local again, ba = make(nil)
again:restore(file)
sameBody(br, bc, 0, "restored whole")
sameBody(ba, bc, 0, "restored here")
assert(largestDifference(again:positions(), cut:positions()) == 0, "restored here: other positions")
cut:run(200)
again:run(200)
restoredWhole:run(200)
assert(largestDifference(again:positions(), cut:positions()) == 0, "the restored run on these ranks differs")
sameBody(ba, bc, 0, "continued here")
local close = largestDifference(restoredWhole:positions(), cut:positions())
assert(close < 1e-7, "the restored run on one rank differs by " .. close)
print(string.format("%d ranks: checkpoint with a rigid body restored here (bitwise) and whole (within %.2g)", ranks, close))
