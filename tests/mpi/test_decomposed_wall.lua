-- Plane Poiseuille flow between two frozen-particle walls with image velocities (section 2.2 of
-- the seed), cut over the ranks of mpirun, against the same flow run whole on every rank
-- (decompose = "none"), in one script. Fails by raising an error (which ends every rank).
--
--   hemodpd tests/mpi/test_decomposed_wall.lua AXIS [CHECKPOINT]
--
-- AXIS is the axis of the slabs: "x" (along the flow, so every rank holds a piece of both walls
-- and the fluid meets wall particles owned by the next rank) or "z" (across the channel, so the
-- walls lie on different ranks and the flow crosses the cut).
--
-- - 300 steps: the decomposed trajectory is the serial one to round-off growth, and so are the
--   walls' force sums, their bounce counts and their image-velocity means (the fluid near the
--   surface is sampled on its own rank and the sums added over the ranks);
-- - 2000 steps more with many migrations: every id once over the ranks, no fluid particle inside
--   a wall, and the fluid's momentum balance: its change is the body force's impulse less the
--   walls' measured force (within one step's force, the velocity-Verlet boundary term);
-- - a checkpoint of these ranks restores whole (the same state to the last bit, walls included)
--   and on the same ranks (the continuation bitwise the same); it is kept as
--   decomposed_wall_<ranks>.h5.
--
-- With CHECKPOINT (a file of another rank count), only that file is restored, on these ranks (one
-- included) and whole, and the two continue within round-off of each other.
local hd = require "hemodpd"
local here = debug.getinfo(1, "S").source:match("^@(.*)/[^/]+$") or "."
local largestDifference = dofile(here .. "/compare.lua").largestDifference
local ranks = hd.mpi.size()
local axis = arg and arg[1] or "x"
local restoreFrom = arg and arg[2]
assert(ranks > 1 or restoreFrom, "run under mpirun -np 2 or more (or give a checkpoint to restore)")
local f, lo, hi, rho = 0.05, 2, 14, 3

local function make(decompose)
  local sim = hd.Simulation{ box = { 8, 6, 16 }, dt = 0.01, seed = 7,
                             threads = 1, decompose = decompose }
  local fl = sim:add_species{ name = "fluid" }
  sim:add_interaction("dpd", fl, fl, { a = 25, gamma = 4.5, kBT = 1, rc = 1 })
  local wall = sim:add_wall{ shape = hd.walls.channel{ axis = "z", lower = lo, upper = hi },
                             fluid = fl, density = rho, equilibrate = 200 }
  sim:fill{ species = fl, density = rho, kBT = 1 }
  sim:set_body_force(fl, { f, 0, 0 })
  return sim, fl, wall
end


local function sameWall(a, b, tolerance, what)
  local fa, fb = { a:force() }, { b:force() }
  for k = 1, 3 do
    assert(math.abs(fa[k] - fb[k]) <= tolerance * (1 + math.abs(fb[k])),
           string.format("%s: wall force %d %.15g against %.15g", what, k, fa[k], fb[k]))
  end
  assert(a:samples() == b:samples(), what .. ": wall samples differ")
  assert(a:bounces() == b:bounces(),
         string.format("%s: %d bounces against %d", what, a:bounces(), b:bounces()))
  assert(a:count() == b:count(), what .. ": wall particle counts differ")
end

if restoreFrom then
  local cut, fc, wc = make(axis)
  local whole, fw, ww = make("none")
  cut:restore(restoreFrom)
  whole:restore(restoreFrom)
  assert(largestDifference(cut:positions(), whole:positions()) == 0, "restored elsewhere")
  sameWall(wc, ww, 0, "restored")
  local ids = cut:ids()
  for i = 1, #ids do assert(ids[i] == i - 1, "id " .. (i - 1) .. " missing or duplicated") end
  cut:run(300)
  whole:run(300)
  local d = largestDifference(cut:positions(fc), whole:positions(fw))
  assert(d < 1e-7, "the continuations differ by " .. d)
  sameWall(wc, ww, 1e-9, "continued")
  assert(wc:inside() == 0, "fluid inside the wall")
  print(string.format("%s restored on %d ranks (slabs along %s): %d particles, continued within %.2g",
                      restoreFrom, ranks, axis, cut:count(), d))
  return
end

local whole, fw, ww = make("none")
local cut, fc, wc = make(axis)
local d = cut:domain()
assert(d and d.axis == axis and d.ranks == ranks, "slabs along " .. axis)
assert(cut:count() == whole:count() and wc:count() == ww:count(),
       string.format("%d particles and %d wall particles over the ranks, %d and %d whole",
                     cut:count(), wc:count(), whole:count(), ww:count()))

-- one trajectory to round-off, walls included
whole:run(300)
cut:run(300)
local worst = largestDifference(whole:positions(), cut:positions())
assert(worst < 1e-7, "positions after 300 steps differ from the whole run's by " .. worst)
sameWall(wc, ww, 1e-9, "300 steps")
assert(ww:bounces() > 0, "no particle met the wall")
print(string.format("%d ranks, slabs along %s: 300 steps within %.2g of the whole run, %d bounces",
                    ranks, axis, worst, wc:bounces()))

-- many migrations: ids, the walls' insides, the momentum balance
local n = cut:count(fc)
wc:reset_force()
local p0 = { cut:momentum(fc) }
local inside, steps = 0, 2000
local hook = cut:every(10, function() inside = inside + wc:inside() end)
cut:run(steps)
hook:remove()
local p1 = { cut:momentum(fc) }
local F = { wc:force() }
local time = steps * 0.01
local change, expected = p1[1] - p0[1], (n * f - F[1]) * time
-- the walls' force is sampled once per step, the integrator averages two: the sums differ by
-- half a step's pair force at each end, dt (F_N - F_0) / 2. Along the flow that is 0.004-0.25
-- measured on 2 and 3 ranks, against 1200 of impulse; across it the walls' normal forces
-- (about 1100 each, opposite) fluctuate more: up to 2.6 measured. A wall force counted twice or
-- on one rank only would be off by hundreds along the flow and thousands across it.
local balance = { 2, 10, 10 }
assert(math.abs(change - expected) < balance[1],
       string.format("momentum along the flow changed by %.4f, body force less wall force %.4f",
                     change, expected))
for k = 2, 3 do
  local e = -F[k] * time
  assert(math.abs(p1[k] - p0[k] - e) < balance[k],
         string.format("momentum %d changed by %.4f, the wall force gives %.4f", k, p1[k] - p0[k], e))
end
assert(inside == 0, inside .. " fluid particles found inside the walls")
local ids = cut:ids()
assert(#ids == whole:count(), "ids over the ranks")
for i = 1, #ids do assert(ids[i] == i - 1, "id " .. (i - 1) .. " missing or duplicated") end
print(string.format("%d steps: momentum change %.3f, body force less wall force %.3f (F_wall %.3f);"
                    .. " across: %.3f and %.3f off", steps, change, expected, F[1],
                    p1[2] - p0[2] + F[2] * time, p1[3] - p0[3] + F[3] * time))

-- a checkpoint: whole and on these ranks again
local file = "decomposed_wall_" .. ranks .. ".h5"
cut:checkpoint(file)
local restoredWhole, fr, wr = make("none")
restoredWhole:restore(file)
local again, fa, wa = make(axis)
again:restore(file)
assert(largestDifference(restoredWhole:positions(), cut:positions()) == 0, "restored whole: other positions")
assert(largestDifference(again:positions(), cut:positions()) == 0, "restored here: other positions")
sameWall(wr, wc, 0, "restored whole")
sameWall(wa, wc, 0, "restored here")
cut:run(200)
again:run(200)
restoredWhole:run(200)
local same = largestDifference(again:positions(fa), cut:positions(fc))
assert(same == 0, "the restored run on these ranks differs by " .. same)
sameWall(wa, wc, 0, "continued here")
local close = largestDifference(restoredWhole:positions(fr), cut:positions(fc))
assert(close < 1e-7, "the restored run on one rank differs by " .. close)
sameWall(wr, wc, 1e-9, "continued whole")
print(string.format("%d ranks: checkpoint with walls restored here (bitwise) and whole (within %.2g)",
                    ranks, close))
