#pragma once
// Counter-based random numbers: a value is a pure function of its key (seed, step, ids), so it
// is the same whatever the thread count or particle order, and a restart continues exactly.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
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

// The pair's two uniform numbers as Box-Muller takes them: u1 in (0, 1], u2 in [0, 1).
inline void uniformPairOfPair(uint64_t key, uint32_t idA, uint32_t idB, double& u1, double& u2) {
  double first, second;
  pairNoise2(key, idA, idB, first, second);
  constexpr double kInverseRoot3 = 0.57735026918962576;
  u1 = 1 - 0.5 * (first * kInverseRoot3 + 1);  // (0, 1]
  u2 = 0.5 * (second * kInverseRoot3 + 1);     // [0, 1)
}

// Box-Muller's radius and angle from the pair's two uniform numbers: radius cos(angle) and
// radius sin(angle) are two independent Gaussian numbers of unit variance.
inline void boxMullerOfPair(uint64_t key, uint32_t idA, uint32_t idB, double& radius,
                            double& angle) {
  double u1, u2;
  uniformPairOfPair(key, idA, idB, u1, u2);
  radius = std::sqrt(-2 * std::log(u1));
  angle = 2 * M_PI * u2;
}

// The natural logarithm of u in (0, 1] (a normal number), without branches or calls, so that a
// loop of them vectorises: u = 2^e m with m in [sqrt(1/2), sqrt(2)), and log m = 2 atanh(s) with
// s = (m - 1) / (m + 1), |s| <= 0.1716, summed to s^21 (the next term is below 1e-17 of it).
// Within a few ulps of std::log.
inline double logOfUnit(double u) {
  uint64_t bits;
  std::memcpy(&bits, &u, sizeof bits);
  int64_t e = int64_t((bits >> 52) & 0x7ff) - 1023;
  uint64_t mantissa = (bits & 0x000fffffffffffffULL) | 0x3ff0000000000000ULL;  // [1, 2)
  double m;
  std::memcpy(&m, &mantissa, sizeof m);
  const bool high = m > 1.4142135623730951;
  m = high ? 0.5 * m : m;
  e = high ? e + 1 : e;
  const double s = (m - 1) / (m + 1), s2 = s * s;
  // 1 + s2/3 + s2^2/5 + ... + s2^10/21, by Horner
  double sum = 1.0 / 21;
  sum = sum * s2 + 1.0 / 19;
  sum = sum * s2 + 1.0 / 17;
  sum = sum * s2 + 1.0 / 15;
  sum = sum * s2 + 1.0 / 13;
  sum = sum * s2 + 1.0 / 11;
  sum = sum * s2 + 1.0 / 9;
  sum = sum * s2 + 1.0 / 7;
  sum = sum * s2 + 1.0 / 5;
  sum = sum * s2 + 1.0 / 3;
  sum = sum * s2 + 1;
  return double(e) * 0.69314718055994531 + 2 * s * sum;
}

// The sine and cosine of the angle 2 pi u for u in [0, 1), without branches or calls (see
// logOfUnit): u = j/4 + r with |r| <= 1/8, and the angle 2 pi r (within pi/4) by Taylor's series
// to x^17 and x^18 (the next terms are below 1e-19), turned by j quarter turns. Within a few
// ulps of std::sin and std::cos.
inline void sinCosOfTurn(double u, double& sine, double& cosine) {
  const double j = std::nearbyint(4 * u);
  const double x = 6.2831853071795865 * (u - 0.25 * j), x2 = x * x;
  // sin x = x - x^3 (1/3! - x^2/5! + ... - x^14/17!)
  double sn = -1.0 / 355687428096000;  // -1/17!
  sn = sn * x2 + 1.0 / 1307674368000;  // 1/15!
  sn = sn * x2 - 1.0 / 6227020800;
  sn = sn * x2 + 1.0 / 39916800;
  sn = sn * x2 - 1.0 / 362880;
  sn = sn * x2 + 1.0 / 5040;
  sn = sn * x2 - 1.0 / 120;
  sn = sn * x2 + 1.0 / 6;
  sn = x - x * x2 * sn;
  // cos x = 1 - x^2 (1/2! - x^2/4! + ... + x^16/18!)
  double cs = 1.0 / 6402373705728000;   // 1/18!
  cs = cs * x2 - 1.0 / 20922789888000;  // -1/16!
  cs = cs * x2 + 1.0 / 87178291200;
  cs = cs * x2 - 1.0 / 479001600;
  cs = cs * x2 + 1.0 / 3628800;
  cs = cs * x2 - 1.0 / 40320;
  cs = cs * x2 + 1.0 / 720;
  cs = cs * x2 - 1.0 / 24;
  cs = cs * x2 + 0.5;
  cs = 1 - x2 * cs;
  // a quarter turn maps (sin, cos) to (cos, -sin)
  const int quarter = int(j) & 3;
  const double s1 = (quarter & 1) ? cs : sn, c1 = (quarter & 1) ? -sn : cs;
  sine = (quarter & 2) ? -s1 : s1;
  cosine = (quarter & 2) ? -c1 : c1;
}

// Three independent Gaussian numbers of unit variance for the pair from two keys: Box-Muller's
// cosine and sine of key1's two uniform numbers and the cosine of key2's, as
// gaussianPairNoise2(key1) and gaussianPairNoise(key2) give them but with logOfUnit and
// sinCosOfTurn, so that a loop over pairs vectorises (the numbers agree to a few ulps).
inline void gaussianPairNoise3(uint64_t key1, uint64_t key2, uint32_t idA, uint32_t idB,
                               double& first, double& second, double& third) {
  double u1, u2, u3, u4;
  uniformPairOfPair(key1, idA, idB, u1, u2);
  uniformPairOfPair(key2, idA, idB, u3, u4);
  const double r1 = std::sqrt(-2 * logOfUnit(u1)), r2 = std::sqrt(-2 * logOfUnit(u3));
  double s1, c1, s2, c2;
  sinCosOfTurn(u2, s1, c1);
  sinCosOfTurn(u4, s2, c2);
  first = r1 * c1;
  second = r1 * s1;
  third = r2 * c2;
}

// A Gaussian number of unit variance from the pair's two uniform numbers (Box-Muller).
inline double gaussianPairNoise(uint64_t key, uint32_t idA, uint32_t idB) {
  double radius, angle;
  boxMullerOfPair(key, idA, idB, radius, angle);
  return radius * std::cos(angle);
}

// Two independent Gaussian numbers of unit variance from one hash of the pair (Box-Muller's
// cosine and sine of the same two uniform numbers); the first is gaussianPairNoise's. With
// libm's logarithm, cosine and sine: the reference gaussianPairNoise3 is tested against.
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
