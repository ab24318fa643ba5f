-- No slip at a sheet of membrane vertices, measured directly: two flat sheets of vertices (15 x 15
-- on 8 x 8, 0.53 apart: about the spacing of a 500-vertex red cell, 3.5 per area) move at +U and
-- -U through the blood model's solvent in a periodic box, coupled to it by the no-slip gamma of
-- core/cells/fluid_coupling.hpp for their density (no conservative force; the fluid flows
-- through the sheets). Between them the fluid's profile is linear; where it reaches +U says how
-- far from the sheet the fluid's no-slip plane lies (the slip length; negative: inside the gap).
-- The sheet has fluid on both sides, so the drag's centroid (0.39 rc on each side) cancels and
-- the plane lies at the sheet itself when the coupling carries the stress it is derived for.
--
-- Measured (2026-12-22, 1500 + 3000 steps, from the slope of the profile): at the reach of 1 (the
-- experiments' coupling_rc_um), slip lengths of -0.11 to 0.00 for the velocity-Verlet force and
-- -0.07 to 0.03 for the Shardlow sweep over seeds 5-9 (each seed's two within 0.04 of each other),
-- a scatter of 0.05 between seeds that longer runs (6000 steps) and three times the speed did not
-- shrink. At shorter reaches the coupling slips: 0.06 (Verlet) and 0.11 (Shardlow) at 0.75
-- (3000 + 3000 steps, seed 5); at 0.5 the Verlet step breaks within 10 steps and the Shardlow
-- sweep runs with a slip of 0.30. A reach of one vertex spacing leaves fluid between the vertices
-- with few partners, and a pair that relaxes completely in one step cannot carry more. This test
-- checks the two integrations at the reach of 1 (|slip| < 0.15, three times the scatter) and
-- prints the sweep's slip at 0.5 for the record.
local hd = require "hemodpd"
local fluids = require "hemodpd.fluids"

local kBT, rho = 0.0945, 3
local solvent = fluids.dpd(fluids.blood_solvent, { kBT = kBT })
local L, Lz, U, n = 8, 16, 0.5, 15

local function slip(dissipation, rc, seed, settle, steps)
  local sim = hd.Simulation{ box = { L, L, Lz }, dt = 0.002, seed = seed, threads = 2, blowup_checkpoint = "" }
  local plasma = sim:add_species{ name = "plasma" }
  local membrane = sim:add_species{ name = "membrane" }
  sim:fill{ species = plasma, density = rho, kBT = kBT }
  fluids.interact(sim, { plasma }, solvent)
  local xyz, velocity, height = {}, {}, {}
  for _, z in ipairs{ 4, 12 } do
    for i = 0, n - 1 do
      for j = 0, n - 1 do
        xyz[#xyz + 1] = { (i + 0.5) * L / n, (j + 0.5) * L / n, z }
        velocity[#velocity + 1] = { z < 8 and U or -U, 0, 0 }
        height[#height + 1] = z
      end
    end
  end
  sim:add_particles(membrane, xyz, velocity)
  -- the no-slip gamma of a plane of n^2 / L^2 vertices per area (fluid_coupling.hpp)
  local k = solvent.k
  local I = math.pi / 4 * rc ^ 4 * 6 / ((2 * k + 1) * (2 * k + 2) * (2 * k + 3) * (2 * k + 4))
  local gamma = fluids.blood_solvent.viscosity / (rho * (n * n / (L * L)) * I)
  sim:add_interaction("dpd", plasma, membrane,
                      { a = 0, gamma = gamma, kBT = kBT, rc = rc, k = k, dissipation = dissipation })
  -- the sheets are driven: each step puts them back at their heights and speeds
  sim:every(1, function()
    local p = sim:positions(membrane)
    for q = 1, #p do p[q][3] = height[q] end
    sim:set_positions(membrane, p)
    sim:set_velocities(membrane, velocity)
  end)
  sim:run(settle)
  local profile = hd.Profile{ sim = sim, species = plasma, axis = "z", lower = 0, upper = Lz, bins = 64, every = 10 }
  sim:run(steps)
  local r = profile:result()
  -- least squares u = A + B z over the gap's middle half, 6 < z < 10
  local sz, su, szz, szu, m = 0, 0, 0, 0, 0
  for b, z in ipairs(r.position) do
    if z > 6 and z < 10 then
      local u = r.velocity_x[b]
      sz, su, szz, szu, m = sz + z, su + u, szz + z * z, szu + z * u, m + 1
    end
  end
  -- the slope alone (the profile's offset wanders with the fluid's mean velocity): with a slip
  -- length s at each sheet, B = -2 U / (gap + 2 s)
  local B = (m * szu - sz * su) / (m * szz - sz * sz)
  return (-2 * U / B - 8) / 2, gamma
end

for _, case in ipairs{ { "verlet", 5 }, { "shardlow", 5 } } do
  local s, gamma = slip(case[1], 1.0, case[2], 1500, 3000)
  print(string.format("%s, reach 1 (gamma %.1f): slip length %.3f", case[1], gamma, s))
  assert(math.abs(s) < 0.15, case[1] .. ": the fluid slips on the sheet by " .. s)
end
local s, gamma = slip("shardlow", 0.5, 5, 1500, 3000)
print(string.format("shardlow, reach 0.5 (gamma %.1f): slip length %.3f (for the record: a reach of one vertex spacing slips)", gamma, s))
print("coupling slip ok")
