-- The physics does not depend on the model length unit a user picks: the same healthy cell,
-- set up once with 1 model length = 1 um (the published choice) and once with 1 model length =
-- 0.5 um (a mesh twice as large in model units, vertex mass and time step the same physical
-- ones), is stretched by 193 pN and released. D_A and D_T agree within the runs' noise, and so
-- does the relaxation time in seconds after the release (the membrane viscosity sets it).
local hd = require "hemodpd"
local flow = require "hemodpd.flow"

local force = 192.688e-12  -- N
local dtSeconds, timeUnit = 2e-5, 1e-2
local function stretchAndRelease(umPerModelLength)
  local units = hd.Units{ length_um = umPerModelLength, model_length = 1, temperature = 310, model_kBT = 0.0945,
                          time = timeUnit }
  local toUm = function(x) return units:to_physical(x, "um") end
  local cell = hd.mesh.biconcave{ vertices = 500, diameter = 7.82 / umPerModelLength }
  local params = hd.rbc_parameters{ units = units, mesh = cell }
  local side = 40 / umPerModelLength
  local sim = hd.Simulation{ box = { side, side, side }, dt = dtSeconds / timeUnit, seed = 11, threads = 2 }
  -- the vertex mass of the published set-up (1 model mass in the 1 um units), in these units
  local published = hd.Units{ length_um = 1, model_length = 1, temperature = 310, model_kBT = 0.0945,
                              time = timeUnit }
  local membrane = sim:add_species{ name = "membrane", mass = units:to_model(published:to_physical(1, "kg"), "kg") }
  local cells = sim:add_cells{ mesh = cell, species = membrane, centers = { { side / 2, side / 2, side / 2 } },
                               parameters = params }
  local plus = cells:select{ cell = 1, fraction = 0.02, axis = "x", side = "max" }
  local minus = cells:select{ cell = 1, fraction = 0.02, axis = "x", side = "min" }
  local F = units:to_model(force, "N")
  local pullPlus = cells:apply_force(1, plus, { F, 0, 0 })
  local pullMinus = cells:apply_force(1, minus, { -F, 0, 0 })
  sim:run(8000)
  local a, t = {}, {}
  local sampler = sim:every(50, function()
    local dA, dT = cells:stretch_diameters(1, plus, minus, "x")
    a[#a + 1], t[#t + 1] = toUm(dA), toUm(dT)
  end)
  sim:run(4000)
  sampler:remove()
  -- release, and follow D_A back down
  pullPlus:set{ 0, 0, 0 }
  pullMinus:set{ 0, 0, 0 }
  local release, trace = sim.time, {}
  sim:every(10, function()
    trace[#trace + 1] = { (sim.time - release) * timeUnit, toUm(cells:stretch_diameters(1, plus, minus, "x")) }
  end)
  sim:run(12000)
  return a, t, trace
end

-- the standard error from 4 blocks (the samples are correlated over a few hundred steps)
local function meanAndError(x) return flow.block_mean_and_error(x, 4) end

-- the time after the release at which D_A has lost 1 - 1/e of its excess over the end value
local function relaxationTime(trace, stretched)
  local final = 0
  local tail = math.floor(#trace / 10)
  for k = #trace - tail + 1, #trace do final = final + trace[k][2] end
  final = final / tail
  local level = final + (stretched - final) / math.exp(1)
  for k = 2, #trace do
    if trace[k][2] <= level then
      local t0, t1, d0, d1 = trace[k - 1][1], trace[k][1], trace[k - 1][2], trace[k][2]
      return t0 + (level - d0) * (t1 - t0) / (d1 - d0), final
    end
  end
  error("D_A did not relax within the run")
end

local results = {}
for _, um in ipairs{ 1, 0.5 } do
  local a, t, trace = stretchAndRelease(um)
  local dA, eA = meanAndError(a)
  local dT, eT = meanAndError(t)
  local tau, final = relaxationTime(trace, dA)
  results[#results + 1] = { dA = dA, eA = eA, dT = dT, eT = eT, tau = tau }
  print(string.format("1 model length = %.1f um: D_A %.3f +- %.3f um, D_T %.3f +- %.3f um at 193 pN; " ..
                      "released, D_A relaxes to %.2f um with a time of %.2f ms", um, dA, eA, dT, eT, final, 1e3 * tau))
end
local r1, r2 = results[1], results[2]
local function agree(x1, e1, x2, e2, what)
  local limit = 4 * math.sqrt(e1 ^ 2 + e2 ^ 2) + 0.005
  assert(math.abs(x1 - x2) < limit, string.format("%s differs: %.4f and %.4f (limit %.4f)", what, x1, x2, limit))
end
agree(r1.dA, r1.eA, r2.dA, r2.eA, "D_A")
agree(r1.dT, r1.eT, r2.dT, r2.eT, "D_T")
assert(math.abs(r1.tau / r2.tau - 1) < 0.1,
       string.format("the relaxation time differs: %.3f and %.3f ms", 1e3 * r1.tau, 1e3 * r2.tau))
