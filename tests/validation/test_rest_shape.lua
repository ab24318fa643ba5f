-- A healthy cell at rest with thermal noise (its own membrane viscosity and random forces) keeps
-- its area and volume within 1% of the targets and its biconcave shape; with the stress-free
-- model no vertex drifts into a bump.
local hd = require "hemodpd"
local units = hd.Units{ length_um = 1, model_length = 1, temperature = 310, model_kBT = 0.0945, time = 1e-2 }
local cell = hd.mesh.biconcave{ vertices = 500 }
local params = hd.rbc_parameters{ units = units, mesh = cell }

local function rest(stressFree)
  local sim = hd.Simulation{ box = {30, 30, 30}, dt = 0.002, seed = 21, threads = 2 }
  local membrane = sim:add_species{ name = "membrane" }
  local cells = sim:add_cells{ mesh = cell, species = membrane, centers = {{15, 15, 15}},
                               parameters = params, stress_free = stressFree }
  local g0 = { cells:gyration(1) }
  local worstArea, worstVolume, worstMax, sumRms, n = 0, 0, 0, 0, 0
  sim:every(500, function()
    worstArea = math.max(worstArea, math.abs(cells:area(1) / params.area0 - 1))
    worstVolume = math.max(worstVolume, math.abs(cells:volume(1) / params.volume0 - 1))
    local rms, max = cells:shape_deviation(1)
    if sim.step > 5000 then
      worstMax = math.max(worstMax, max)
      sumRms, n = sumRms + rms, n + 1
    end
  end)
  sim:run(30000)
  local g = { cells:gyration(1) }
  print(string.format("stress_free = %s: area within %.3f%%, volume within %.3f%%, shape rms %.3f um, " ..
                      "largest vertex deviation %.3f um, gyration eigenvalues %.3f %.3f %.3f (rest %.3f %.3f %.3f)",
                      tostring(stressFree), 100 * worstArea, 100 * worstVolume, sumRms / n, worstMax,
                      g[1], g[2], g[3], g0[1], g0[2], g0[3]))
  return worstArea, worstVolume, worstMax, g, g0
end

local area, volume, maxDeviation, g, g0 = rest(true)
assert(area < 0.01 and volume < 0.01, "area and volume within 1%")
for k = 1, 3 do assert(math.abs(g[k] / g0[k] - 1) < 0.05, "the biconcave shape holds") end
-- thermal motion alone: a few tenths of the 0.56 um edge at most
assert(maxDeviation < 0.3, "no bump: largest vertex deviation " .. maxDeviation .. " um")
-- the plain model (one l0 for all springs, theta0 = 0) does leave bumps: measured 0.65 um
local _, _, plainMax = rest(false)
assert(plainMax > 2 * maxDeviation, "the stress-free model should remove the bumps of the plain one")
