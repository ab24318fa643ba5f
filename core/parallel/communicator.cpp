#include "core/parallel/communicator.hpp"

#include <cstdlib>
#include <cstring>

#include "core/base/error.hpp"

#if defined(HEMODPD_HAVE_MPI)
#include <mpi.h>
#endif

namespace hemo::parallel {

namespace {
bool started = false;
int myRank = 0, ranks = 1;

bool launchedByMpirun() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK", "MPI_LOCALNRANKS"})
    if (std::getenv(name)) return true;
  return false;
}
}  // namespace

bool compiledWithMpi() {
#if defined(HEMODPD_HAVE_MPI)
  return true;
#else
  return false;
#endif
}

void initialize(int& argc, char**& argv) {
#if defined(HEMODPD_HAVE_MPI)
  if (started || !launchedByMpirun()) return;
  int provided = 0;
  // threads within a rank (OpenMP) never call MPI: the main thread does all communication
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  started = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &myRank);
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
#else
  (void)argc;
  (void)argv;
#endif
}

void finalize() {
#if defined(HEMODPD_HAVE_MPI)
  if (started) MPI_Finalize();
#endif
  started = false;
}

void abortAll(int code) {
#if defined(HEMODPD_HAVE_MPI)
  if (started && ranks > 1) MPI_Abort(MPI_COMM_WORLD, code);
#else
  (void)code;
#endif
}

int rank() {
  return myRank;
}
int size() {
  return ranks;
}

void barrier() {
#if defined(HEMODPD_HAVE_MPI)
  if (ranks > 1) MPI_Barrier(MPI_COMM_WORLD);
#endif
}

void sum(double* values, int n) {
#if defined(HEMODPD_HAVE_MPI)
  if (ranks > 1) MPI_Allreduce(MPI_IN_PLACE, values, n, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
#else
  (void)values;
  (void)n;
#endif
}

void sum(long long* values, int n) {
#if defined(HEMODPD_HAVE_MPI)
  if (ranks > 1) MPI_Allreduce(MPI_IN_PLACE, values, n, MPI_LONG_LONG, MPI_SUM, MPI_COMM_WORLD);
#else
  (void)values;
  (void)n;
#endif
}

bool any(bool flag) {
#if defined(HEMODPD_HAVE_MPI)
  if (ranks > 1) {
    int v = flag ? 1 : 0;
    MPI_Allreduce(MPI_IN_PLACE, &v, 1, MPI_INT, MPI_LOR, MPI_COMM_WORLD);
    return v != 0;
  }
#endif
  return flag;
}

void exchangeBytes(const std::vector<std::vector<uint8_t>>& send, std::vector<uint8_t>& received,
                   std::vector<size_t>& from, const std::vector<size_t>* expected) {
  if (send.size() != size_t(ranks)) fail("exchange: one buffer per rank expected");
  from.assign(ranks + 1, 0);
  if (ranks == 1) {
    received = send[0];
    from[1] = received.size();
    return;
  }
#if defined(HEMODPD_HAVE_MPI)
  // MPI counts are ints: a part over 2 GiB is refused rather than truncated
  std::vector<int> sendCount(ranks), recvCount(ranks), sendAt(ranks), recvAt(ranks);
  size_t total = 0;
  for (int r = 0; r < ranks; ++r) {
    if (send[r].size() > size_t(1) << 30) fail("exchange: a message over 1 GiB to rank ", r);
    sendCount[r] = static_cast<int>(send[r].size());
    sendAt[r] = static_cast<int>(total);
    total += send[r].size();
  }
  if (total > size_t(1) << 30) fail("exchange: over 1 GiB sent by one rank in one exchange");
  std::vector<uint8_t> packed(total);
  for (int r = 0; r < ranks; ++r)
    if (!send[r].empty()) std::memcpy(packed.data() + sendAt[r], send[r].data(), send[r].size());
  if (expected) {
    if (expected->size() != size_t(ranks)) fail("exchange: one expected size per rank");
    for (int r = 0; r < ranks; ++r) recvCount[r] = static_cast<int>((*expected)[r]);
  } else {
    MPI_Alltoall(sendCount.data(), 1, MPI_INT, recvCount.data(), 1, MPI_INT, MPI_COMM_WORLD);
  }
  size_t in = 0;
  for (int r = 0; r < ranks; ++r) {
    recvAt[r] = static_cast<int>(in);
    from[r] = in;
    in += size_t(recvCount[r]);
  }
  from[ranks] = in;
  received.resize(in);
  MPI_Alltoallv(packed.data(), sendCount.data(), sendAt.data(), MPI_BYTE, received.data(),
                recvCount.data(), recvAt.data(), MPI_BYTE, MPI_COMM_WORLD);
#endif
}

namespace {
// Every rank's bytes in rank order, on every rank or (toRoot) on rank 0 only. Every rank learns
// the counts, so that all of them refuse an oversized gather together.
std::vector<uint8_t> gather(const std::vector<uint8_t>& mine, bool toRoot) {
  if (ranks == 1) return mine;
#if defined(HEMODPD_HAVE_MPI)
  if (mine.size() > size_t(1) << 30) fail("gather: over 1 GiB from one rank");
  const int count = static_cast<int>(mine.size());
  std::vector<int> counts(ranks), at(ranks);
  MPI_Allgather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, MPI_COMM_WORLD);
  size_t total = 0;
  for (int r = 0; r < ranks; ++r) {
    at[r] = static_cast<int>(total);
    total += size_t(counts[r]);
  }
  if (total > size_t(1) << 31) fail("gather: over 2 GiB in all");
  std::vector<uint8_t> out(!toRoot || myRank == 0 ? total : 0);
  if (toRoot)
    MPI_Gatherv(mine.data(), count, MPI_BYTE, out.data(), counts.data(), at.data(), MPI_BYTE, 0,
                MPI_COMM_WORLD);
  else
    MPI_Allgatherv(mine.data(), count, MPI_BYTE, out.data(), counts.data(), at.data(), MPI_BYTE,
                   MPI_COMM_WORLD);
  return out;
#else
  (void)toRoot;
  return mine;
#endif
}
}  // namespace

std::vector<uint8_t> gatherBytes(const std::vector<uint8_t>& mine) {
  return gather(mine, false);
}
std::vector<uint8_t> gatherBytesToRoot(const std::vector<uint8_t>& mine) {
  return gather(mine, true);
}

void broadcast(std::string& text) {
#if defined(HEMODPD_HAVE_MPI)
  if (ranks == 1) return;
  long long length = static_cast<long long>(text.size());
  MPI_Bcast(&length, 1, MPI_LONG_LONG, 0, MPI_COMM_WORLD);
  text.resize(static_cast<size_t>(length));
  if (length > 0) MPI_Bcast(text.data(), static_cast<int>(length), MPI_CHAR, 0, MPI_COMM_WORLD);
#else
  (void)text;
#endif
}

void onRoot(const std::function<void()>& work) {
  if (size() == 1) {
    work();
    return;
  }
  std::string error;
  if (rank() == 0) {
    try {
      work();
    } catch (const std::exception& e) {
      error = e.what();
      if (error.empty()) error = "an error on rank 0";
    }
  }
  broadcast(error);
  if (!error.empty()) fail(error);
}

}  // namespace hemo::parallel
