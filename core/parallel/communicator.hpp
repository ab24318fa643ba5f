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
#include <functional>
#include <string>
#include <vector>

namespace hemo::parallel {

// Starts MPI if launched under mpirun (call once, first thing in main); safe to call without.
void initialize(int& argc, char**& argv);
// Ends MPI if it was started (at a normal exit).
void finalize();
// Over several ranks, ends every rank at once with this exit code (an error on one rank would
// otherwise leave the others waiting in a collective); on one rank it does nothing (the caller
// returns from main). Only the executable calls it, never the library.
void abortAll(int code);
// Whether this build was compiled with MPI.
bool compiledWithMpi();

int rank();
int size();
inline bool decomposed() {
  return size() > 1;
}
void barrier();

// Sums n values over all ranks, in place.
void sum(double* values, int n);
void sum(long long* values, int n);
// True on every rank when true on any.
bool any(bool flag);

// Every rank sends bytes[r] to rank r and receives what each rank sent it, concatenated in rank
// order into `received`; `from[r]` is where rank r's part starts (size() + 1 offsets).
// `expected`, when given, holds the byte count each rank sends here (known to both sides, as
// between two list builds): the exchange of the counts is then left out.
void exchangeBytes(const std::vector<std::vector<uint8_t>>& send, std::vector<uint8_t>& received,
                   std::vector<size_t>& from, const std::vector<size_t>* expected = nullptr);
// Every rank's bytes, concatenated in rank order, on every rank.
std::vector<uint8_t> gatherBytes(const std::vector<uint8_t>& mine);
namespace detail {
// Values to bytes and back, for the gathers below.
template <typename T>
std::vector<uint8_t> bytesOf(const std::vector<T>& values) {
  std::vector<uint8_t> bytes(values.size() * sizeof(T));
  if (!values.empty()) std::memcpy(bytes.data(), values.data(), bytes.size());
  return bytes;
}
template <typename T>
std::vector<T> valuesOf(const std::vector<uint8_t>& bytes) {
  std::vector<T> values(bytes.size() / sizeof(T));
  if (!values.empty()) std::memcpy(values.data(), bytes.data(), values.size() * sizeof(T));
  return values;
}
}  // namespace detail

// Every rank's values, concatenated in rank order, on every rank.
template <typename T>
std::vector<T> gatherAll(const std::vector<T>& mine) {
  if (size() == 1) return mine;
  return detail::valuesOf<T>(gatherBytes(detail::bytesOf(mine)));
}
// The same, on rank 0 only (the others get an empty vector): what a writer on rank 0 needs,
// without every rank holding the whole system.
std::vector<uint8_t> gatherBytesToRoot(const std::vector<uint8_t>& mine);
template <typename T>
std::vector<T> gatherToRoot(const std::vector<T>& mine) {
  if (size() == 1) return mine;
  return detail::valuesOf<T>(gatherBytesToRoot(detail::bytesOf(mine)));
}
// Rank 0's text on every rank.
void broadcast(std::string& text);
// Runs `work` on rank 0 only (a file written once); an error there is raised on every rank.
// Collective.
void onRoot(const std::function<void()>& work);

}  // namespace hemo::parallel
