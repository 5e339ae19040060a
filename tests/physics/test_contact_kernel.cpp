// The Highway contact passes (core/contact_simd) against the scalar reference loop of
// engine_forces.cpp, bit for bit: forces, torques, springs and whole trajectories, 2D
// and 3D, both integrators, one and two threads; Cundall–Strack in beds where contacts
// stick, turn and slide, and the frictionless law with either damping.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "helpers.hpp"

using namespace sedonset;

namespace {

/// Bitwise equality of two arrays (== would call −0 and +0 equal): the number that differ.
template <class T>
std::size_t bits_differ(const std::vector<T>& a, const std::vector<T>& b) {
  if (a.size() != b.size()) return a.size() + b.size();
  std::size_t n = 0;
  for (std::size_t i = 0; i < a.size(); ++i) n += std::memcmp(&a[i], &b[i], sizeof(T)) != 0;
  return n;
}

/// A jittered lattice (spacing 1.02 D, jitter ± jitter/2) of two sizes, small and large
/// at random, with random velocities (± speed/2 per component) and spins (± spin/2), in
/// a periodic box narrow enough that grains near its sides touch images of grains across
/// it; `layers` deep.
struct LatticeBed {
  double small, large, jitter, speed, spin;
};
template <int D>
Grains<D> lattice_bed(int side, int layers, Rng& rng, const LatticeBed& b) {
  Grains<D> g;
  const double a = 1.02;
  const int ny = D == 3 ? side : 1;
  for (int iz = 0; iz < layers; ++iz)
    for (int iy = 0; iy < ny; ++iy)
      for (int ix = 0; ix < side; ++ix) {
        const bool large = rng.uniform() >= 0.5;
        Vec<D> p{};
        p[0] = a * (ix + 0.5) + b.jitter * (rng.uniform() - 0.5);
        if constexpr (D == 3) p[1] = a * (iy + 0.5) + b.jitter * (rng.uniform() - 0.5);
        p[kZ<D>] = 0.55 + a * iz + b.jitter * (rng.uniform() - 0.5);
        g.add(p, large ? b.large : b.small, large ? Species::kLarge : Species::kSmall);
        for (int k = 0; k < D; ++k) g.v.back()[k] = b.speed * (rng.uniform() - 0.5);
        if constexpr (D == 3)
          for (int k = 0; k < 3; ++k) g.omega.back()[k] = b.spin * (rng.uniform() - 0.5);
        else
          g.omega.back() = b.spin * (rng.uniform() - 0.5);
      }
  return g;
}

/// Dense and fast: sizes 1.0 and 1.25 D, so big grains overlap their neighbours at the
/// start, velocities ± 0.5 and spins ± 2.
template <int D>
Grains<D> spinning_bed(int side, int layers, Rng& rng) {
  return lattice_bed<D>(side, layers, rng, {1.0, 1.25, 0.1, 1.0, 4.0});
}

struct Case {
  int dim;
  Integrator integrator;
  double mu;
  int threads;
  Friction friction = Friction::kCundallStrack;
  bool relative_damping = false;  ///< contact.damping = "relative" (frictionless only)
};

void PrintTo(const Case& c, std::ostream* os) {
  *os << c.dim << "D, " << (c.integrator == Integrator::kGear6 ? "Gear-6" : "Verlet") << ", ";
  if (c.friction == Friction::kCundallStrack)
    *os << "mu = " << c.mu;
  else
    *os << "frictionless" << (c.relative_damping ? ", relative damping" : "");
  *os << ", " << c.threads << " thread(s)";
}

/// A case's test name, e.g. 3DVerletMu50_1Threads or 2DGear6FrictionlessRelative_2Threads.
std::string case_name(const ::testing::TestParamInfo<Case>& p) {
  const Case& c = p.param;
  const std::string law = c.friction == Friction::kCundallStrack
                              ? "Mu" + std::to_string(static_cast<int>(std::lround(100 * c.mu)))
                              : std::string(c.relative_damping ? "FrictionlessRelative" : "Frictionless");
  return std::to_string(c.dim) + "D" + (c.integrator == Integrator::kGear6 ? "Gear6" : "Verlet") + law + "_" +
         std::to_string(c.threads) + "Threads";
}

class ContactKernelBits : public ::testing::TestWithParam<Case> {};

/// Touching pairs whose spring is at the Coulomb cap, |k_t u_t| = μ K ξ to 10^-9 (the
/// sliding branch ran), and those with a spring at all. With Verlet the forces (and
/// springs) belong to the grains' current positions.
template <int D>
std::pair<int, int> capped_and_loaded(const Engine<D>& e, double mu, double K) {
  const Grains<D>& g = e.grains();
  const PairList& l = e.lists().contact();
  const std::vector<Vec<D>>& u = e.tangential_springs();
  int capped = 0, loaded = 0;
  for (std::size_t i = 0; i + 1 < l.start.size(); ++i)
    for (std::uint32_t q = l.start[i]; q < l.start[i + 1]; ++q) {
      const std::uint32_t j = l.j[q];
      const double dij = 0.5 * (g.diameter[i] + g.diameter[j]);
      const double xi = 1.0 - norm(g.x[i] - (g.x[j] + e.lists().shift(l.image[q]))) / dij;
      if (xi <= 0.0 || norm2(u[q]) == 0.0) continue;
      ++loaded;
      const double ft = K / (3.0 * dij) * norm(u[q]);
      capped += std::abs(ft / (mu * K * xi) - 1.0) < 1e-9;
    }
  return {capped, loaded};
}

/// The engine of a case, on the vector pass.
EngineParams case_params(const Case& c) {
  EngineParams p = testkit::bare_params(0.5);
  p.gravity = 1.0;
  p.floor = true;
  p.d_large = 1.25;
  p.friction = c.friction;
  p.relative_damping = c.relative_damping;
  p.tangential.mu = c.mu;
  p.integrator = c.integrator;
  p.threads = c.threads;
  p.contact_kernel = ContactKernel::kVector;
  return p;
}

template <int D>
void compare(const Case& c) {
  Rng rng(11 + c.dim);
  // Two threads share the loops only from 2000 grains on (parallel.hpp).
  const int side = c.threads > 1 ? (D == 3 ? 13 : 100) : (D == 3 ? 6 : 20);
  const int layers = D == 3 ? 12 : 20;
  const Grains<D> g = spinning_bed<D>(side, layers, rng);
  Box<D> box = testkit::cube<D>(1.02 * side);
  const EngineParams p = case_params(c);
  EngineParams ps = p, pa = p;
  ps.contact_kernel = ContactKernel::kScalar;
  pa.contact_kernel = ContactKernel::kAuto;  // both of the choice's passes, by turns in its trials
  pa.contact_choice = {20, 30, 40, 60};      // a trial every 100 evaluations
  Engine<D> vec(g, box, p), ref(g, box, ps), aut(g, box, pa);
  ASSERT_EQ(vec.threads_in_use(), c.threads);
  EXPECT_EQ(bits_differ(vec.grains().f, ref.grains().f), 0u) << "forces of the first evaluation";
  EXPECT_EQ(bits_differ(vec.grains().torque, ref.grains().torque), 0u) << "torques of the first evaluation";
  EXPECT_EQ(vec.max_overlap(), ref.max_overlap());
  // Not a vacuous comparison: overlaps are large and most contacts carry a spring.
  EXPECT_GT(vec.max_overlap(), 0.05);
  for (int k = 0; k < 300; ++k) vec.step(), ref.step(), aut.step();
  EXPECT_GT(vec.lists().builds(), 1);  // rows change, blocks wrap differently
  EXPECT_EQ(bits_differ(vec.grains().x, ref.grains().x), 0u);
  EXPECT_EQ(bits_differ(vec.grains().v, ref.grains().v), 0u);
  EXPECT_EQ(bits_differ(vec.grains().omega, ref.grains().omega), 0u);
  EXPECT_EQ(bits_differ(vec.grains().f, ref.grains().f), 0u);
  EXPECT_EQ(bits_differ(vec.grains().torque, ref.grains().torque), 0u);
  EXPECT_EQ(bits_differ(vec.tangential_springs(), ref.tangential_springs()), 0u);
  EXPECT_EQ(vec.max_overlap(), ref.max_overlap());
  // The timed choice switches passes between evaluations and stays on the same bits.
  EXPECT_EQ(bits_differ(aut.grains().x, ref.grains().x), 0u);
  EXPECT_EQ(bits_differ(aut.grains().v, ref.grains().v), 0u);
  EXPECT_EQ(bits_differ(aut.grains().f, ref.grains().f), 0u);
  // Both of the choice's passes ran (frictionless: scalar and vector; Cundall–Strack: the
  // vector pass with its touching test as a branch and without).
  EXPECT_GE(aut.contact_choice().runs(0), 50);
  EXPECT_GE(aut.contact_choice().runs(1), 50);
  // Both branches of the law ran: springs that stick and, at μ = 0.05, springs that slide.
  if (c.friction == Friction::kCundallStrack && c.integrator == Integrator::kVerlet) {
    const auto [capped, loaded] = capped_and_loaded(vec, c.mu, p.normal.stiffness);
    EXPECT_GT(loaded, 50);
    if (c.mu < 0.1) {
      EXPECT_GT(capped, 10);
    }
    EXPECT_LT(capped, loaded);
  }
}

TEST_P(ContactKernelBits, VectorGivesTheScalarBits) {
  const Case c = GetParam();
  if (c.dim == 2)
    compare<2>(c);
  else
    compare<3>(c);
}

/// Cundall–Strack's vector pass keeps which pairs touched at its last evaluation and
/// writes an apart pair's zeros (slots, spring) only when the pair has just come apart.
/// Scalar evaluations in between (`sedonset bench --ab contacts` switches so) may open and
/// close a contact it did not see, so after them it must write every apart pair's zeros
/// again. Two grains collide obliquely, the scalar pass runs exactly while they touch and
/// the vector pass before and after, with no list rebuild in between: the trajectory stays
/// the scalar pass's, bit for bit. (If the vector pass trusted its old flags, the pair's
/// last scalar force and spring would stay in its slot after they part.)
TEST(ContactKernelBits, CundallStrackVectorPassAfterScalarEvaluations) {
  Grains<3> g;
  g.add(Vec<3>{{2.0, 2.0, 2.0}}, 1.0, Species::kSmall);
  g.add(Vec<3>{{2.98, 2.3, 2.0}}, 1.0, Species::kSmall);
  g.v[0] = Vec<3>{{0.5, 0.0, 0.0}};
  g.omega[0] = Vec<3>{{0.0, 0.0, 3.0}};
  const Box<3> box = testkit::cube<3>(6.0);
  EngineParams p = case_params(Case{3, Integrator::kVerlet, 0.5, 1});
  p.gravity = 0.0;
  p.floor = false;
  EngineParams ps = p;
  ps.contact_kernel = ContactKernel::kScalar;
  Engine<3> ref(g, box, ps);
  std::vector<bool> touching;  // at each step's evaluation
  for (int k = 0; k < 150; ++k) ref.step(), touching.push_back(ref.max_overlap() > 0.0);
  const auto first = std::find(touching.begin(), touching.end(), true) - touching.begin();
  const auto after = std::find(touching.begin() + first, touching.end(), false) - touching.begin();
  ASSERT_GT(first, 10);                                       // apart at first, on the vector pass
  ASSERT_LT(after + 10, static_cast<long>(touching.size()));  // and apart again by the end
  EXPECT_EQ(ref.lists().builds(), 1);                         // one list for the whole run: its flags stay valid
  Engine<3> mixed(g, box, p);
  for (int k = 0; k < 150; ++k) {
    mixed.set_contact_kernel(touching[k] ? ContactKernel::kScalar : ContactKernel::kVector);
    mixed.step();
  }
  EXPECT_EQ(bits_differ(mixed.grains().x, ref.grains().x), 0u);
  EXPECT_EQ(bits_differ(mixed.grains().v, ref.grains().v), 0u);
  EXPECT_EQ(bits_differ(mixed.grains().omega, ref.grains().omega), 0u);
  EXPECT_EQ(bits_differ(mixed.tangential_springs(), ref.tangential_springs()), 0u);
  EXPECT_GT(norm(mixed.grains().omega[1]), 0.0);  // the spring acted on the second grain
}

/// The contact pass over the near rows (run.near_skin, core/near_list.hpp) against the
/// whole list (near_skin = 0) on the scalar reference: the same bits at any floor of the
/// margin, on every pass (Cundall–Strack: springs too, kept with their list pairs), while
/// the bed settles from a fast start (wide margins, then thin ones) and its rows are
/// taken again many times.
/// Sizes 0.9 and 1.0 D, a few pairs touching, slow velocities: it settles under
/// gravity, first faster, then slower.
template <int D>
Grains<D> creeping_bed(int side, int layers, Rng& rng) {
  return lattice_bed<D>(side, layers, rng, {0.9, 1.0, 0.04, 0.05, 0.0});
}

template <int D>
void compare_near_rows(const Case& c) {
  Rng rng(23 + c.dim);
  const int side = c.threads > 1 ? (D == 3 ? 13 : 100) : (D == 3 ? 6 : 20);
  const Grains<D> g = creeping_bed<D>(side, D == 3 ? 8 : 12, rng);
  const Box<D> box = testkit::cube<D>(1.02 * side);
  EngineParams p = case_params(c);
  p.contact_kernel = ContactKernel::kScalar;
  p.near_skin = 0.0;
  EngineParams pv = p, ps = p, pa = p;
  pv.contact_kernel = ContactKernel::kVector, pv.near_skin = 0.02;
  ps.near_skin = 0.01;
  pa.contact_kernel = ContactKernel::kAuto, pa.near_skin = 0.1;
  pa.contact_choice = {20, 30, 40, 60};
  Engine<D> ref(g, box, p), vec(g, box, pv), sca(g, box, ps), aut(g, box, pa);
  int thin = 0;                                      // evaluations on rows thinner than the list
  long aut_whole = aut.near_rows().whole() ? 1 : 0;  // the choice's evaluations (frictionless)
  for (int k = 0; k < 1500; ++k) {
    ref.step(), vec.step(), sca.step(), aut.step();
    thin += vec.near_rows().whole() ? 0 : 1;
    aut_whole += aut.near_rows().whole() ? 1 : 0;
  }
  // Frictionless, the timed choice runs on whole rows only: on thin ones kAuto takes the
  // flat vector pass, with no trial.
  if (c.friction == Friction::kNone) {
    EXPECT_EQ(aut.contact_choice().runs(0) + aut.contact_choice().runs(1), aut_whole);
    EXPECT_LT(aut_whole, 1501 - 1000);
  }
  for (const Engine<D>* e : {&vec, &sca, &aut}) {
    EXPECT_EQ(bits_differ(e->grains().x, ref.grains().x), 0u);
    EXPECT_EQ(bits_differ(e->grains().v, ref.grains().v), 0u);
    EXPECT_EQ(bits_differ(e->grains().f, ref.grains().f), 0u);
    EXPECT_EQ(bits_differ(e->grains().omega, ref.grains().omega), 0u);
    EXPECT_EQ(bits_differ(e->grains().torque, ref.grains().torque), 0u);
    EXPECT_EQ(bits_differ(e->tangential_springs(), ref.tangential_springs()), 0u);
    EXPECT_EQ(e->max_overlap(), ref.max_overlap());
  }
  // Not vacuous: thin rows carried most evaluations, were taken again and again, and
  // left out pairs of the list.
  EXPECT_GT(thin, 1000);
  EXPECT_GT(vec.near_rows().takes(), 10);
  EXPECT_GT(vec.near_rows().takes(), 2 * vec.lists().builds());
  EXPECT_GT(ref.max_overlap(), 0.0);
  if (c.friction == Friction::kCundallStrack) {  // springs carried through the takes
    const auto& u = ref.tangential_springs();
    EXPECT_GT(std::count_if(u.begin(), u.end(), [](const Vec<D>& s) { return norm2(s) > 0.0; }), 20);
  }
  if (!vec.near_rows().whole()) {
    EXPECT_LT(vec.near_rows().list().pairs(), vec.lists().contact().pairs());
  }
}

class NearRowsBits : public ::testing::TestWithParam<Case> {};

TEST_P(NearRowsBits, NearRowsGiveTheWholeListsBits) {
  const Case c = GetParam();
  if (c.dim == 2)
    compare_near_rows<2>(c);
  else
    compare_near_rows<3>(c);
}

/// The partner sums (PartnerSums): added straight onto the partners by a one-thread pass
/// (kAuto), or written to the slots and added by pass 2 (kSlots, and every pass on two
/// threads), the same bits on every pass: forces, torques, springs and trajectories.
/// A third engine switches between the two forms every few steps, so Cundall–Strack's
/// branch-free pass meets slots that partner-sum evaluations left unwritten.
struct SumsCase {
  int dim;
  Friction friction;
  ContactKernel kernel;
  int side;               ///< lattice sites per axis: 1 puts a grain's own images in its row
  bool creeping = false;  ///< the slow bed, on thin near rows (else the fast one, whole rows)
  bool relative = false;  ///< contact.damping = "relative"
};

void PrintTo(const SumsCase& c, std::ostream* os) {
  *os << c.dim << "D, " << (c.friction == Friction::kCundallStrack ? "Cundall-Strack" : "frictionless")
      << (c.relative ? " relative" : "") << ", kernel " << static_cast<int>(c.kernel) << ", side " << c.side
      << (c.creeping ? ", creeping" : "");
}

template <int D>
void compare_partner_sums(const SumsCase& c) {
  Rng rng(31 + c.dim);
  const int layers = D == 3 ? 12 : 20;
  const Grains<D> g = c.creeping ? creeping_bed<D>(c.side, D == 3 ? 8 : 12, rng) : spinning_bed<D>(c.side, layers, rng);
  const Box<D> box = testkit::cube<D>(1.02 * c.side);
  EngineParams p = case_params(Case{c.dim, Integrator::kVerlet, 0.05, 1, c.friction, c.relative});
  p.contact_kernel = c.kernel;
  p.contact_choice = {20, 30, 40, 60};  // kAuto: both passes, by turns
  EngineParams ps = p, p2 = p;
  ps.partner_sums = PartnerSums::kSlots;
  p2.threads = 2;
  Engine<D> on(g, box, p), slots(g, box, ps), mixed(g, box, p), two(g, box, p2);
  const bool team = g.size() >= 2000;  // two threads share the loops from 2000 grains on
  EXPECT_EQ(two.threads_in_use(), team ? 2 : 1);
  EXPECT_EQ(bits_differ(on.grains().f, slots.grains().f), 0u) << "forces of the first evaluation";
  const int steps = c.creeping ? 1500 : 300;
  int thin = 0;
  for (int k = 0; k < steps; ++k) {
    mixed.set_partner_sums(k % 10 < 5 ? PartnerSums::kAuto : PartnerSums::kSlots);
    on.step(), slots.step(), mixed.step();
    if (team) two.step();
    thin += on.near_rows().whole() ? 0 : 1;
  }
  std::vector<const Engine<D>*> others{&slots, &mixed};
  if (team) others.push_back(&two);
  for (const Engine<D>* e : others) {
    EXPECT_EQ(bits_differ(e->grains().x, on.grains().x), 0u);
    EXPECT_EQ(bits_differ(e->grains().v, on.grains().v), 0u);
    EXPECT_EQ(bits_differ(e->grains().omega, on.grains().omega), 0u);
    EXPECT_EQ(bits_differ(e->grains().f, on.grains().f), 0u);
    EXPECT_EQ(bits_differ(e->grains().torque, on.grains().torque), 0u);
    EXPECT_EQ(bits_differ(e->tangential_springs(), on.tangential_springs()), 0u);
    EXPECT_EQ(e->max_overlap(), on.max_overlap());
  }
  // Not vacuous: contacts made and broken across list builds, on thin rows for the
  // creeping bed, and with a grain's own images for side 1.
  EXPECT_GT(on.lists().builds(), 1);
  EXPECT_GT(on.max_overlap(), 0.0);
  if (c.creeping) {
    EXPECT_GT(thin, steps / 2);
  }
  if (c.side == 1) {
    const PairList& l = on.lists().contact();
    int own_images = 0;
    for (std::size_t i = 0; i + 1 < l.start.size(); ++i)
      for (std::uint32_t q = l.start[i]; q < l.start[i + 1]; ++q) own_images += l.j[q] == i;
    EXPECT_GT(own_images, 0);
  }
}

class PartnerSumsBits : public ::testing::TestWithParam<SumsCase> {};

TEST_P(PartnerSumsBits, AddedOnGivesTheSlotsBits) {
  const SumsCase c = GetParam();
  if (c.dim == 2)
    compare_partner_sums<2>(c);
  else
    compare_partner_sums<3>(c);
}

INSTANTIATE_TEST_SUITE_P(Beds, PartnerSumsBits,
                         ::testing::Values(SumsCase{3, Friction::kCundallStrack, ContactKernel::kVector, 6},
                                           SumsCase{3, Friction::kCundallStrack, ContactKernel::kAuto, 13},
                                           SumsCase{3, Friction::kCundallStrack, ContactKernel::kScalar, 1},
                                           SumsCase{2, Friction::kCundallStrack, ContactKernel::kVector, 100},
                                           SumsCase{2, Friction::kCundallStrack, ContactKernel::kScalar, 20, true},
                                           SumsCase{3, Friction::kNone, ContactKernel::kVector, 13},
                                           SumsCase{3, Friction::kNone, ContactKernel::kAuto, 1},
                                           SumsCase{3, Friction::kNone, ContactKernel::kScalar, 6, true},
                                           SumsCase{2, Friction::kNone, ContactKernel::kVector, 20, false, true},
                                           SumsCase{2, Friction::kNone, ContactKernel::kAuto, 100, true}));

INSTANTIATE_TEST_SUITE_P(Beds, NearRowsBits,
                         ::testing::Values(Case{3, Integrator::kVerlet, 0.0, 1, Friction::kNone},
                                           Case{2, Integrator::kVerlet, 0.0, 1, Friction::kNone},
                                           Case{3, Integrator::kGear6, 0.0, 1, Friction::kNone},
                                           Case{3, Integrator::kVerlet, 0.5, 1}, Case{3, Integrator::kVerlet, 0.05, 2},
                                           Case{2, Integrator::kGear6, 0.05, 1},
                                           Case{3, Integrator::kVerlet, 0.0, 2, Friction::kNone},
                                           Case{2, Integrator::kVerlet, 0.0, 1, Friction::kNone, true}),
                         case_name);

INSTANTIATE_TEST_SUITE_P(Beds, ContactKernelBits,
                         ::testing::Values(Case{3, Integrator::kVerlet, 0.5, 1}, Case{3, Integrator::kVerlet, 0.05, 1},
                                           Case{2, Integrator::kVerlet, 0.5, 1}, Case{2, Integrator::kGear6, 0.05, 1},
                                           Case{3, Integrator::kGear6, 0.5, 1}, Case{3, Integrator::kVerlet, 0.5, 2},
                                           Case{2, Integrator::kVerlet, 0.05, 2},
                                           Case{3, Integrator::kVerlet, 0.0, 1, Friction::kNone},
                                           Case{2, Integrator::kVerlet, 0.0, 1, Friction::kNone},
                                           Case{3, Integrator::kGear6, 0.0, 1, Friction::kNone},
                                           Case{3, Integrator::kVerlet, 0.0, 2, Friction::kNone},
                                           Case{3, Integrator::kVerlet, 0.0, 1, Friction::kNone, true},
                                           Case{2, Integrator::kVerlet, 0.0, 2, Friction::kNone, true}),
                         case_name);

}  // namespace
