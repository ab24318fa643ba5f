-- Fingerprint of a trajectory with cells: blood in a 10 um tube at Ht 0.45 (the blood-tube
-- benchmark's set-up at D = 10) run for N steps, then every position and velocity written with
-- 17 digits, so that two builds (or thread counts) can be compared with cmp or md5sum:
--
--   hemodpd tests/benchmarks/fingerprint_blood.lua [threads] [steps] [file] [membrane_viscosity]
--                                                   (1, 3000, state.txt)
--
-- The word membrane_viscosity adds the chapter's membrane viscosity, integrated by the edge sweep
-- (the blood-tube experiment's default of 2026-12-24, its departure edge_sweep_membrane_viscosity
-- since); without it, the cells have none (the set-up's default).
-- A change that should not alter results must leave the file the same.
local threads = tonumber(arg[1]) or 1
local steps = tonumber(arg[2]) or 3000
local out = arg[3] or "state.txt"
local withViscosity = arg[4] == "membrane_viscosity"
if arg[4] and not withViscosity then error("the fourth argument can only be membrane_viscosity, got " .. arg[4], 0) end
local b = dofile((arg[0]:match("^(.*/)") or "./") .. "blood_in_tube.lua")(10, 0.45, threads, withViscosity and "exact")
local sim, plasma, cytosol, membrane = b.sim, b.plasma, b.cytosol, b.membrane
sim:run(steps)
local f = io.open(out, "w")
for _, s in ipairs{ plasma, cytosol, membrane } do
  for _, p in ipairs(sim:unwrapped_positions(s)) do f:write(string.format("%.17g %.17g %.17g\n", p[1], p[2], p[3])) end
  for _, v in ipairs(sim:velocities(s)) do f:write(string.format("%.17g %.17g %.17g\n", v[1], v[2], v[3])) end
end
f:close()
