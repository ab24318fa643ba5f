-- How much of eq. (3)'s membrane viscosity each integration realises: a red cell of 300 vertices
-- in vacuum (the chapter's form, eta_m = 0.022 Pa s in the blood experiments' units, gamma^T =
-- 634 with vertex mass 1) turned by a constant couple about z (opposite forces on the tenths of
-- its vertices at either end of x). Its steady turn, measured from the positions, gives the
-- rotational friction torque / omega, which the chapter's gamma^T sets (eq. 3 brakes a rigid
-- turn). Each run is paired with one without the couple and the same seed, whose thermal turn
-- is subtracted.
--
-- The force (viscosity_integration = "verlet") at dt 0.00005 and 0.0001 (gamma^T (2/m) dt = 0.06
-- and 0.13) and the exact sweep at dt 0.0001 agree within 0.6% (230,200-230,500 and 229,100 in
-- model units, 2026-12-25): that is the friction of eq. (3). At the experiments' dt 0.002
-- (gamma^T (2/m) dt = 2.5) the sweep realises 0.57 of it: it relaxes each edge's relative
-- velocity exactly, but apart from the drift, and a network's smooth motions (a turn, a strain)
-- are braked less than eq. (3) asks (0.32 at dt 0.004, 0.81 at 0.001, 0.93 at 0.0005, 0.98 at
-- 0.00025). add_cells warns of this; docs/cells.md has the table. The implicit solve of each
-- cell's network (viscosity_integration = "implicit", the Gronbech-Jensen-Farago scheme for a
-- network) moves the positions by the mean of the velocities before and after the friction and
-- keeps the whole of it: 230,400 at dt 0.002 and 0.004. The test checks that the sweep converges
-- to the force at a small step, the implicit solve at the experiments' step and at twice it
-- (windows of 3%), and the sweep's shortfall the warning states at dt 0.002 (0.50-0.65).
local hd = require "hemodpd"

local units = hd.Units{ length_um = 1, model_length = 1, temperature = 310, model_kBT = 0.0945, time = 4.08e-4 }
local mesh = hd.mesh.biconcave{ vertices = 300, diameter = 7.82 }
local params = hd.rbc_parameters{ units = units, mesh = mesh, membrane_viscosity = 0.022 }

-- the turn of the positions about z between two samples (small angles), about their centre
local function turn(before, now)
  local gx, gy = 0, 0
  for _, p in ipairs(now) do
    gx, gy = gx + p[1] / #now, gy + p[2] / #now
  end
  local cross, inertia = 0, 0
  for i, p in ipairs(now) do
    local ax, ay, bx, by = before[i][1] - gx, before[i][2] - gy, p[1] - gx, p[2] - gy
    cross, inertia = cross + ax * by - ay * bx, inertia + ax * ax + ay * ay
  end
  return cross / inertia
end

-- the mean angular velocity over the last 3/4 of 0.4 model time units, and the couple's torque
local function spin(integration, dt, force)
  local sim = hd.Simulation{ box = { 20, 20, 20 }, dt = dt, seed = 8, threads = 1, blowup_checkpoint = "" }
  local membrane = sim:add_species{ name = "membrane", mass = 1 }
  local cells = sim:add_cells{ name = "rbc", mesh = mesh, species = membrane, centers = { { 10, 10, 10 } },
                               parameters = params, forces = "springs,bending,area_volume,viscosity",
                               viscosity_integration = integration }
  local x = sim:positions(membrane)
  local cx = 0
  for _, p in ipairs(x) do cx = cx + p[1] / #x end
  local plus = cells:select{ cell = 1, fraction = 0.1, axis = "x", side = "max" }
  local minus = cells:select{ cell = 1, fraction = 0.1, axis = "x", side = "min" }
  local arm = 0
  for _, k in ipairs(plus) do arm = arm + (x[k][1] - cx) / #plus end
  for _, k in ipairs(minus) do arm = arm - (x[k][1] - cx) / #minus end
  cells:apply_force(1, plus, { 0, force, 0 })
  cells:apply_force(1, minus, { 0, -force, 0 })
  local steps = math.floor(0.4 / dt + 0.5)
  sim:run(steps // 4)  -- the turn's transient: the friction over the inertia, about 0.01
  local angle, before, t0 = 0, sim:positions(membrane), sim.time
  sim:every(math.max(1, steps // 400), function()
    local now = sim:positions(membrane)
    angle, before = angle + turn(before, now), now
  end)
  sim:run(steps - steps // 4)
  return angle / (sim.time - t0), force * arm
end

local function friction(integration, dt)
  local omega, torque = spin(integration, dt, 2.0)
  local thermal = spin(integration, dt, 0.0)
  local value = torque / (omega - thermal)
  print(string.format("%-6s dt %-7g gamma^T (2/m) dt %.3f: rotational friction %.0f (torque %.3f, omega %.3g)",
                      integration, dt, params.gamma_T * 2 * dt, value, torque, omega - thermal))
  return value
end

local force = friction("verlet", 0.00005)
local exactSmall = friction("exact", 0.0001)
local exactUsual = friction("exact", 0.002)
local implicitUsual = friction("implicit", 0.002)
local implicitLarge = friction("implicit", 0.004)
print(string.format("exact at dt 0.0001: %.4f of the force's; at dt 0.002: %.4f; implicit at dt 0.002: %.4f, at 0.004: %.4f",
                    exactSmall / force, exactUsual / force, implicitUsual / force, implicitLarge / force))
assert(math.abs(exactSmall / force - 1) < 0.03, "the exact sweep at dt 0.0001 against the force: " .. exactSmall / force)
assert(math.abs(implicitUsual / force - 1) < 0.03, "the implicit solve at dt 0.002 against the force: " .. implicitUsual / force)
assert(math.abs(implicitLarge / force - 1) < 0.03, "the implicit solve at dt 0.004 against the force: " .. implicitLarge / force)
assert(exactUsual / force > 0.50 and exactUsual / force < 0.65,
       "the exact sweep's friction at dt 0.002 left the window the warning states: " .. exactUsual / force)
