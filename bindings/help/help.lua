-- The help system: help(x), tab completion and the manual's API page, all from one source
-- (bindings/help/api.lua). Loaded once by luaopen_hemodpd with the module table, the API
-- source and the C++ nearest-name function; it adds hd.help, hd.complete, hd.api_markdown,
-- hd.api_names and makes an unknown name of the module an error that suggests the nearest.
local hd, api, nearest = ...

-- ---- the registered functions: "hd.x.y" for the module, "Type:method" for objects
local registry = debug.getregistry()
local typeNames = {} -- "Simulation", ...
for key, value in pairs(registry) do
  if type(key) == "string" and key:match("^hemodpd%.") and type(value) == "table" then
    typeNames[#typeNames + 1] = key:sub(9)
  end
end
table.sort(typeNames)

local function methodsOf(typeName)
  local mt = registry["hemodpd." .. typeName]
  return mt and mt.__methods or {}
end

local nameOfFunction = {} -- function value -> registered name
local registered = {}     -- name -> "function" | "method" | "value"
for _, t in ipairs(typeNames) do
  for m, f in pairs(methodsOf(t)) do nameOfFunction[f] = t .. ":" .. m end
end
local function walkModule(t, prefix, seen)
  for key, value in pairs(t) do
    if type(key) == "string" then
      if type(value) == "function" then
        nameOfFunction[value] = nameOfFunction[value] or prefix .. key
        registered[prefix .. key] = "function"
      elseif type(value) == "string" or type(value) == "number" then
        registered[prefix .. key] = "value"  -- (hd.version, hd.share_dir)
      elseif type(value) == "table" and not seen[value] then
        seen[value] = true
        walkModule(value, prefix .. key .. ".", seen)
      end
    end
  end
end

-- ---- the documented names: entries by name, sections in order
local entriesByName = {} -- name -> list of entries
local sectionOf = {}     -- entry -> section
for _, section in ipairs(api) do
  for _, entry in ipairs(section) do
    sectionOf[entry] = section
    for _, name in ipairs(entry) do
      local list = entriesByName[name] or {}
      list[#list + 1] = entry
      entriesByName[name] = list
    end
  end
end

local function summaryOf(entry, name)
  if type(entry.summary) == "table" then return entry.summary[name] or "" end
  return entry.summary or ""
end

-- fields (documented "Type.field") per type, for completion and the unknown-name errors
local fieldsOf = {}
for name in pairs(entriesByName) do
  local typeName, field = name:match("^(%u%w*)%.([%w_]+)$")
  if typeName then
    fieldsOf[typeName] = fieldsOf[typeName] or {}
    fieldsOf[typeName][field] = true
  end
end

-- ---- text for the terminal: backticks dropped, wrapped at 96 columns
local function plain(text) return (text:gsub("`", "")) end

local function wrap(text, indent, width)
  width = width or 96
  local out, line = {}, indent
  for word in plain(text):gmatch("%S+") do
    if #line + #word + 1 > width and #line > #indent then
      out[#out + 1] = line
      line = indent .. word
    elseif #line == #indent then
      line = line .. word
    else
      line = line .. " " .. word
    end
  end
  if #line > #indent then out[#out + 1] = line end
  return table.concat(out, "\n")
end

local function suggest(name, candidates)
  local near = nearest(name, candidates)
  if #near == 0 then return "" end
  return "; did you mean '" .. table.concat(near, "' or '") .. "'?"
end

local function sortedKeys(t)
  local keys = {}
  for k in pairs(t) do if type(k) == "string" then keys[#keys + 1] = k end end
  table.sort(keys)
  return keys
end

-- the text of one name: each of its entries' call and description
local function describeName(name)
  local parts = {}
  for _, entry in ipairs(entriesByName[name]) do
    parts[#parts + 1] = plain(entry.call) .. "\n" .. wrap(entry.text, "  ")
  end
  local section = sectionOf[entriesByName[name][1]]
  parts[#parts + 1] = "(section '" .. section.title .. "' of docs/api.md)"
  return table.concat(parts, "\n")
end

-- an object's methods and fields, each with one line
local function describeType(typeName)
  local lines = { typeName .. " (hd.help('" .. typeName .. ":method') for one in full)" }
  local fields = sortedKeys(fieldsOf[typeName] or {})
  if #fields > 0 then
    lines[#lines + 1] = "fields:"
    for _, f in ipairs(fields) do
      local name = typeName .. "." .. f
      lines[#lines + 1] = string.format("  .%-22s %s", f, summaryOf(entriesByName[name][1], name))
    end
  end
  lines[#lines + 1] = "methods:"
  for _, m in ipairs(sortedKeys(methodsOf(typeName))) do
    local name = typeName .. ":" .. m
    local list = entriesByName[name]
    lines[#lines + 1] = string.format("  :%-22s %s", m, list and summaryOf(list[1], name) or "")
  end
  return table.concat(lines, "\n")
end

-- a module table (hd, hd.mesh, hd.walls): its functions with one line each
local function describeModule(t, prefix)
  local lines = {}
  for _, key in ipairs(sortedKeys(t)) do
    local value, name = t[key], prefix .. key
    if type(value) == "function" then
      local list = entriesByName[name]
      lines[#lines + 1] = string.format("  %-26s %s", name, list and summaryOf(list[1], name) or "")
    elseif type(value) == "table" then
      lines[#lines + 1] = string.format("  %-26s (functions: help(%s))", name .. ".*", name)
    end
  end
  return table.concat(lines, "\n")
end

local function overview()
  local lines = {
    "hemodpd " .. hd.version .. ": help(x) for a function, an object or a name",
    "  help(hd.Simulation), help(sim), help(sim.fill), help('fill'), help('Cells')",
    "Tab completes names (hd.mesh.<Tab>, sim:<Tab>). The same texts: docs/api.md.",
    "sections:",
  }
  for _, section in ipairs(api) do
    local names = {}
    for _, entry in ipairs(section) do
      for _, name in ipairs(entry) do
        if not name:match("^%u%w*[.:]") then names[#names + 1] = name end
      end
    end
    if #names > 0 then
      lines[#lines + 1] = wrap(section.title .. ": " .. table.concat(names, ", "), "  ")
    else
      lines[#lines + 1] = "  " .. section.title .. ": help('" .. section.title .. "')"
    end
  end
  lines[#lines + 1] = wrap("objects (help('Name')): " .. table.concat(typeNames, ", "), "")
  return table.concat(lines, "\n")
end

-- the names a string can mean: exact, a type, a section, or a short name ("fill")
local function describeString(text)
  if entriesByName[text] then return describeName(text) end
  local bare = text:gsub("^hd%.", "")
  if registry["hemodpd." .. bare] then return describeType(bare) end
  for _, section in ipairs(api) do
    if section.title:lower() == text:lower() then
      local lines = { section.title .. ":" }
      for _, entry in ipairs(section) do
        for _, name in ipairs(entry) do
          lines[#lines + 1] = string.format("  %-30s %s", name, summaryOf(entry, name))
        end
      end
      return table.concat(lines, "\n")
    end
  end
  -- a short name ("fill", "gyr"): the names that end with it, else those it begins
  local short = text:match("[.:]([%w_]+)$") or text
  local found, begun, shortNames = {}, {}, {}
  for name in pairs(entriesByName) do
    local tail = name:match("[.:]([%w_]+)$") or name
    if tail == short then found[#found + 1] = name end
    if tail:sub(1, #short) == short then begun[#begun + 1] = name end
    shortNames[#shortNames + 1] = tail
  end
  table.sort(found)
  table.sort(begun)
  if #found == 0 and #begun == 1 then found = begun end
  if #found == 1 then return describeName(found[1]) end
  if #found > 1 then
    local parts = {}
    for _, name in ipairs(found) do parts[#parts + 1] = describeName(name) end
    return table.concat(parts, "\n\n")
  end
  if #begun > 1 then
    local lines = { "names that begin with '" .. short .. "':" }
    for _, name in ipairs(begun) do
      lines[#lines + 1] = string.format("  %-30s %s", name, summaryOf(entriesByName[name][1], name))
    end
    return table.concat(lines, "\n")
  end
  for _, t in ipairs(typeNames) do shortNames[#shortNames + 1] = t end
  return "no help for '" .. text .. "'" .. suggest(short, shortNames)
end

-- help(x): prints what x is and does
local function helpText(x)
  if x == nil or x == hd then return overview() end
  if type(x) == "string" then return describeString(x) end
  if type(x) == "function" then
    local name = nameOfFunction[x]
    if name and entriesByName[name] then return describeName(name) end
    if name then return name .. " (no help text)" end
    return "a Lua function (not part of hemodpd)"
  end
  if type(x) == "userdata" then
    local mt = getmetatable(x)
    local name = type(mt) == "table" and rawget(mt, "__name")
    if type(name) == "string" and name:match("^hemodpd%.") then return describeType(name:sub(9)) end
  end
  if type(x) == "table" then
    for prefix, t in pairs({ ["hd.mesh."] = hd.mesh, ["hd.walls."] = hd.walls }) do
      if x == t then return describeModule(t, prefix) end
    end
    local keys = sortedKeys(x)
    return "a table with keys: " .. (#keys > 0 and table.concat(keys, ", ") or "(none with string names)")
  end
  return "a " .. type(x) .. " value"
end

local function help(x) print(helpText(x)) end

-- ---- completion: the word before the cursor ("hd.mesh.bi", "sim:fi", "pri") -> full words
local keywords = { "and", "break", "do", "else", "elseif", "end", "false", "for", "function",
                   "goto", "if", "in", "local", "nil", "not", "or", "repeat", "return", "then",
                   "true", "until", "while" }

local function complete(word)
  local head, sep, partial = word:match("^(.-)([.:])([%w_]*)$")
  local candidates = {}
  if not head then
    partial = word
    for k in pairs(_G) do candidates[#candidates + 1] = k end
    for _, k in ipairs(keywords) do candidates[#candidates + 1] = k end
    head, sep = "", ""
  else
    -- resolve the head through plain names only (no code runs but metamethods of our objects)
    local value = _G
    for part in (head .. "."):gmatch("([^.:]*)[.:]") do
      if not part:match("^[%a_][%w_]*$") then return {} end
      local ok, v = pcall(function() return value[part] end)
      if value == _G and part == "hd" and v == nil then ok, v = true, hd end -- hd as a local
      if not ok or v == nil then return {} end
      value = v
    end
    if type(value) == "table" and sep == "." then
      for k in pairs(value) do candidates[#candidates + 1] = k end
      local mt = getmetatable(value)
      if type(mt) == "table" and type(rawget(mt, "__names")) == "table" then
        for k in pairs(mt.__names) do candidates[#candidates + 1] = k end
      end
    elseif type(value) == "userdata" then
      local mt = getmetatable(value)
      local name = type(mt) == "table" and rawget(mt, "__name")
      if type(name) == "string" and name:match("^hemodpd%.") then
        local typeName = name:sub(9)
        for k in pairs(methodsOf(typeName)) do candidates[#candidates + 1] = k end
        if sep == "." then
          for k in pairs(fieldsOf[typeName] or {}) do candidates[#candidates + 1] = k end
        end
      end
    elseif type(value) == "string" and sep == ":" then
      for k in pairs(string) do candidates[#candidates + 1] = k end
    elseif type(value) == "table" and sep == ":" then
      for k, v in pairs(value) do
        if type(v) == "function" then candidates[#candidates + 1] = k end
      end
    end
  end
  local out, seen = {}, {}
  for _, k in ipairs(candidates) do
    if type(k) == "string" and k:match("^[%a_][%w_]*$") and k:sub(1, #partial) == partial
       and not seen[k] then
      seen[k] = true
      out[#out + 1] = head .. sep .. k
    end
  end
  table.sort(out)
  return out
end

-- ---- the manual's API page (docs/api.md), generated from the same source
local function markdown()
  local lines = {
    "# API reference",
    "",
    "Generated from `bindings/help/api.lua`, the source of the REPL's `help` too (do not edit",
    "this page: edit that file and run `build/hemodpd -e 'io.write(hd.api_markdown())' > docs/api.md`).",
    "`bindings.test_help` fails when the two differ.",
    "",
  }
  for _, section in ipairs(api) do
    lines[#lines + 1] = "- [" .. section.title .. "](#" ..
        section.title:lower():gsub("[^%w%s-]", ""):gsub("%s", "-") .. ")"
  end
  for _, section in ipairs(api) do
    lines[#lines + 1] = ""
    lines[#lines + 1] = "## " .. section.title
    lines[#lines + 1] = ""
    if section.intro then
      lines[#lines + 1] = section.intro
      lines[#lines + 1] = ""
    end
    lines[#lines + 1] = "| call | what it does |"
    lines[#lines + 1] = "| --- | --- |"
    for _, entry in ipairs(section) do
      local call = "`" .. entry.call:gsub("|", "\\|") .. "`"
      lines[#lines + 1] = "| " .. call .. " | " .. entry.text:gsub("|", "\\|"):gsub("\n", " ") .. " |"
    end
  end
  return table.concat(lines, "\n") .. "\n"
end

-- ---- what the test compares: registered against documented names
local function apiNames()
  walkModule(hd, "hd.", {})
  local reg = {}
  for name in pairs(registered) do reg[#reg + 1] = name end
  for _, t in ipairs(typeNames) do
    for m in pairs(methodsOf(t)) do reg[#reg + 1] = t .. ":" .. m end
  end
  local doc = {}
  for name in pairs(entriesByName) do doc[#doc + 1] = name end
  table.sort(reg)
  table.sort(doc)
  return { registered = reg, documented = doc }
end

hd.help = help
hd.help_text = helpText
hd.complete = complete
hd.api_markdown = markdown
hd.api_names = apiNames
walkModule(hd, "hd.", {})

-- fields of each type for the C++ unknown-name error
for typeName, fields in pairs(fieldsOf) do
  local mt = registry["hemodpd." .. typeName]
  if mt then rawset(mt, "__fields", fields) end
end

-- an unknown name of the module or its sub-tables is an error with the nearest names
local function guard(t, label)
  setmetatable(t, { __index = function(_, key)
    error(string.format("%s has no field '%s'%s", label, tostring(key),
                        suggest(tostring(key), sortedKeys(t))), 2)
  end })
end
guard(hd, "hd")
guard(hd.mesh, "hd.mesh")
guard(hd.walls, "hd.walls")
