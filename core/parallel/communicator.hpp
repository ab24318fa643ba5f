#pragma once
// The MPI ranks of a run, behind one small interface: the rest of the code never includes
// mpi.h. A build without MPI, or a run not started by mpirun, is one rank (rank 0 of 1) and
// every collective below is then the identity.
//
// MPI is started only when the program was launched by an MPI launcher (mpirun sets
// OMPI_COMM_WORLD_SIZE, PMI_SIZE or PMIX_RANK): a plain `hemodpd` run does not pay for
// MPI_Init, and never needs an MPI daemon.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace hemo::parallel {

// Starts MPI if launched under mpirun (call once, first thing in main); safe to call without.
void initialize(int& argc, char**& argv);
// Ends MPI if it was started (at a normal exit).
void finalize();
// Ends every rank at once with this exit code (an error on one rank would otherwise leave the
// others waiting in a collective).
[[noreturn]] void abortAll(int code);
// Whether this build was compiled with MPI.
bool compiledWithMpi();

int rank();
int size();
inline bool decomposed() {
  return size() > 1;
}
void barrier();

// Sums (or takes the maximum of) n values over all ranks, in place.
void sum(double* values, int n);
void sum(long long* values, int n);
void maximum(double* values, int n);
// True on every rank when true on any.
bool any(bool flag);

// Every rank sends bytes[r] to rank r and receives what each rank sent it, concatenated in rank
// order into `received`; `from[r]` is where rank r's part starts (size() + 1 offsets).
void exchangeBytes(const std::vector<std::vector<uint8_t>>& send, std::vector<uint8_t>& received,
                   std::vector<size_t>& from);
// Every rank's bytes, concatenated in rank order, on every rank.
std::vector<uint8_t> gatherBytes(const std::vector<uint8_t>& mine);
// Every rank's values, concatenated in rank order, on every rank.
template <typename T>
std::vector<T> gatherAll(const std::vector<T>& mine) {
  if (size() == 1) return mine;
  std::vector<uint8_t> bytes(mine.size() * sizeof(T));
  if (!mine.empty()) std::memcpy(bytes.data(), mine.data(), bytes.size());
  const std::vector<uint8_t> all = gatherBytes(bytes);
  std::vector<T> out(all.size() / sizeof(T));
  if (!out.empty()) std::memcpy(out.data(), all.data(), out.size() * sizeof(T));
  return out;
}
// The same, on rank 0 only (the others get an empty vector): what a writer on rank 0 needs,
// without every rank holding the whole system.
std::vector<uint8_t> gatherBytesToRoot(const std::vector<uint8_t>& mine);
template <typename T>
std::vector<T> gatherToRoot(const std::vector<T>& mine) {
  if (size() == 1) return mine;
  std::vector<uint8_t> bytes(mine.size() * sizeof(T));
  if (!mine.empty()) std::memcpy(bytes.data(), mine.data(), bytes.size());
  const std::vector<uint8_t> all = gatherBytesToRoot(bytes);
  std::vector<T> out(all.size() / sizeof(T));
  if (!out.empty()) std::memcpy(out.data(), all.data(), out.size() * sizeof(T));
  return out;
}
// Rank 0's text on every rank.
void broadcast(std::string& text);

}  // namespace hemo::parallel
