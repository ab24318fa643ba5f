-- The arguments and the provenance of an experiment script, the same for all of them:
--
--   local experiment = require "hemodpd.experiment"
--   local run = experiment.start{
--     name = "parachute", summary = "one line",
--     positional = { { "out", "out/parachute", "output folder" }, ... },
--     words = { quick = "what the word does", ... },        -- bare words after the positional
--     parameters = { { "diameter_um", 9, "um", "tube diameter", min = 0 }, ... },
--     seed = 31, threads = 0,     -- the rows every experiment has (threads 0: all cores)
--   }
--   if not run then return end           -- `help` as the first argument printed the list
--   ... run.out, run.words.quick, run.parameters.diameter_um ...
--   run:finish{ results = { ... } }     -- run.json again, with the wall time and the results
--
-- Arguments: the positional ones first (in order; a missing one takes its default), then bare
-- words and key=value parameters in any order. A value takes the type of its default: an
-- integer, a number, a string, a boolean (true/false), or a list of numbers (comma-separated,
-- "a,b,c"). An unknown key or word is an error that names the nearest known ones. `start`
-- writes <out>/run.json at once (status "running", so a run that dies is traced too) and
-- `finish` rewrites it (status "finished").
local hd = require "hemodpd"

local M = {}

local function typeOf(default)
  if math.type(default) == "integer" then return "integer" end
  if type(default) == "table" then return "list" end
  return type(default)
end

local function show(value)
  if type(value) == "table" then
    if #value == 0 then return "(none)" end
    local parts = {}
    for k, v in ipairs(value) do parts[k] = tostring(v) end
    return table.concat(parts, ",")
  end
  return tostring(value)
end

-- a key=value text as the default's type, or an error that says what was expected
local function convert(name, text, spec)
  local kind = typeOf(spec[2])
  local function bad(expected) error(string.format("%s: %s=%s: expected %s", M.current, name, text, expected), 0) end
  local value
  if kind == "integer" then
    value = math.tointeger(tonumber(text))
    if not value then bad("an integer") end
  elseif kind == "number" then
    value = tonumber(text)
    if not value or value ~= value then bad("a number") end
  elseif kind == "boolean" then
    if text == "true" then value = true elseif text == "false" then value = false else bad("true or false") end
  elseif kind == "list" then
    value = {}
    for item in (text .. ","):gmatch("([^,]*),") do
      local x = tonumber(item)
      if not x then bad("a comma-separated list of numbers") end
      value[#value + 1] = math.tointeger(x) or x
    end
    if #value == 0 then bad("at least one number") end
  else
    value = text
  end
  local items = type(value) == "table" and value or { value }
  for _, x in ipairs(items) do
    if type(x) == "number" then
      if spec.min and x < spec.min then bad("a value of at least " .. spec.min) end
      if spec.above and x <= spec.above then bad("a value above " .. spec.above) end
      if spec.max and x > spec.max then bad("a value of at most " .. spec.max) end
    end
  end
  if spec.choices then
    local ok = false
    for _, c in ipairs(spec.choices) do ok = ok or c == value end
    if not ok then bad("one of " .. table.concat(spec.choices, ", ")) end
  end
  return value
end

-- The spec with its standard parameters: `seed = N` and `threads = N` (0: all cores) add the
-- rows every experiment has; a positional `{ name, parameter = true }` is the parameter of that
-- name given by position.
local function withStandardRows(spec)
  if spec.seed == nil and spec.threads == nil then return spec end
  local full = {}
  for k, v in pairs(spec) do full[k] = v end
  full.parameters = { table.unpack(spec.parameters or {}) }
  if spec.seed ~= nil then
    full.parameters[#full.parameters + 1] = { "seed", spec.seed, "", "random seed", min = 0 }
  end
  if spec.threads ~= nil then
    full.parameters[#full.parameters + 1] = { "threads", spec.threads, "", "threads (0: all cores)", min = 0 }
  end
  full.seed, full.threads = nil, nil
  return full
end

-- the text `help` prints
function M.usage(spec)
  spec = withStandardRows(spec)
  local lines = { spec.name .. ": " .. (spec.summary or "") }
  local words = {}
  for _, p in ipairs(spec.positional or {}) do words[#words + 1] = "[" .. p[1] .. "]" end
  lines[#lines + 1] = "usage: hemodpd " .. (spec.script or (spec.name .. ".lua")) .. " " ..
      table.concat(words, " ") .. " [word ...] [key=value ...]"
  if spec.positional and #spec.positional > 0 then
    lines[#lines + 1] = "positional (in order):"
    for _, p in ipairs(spec.positional) do
      if p.parameter then
        lines[#lines + 1] = string.format("  %-36s as %s= below", p[1], p[1])
      else
        lines[#lines + 1] = string.format("  %-36s %s (default %s)", p[1], p[3] or "", show(p[2]))
      end
    end
  end
  local wordNames = {}
  for w in pairs(spec.words or {}) do wordNames[#wordNames + 1] = w end
  table.sort(wordNames)
  if #wordNames > 0 then
    lines[#lines + 1] = "words:"
    for _, w in ipairs(wordNames) do lines[#lines + 1] = string.format("  %-36s %s", w, spec.words[w]) end
  end
  if spec.parameters and #spec.parameters > 0 then
    lines[#lines + 1] = "parameters (key=value; the default, its unit):"
    for _, p in ipairs(spec.parameters) do
      local unit = (p[3] and p[3] ~= "") and (" " .. p[3]) or ""
      local key = p[1] .. "=" .. show(p[2]) .. unit
      lines[#lines + 1] = string.format("  %-36s %s", key, p[4] or "")
    end
  end
  return table.concat(lines, "\n")
end

-- Reads the arguments (`args`, the script's global arg by default); nil after printing the
-- usage when the first argument is `help` (or -h, --help).
function M.start(spec)
  assert(type(spec) == "table" and spec.name, "experiment.start: give a table with a name")
  spec = withStandardRows(spec)
  M.current = spec.name
  local args = spec.args or arg or {}
  if args[1] == "help" or args[1] == "-h" or args[1] == "--help" then
    print(M.usage(spec))
    return nil
  end
  local byName, known = {}, {}
  for _, p in ipairs(spec.parameters or {}) do
    byName[p[1]] = p
    known[#known + 1] = p[1]
  end
  for w in pairs(spec.words or {}) do known[#known + 1] = w end
  table.sort(known)
  local function unknown(what, name)
    local near = hd.nearest_names(name, known)
    error(string.format("%s: unknown %s '%s'%s (help as the first argument lists them)", spec.name, what, name,
                        #near > 0 and ("; did you mean '" .. table.concat(near, "' or '") .. "'?") or ""), 0)
  end
  local run = { name = spec.name, words = {}, parameters = {}, given = {}, spec = spec }
  for _, p in ipairs(spec.parameters or {}) do run.parameters[p[1]] = p[2] end
  for w in pairs(spec.words or {}) do run.words[w] = false end
  local positional = spec.positional or {}
  -- a positional's own spec: itself, or the parameter it gives by position
  local function specOf(p) return p.parameter and assert(byName[p[1]], "no parameter " .. p[1]) or p end
  local byPosition = {}  -- parameters given by position (a key=value of the same name wins)
  local k, used = 1, 0
  -- positional arguments: up to their count, and not a word or key=value
  while k <= #args and used < #positional do
    local a = args[k]
    if a:find("=", 1, true) or (spec.words and spec.words[a]) then break end
    -- a later positional's choice in an earlier place ("parachute.lua smoke"): the earlier
    -- ones were left out, which would take the word for, say, the output folder
    for j = used + 2, #positional do
      for _, choice in ipairs(specOf(positional[j]).choices or {}) do
        if a == choice and not specOf(positional[used + 1]).choices then
          error(string.format("%s: '%s' is a %s; give the %s first (help lists the arguments)", spec.name, a,
                              positional[j][1], positional[used + 1][1]), 0)
        end
      end
    end
    used = used + 1
    local p = positional[used]
    local value = convert(p[1], a, specOf(p))
    if p.parameter then byPosition[p[1]] = value else run[p[1]] = value end
    k = k + 1
  end
  for j = used + 1, #positional do
    if not positional[j].parameter then run[positional[j][1]] = positional[j][2] end
  end
  for j = k, #args do
    local a = args[j]
    local key, text = a:match("^([%w_]+)=(.*)$")
    if key then
      if not byName[key] then unknown("parameter", key) end
      run.parameters[key] = convert(key, text, byName[key])
      run.given[key] = true
    elseif spec.words and spec.words[a] then
      run.words[a] = true
    else
      unknown("argument", a)
    end
  end
  for name, value in pairs(byPosition) do
    if not run.given[name] then run.parameters[name], run.given[name] = value, true end
  end
  run.started = hd.wall_clock()
  setmetatable(run, { __index = M.Run })
  run:write_info("running")
  return run
end

M.Run = {}

-- <out>/run.json: how the run was made (hd.run_info), the arguments and every parameter value
-- used, with its unit; `extra` adds fields (results, the simulation's seed, ...)
function M.Run:write_info(status, extra)
  if not self.out then return end
  local parameters, units = {}, {}
  for _, p in ipairs(self.spec.parameters or {}) do
    parameters[p[1]] = self.parameters[p[1]]
    if p[3] and p[3] ~= "" then units[p[1]] = p[3] end
  end
  local words = {}
  for w, on in pairs(self.words) do if on then words[#words + 1] = w end end
  table.sort(words)
  local positional = {}
  for _, p in ipairs(self.spec.positional or {}) do
    if not p.parameter then positional[p[1]] = self[p[1]] end
  end
  local info = hd.run_info{ sim = self.sim, parameters = parameters }
  info.experiment = self.name
  info.status = status
  info.units = next(units) and units or nil  -- an empty table would read as a JSON array
  info.words = words
  info.positional = next(positional) and positional or nil
  info.seed = info.seed or self.parameters.seed
  info.threads = info.threads or self.parameters.threads
  for key, value in pairs(extra or {}) do info[key] = value end
  hd.write_json(self.out .. "/run.json", info)
  self.info = info
end

-- A value as Lua source with every digit: numbers to 17 significant digits (NaN, infinities and
-- -0 kept), strings quoted, booleans; a table as its array part, then its named keys in sorted
-- order (the same table gives the same text). Anything else is an error that names where.
local function luaSource(v, where, depth)
  depth = depth or 0
  if type(v) == "number" then
    if v ~= v then  -- (0/0), as the reader computes it, or its negation: the sign kept
      local negative = string.format("%g", v):sub(1, 1) == "-"
      return negative == (string.format("%g", 0 / 0):sub(1, 1) == "-") and "(0/0)" or "-(0/0)"
    end
    if v == 0 and 1 / v < 0 then return "-0.0" end
    if v == math.huge then return "1/0" end
    if v == -math.huge then return "-1/0" end
    if math.type(v) == "integer" then return string.format("%d", v) end
    return string.format("%.17g", v)
  elseif type(v) == "string" then
    return string.format("%q", v)
  elseif type(v) == "boolean" then
    return tostring(v)
  elseif type(v) ~= "table" then
    error(string.format("write_table: %s is a %s (numbers, strings, booleans and tables only)", where, type(v)), 0)
  end
  if depth >= 32 then error(string.format("write_table: %s nests more than 32 tables deep (a cycle?)", where), 0) end
  local parts = {}
  for i, x in ipairs(v) do parts[i] = luaSource(x, where .. "[" .. i .. "]", depth + 1) end
  local keys = {}
  for k in pairs(v) do
    if type(k) == "string" then
      if not k:match("^[%a_][%w_]*$") then
        error(string.format("write_table: %s has the key %q, not a name", where, k), 0)
      end
      keys[#keys + 1] = k
    elseif not (math.type(k) == "integer" and k >= 1 and k <= #parts) then
      error(string.format("write_table: %s has the key %s (names and array indices only)", where, tostring(k)), 0)
    end
  end
  table.sort(keys)
  for _, k in ipairs(keys) do parts[#parts + 1] = k .. " = " .. luaSource(v[k], where .. "." .. k, depth + 1) end
  return "{ " .. table.concat(parts, ", ") .. " }"
end

-- Writes table t to path as `return { ... }` with every digit (luaSource above), through a
-- temporary name renamed over path, so that a reader never sees half a file; over several MPI
-- ranks, rank 0 writes. The folder must exist.
function M.write_table(path, t)
  local text = "return " .. luaSource(t, "the table") .. "\n"
  if hd.mpi.rank() > 0 then return end
  local tmp = path .. ".tmp"
  local f, err = io.open(tmp, "w")
  if not f then error("write_table: cannot write " .. tmp .. ": " .. tostring(err), 0) end
  local ok, werr = f:write(text)
  f:close()
  if not ok then
    os.remove(tmp)
    error("write_table: cannot write " .. tmp .. ": " .. tostring(werr), 0)
  end
  local renamed, rerr = os.rename(tmp, path)
  if not renamed then error("write_table: cannot rename " .. tmp .. " to " .. path .. ": " .. tostring(rerr), 0) end
end

-- whether a file can be opened for reading at path
function M.file_exists(path)
  local f = io.open(path, "r")
  if f then f:close() end
  return f ~= nil
end

-- Reads a table written by write_table (the file runs with no globals): the table, or nil and
-- what is wrong (no file, not Lua, not a table).
function M.read_table(path)
  if not M.file_exists(path) then return nil, path .. ": no such file" end
  local chunk, err = loadfile(path, "t", {})
  if not chunk then return nil, err end
  local ok, t = pcall(chunk)
  if not ok then return nil, tostring(t) end
  if type(t) ~= "table" then return nil, path .. " does not return a table" end
  return t
end

-- the numbers of a parameter table (hd.rbc_parameters' model parameters) for run.json
function M.numbers(t)
  local out = {}
  for k, v in pairs(t) do
    if type(k) == "string" and type(v) == "number" then out[k] = v end
  end
  return out
end

-- the threads parameter for hd.Simulation: nil (all cores) for 0
function M.Run:threads()
  local t = self.parameters.threads
  if t == nil or t == 0 then return nil end
  return t
end

-- a simulation whose seed, threads and step go into run.json
function M.Run:record(sim) self.sim = sim end

-- The membrane viscosity of a cell experiment from its words: "chapter" (eq. 3-4 as the chapter
-- writes it, the default), "central" (the word central_membrane_viscosity, a departure) or "none"
-- (no_membrane_viscosity, a departure); membrane_viscosity names the default. `also` lists the
-- experiment's other words that choose it (the parachute's viscosity, the force): at most one of
-- them all, or an error that names those given.
function M.Run:membrane_viscosity_form(also)
  local words = {}
  for _, w in ipairs(also or {}) do words[#words + 1] = w end
  for _, w in ipairs{ "membrane_viscosity", "no_membrane_viscosity", "central_membrane_viscosity" } do
    words[#words + 1] = w
  end
  local given = {}
  for _, w in ipairs(words) do
    if self.words[w] then given[#given + 1] = w end
  end
  if #given > 1 then error("give only one of " .. table.concat(given, " and "), 0) end
  if self.words.no_membrane_viscosity then return "none" end
  if self.words.central_membrane_viscosity then return "central" end
  return "chapter"
end

-- How a cell experiment integrates its membrane viscosity at the usual step, from its words
-- (add_cells' viscosity_integration): "implicit", each cell's network solved at once, which
-- keeps the whole of eq. (3)'s friction (the default since 2026-12-25; the word
-- implicit_membrane_viscosity kept so that older commands run), or "exact", edge by edge (the
-- word edge_sweep_membrane_viscosity, a departure: the default of 2026-12-24, which realises 0.57
-- of a cell's rotational friction at dt 0.002; docs/cells.md).
M.implicit_word = "solve each cell's edge network at once (add_cells' viscosity_integration = \"implicit\"), which keeps the whole of eq. (3)'s membrane viscosity at this step: the default since 2026-12-25, the word kept so that older commands run"
M.edge_sweep_word = "integrate the membrane viscosity edge by edge instead (add_cells' viscosity_integration = \"exact\"), a departure: the default of 2026-12-24, which at dt 0.002 realises only 0.57 of a cell's rotational friction and about 0.6 of its strain viscosity (a third in the central form; docs/cells.md)"
function M.Run:membrane_viscosity_integration()
  if self.words.edge_sweep_membrane_viscosity and self.words.implicit_membrane_viscosity then
    error("give only one of edge_sweep_membrane_viscosity and implicit_membrane_viscosity", 0)
  end
  return self.words.edge_sweep_membrane_viscosity and "exact" or "implicit"
end

-- The integration of the membrane viscosity at the usual step runs on one MPI rank: over
-- several, an error before anything runs that names the word that runs without it.
function M.Run:exact_sweep_on_one_rank()
  if hd.mpi.size() > 1 then
    error("the membrane viscosity is integrated cell by cell at the usual step, which runs on one MPI rank only: " ..
          "give no_membrane_viscosity to run over " .. hd.mpi.size() .. " ranks", 0)
  end
end

function M.Run:finish(extra)
  self:write_info("finished", extra)
end

return M
