-- Walls, drivers and profiles from Lua: construction, queries and clear errors for bad input.
local hd = require "hemodpd"

local function expectError(pattern, f, ...)
  local ok, err = pcall(f, ...)
  assert(not ok, "expected an error matching '" .. pattern .. "'")
  assert(tostring(err):find(pattern, 1, true), "error '" .. tostring(err) .. "' does not mention '" .. pattern .. "'")
end

local tube = hd.walls.cylinder{ axis = "x", center = { 0, 5, 5 }, radius = 3 }
assert(math.abs(tube:distance(1, 5, 7) - (-1)) < 1e-12)
assert(math.abs(tube:distance{ 1, 5, 9 } - 1) < 1e-12)
assert(tostring(tube):find("tube of radius 3"))
local post = hd.walls.sphere{ center = { 5, 5, 5 }, radius = 1 }  -- fluid outside by default
assert(post:distance(5, 5, 5) > 0)
local both = hd.walls.union{ hd.walls.channel{ axis = "z", lower = 1, upper = 9 }, post }
assert(math.abs(both:distance(5, 5, 5) - 1) < 1e-12)
local grid = hd.walls.grid{ sdf = function(x, y, z) return z - 8 end, lower = { 0, 0, 0 }, upper = { 10, 10, 10 }, spacing = 0.5 }
assert(math.abs(grid:distance(3, 3, 7) + 1) < 1e-9)

expectError("missing required key 'radius' (unknown key 'radus' given)", hd.walls.cylinder, { axis = "x", center = { 0, 5, 5 }, radus = 3 })
expectError("axis must be 'x', 'y' or 'z'", hd.walls.channel, { axis = "w", lower = 1, upper = 2 })
expectError("fluid must be 'inside' or 'outside'", hd.walls.box, { lower = { 0, 0, 0 }, upper = { 1, 1, 1 }, fluid = "within" })
expectError("radius must be > 0", hd.walls.sphere, { center = { 0, 0, 0 }, radius = -2 })
expectError("item 2 is not a wall shape", hd.walls.union, { tube, 3 })
expectError("sdf must be a function", hd.walls.grid, { sdf = 1, lower = { 0, 0, 0 }, upper = { 1, 1, 1 }, spacing = 0.5 })
expectError("returned nil", hd.walls.grid, { sdf = function() end, lower = { 0, 0, 0 }, upper = { 1, 1, 1 }, spacing = 0.5 })

local sim = hd.Simulation{ box = { 6, 10, 10 }, seed = 2, threads = 1 }
local fluid = sim:add_species{ name = "fluid" }
expectError("no dpd interaction", sim.add_wall, sim, { shape = tube, fluid = fluid, density = 3 })
sim:add_interaction("dpd", fluid, fluid, { a = 25, gamma = 4.5, kBT = 1, rc = 1 })
expectError("missing required key 'shape'", sim.add_wall, sim, { fluid = fluid, density = 3 })
expectError("shape must be a wall shape", sim.add_wall, sim, { shape = "tube", fluid = fluid, density = 3 })
expectError("no species named 'water'", sim.add_wall, sim, { shape = tube, fluid = "water", density = 3 })
expectError("density must be > 0", sim.add_wall, sim, { shape = tube, fluid = fluid, density = -3 })
expectError("needs the box to be at least", sim.add_wall, sim,
            { shape = hd.walls.cylinder{ axis = "x", center = { 0, 5, 5 }, radius = 5 }, fluid = fluid, density = 3 })
expectError("leaves no fluid", sim.add_wall, sim,
            { shape = hd.walls.box{ lower = { -1, -1, -1 }, upper = { 11, 11, 11 }, fluid = "outside" }, fluid = fluid, density = 3 })
expectError("unknown key 'velocty'", sim.add_wall, sim, { shape = tube, fluid = fluid, density = 3, velocty = { 1, 0, 0 } })
expectError("image_memory must be a positive number of steps", sim.add_wall, sim,
            { shape = tube, fluid = fluid, density = 3, image_memory = 0 })
expectError("image_velocities", sim.add_wall, sim, { shape = tube, fluid = fluid, density = 3, image_velocities = "yes" })
expectError("give gamma_factor or viscosity, not both", sim.add_wall, sim,
            { shape = tube, fluid = fluid, density = 3, gamma_factor = 2, viscosity = 0.85 })
expectError("viscosity must be > 0", sim.add_wall, sim, { shape = tube, fluid = fluid, density = 3, viscosity = -1 })
expectError("gamma_factor must be > 0", sim.add_wall, sim, { shape = tube, fluid = fluid, density = 3, gamma_factor = 0 })

-- a bounce list naming a wall species fails before anything changes (no species left behind)
do
  local probe = hd.Simulation{ box = { 6, 10, 10 }, seed = 2, threads = 1 }
  local f = probe:add_species{ name = "f" }
  probe:add_interaction("dpd", f, f, { a = 25, gamma = 4.5, kBT = 1, rc = 1 })
  probe:add_wall{ shape = tube, fluid = f, density = 3, equilibrate = 5 }
  expectError("bounce lists an unknown or frozen species", probe.add_wall, probe,
              { shape = hd.walls.channel{ axis = "z", lower = 1, upper = 9 }, fluid = f, density = 3, bounce = { "wall" } })
  assert(probe:species("wall2") == nil, "a failed add_wall left its species")
end
local wall = sim:add_wall{ shape = tube, fluid = fluid, density = 3, equilibrate = 100 }
assert(wall:species() == "wall")
assert(tostring(wall):find("image velocities"), tostring(wall))
assert(wall:gamma_factor() == 1)
assert(wall:count() > 0.9 * 3 * math.pi * (16 - 9) * 6)
sim:fill{ species = fluid, density = 3, kBT = 1 }
assert(wall:inside() == 0)
assert(math.abs(wall:distance(1, 5, 5) + 3) < 1e-12)
expectError("is frozen", sim.set_body_force, sim, "wall", { 1, 0, 0 })
sim:set_body_force(fluid, { 0.05, 0, 0 })
local profile = hd.Profile{ sim = sim, species = fluid, radial = "x", center = { 0, 5, 5 }, upper = 3, bins = 6, every = 2 }
sim:run(20)
assert(profile:samples() == 10)
local r = profile:result()
assert(#r.r == 6 and #r.velocity_x == 6 and r.samples == 10)
-- the running sums: a profile given them (a restart) goes on exactly as the one it took them from
do
  local sums = profile:sums()
  assert(sums.samples == 10 and #sums.count == 6 and #sums.velocity_sum_z == 6)
  local total = 0
  for k = 1, 6 do total = total + sums.count[k] end
  assert(math.abs(total / 10 - r.count[1] - r.count[2] - r.count[3] - r.count[4] - r.count[5] - r.count[6]) < 1e-9)
  local copy = hd.Profile{ sim = sim, species = fluid, radial = "x", center = { 0, 5, 5 }, upper = 3, bins = 6 }
  copy:set_sums(sums)
  profile:sample()
  copy:sample()
  local a, b = profile:result(), copy:result()
  for k = 1, 6 do
    assert(a.density[k] == b.density[k] and a.velocity_x[k] == b.velocity_x[k] and a.velocity_y[k] == b.velocity_y[k],
           "bin " .. k .. " of the restarted profile")
  end
  assert(b.samples == 11)
  expectError("count has 6 bins, the profile 4",
              function() hd.Profile{ sim = sim, species = fluid, axis = "z", bins = 4 }:set_sums(sums) end)
  local bad = profile:sums()
  bad.count[2] = -1
  expectError("count[2] must be a finite number >= 0", copy.set_sums, copy, bad)
  bad = profile:sums()
  bad.velocity_sum_x[3] = 0 / 0
  expectError("velocity_sum_x[3] must be finite", copy.set_sums, copy, bad)
  bad = profile:sums()
  bad.samples = 0
  expectError("with no samples", copy.set_sums, copy, bad)
  bad = profile:sums()
  bad.samples = 10.0  -- a whole number written as a float is one
  copy:set_sums(bad)
  bad.velocity_sum_z = 7
  expectError("velocity_sum_z must be a list of numbers", copy.set_sums, copy, bad)
  bad = profile:sums()
  bad.samples = 1.5
  expectError("samples must be a whole number", copy.set_sums, copy, bad)
  bad.samples, bad.velocity_sum_y = 3, nil
  expectError("missing required key 'velocity_sum_y'", copy.set_sums, copy, bad)
  expectError("give the table of profile:sums()", copy.set_sums, copy, 5)
end
assert(wall:samples() == 20 and wall:bounces() > 0)
assert(wall:force() > 0, "the fluid pushed along the flow drags the wall along +x")
-- the fluid's momentum balance over 300 more steps: what the body force put in less what the
-- wall took out (its measured force) is what the fluid gained (velocity-Verlet books the forces
-- of the first and last step by halves: a residual of about a step's fluctuation / 300)
wall:reset_force()
local p0 = sim:momentum(fluid)
sim:run(300)
local fx = wall:force()
local gained = (sim:momentum(fluid) - p0) / (300 * sim.dt)
local pushed = 0.05 * sim:count(fluid)
print(string.format("wall force %.4f, body force %.4f, fluid momentum gain per time %.4f", fx, pushed, gained))
assert(math.abs(pushed - fx - gained) < 0.03 * pushed, "momentum balance: " .. pushed .. " - " .. fx .. " vs " .. gained)
profile:write_csv("walls_profile.csv")
local header = io.open("walls_profile.csv"):read("l")
assert(header == "r,density,velocity_x,velocity_y,velocity_z,count", header)
expectError("give exactly one of 'axis'", hd.Profile, { sim = sim, species = fluid, bins = 4 })
expectError("bins must be a positive number", hd.Profile, { sim = sim, species = fluid, axis = "z", bins = -1 })

local rp = hd.ReversePoiseuille{ sim = sim, species = fluid, force = 0.1, flow = "x", across = "y" }
rp:set_force(0.2)
assert(rp:force() == 0.2)
expectError("the flow and across axes must differ", hd.ReversePoiseuille, { sim = sim, species = fluid, force = 0.1, flow = "x", across = "x" })
expectError("missing required key 'force'", hd.ReversePoiseuille, { sim = sim, species = fluid })
-- viscosity sets the gamma factor: eta over Marsh's dissipative viscosity, which for
-- w^D = (1 - r)^2 is 2 pi gamma rho^2 / 15 * B(5, 3) = 2 pi 4.5 9 / (15 105)
local other = hd.Simulation{ box = { 6, 10, 10 }, seed = 2, threads = 1 }
other:add_species{ name = "fluid" }
other:add_interaction("dpd", "fluid", "fluid", { a = 25, gamma = 4.5, kBT = 1, rc = 1 })
local viscous = other:add_wall{ shape = tube, fluid = "fluid", density = 3, equilibrate = 10, viscosity = 0.85 }
local expected = 0.85 / (2 * math.pi * 4.5 * 9 / (15 * 105))
assert(math.abs(viscous:gamma_factor() / expected - 1) < 1e-12, viscous:gamma_factor())
assert(tostring(viscous):find("gamma factor 5.26"), tostring(viscous))
print("walls from Lua: ok")

-- walls in a scene
local scene = hd.Scene{ sim = sim, species = { fluid }, walls = { wall }, width = 64, height = 48, view = "x", particle_fraction = 0.1 }
scene:frame("walls_scene.png")
assert(io.open("walls_scene.png"):read(8):find("PNG"))
expectError("walls must be a list", hd.Scene, { sim = sim, species = { fluid }, walls = wall })
expectError("must be a Wall", hd.Scene, { sim = sim, species = { fluid }, walls = { tube } })
-- a scale bar: the frame says its length, a round number of micrometres
local barred = hd.Scene{ sim = sim, species = { fluid }, walls = { wall }, width = 160, height = 120, view = "x",
                         particle_fraction = 0.1, length_unit_um = 0.25, scale_bar = "lower left" }
local um = barred:frame("walls_scene_bar.png")
assert(type(um) == "number" and um > 0, "the scale bar's length: " .. tostring(um))
local lead = um / 10 ^ math.floor(math.log(um, 10) + 1e-9)
assert(math.abs(lead - 1) < 1e-6 or math.abs(lead - 2) < 1e-6 or math.abs(lead - 5) < 1e-6, "round length: " .. um)
assert(scene:frame("walls_scene.png") == nil, "no scale bar without length_unit_um")
print("walls in a scene: ok")

-- the plot's new keys through Lua: the SVG copy beside the PNG with the series' points, the
-- legend's placement returned
local svg, legend = hd.plot{ path = "walls_plot.png", title = "keys", legend = "auto", xrange = { 0, 4 },
  yrange = { 0, 10 }, vlines = {{ x = 2, label = "mark", dashed = true, color = { 0.3, 0.3, 0.3 } }},
  hlines = {{ y = 5 }},
  series = {{ name = "a", x = { 0, 1, 2, 3 }, y = { 1, 2, 3, 4 }, err = { 0.5, 0.5, 0.5, 0.5 }, markers = true },
            { name = "b", x = { 0, 4 }, y = { 9, 9 }, dashed = true, color = { 0, 0, 0 } },
            { name = "c", x = { 1, 2 }, y = { 6, 7 }, err_lo = { 5, 6 }, err_hi = { 7, 8 }, points = true }} }
assert(svg == "walls_plot.svg" and legend == "lower right", tostring(svg) .. ", " .. tostring(legend))
local text = assert(io.open(svg)):read("a")
local a = text:match("<title>a</title>.-points=\"([^\"]*)\"")
local n = 0
for _ in a:gmatch("[^ ]+") do n = n + 1 end
assert(n == 4, "series a as 4 points in the SVG, got " .. n)
assert(text:find(">mark</text>", 1, true))
assert(hd.plot{ path = "walls_plot2.png", vector = false, legend = "none", series = {{ x = { 1, 2 }, y = { 1, 2 } }} } == nil)
assert(not io.open("walls_plot2.svg"), "no SVG with vector = false")
print("plot keys: ok")

-- wall:add_contact: a particle near the surface of a channel is pushed off it by the WCA of its
-- distance (by hand), and bad input is named
do
  local s = hd.Simulation{ box = { 6, 6, 10 }, seed = 3, threads = 1, dt = 1e-3 }
  local f = s:add_species{ name = "fluid" }
  s:add_interaction("dpd", f, f, { a = 25, gamma = 4.5, kBT = 1, rc = 1 })
  local w = s:add_wall{ shape = hd.walls.channel{ axis = "z", lower = 2, upper = 8 }, fluid = f, density = 3, equilibrate = 50 }
  local v = s:add_species{ name = "vertex" }
  s:add_particles(v, { { 3, 3, 2.25 } }, { { 0, 0, 0 } })
  expectError("expected a table", w.add_contact, w, 3)
  expectError("missing required key 'species'", w.add_contact, w, { epsilon = 1, sigma = 0.3 })
  expectError("no species named 'membrane'", w.add_contact, w, { species = "membrane", epsilon = 1, sigma = 0.3 })
  expectError("sigma must be a positive number", w.add_contact, w, { species = v, epsilon = 1, sigma = 0 })
  expectError("is a wall's", w.add_contact, w, { species = w:species(), epsilon = 1, sigma = 0.3 })
  expectError("unknown key 'sigm'", w.add_contact, w, { species = v, epsilon = 1, sigm = 0.3 })
  w:add_contact{ species = v, epsilon = 1, sigma = 0.3 }
  s:run(1)
  local vel = s:velocities(v)[1]
  -- one velocity-Verlet step from rest (mass 1): the drift moves it by F(d) dt^2 / 2, and the
  -- velocity is the mean of the forces at both ends times dt, F(d) = 24 / d (2 (0.3/d)^12 - (0.3/d)^6)
  local function F(d)
    local q6 = (0.3 / d) ^ 6
    return 24 / d * (2 * q6 * q6 - q6)
  end
  local dt = 1e-3
  local expected = 0.5 * dt * (F(0.25) + F(0.25 + 0.5 * F(0.25) * dt * dt))
  assert(math.abs(vel[3] - expected) < 1e-9 * expected, "wall contact velocity " .. vel[3] .. " against " .. expected)
  assert(vel[1] == 0 and vel[2] == 0)
  print("wall contact: ok")
end
