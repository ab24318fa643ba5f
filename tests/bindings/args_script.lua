-- used by check_cli.cmake: prints its arguments and a global set with -e
print("script " .. arg[0]:match("[^/]*$") .. " args " .. table.concat(arg, ",") .. " n " .. select("#", ...))
print("from -e " .. tostring(preset))
