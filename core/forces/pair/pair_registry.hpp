#pragma once
// The registry of pair forces: one line per kind in pair_registry.cpp. sim:add_interaction,
// walls (which copy their fluid's pairs) and hd.pair_forces() read it.
#include <memory>
#include <string>
#include <vector>

#include "core/forces/pair/pair_force.hpp"

namespace hemo::forces {

struct PairForceEntry {
  const char* name;
  const char* summary;  // one line: what it is, which equation
  const char* keys;     // its keyword table, with defaults
  std::unique_ptr<PairForce> (*make)(int speciesCount);
};

const std::vector<PairForceEntry>& pairForceRegistry();
// The entry of that name; an unknown name is an error that lists the known ones.
const PairForceEntry& pairForceEntry(const std::string& name);

}  // namespace hemo::forces
