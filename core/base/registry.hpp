#pragma once
// Lookup in the project's registries (pair forces, membrane terms, cell models): each is a
// vector of entries with a `name`; an unknown name is an error that lists the known ones.
#include <string>
#include <vector>

#include "core/base/error.hpp"

namespace hemo {

// "a, b, c": the names of the entries, in order.
template <typename Entry>
std::string registryNames(const std::vector<Entry>& entries) {
  std::string known;
  for (const auto& e : entries) known += (known.empty() ? "" : ", ") + std::string(e.name);
  return known;
}

// The entry called `name`; else "unknown <what> '<name>' (<listWord>: a, b, c)".
template <typename Entry>
const Entry& registryEntry(const std::vector<Entry>& entries, const std::string& name,
                           const char* what, const char* listWord) {
  for (const auto& e : entries)
    if (name == e.name) return e;
  fail("unknown ", what, " '", name, "' (", listWord, ": ", registryNames(entries), ")");
}

}  // namespace hemo
