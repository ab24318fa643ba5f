-- An experiment over several ranks: its default, the chapter's membrane viscosity, is integrated
-- cell by cell (each cell's network solved at once) on one rank only, so the experiment stops
-- before it runs anything and names the word that runs it over several (no_membrane_viscosity).
--
--   mpirun -np 2 hemodpd tests/mpi/test_membrane_viscosity_refused.lua EXPERIMENT CSV
--
-- EXPERIMENT: blood_tube or parachute; CSV: the table a case or a run would have written.
local hd = require "hemodpd"
local here = debug.getinfo(1, "S").source:match("^@(.*)/tests/mpi/[^/]+$") or "."
assert(hd.mpi.size() > 1, "run under mpirun -np 2 or more")
local experiment, csv = arg[1], arg[2]
assert(experiment and csv, "usage: test_membrane_viscosity_refused.lua EXPERIMENT CSV")
local out = "out_mpi_" .. experiment .. "_membrane_viscosity"
arg = { out, "smoke" }
local ok, err = pcall(dofile, here .. "/scripts/experiments/" .. experiment .. ".lua")
assert(not ok, "the default ran over several ranks")
local expected = "runs on one MPI rank only: give no_membrane_viscosity to run over " .. hd.mpi.size() .. " ranks"
assert(tostring(err):find(expected, 1, true), tostring(err))
assert(not io.open(out .. "/" .. csv), "a run was made")
print(experiment .. " over " .. hd.mpi.size() .. " ranks: refused with the word named")
