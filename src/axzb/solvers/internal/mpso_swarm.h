// The swarm update of `mpso` (mpso.h, equations (12), (13), (15)), exposed
// for its unit test.
#ifndef AXZB_SOLVERS_INTERNAL_MPSO_SWARM_H_
#define AXZB_SOLVERS_INTERNAL_MPSO_SWARM_H_

#include <array>
#include <cstdint>
#include <limits>

#include "axzb/core/random.h"
#include "axzb/solvers/mpso.h"

namespace axzb::internal {

constexpr int kMpsoDim = 14;
using MpsoCoords = std::array<double, kMpsoDim>;

// A particle in normalized coordinates u in [-1, 1]^14, its velocity, its
// best position p_j and fitness, and its own random stream.
struct MpsoParticle {
  explicit MpsoParticle(uint64_t seed) : rng(seed) {}
  MpsoCoords u{}, v{}, best_u{};
  double best_f = std::numeric_limits<double>::infinity();
  Rng rng;
};

// One move at iteration k >= 1 towards the swarm's best g with inertia w:
// (12) with r1, r2 from the particle's stream and the velocity clamped to
// +-velocity_clamp, (13), then the mutation (15) with standard deviation
// mutation_sd[d] / sqrt(k) per coordinate with probability
// mutation_probability, then the walls (a coordinate beyond +-1 stops there
// and its velocity is zeroed).
void MoveParticle(const MpsoOptions& options, const MpsoCoords& mutation_sd, const MpsoCoords& g,
                  double inertia, int k, MpsoParticle* particle);

}  // namespace axzb::internal

#endif  // AXZB_SOLVERS_INTERNAL_MPSO_SWARM_H_
