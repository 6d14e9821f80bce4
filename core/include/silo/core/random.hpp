#pragma once
/// The project's portable random numbers: a seeded generator and the mappings from raw 64-bit
/// output to uniform and normal numbers, so that a seed gives the same draws on every standard
/// library. The engines of <random> (std::mt19937_64) are specified bit for bit by the C++
/// standard ([rand.eng.mers]), but the distributions that map their bits to numbers are not
/// (std::uniform_real_distribution, std::normal_distribution differ between standard
/// libraries), so every draw of the project maps bits through the functions below.
#include <cmath>
#include <cstdint>
#include <numbers>

namespace silo {

/// [0, 1): the top 53 bits of `bits` as a fraction, k 2^-53 for k in [0, 2^53).
inline double unit_interval(std::uint64_t bits) { return static_cast<double>(bits >> 11) * 0x1.0p-53; }

/// (0, 1): the same 53 bits taken at the middle of their cell, (k + 1/2) 2^-53, so that a
/// logarithm of it is finite.
inline double open_unit_interval(std::uint64_t bits) { return (static_cast<double>(bits >> 11) + 0.5) * 0x1.0p-53; }

/// A standard normal number from two uniform ones by the Box-Muller transform (Box & Muller
/// 1958, "A note on the generation of random normal deviates", Ann. Math. Stat. 29:610-611);
/// u1 in (0, 1] (the logarithm), u2 in [0, 1).
inline double box_muller(double u1, double u2) {
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

/// xoshiro256** (Blackman & Vigna 2018, "Scrambled linear pseudorandom number generators"),
/// seeded through SplitMix64 (Steele, Lea & Flood 2014) as its authors recommend.
class Random {
 public:
  explicit Random(std::uint64_t seed) {
    std::uint64_t z = seed;
    for (auto& s : s_) {
      z += 0x9E3779B97F4A7C15ULL;
      std::uint64_t t = z;
      t = (t ^ (t >> 30)) * 0xBF58476D1CE4E5B9ULL;
      t = (t ^ (t >> 27)) * 0x94D049BB133111EBULL;
      s = t ^ (t >> 31);
    }
  }
  std::uint64_t next() {
    const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }
  /// Uniform in [0, 1) with 53 random bits.
  double uniform() { return unit_interval(next()); }
  double uniform(double a, double b) { return a + (b - a) * uniform(); }
  /// Standard normal by the Box-Muller transform, one value per call (two uniforms).
  double normal() {
    const double u1 = 1.0 - uniform();  // (0, 1]: log is finite
    const double u2 = uniform();
    return box_muller(u1, u2);
  }
  /// Normal with the given mean and standard deviation.
  double normal(double mean, double sd) { return mean + sd * normal(); }

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::uint64_t s_[4];
};

}  // namespace silo
