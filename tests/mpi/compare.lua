-- What the tests in tests/mpi compare a decomposed run with the whole run by, loaded with
-- dofile(<this folder> .. "/compare.lua").
local compare = {}

-- The largest difference of any coordinate of two lists of points of the same length ({x, y,
-- z} each, as sim:positions() gives them).
function compare.largestDifference(x, y)
  assert(#x == #y, "counts differ: " .. #x .. " and " .. #y)
  local m = 0
  for i = 1, #x do
    for k = 1, #x[i] do m = math.max(m, math.abs(x[i][k] - y[i][k])) end
  end
  return m
end

-- Runs two simulations `steps` steps each (every rank the same calls) and returns the largest
-- difference of their positions.
function compare.runBoth(a, b, steps)
  a:run(steps)
  b:run(steps)
  return compare.largestDifference(a:positions(), b:positions())
end

return compare
