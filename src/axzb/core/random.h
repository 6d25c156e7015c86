// A seeded random source whose output is the same on every platform and
// standard library: std::mt19937_64 (its sequence is fixed by the C++
// standard) with our own uniform and Gaussian transforms (the standard
// distributions are implementation-defined).
#ifndef AXZB_CORE_RANDOM_H_
#define AXZB_CORE_RANDOM_H_

#include <cmath>
#include <cstdint>
#include <random>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace axzb {

class Rng {
 public:
  explicit Rng(uint64_t seed) : engine_(seed) {}

  // Uniform on [0, 1), 53 random bits.
  double Uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  // Uniform on [lo, hi).
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  // Standard normal (Box-Muller; no cached second sample, so the stream
  // position depends only on the number of calls).
  double Gaussian() {
    const double u1 = 1.0 - Uniform();  // (0, 1]
    const double u2 = Uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }
  uint64_t Next() { return engine_(); }

 private:
  std::mt19937_64 engine_;
};

// SplitMix64 mixing of (seed, stream): independent seeds for independent
// streams of one experiment (stations, noise on A, noise on B, trials).
inline uint64_t DeriveSeed(uint64_t seed, uint64_t stream) {
  uint64_t z = seed + 0x9E3779B97F4A7C15ull * (stream + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// A direction uniform on the unit sphere (a normalized Gaussian vector).
inline Eigen::Vector3d UniformUnitVector(Rng& rng) {
  Eigen::Vector3d v;
  do {
    v = Eigen::Vector3d(rng.Gaussian(), rng.Gaussian(), rng.Gaussian());
  } while (v.norm() < 1e-6);
  return v.normalized();
}

// A rotation uniform on SO(3) (Haar measure: a normalized Gaussian
// quaternion, Shoemake 1992).
inline Eigen::Matrix3d UniformRotation(Rng& rng) {
  Eigen::Quaterniond q;
  do {
    q = Eigen::Quaterniond(rng.Gaussian(), rng.Gaussian(), rng.Gaussian(), rng.Gaussian());
  } while (q.norm() < 1e-6);
  return q.normalized().toRotationMatrix();
}

// A point uniform in the ball of radius r.
inline Eigen::Vector3d UniformInBall(double r, Rng& rng) {
  return r * std::cbrt(rng.Uniform()) * UniformUnitVector(rng);
}

}  // namespace axzb

#endif  // AXZB_CORE_RANDOM_H_
