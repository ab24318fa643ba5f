#include "core/system/float_search.hpp"

#include <algorithm>
#if defined(__AVX512F__)
#include <immintrin.h>
#endif

namespace hemo::system {

#if defined(__AVX512F__)
namespace {

// Lane l of component k (x, y, z) is element 3l + k of the 48 floats of 16 particles: the first
// permutation takes those below 32 from the first two registers, the second the rest from the
// third.
struct Deinterleave {
  alignas(64) int first[3][16];
  alignas(64) int second[3][16];
  constexpr Deinterleave() : first{}, second{} {
    for (int k = 0; k < 3; ++k)
      for (int l = 0; l < 16; ++l) {
        const int e = 3 * l + k;
        first[k][l] = e < 32 ? e : 0;
        second[k][l] = e < 32 ? l : 16 + (e - 32);
      }
  }
};
constexpr Deinterleave kDeinterleave;

// 16 candidates from j (count of them valid) de-interleaved into x, y, z; masked loads never
// touch the floats past the last particle
struct Chunk {
  __m512 x, y, z;
};
inline Chunk loadChunk(const float* ref, uint32_t j, uint32_t count) {
  const __m512i f0 = _mm512_load_si512(kDeinterleave.first[0]),
                f1 = _mm512_load_si512(kDeinterleave.first[1]),
                f2 = _mm512_load_si512(kDeinterleave.first[2]);
  const __m512i s0 = _mm512_load_si512(kDeinterleave.second[0]),
                s1 = _mm512_load_si512(kDeinterleave.second[1]),
                s2 = _mm512_load_si512(kDeinterleave.second[2]);
  const float* base = ref + 3 * size_t(j);
  __m512 a, b, c;
  if (count == 16) {
    a = _mm512_loadu_ps(base);
    b = _mm512_loadu_ps(base + 16);
    c = _mm512_loadu_ps(base + 32);
  } else {
    const uint32_t floats = 3 * count;
    auto part = [&](uint32_t from) -> __mmask16 {
      if (floats <= from) return 0;
      const uint32_t k = std::min<uint32_t>(16, floats - from);
      return static_cast<__mmask16>(k == 16 ? 0xffffu : (1u << k) - 1);
    };
    a = _mm512_maskz_loadu_ps(part(0), base);
    b = _mm512_maskz_loadu_ps(part(16), base + 16);
    c = _mm512_maskz_loadu_ps(part(32), base + 32);
  }
  return {_mm512_permutex2var_ps(_mm512_permutex2var_ps(a, f0, b), s0, c),
          _mm512_permutex2var_ps(_mm512_permutex2var_ps(a, f1, b), s1, c),
          _mm512_permutex2var_ps(_mm512_permutex2var_ps(a, f2, b), s2, c)};
}

// the lanes of a chunk within reach of a particle shifted by (sx, sy, sz), among `valid`
inline __mmask16 nearLanes(const Chunk& q, float sx, float sy, float sz, __m512 loose2,
                           __mmask16 valid) {
  const __m512 dx = _mm512_add_ps(q.x, _mm512_set1_ps(sx)),
               dy = _mm512_add_ps(q.y, _mm512_set1_ps(sy)),
               dz = _mm512_add_ps(q.z, _mm512_set1_ps(sz));
  const __m512 r2 = _mm512_fmadd_ps(dz, dz, _mm512_fmadd_ps(dy, dy, _mm512_mul_ps(dx, dx)));
  return _mm512_mask_cmp_ps_mask(valid, r2, loose2, _CMP_LT_OQ);
}

inline __m512i lanes() {
  return _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
}

}  // namespace

void appendNearInFloatsBlock(const float* ref, uint32_t jBegin, uint32_t jEnd, const float* sx,
                             const float* sy, const float* sz, uint32_t count, uint32_t firstI,
                             bool later, float loose2, uint32_t flag, uint32_t* rows, size_t width,
                             size_t* fill) {
  const __m512 vloose2 = _mm512_set1_ps(loose2);
  const __m512i vflag = _mm512_set1_epi32(static_cast<int>(flag)), kLanes = lanes();
  for (uint32_t j = jBegin; j < jEnd; j += 16) {
    const uint32_t n = std::min<uint32_t>(16, jEnd - j);
    const Chunk q = loadChunk(ref, j, n);
    const __mmask16 valid = static_cast<__mmask16>(n == 16 ? 0xffffu : (1u << n) - 1);
    const __m512i index = _mm512_add_epi32(_mm512_set1_epi32(static_cast<int>(j)), kLanes);
    const __m512i entries = _mm512_or_si512(index, vflag);
    for (uint32_t k = 0; k < count; ++k) {
      // in the particle's own slab, the candidates after it (j > i: each pair once)
      const __mmask16 mine =
          later ? _mm512_mask_cmpgt_epu32_mask(valid, index,
                                               _mm512_set1_epi32(static_cast<int>(firstI + k)))
                : valid;
      const __mmask16 near = nearLanes(q, sx[k], sy[k], sz[k], vloose2, mine);
      _mm512_storeu_si512(rows + k * width + fill[k], _mm512_maskz_compress_epi32(near, entries));
      fill[k] += static_cast<size_t>(__builtin_popcount(near));
    }
  }
}

size_t appendNearInFloats(const float* ref, uint32_t jBegin, uint32_t jEnd, float sx, float sy,
                          float sz, float loose2, uint32_t flag, uint32_t* out, size_t used) {
  appendNearInFloatsBlock(ref, jBegin, jEnd, &sx, &sy, &sz, 1, 0, false, loose2, flag, out, 0,
                          &used);
  return used;
}
#endif

}  // namespace hemo::system
