#pragma once
// The neighbour search's distance test in floats, 16 candidates at a time (AVX-512): the float
// positions of the last build (xyz interleaved) against a particle i, or against a block of
// consecutive particles of one cell that share their neighbour cells. A pair is kept when its
// distance is within sqrt(loose2), a reach widened by a hair for the floats' rounding
// (neighbor_list.cpp says why the list is then the exact one). Entries are j | flag.
#include <cstddef>
#include <cstdint>

namespace hemo::system {

#if defined(__AVX512F__)
// Appends to out[used...] the entries of the particles j in [jBegin, jEnd) whose position,
// shifted by (sx, sy, sz) = image shift - position of i, lies within reach; returns the new
// count. out needs 16 entries of room beyond the appended ones.
size_t appendNearInFloats(const float* ref, uint32_t jBegin, uint32_t jEnd, float sx, float sy,
                          float sz, float loose2, uint32_t flag, uint32_t* out, size_t used);

// The same for `count` (at most 16) particles i = firstI + k at once, each chunk of candidates
// loaded once for all of them: particle k's shift is (sx[k], sy[k], sz[k]), its entries go to
// rows + k * width from fill[k] on (fill[k] grows by their number). With `later`, only the
// candidates j > i are tested (the particle's own slab). Each row needs 16 entries of room
// beyond its entries. Each particle's entries are those appendNearInFloats gives it, in order.
void appendNearInFloatsBlock(const float* ref, uint32_t jBegin, uint32_t jEnd, const float* sx,
                             const float* sy, const float* sz, uint32_t count, uint32_t firstI,
                             bool later, float loose2, uint32_t flag, uint32_t* rows, size_t width,
                             size_t* fill);
#endif

}  // namespace hemo::system
