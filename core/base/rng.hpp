#pragma once
// Counter-based random numbers: a value is a pure function of its key (seed, step, ids), so it
// is the same whatever the thread count or particle order, and a restart continues exactly.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>

namespace hemo {

// 64-bit finaliser (xor-shift-multiply, as in SplitMix64): a bijection with full avalanche.
inline uint64_t mix64(uint64_t x) {
  x ^= x >> 30;
  x *= 0xbf58476d1ce4e5b9ULL;
  x ^= x >> 27;
  x *= 0x94d049bb133111ebULL;
  x ^= x >> 31;
  return x;
}

// A 64-bit hash as 16 hex digits (the digests in checkpoint signatures).
inline std::string hexDigest(uint64_t h) {
  char digits[20];
  std::snprintf(digits, sizeof digits, "%016llx", static_cast<unsigned long long>(h));
  return digits;
}

// One key per (seed, step, stream); computed once per step, outside the pair loop.
inline uint64_t stepKey(uint64_t seed, uint64_t step, uint64_t stream = 0) {
  return mix64(mix64(seed + 0x9e3779b97f4a7c15ULL * (stream + 1)) ^ (step * 0xd1b54a32d192ed03ULL));
}

// The pair random variable xi_ij of eq. (16): symmetric in (i, j), zero mean, unit variance
// (uniform on [-sqrt 3, sqrt 3]).
inline double pairNoise(uint64_t key, uint32_t idA, uint32_t idB) {
  uint64_t lo = idA < idB ? idA : idB, hi = idA < idB ? idB : idA;
  uint64_t h = mix64(key ^ (((hi << 32) | lo) * 0x9e3779b97f4a7c15ULL));
  // top 53 bits as a signed integer in [-2^52, 2^52), scaled to unit variance
  return static_cast<double>(static_cast<int64_t>(h) >> 11) * (1.7320508075688772 / 4503599627370496.0);
}

// Two independent unit-variance numbers (uniform, 32 bits each) from one hash of the pair.
inline void pairNoise2(uint64_t key, uint32_t idA, uint32_t idB, double& first, double& second) {
  uint64_t lo = idA < idB ? idA : idB, hi = idA < idB ? idB : idA;
  uint64_t h = mix64(key ^ (((hi << 32) | lo) * 0x9e3779b97f4a7c15ULL));
  constexpr double scale = 1.7320508075688772 / 2147483648.0;  // sqrt(3) / 2^31
  first = static_cast<double>(static_cast<int32_t>(static_cast<uint32_t>(h >> 32))) * scale;
  second = static_cast<double>(static_cast<int32_t>(static_cast<uint32_t>(h))) * scale;
}

// Box-Muller's radius and angle from the pair's two uniform numbers: radius cos(angle) and
// radius sin(angle) are two independent Gaussian numbers of unit variance.
inline void boxMullerOfPair(uint64_t key, uint32_t idA, uint32_t idB, double& radius,
                            double& angle) {
  double first, second;
  pairNoise2(key, idA, idB, first, second);
  constexpr double kInverseRoot3 = 0.57735026918962576;
  const double u1 = 1 - 0.5 * (first * kInverseRoot3 + 1);  // (0, 1]
  const double u2 = 0.5 * (second * kInverseRoot3 + 1);     // [0, 1)
  radius = std::sqrt(-2 * std::log(u1));
  angle = 2 * M_PI * u2;
}

// A Gaussian number of unit variance from the pair's two uniform numbers (Box-Muller).
inline double gaussianPairNoise(uint64_t key, uint32_t idA, uint32_t idB) {
  double radius, angle;
  boxMullerOfPair(key, idA, idB, radius, angle);
  return radius * std::cos(angle);
}

// Two independent Gaussian numbers of unit variance from one hash of the pair (Box-Muller's
// cosine and sine of the same two uniform numbers); the first is gaussianPairNoise's.
inline void gaussianPairNoise2(uint64_t key, uint32_t idA, uint32_t idB, double& first,
                               double& second) {
  double radius, angle;
  boxMullerOfPair(key, idA, idB, radius, angle);
  first = radius * std::cos(angle);
  second = radius * std::sin(angle);
}

// A uniform number in [0, 1) from a key.
inline double uniform01(uint64_t key) {
  return static_cast<double>(mix64(key) >> 11) * (1.0 / 9007199254740992.0);
}

}  // namespace hemo
