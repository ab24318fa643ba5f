#pragma once
// HDF5 checkpoints: everything needed to continue a run bitwise (particles in their internal
// order with positions, velocities, forces, image counters, ids and species; step, time, seed,
// counters; species; membrane populations; each boundary's own state, e.g. a wall's image
// means), with a format version. The script rebuilds its set-up (species, interactions, cells,
// walls) and restores the state; a mismatch is a clear error, and so is a truncated, corrupted
// or foreign file: every dataset carries a checksum, the attributes a digest, and every value is
// checked (finite, inside the box, ids and counts consistent) before anything changes.
#include <string>

namespace hemo::system {
class Simulation;
}

namespace hemo::io {

// Version 2 adds a Fletcher32 checksum to every dataset and a digest of every attribute; a
// version 1 file (no checksums) still restores.
constexpr int kCheckpointVersion = 2;

// Written to a temporary name and renamed; re-sorts the particles first (see
// Simulation::settleForCheckpoint).
void writeCheckpoint(const std::string& path, system::Simulation& sim);
void readCheckpoint(const std::string& path, system::Simulation& sim);

}  // namespace hemo::io
