// The Highway contact pass (core/contact_simd) against the scalar reference loop of
// engine_forces.cpp, bit for bit: forces, slots and whole trajectories, 2D and 3D, both
// damping readings, one and two threads.
#include <gtest/gtest.h>

#include <cstring>

#include "helpers.hpp"

using namespace sedonset;

namespace {

/// Bitwise equality of two arrays of vectors (== would call −0 and +0 equal).
template <int D>
std::size_t bits_differ(const std::vector<Vec<D>>& a, const std::vector<Vec<D>>& b) {
  if (a.size() != b.size()) return a.size() + b.size();
  std::size_t n = 0;
  for (std::size_t i = 0; i < a.size(); ++i) n += std::memcmp(a[i].c, b[i].c, sizeof(a[i].c)) != 0;
  return n;
}

/// A dense, jittered lattice of two sizes (1.0 and 1.25 D) with random velocities,
/// overlapping at the start, in a periodic box narrow enough that grains near its sides
/// touch images of grains across it; `layers` deep.
template <int D>
Grains<D> jittered_bed(int side, int layers, Rng& rng) {
  Grains<D> g;
  const double a = 1.02;  // lattice spacing: big grains overlap their neighbours
  const int ny = D == 3 ? side : 1;
  for (int iz = 0; iz < layers; ++iz)
    for (int iy = 0; iy < ny; ++iy)
      for (int ix = 0; ix < side; ++ix) {
        const double d = rng.uniform() < 0.5 ? 1.0 : 1.25;
        Vec<D> p{};
        p[0] = a * (ix + 0.5) + 0.1 * (rng.uniform() - 0.5);
        if constexpr (D == 3) p[1] = a * (iy + 0.5) + 0.1 * (rng.uniform() - 0.5);
        p[kZ<D>] = 0.55 + a * iz + 0.1 * (rng.uniform() - 0.5);
        g.add(p, d, d > 1.1 ? Species::kLarge : Species::kSmall);
        for (int k = 0; k < D; ++k) g.v.back()[k] = rng.uniform() - 0.5;
      }
  return g;
}

struct Case {
  int dim;
  bool relative;
  int threads;
};

class ContactKernelBits : public ::testing::TestWithParam<Case> {};

template <int D>
void compare(const Case& c) {
  Rng rng(5 + c.dim);
  // Two threads share the loops only from 2000 grains on (parallel.hpp).
  const int side = c.threads > 1 ? (D == 3 ? 13 : 100) : (D == 3 ? 6 : 20);
  const int layers = D == 3 ? 12 : 20;
  const Grains<D> g = jittered_bed<D>(side, layers, rng);
  Box<D> box = testkit::cube<D>(1.02 * side);
  EngineParams p = testkit::bare_params(0.5);
  p.gravity = 1.0;
  p.floor = true;
  p.d_large = 1.25;
  p.relative_damping = c.relative;
  p.threads = c.threads;
  EngineParams ps = p;
  ps.contact_kernel = ContactKernel::kScalar;
  Engine<D> vec(g, box, p), ref(g, box, ps);
  ASSERT_EQ(vec.threads_in_use(), c.threads);
  EXPECT_EQ(bits_differ(vec.grains().f, ref.grains().f), 0u) << "forces of the first evaluation";
  EXPECT_EQ(vec.max_overlap(), ref.max_overlap());
  // Not a vacuous comparison: most listed pairs touch, and overlaps are large.
  EXPECT_GT(vec.max_overlap(), 0.05);
  for (int k = 0; k < 300; ++k) vec.step(), ref.step();
  EXPECT_GT(vec.lists().builds(), 1);  // rows change, blocks wrap differently
  EXPECT_EQ(bits_differ(vec.grains().x, ref.grains().x), 0u);
  EXPECT_EQ(bits_differ(vec.grains().v, ref.grains().v), 0u);
  EXPECT_EQ(bits_differ(vec.grains().f, ref.grains().f), 0u);
  EXPECT_EQ(vec.max_overlap(), ref.max_overlap());
}

TEST_P(ContactKernelBits, VectorGivesTheScalarBits) {
  const Case c = GetParam();
  if (c.dim == 2)
    compare<2>(c);
  else
    compare<3>(c);
}

INSTANTIATE_TEST_SUITE_P(Beds, ContactKernelBits,
                         ::testing::Values(Case{3, false, 1}, Case{3, true, 1}, Case{2, false, 1}, Case{2, true, 1},
                                           Case{3, false, 2}, Case{2, true, 2}),
                         [](const auto& p) {
                           const Case& c = p.param;
                           return std::to_string(c.dim) + "D" + (c.relative ? "RelativeDamping" : "NormalDamping") +
                                  std::to_string(c.threads) + "Threads";
                         });

}  // namespace
