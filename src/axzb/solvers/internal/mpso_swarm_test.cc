#include "axzb/solvers/internal/mpso_swarm.h"

#include <cmath>

#include <gtest/gtest.h>

namespace axzb::internal {
namespace {

MpsoCoords Filled(double v) {
  MpsoCoords c;
  c.fill(v);
  return c;
}

// Equation (13): with no attraction (c1 = c2 = 0) and no mutation the
// particle keeps its velocity scaled by the inertia and moves by it.
TEST(MpsoSwarm, MovesByItsVelocity) {
  MpsoOptions o;
  o.c1 = o.c2 = 0.0;
  o.mutation_probability = 0.0;
  MpsoParticle p(1);
  p.u = Filled(0.1);
  p.v = Filled(0.2);
  MoveParticle(o, Filled(1.0), Filled(0.0), 0.5, 1, &p);
  for (int d = 0; d < kMpsoDim; ++d) {
    EXPECT_DOUBLE_EQ(p.v[d], 0.1);
    EXPECT_DOUBLE_EQ(p.u[d], 0.2);
  }
}

// Equation (12): attraction towards p_j and G, never beyond the velocity
// clamp; the walls stop a particle at +-1 and zero its velocity.
TEST(MpsoSwarm, AttractionIsClampedAndWallsStop) {
  MpsoOptions o;
  o.mutation_probability = 0.0;
  o.velocity_clamp = 0.3;
  MpsoParticle p(7);
  p.u = Filled(0.0);
  p.best_u = Filled(0.0);
  MoveParticle(o, Filled(1.0), Filled(1.0), 0.0, 1, &p);  // G at the upper corner
  for (int d = 0; d < kMpsoDim; ++d) {
    EXPECT_GE(p.v[d], 0.0);  // towards G
    EXPECT_LE(p.v[d], 0.3 + 1e-15);
    EXPECT_DOUBLE_EQ(p.u[d], p.v[d]);
  }
  p.u = Filled(0.95);
  p.v = Filled(0.3);
  o.c1 = o.c2 = 0.0;
  MoveParticle(o, Filled(1.0), Filled(1.0), 1.0, 1, &p);
  for (int d = 0; d < kMpsoDim; ++d) {
    EXPECT_EQ(p.u[d], 1.0);
    EXPECT_EQ(p.v[d], 0.0);
  }
}

// Mutation (15): every coordinate, with probability 1, gets a Gaussian of
// variance (sd / sqrt(k))^2: the spread of the moves over many particles.
TEST(MpsoSwarm, MutationHasTheVarianceOfEquation15) {
  MpsoOptions o;
  o.c1 = o.c2 = 0.0;
  o.mutation_probability = 1.0;
  const int k = 4;
  const double sd = 0.2;
  double sum = 0.0, sum2 = 0.0;
  int count = 0;
  for (uint64_t seed = 1; seed <= 400; ++seed) {
    MpsoParticle p(seed);
    MoveParticle(o, Filled(sd), Filled(0.0), 0.0, k, &p);
    for (int d = 0; d < kMpsoDim; ++d) {
      sum += p.u[d];
      sum2 += p.u[d] * p.u[d];
      ++count;
    }
  }
  const double mean = sum / count, variance = sum2 / count - mean * mean;
  EXPECT_NEAR(mean, 0.0, 0.01);
  EXPECT_NEAR(variance, sd * sd / k, 0.1 * sd * sd / k);
}

}  // namespace
}  // namespace axzb::internal
