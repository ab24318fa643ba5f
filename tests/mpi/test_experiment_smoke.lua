-- An experiment's smoke run under mpirun against the same run on one rank: the experiment script
-- unchanged, its CSV rows the one-rank run's.
--
--   mpirun -np 2 hemodpd tests/mpi/test_experiment_smoke.lua EXPERIMENT CSV ONE_RANK_FOLDER [FILE | word=W ...]
--
-- runs scripts/experiments/EXPERIMENT.lua in smoke mode into out_mpi_EXPERIMENT_<ranks> and
-- compares its CSV with the one in ONE_RANK_FOLDER (written by the experiment's outputs test,
-- tests/bindings/test_EXPERIMENT_outputs.lua, on one rank): the same header, every number
-- within 1e-6 relative (the decomposed run follows the one-rank run to round-off over a smoke
-- run's steps; bounce-back on membranes may depart by a little more), and the pictures and
-- files the outputs test asks for written once.
local hd = require "hemodpd"
local here = debug.getinfo(1, "S").source:match("^@(.*)/tests/mpi/[^/]+$") or "."
local experiment, csv, reference = arg[1], arg[2], arg[3]
assert(experiment and csv and reference, "usage: test_experiment_smoke.lua EXPERIMENT CSV ONE_RANK_FOLDER")
local ranks = hd.mpi.size()
assert(ranks > 1, "run under mpirun -np 2 or more")
local out = "out_mpi_" .. experiment .. "_" .. ranks
-- the files the outputs test asks for, and `word=W`: a word given to the experiment (the one-rank
-- run in ONE_RANK_FOLDER was made with the same)
local files, words = {}, {}
for _, a in ipairs{ table.unpack(arg, 4) } do
  local w = a:match("^word=(.+)$")
  if w then words[#words + 1] = w else files[#files + 1] = a end
end

local readCsv = dofile(here .. "/tests/bindings/read_csv.lua")

local saved = arg
arg = { out, "smoke", table.unpack(words) }
dofile(here .. "/scripts/experiments/" .. experiment .. ".lua")
arg = saved
hd.mpi.barrier()

local headerCut, _, cut, commentsCut = readCsv(out .. "/" .. csv)
local headerOne, _, one, commentsOne = readCsv(reference .. "/" .. csv)
assert(table.concat(commentsCut, "\n") == table.concat(commentsOne, "\n"), "the comment lines differ")
assert(headerCut == headerOne, "headers differ:\n" .. headerCut .. "\n" .. headerOne)
assert(#cut == #one and #cut > 0, #cut .. " rows over the ranks, " .. #one .. " on one rank")
local names = {}
for name in headerOne:gmatch("[^,]+") do names[#names + 1] = name end
local worst = 0
for r = 1, #one do
  assert(#cut[r] == #one[r], "row " .. r .. ": the number of values differs")
  for k = 1, #one[r] do
    local a, b = tonumber(cut[r][k]), tonumber(one[r][k])
    if a and b then
      local d = math.abs(a - b) / math.max(1e-12, math.abs(b))
      if math.abs(a - b) > 1e-12 then worst = math.max(worst, d) end
      assert(d < 1e-6 or math.abs(a - b) < 1e-12,
             string.format("row %d, %s: %s over %d ranks, %s on one", r, names[k] or tostring(k),
                           cut[r][k], ranks, one[r][k]))
    else
      assert(cut[r][k] == one[r][k], "row " .. r .. ", value " .. k .. ": " .. cut[r][k] .. " against " .. one[r][k])
    end
  end
end
for _, path in ipairs(files) do
  local f = io.open(out .. "/" .. path, "rb")
  assert(f, "missing " .. out .. "/" .. path)
  f:close()
end
print(string.format("%s smoke on %d ranks: %d rows of %s as on one rank (largest relative difference %.2g)",
                    experiment, ranks, #one, csv, worst))
