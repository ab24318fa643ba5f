// Lua bindings of the MPI ranks (core/parallel/communicator.hpp): hd.mpi.size(), hd.mpi.rank(),
// hd.mpi.barrier(). Without mpirun (or in a build without MPI) there is one rank, rank 0.
#include "bindings/lua_helpers.hpp"
#include "core/parallel/communicator.hpp"

namespace hemo::lua {

namespace {
int mpiSize(lua_State* L) {
  lua_pushinteger(L, parallel::size());
  return 1;
}
int mpiRank(lua_State* L) {
  lua_pushinteger(L, parallel::rank());
  return 1;
}
int mpiBarrier(lua_State*) {
  parallel::barrier();
  return 0;
}
int mpiCompiled(lua_State* L) {
  lua_pushboolean(L, parallel::compiledWithMpi());
  return 1;
}
}  // namespace

void openMpi(lua_State* L) {
  static const Function functions[] = {{"size", wrap<mpiSize>},
                                       {"rank", wrap<mpiRank>},
                                       {"barrier", wrap<mpiBarrier>},
                                       {"compiled", wrap<mpiCompiled>},
                                       {nullptr, nullptr}};
  lua_newtable(L);
  setFunctions(L, functions, "hemodpd.mpi.");
  lua_setfield(L, -2, "mpi");
}

}  // namespace hemo::lua
