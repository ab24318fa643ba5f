-- The help system: every registered function has a text and every text names something
-- registered; help(x) finds functions, objects and names; unknown names suggest the nearest;
-- completion; docs/api.md is the page the help source generates.
local hd = require "hemodpd"

local names = hd.api_names()
local documented, registered = {}, {}
for _, n in ipairs(names.documented) do documented[n] = true end
for _, n in ipairs(names.registered) do registered[n] = true end
assert(#names.registered > 120, "too few registered functions found: " .. #names.registered)
local missing, unknown = {}, {}
for n in pairs(registered) do if not documented[n] then missing[#missing + 1] = n end end
for n in pairs(documented) do
  local isField = n:match("^%u%w*%.[%w_]+$")
  if not isField and not registered[n] then unknown[#unknown + 1] = n end
end
table.sort(missing)
table.sort(unknown)
assert(#missing == 0, "registered but without help text: " .. table.concat(missing, ", "))
assert(#unknown == 0, "documented but not registered: " .. table.concat(unknown, ", "))

-- documented fields exist on real objects
local sim = hd.Simulation{ box = { 6, 6, 6 }, threads = 1 }
local water = sim:add_species{ name = "water", mass = 1 }
-- a small packing (a coarse cell, no wall) for the CellPacking fields
local coarse = hd.mesh.biconcave{ vertices = 60, relax = 10 }
local packing = hd.pack_cells{ mesh = coarse, box = { 12, 12, 12 }, count = 1, final_iterations = 20,
                               parameters = hd.rbc_parameters{ mesh = coarse, units = hd.Units{ length_um = 1,
                                 model_length = 1, temperature = 310, model_kBT = 0.0945, time = 1 } } }
local instances = { Simulation = sim, Species = water, CellPacking = packing }
for n in pairs(documented) do
  local typeName, field = n:match("^(%u%w*)%.([%w_]+)$")
  if typeName then
    local object = assert(instances[typeName], "no instance to check the field " .. n)
    assert(object[field] ~= nil, "documented field " .. n .. " is nil")
  end
end

local function contains(text, piece)
  assert(text:find(piece, 1, true), "expected '" .. piece .. "' in:\n" .. text)
end
local function lacks(text, piece)
  assert(not text:find(piece, 1, true), "did not expect '" .. piece .. "' in:\n" .. text)
end

-- help(x): a function, an object, a method, a short name, a module, a section
contains(hd.help_text(hd.Simulation), "hd.Simulation{box")
contains(hd.help_text(hd.Simulation), "dt = 0.01")
local simHelp = hd.help_text(sim)
contains(simHelp, ":fill")
contains(simHelp, "random particles of a species")
contains(simHelp, ".step")
contains(hd.help_text(sim.fill), "sim:fill{species, density or count, kBT}")
contains(hd.help_text("fill"), "sim:fill{")
contains(hd.help_text("Cells:gyration"), "eq. (10)")
contains(hd.help_text("gyr"), "cells:gyration(i")
contains(hd.help_text(hd.mesh), "hd.mesh.biconcave")
contains(hd.help_text("Walls and flows"), "hd.walls.cylinder")
contains(hd.help_text(water), ".mass")
contains(hd.help_text("gyraton"), "did you mean 'gyration'")
contains(hd.help_text(), "Simulation")
contains(hd.help_text(print), "not part of hemodpd")

-- unknown names: an error that names the type and the nearest names
local ok, err = pcall(function() return sim:fil{} end)
assert(not ok)
contains(err, "Simulation has no method 'fil'; did you mean 'fill'?")
ok, err = pcall(function() return sim.stpe end)
contains(err, "did you mean 'step'")
ok, err = pcall(function() return hd.Simulaton end)
contains(err, "hd has no field 'Simulaton'; did you mean 'Simulation'?")
ok, err = pcall(function() return hd.mesh.biconcav end)
contains(err, "did you mean 'biconcave'")
ok, err = pcall(function() return sim:zzzzqqq() end)
contains(err, "has no method or field 'zzzzqqq'")
lacks(err, "did you mean")

-- completion: module paths, methods after ':', fields after '.', globals
_G.sim_for_completion = sim
local function has(list, word)
  for _, w in ipairs(list) do if w == word then return true end end
  return false
end
local c = hd.complete("hd.mesh.bi")
assert(#c == 1 and c[1] == "hd.mesh.biconcave", "hd.mesh.bi -> " .. table.concat(c, " "))
assert(has(hd.complete("hd.Sim"), "hd.Simulation"))
c = hd.complete("sim_for_completion:fi")
assert(#c == 1 and c[1] == "sim_for_completion:fill", table.concat(c, " "))
assert(has(hd.complete("sim_for_completion:"), "sim_for_completion:run"))
assert(not has(hd.complete("sim_for_completion:"), "sim_for_completion:step"), "a field after ':'")
assert(has(hd.complete("sim_for_completion.st"), "sim_for_completion.step"))
assert(has(hd.complete("pri"), "print"))
assert(has(hd.complete("whi"), "while"))
assert(#hd.complete("nosuchglobal.x") == 0)
assert(#hd.complete("hd.mesh.zz") == 0)

-- the manual's API page is the one the source generates
local source = arg and arg[0] and arg[0]:match("^(.*)/tests/bindings/[^/]+$")
assert(source, "cannot find the source folder from " .. tostring(arg and arg[0]))
local f = io.open(source .. "/docs/api.md", "rb")
assert(f, "docs/api.md is missing")
local page = f:read("a")
f:close()
assert(page == hd.api_markdown(),
       "docs/api.md differs from bindings/help/api.lua: run build/hemodpd -e " ..
       "'io.write(require(\"hemodpd\").api_markdown())' > docs/api.md")
for _, section in ipairs({ "simulation", "running-callbacks-and-checkpoints", "meshes",
                           "units-and-cell-parameters", "cells", "walls-and-flows",
                           "output-and-pictures", "analysis", "help-and-run-information" }) do
  contains(page, "](#" .. section .. ")")
end
print("help: " .. #names.registered .. " registered, " .. #names.documented .. " documented")
