-- A healthy cell at rest with thermal noise (its own membrane viscosity and random forces) keeps
-- its area and volume within 1% of the targets and stays a biconcave disc; the two parts of the
-- model that decide the rest shape are checked one at a time:
--   * the chapter's "stress-free" springs (each l0 its own edge length) remove the bumps that
--     one l0 for all springs leaves, with the chapter's bending (one theta0 = 0) in both runs;
--   * bending with each edge's own angle as reference (the named departure per_edge_angles)
--     holds the mesh's shape, while the chapter's model relaxes to its own, slightly flatter,
--     biconcave shape.
-- Measured (seed 21, 500 vertices, 30000 steps; largest vertex deviation from the mesh shape
-- after rigid alignment, and the mean axial gyration eigenvalue, rest 0.856 um^2):
--   chapter's model           0.24 um, 0.788 um^2
--   one l0 for all springs    0.65 um, 0.677 um^2
--   per-edge angles           0.18 um, 0.859 um^2
local hd = require "hemodpd"
local units = hd.Units{ length_um = 1, model_length = 1, temperature = 310, model_kBT = 0.0945, time = 1e-2 }
local cell = hd.mesh.biconcave{ vertices = 500 }
local params = hd.rbc_parameters{ units = units, mesh = cell }

local function rest(label, options)
  local sim = hd.Simulation{ box = {30, 30, 30}, dt = 0.002, seed = 21, threads = 2 }
  local membrane = sim:add_species{ name = "membrane" }
  local setup = { mesh = cell, species = membrane, centers = {{15, 15, 15}}, parameters = params }
  for k, v in pairs(options) do setup[k] = v end
  local cells = sim:add_cells(setup)
  local g0 = { cells:gyration(1) }
  local worstArea, worstVolume, worstMax, sumRms, n = 0, 0, 0, 0, 0
  local g = { 0, 0, 0 }
  sim:every(500, function()
    worstArea = math.max(worstArea, math.abs(cells:area(1) / params.area0 - 1))
    worstVolume = math.max(worstVolume, math.abs(cells:volume(1) / params.volume0 - 1))
    local rms, max = cells:shape_deviation(1)
    if sim.step > 5000 then
      worstMax = math.max(worstMax, max)
      sumRms, n = sumRms + rms, n + 1
      local now = { cells:gyration(1) }
      for k = 1, 3 do g[k] = g[k] + now[k] end
    end
  end)
  sim:run(30000)
  for k = 1, 3 do g[k] = g[k] / n end
  print(string.format("%-24s area within %.3f%%, volume within %.3f%%, shape rms %.3f um, " ..
                      "largest vertex deviation %.3f um, mean gyration eigenvalues %.3f %.3f %.3f " ..
                      "(mesh %.3f %.3f %.3f)", label, 100 * worstArea, 100 * worstVolume, sumRms / n,
                      worstMax, g[1], g[2], g[3], g0[1], g0[2], g0[3]))
  return { area = worstArea, volume = worstVolume, max = worstMax, g = g, g0 = g0 }
end

local chapter = rest("chapter's model:", {})
assert(chapter.area < 0.01 and chapter.volume < 0.01, "area and volume within 1%")
-- thermal motion and the relaxation to its own shape: a few tenths of the 0.56 um edge at most
assert(chapter.max < 0.3, "no bump: largest vertex deviation " .. chapter.max .. " um")
-- still a biconcave disc, a little flatter than the mesh: the axial eigenvalue 8% lower
assert(chapter.g[1] / chapter.g0[1] > 0.85 and chapter.g[1] / chapter.g0[1] < 0.97,
       "the axial eigenvalue relaxes by a few per cent: " .. chapter.g[1] / chapter.g0[1])
for k = 2, 3 do assert(math.abs(chapter.g[k] / chapter.g0[k] - 1) < 0.05, "the disc's diameter holds") end

-- springs alone decide the bumps: the same bending, one l0 for all springs
local plain = rest("one l0 for all springs:", { stress_free = false })
assert(plain.max > 2 * chapter.max, "the stress-free springs should remove the bumps of one l0 for all")

-- bending alone decides whether the mesh's own shape is kept
local perEdge = rest("per-edge angles:", { per_edge_angles = true })
assert(perEdge.max < 0.3, "no bump with per-edge angles either")
for k = 1, 3 do
  assert(math.abs(perEdge.g[k] / perEdge.g0[k] - 1) < 0.02, "per-edge angles hold the mesh's shape")
end
