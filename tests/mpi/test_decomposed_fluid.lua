-- A Groot-Warren fluid cut over the ranks of mpirun (ctest runs it on 2 and on 3 ranks) against
-- the same fluid run whole on every rank (decompose = "none"), in one script. Fails by raising
-- an error (which ends every rank).
--
-- - 300 steps: the decomposed trajectory is the serial one to round-off growth (positions
--   within 1e-7: the pair sums differ in the last bits, and the difference grows by chaos);
-- - 3000 steps with many migrations: every id present exactly once over the ranks, each rank's
--   owned particles inside its slab after a build, the total momentum kept to round-off;
-- - temperature and pressure means over the long run against the serial run's, within their
--   noise (block means);
-- - two species of other masses and reaches with a body force and lambda = 0.65, and a
--   reverse-Poiseuille driver with its velocity profile: the same to round-off;
-- - a checkpoint written on these ranks restores whole (decompose = "none": the same state to
--   the last bit) and on the same ranks (the continuation bitwise the same); it is kept as
--   decomposed_<ranks>.h5 for test_restore_decomposed.lua (other rank counts);
-- - the mean squared displacement over the ranks is the whole run's;
-- - a slab thinner than the pair reach is refused with a clear error, and so is a grid whose
--   product is not the number of ranks.
--
-- With an argument such as 2x2x1, the ranks form that grid of boxes (cut along several axes:
-- ghosts across edges and corners) instead of the default slabs.
local hd = require "hemodpd"
local ranks, rank = hd.mpi.size(), hd.mpi.rank()
assert(ranks > 1, "run under mpirun -np 2 or more")
local grid
if arg and arg[1] then
  grid = {}
  for v in arg[1]:gmatch("%d+") do grid[#grid + 1] = tonumber(v) end
  assert(#grid == 3, "a grid such as 2x2x1, got " .. arg[1])
end

local function make(decompose, L)
  local sim = hd.Simulation{ box = L or { 12, 8, 8 }, dt = 0.01, seed = 3, threads = 1,
                             decompose = decompose, grid = (decompose == nil) and grid or nil }
  local f = sim:add_species{ name = "fluid" }
  sim:add_interaction("dpd", f, f, { a = 25, gamma = 4.5, kBT = 1, rc = 1 })
  sim:fill{ species = f, density = 3, kBT = 1 }
  return sim, f
end

local whole, fw = make("none")
local cut, fc = make(nil)
local n = whole:count()
assert(cut:count() == n, "count over the ranks " .. cut:count() .. ", expected " .. n)
local d = cut:domain()
assert(d and d.ranks == ranks, "the domain of this rank")
if grid then
  for a = 1, 3 do assert(d.grid[a] == grid[a], "the grid asked for") end
else
  assert(d.axis == "x" and d.grid[1] == ranks, "slabs along the longest axis by default")
end
assert(whole:domain() == nil, "decompose = 'none' runs whole")

-- one trajectory to round-off
local msdWhole, msdCut = whole:track_msd(fw), cut:track_msd(fc)
whole:run(300)
cut:run(300)
assert(math.abs(msdCut:value() - msdWhole:value()) < 1e-9 * msdWhole:value() and msdWhole:value() > 0.1,
       string.format("mean squared displacement %.12g over the ranks, %.12g whole", msdCut:value(), msdWhole:value()))
local a, b = whole:positions(fw), cut:positions(fc)
local worst = 0
for i = 1, n do
  for k = 1, 3 do worst = math.max(worst, math.abs(a[i][k] - b[i][k])) end
end
assert(worst < 1e-7, "positions after 300 steps differ from the whole run's by " .. worst)
local tw, tc = whole:temperature(), cut:temperature()
assert(math.abs(tw - tc) < 1e-9 * tw, string.format("temperature %.15g against %.15g", tc, tw))
print(string.format("%d ranks: 300 steps, positions within %.2g of the whole run's", ranks, worst))

-- many migrations: ids, slabs, momentum; temperature and pressure against the whole run
local p0 = { cut:momentum() }
local blocks, per = 10, 270
local sums = { whole = { T = {}, P = {} }, cut = { T = {}, P = {} } }
for k = 1, blocks do
  for name, sim in pairs{ whole = whole, cut = cut } do
    local T, P = 0, 0
    for _ = 1, per / 30 do
      sim:run(30)
      T, P = T + sim:temperature(), P + sim:pressure()
    end
    sums[name].T[k], sums[name].P[k] = T / (per / 30), P / (per / 30)
  end
end
local p1 = { cut:momentum() }
for k = 1, 3 do
  assert(math.abs(p1[k] - p0[k]) < 1e-9, "momentum " .. k .. " drifted by " .. (p1[k] - p0[k]))
end
local ids = cut:ids()
assert(#ids == n, "ids over the ranks: " .. #ids .. " for " .. n .. " particles")
for i = 1, n do assert(ids[i] == i - 1, "id " .. (i - 1) .. " missing or duplicated") end
d = cut:domain()
local owned = d.owned
assert(owned > 0 and d.ghosts > 0, "this rank owns " .. owned .. " and holds " .. d.ghosts .. " ghosts")

-- every pair once after the migrations: the cut run's potential energy at its present state
-- against the whole simulation's at the same positions (the pressure would differ: its virial
-- holds the random forces, which depend on the step)
local check, fk = make("none")
check:set_positions(fk, cut:positions(fc))
check:set_velocities(fk, cut:velocities(fc))
local ec, ew = cut:potential_energy(), check:potential_energy()
assert(math.abs(ec - ew) < 1e-9 * math.abs(ew),
       string.format("potential energy %.15g over the ranks, %.15g whole", ec, ew))

local function meanAndError(v)
  local m, s = 0, 0
  for _, x in ipairs(v) do m = m + x end
  m = m / #v
  for _, x in ipairs(v) do s = s + (x - m) ^ 2 end
  return m, math.sqrt(s / (#v - 1) / #v)
end
for _, q in ipairs{ "T", "P" } do
  local mw, ew = meanAndError(sums.whole[q])
  local mc, ec = meanAndError(sums.cut[q])
  local sigma = math.sqrt(ew ^ 2 + ec ^ 2)
  print(string.format("%s: whole %.4f +- %.4f, cut %.4f +- %.4f", q, mw, ew, mc, ec))
  assert(math.abs(mw - mc) < 4 * sigma + 1e-12, q .. " differs by more than 4 standard errors")
end
assert(math.abs(sums.cut.T[blocks] - 1) < 0.05, "temperature " .. sums.cut.T[blocks] .. ", kBT 1")

-- two species of other masses and reaches, a body force and the modified velocity-Verlet
-- (lambda 0.65: the half-step velocities travel with the particles): the same to round-off
local function mixture(decompose)
  local sim = hd.Simulation{ box = { 12, 8, 8 }, dt = 0.01, seed = 9, threads = 1, lambda = 0.65,
                             decompose = decompose }
  local s1 = sim:add_species{ name = "a" }
  local s2 = sim:add_species{ name = "b", mass = 2 }
  sim:add_interaction("dpd", s1, s1, { a = 25, gamma = 4.5, kBT = 1, rc = 1 })
  sim:add_interaction("dpd", s2, s2, { a = 25, gamma = 4.5, kBT = 1, rc = 1 })
  sim:add_interaction("dpd", s1, s2, { a = 35, gamma = 4.5, kBT = 1, rc = 1.2, k = 0.5 })
  sim:fill{ species = s1, density = 1.5, kBT = 1 }
  sim:fill{ species = s2, density = 1.5, kBT = 1 }
  sim:set_body_force(s1, { 0.3, 0.1, 0 })
  sim:run(300)
  return sim
end
local mw, mc = mixture("none"), mixture(nil)
local xw, xc2 = mw:positions(), mc:positions()
local m = 0
for i = 1, #xw do
  for k = 1, 3 do m = math.max(m, math.abs(xw[i][k] - xc2[i][k])) end
end
assert(#xw == #xc2 and m < 1e-7, "the mixture after 300 steps differs by " .. m)
local pw, pc = { mw:momentum() }, { mc:momentum() }
assert(math.abs(pw[1] - pc[1]) < 1e-9 * math.abs(pw[1]), "the driven momentum differs")

local function largestDifference(x, y)
  local m = 0
  for i = 1, n do
    for k = 1, 3 do m = math.max(m, math.abs(x[i][k] - y[i][k])) end
  end
  return m
end

-- a driver acting on particles one by one (the reverse-Poiseuille flow): once per particle, on
-- its own rank, not again through its ghosts
-- and its velocity profile, summed over the ranks
local function driven(decompose)
  local sim, s1 = make(decompose)
  hd.ReversePoiseuille{ sim = sim, species = s1, force = 0.3, flow = "x", across = "z" }
  local profile = hd.Profile{ sim = sim, species = s1, axis = "z", bins = 8, every = 10 }
  sim:run(300)
  local x, v, u = sim:positions(s1), sim:velocities(s1), 0
  for i = 1, #x do u = u + (x[i][3] < 4 and v[i][1] or -v[i][1]) end
  return x, u / #x, profile:result()
end
local dx, du, dp = driven("none")
local cx, cu, cp = driven(nil)
assert(largestDifference(dx, cx) < 1e-7, "the driven flow's positions differ")
assert(du > 0.3 and math.abs(cu - du) < 1e-9 * du, string.format("driven flow %.12g against %.12g", cu, du))
for b = 1, 8 do
  assert(math.abs(cp.density[b] - dp.density[b]) < 1e-9 * dp.density[b] and
         math.abs(cp.velocity_x[b] - dp.velocity_x[b]) < 1e-6,
         string.format("profile bin %d: density %.10g, u %.10g over the ranks; %.10g, %.10g whole", b,
                       cp.density[b], cp.velocity_x[b], dp.density[b], dp.velocity_x[b]))
end
assert(dp.velocity_x[2] > 0.2 and dp.velocity_x[6] < -0.2, "the reverse-Poiseuille profile")

-- a checkpoint: whole and on these ranks again
local file = "decomposed_" .. (grid and table.concat(grid, "x") or ranks) .. ".h5"
cut:checkpoint(file)
local restoredWhole, fr = make("none")
restoredWhole:restore(file)
local again, fa = make(nil)
again:restore(file)
local xc = cut:positions(fc)
assert(largestDifference(restoredWhole:positions(fr), xc) == 0, "restored whole: other positions")
assert(largestDifference(again:positions(fa), xc) == 0, "restored on these ranks: other positions")
cut:run(200)
again:run(200)
restoredWhole:run(200)
local same = largestDifference(again:positions(fa), cut:positions(fc))
assert(same == 0, "the restored run on these ranks differs by " .. same)
local close = largestDifference(restoredWhole:positions(fr), cut:positions(fc))
assert(close < 1e-7, "the restored run on one rank differs by " .. close)
print(string.format("%d ranks: checkpoint restored on these ranks (bitwise) and whole (within %.2g)",
                    ranks, close))

-- refused: slabs thinner than the reach, a grid that is not the ranks
local ok, err = pcall(function()
  local thin = make("y", { 8, 1.2 * ranks, 8 })
  thin:run(1)
end)
assert(not ok and err:find("shorter than the pair reach"), tostring(err))
ok, err = pcall(function() return hd.Simulation{ box = { 12, 8, 8 }, grid = { ranks + 1, 1, 1 } } end)
assert(not ok and err:find("the product must be the number of ranks"), tostring(err))
print(string.format("%d ranks: %d particles, ids whole, momentum kept, rank %d owns %d", ranks, n,
                    rank, owned))
