#include "thicken/neighbours/neighbour_list.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <tuple>
#include <vector>

#include "thicken/core/error.hpp"

namespace thicken {
namespace {

double contact_range(double, double) {
  return 0.0;
}
// Lubrication-like: reduced gap s < 0.5, i.e. h < 0.5 (a_i + a_j) / 2 (M4).
double lubrication_range(double ai, double aj) {
  return 0.25 * (ai + aj);
}

struct Sample {
  std::vector<Vec3> position;
  std::vector<double> radius;
};

// Random spheres (overlaps allowed) with unwrapped positions far outside the box [0, L)^3, of
// radius 4 (the large_fraction) or 1, or with continuous radii in [0.5, 2) (no two equal).
Sample random_sample(std::size_t n, double edge, double large_fraction, std::uint64_t seed,
                     bool continuous = false) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-2.0 * edge, 3.0 * edge);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Sample s;
  for (std::size_t k = 0; k < n; ++k) {
    s.position.emplace_back(u(rng), u(rng), u(rng));
    s.radius.push_back(continuous ? 0.5 + 1.5 * unit(rng) : unit(rng) < large_fraction ? 4.0 : 1.0);
  }
  return s;
}

// Pairs whose nearest images straddle a z face of the box (so the Lees-Edwards shift matters).
std::size_t pairs_across_z(const std::vector<NeighbourPair>& pairs, const Sample& s,
                           const LeesEdwardsBox& box, double strain) {
  std::size_t count = 0;
  for (const NeighbourPair& p : pairs) {
    const double dz = box.wrap(s.position[p.j], strain).z() - box.wrap(s.position[p.i], strain).z();
    if (std::abs(dz) > 0.5 * box.edge()) ++count;
  }
  return count;
}

std::string describe_difference(const std::vector<NeighbourPair>& a,
                                const std::vector<NeighbourPair>& b) {
  std::vector<NeighbourPair> only_a, only_b;
  std::set_difference(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(only_a));
  std::set_difference(b.begin(), b.end(), a.begin(), a.end(), std::back_inserter(only_b));
  std::string text = std::to_string(only_a.size()) + " only in the list, " +
                     std::to_string(only_b.size()) + " only in brute force";
  if (!only_b.empty())
    text += "; e.g. (" + std::to_string(only_b[0].i) + ", " + std::to_string(only_b[0].j) + ")";
  return text;
}

enum class Mix { bidisperse, monodisperse, polydisperse };
enum class Range { contact, lubrication };

std::string case_name(const ::testing::TestParamInfo<std::tuple<Mix, Range, double>>& info) {
  const Mix mix = std::get<0>(info.param);
  const Range range = std::get<1>(info.param);
  // Strain 2.718... is the arbitrary non-trivial one (shift 0.718 L); 7.5 gives shift L/2.
  const long milli = std::lround(1000.0 * std::get<2>(info.param));
  return std::string(mix == Mix::bidisperse     ? "Bidisperse"
                     : mix == Mix::monodisperse ? "Monodisperse"
                                                : "Polydisperse") +
         (range == Range::contact ? "Contact" : "Lubrication") + "StrainMilli" +
         std::to_string(milli);
}

class NeighbourListMatchesBruteForce
    : public ::testing::TestWithParam<std::tuple<Mix, Range, double>> {};

TEST_P(NeighbourListMatchesBruteForce, OnRandomUnwrappedConfigurations) {
  const auto [mix, range_kind, strain] = GetParam();
  const bool bi = mix == Mix::bidisperse;
  const bool poly = mix == Mix::polydisperse;
  const PairRange range =
      range_kind == Range::contact ? PairRange(contact_range) : PairRange(lubrication_range);
  const double skin = 0.7;
  // Just above twice the largest cutoff, so ghosts on opposite faces both matter.
  const double largest = bi ? 4.0 : poly ? 2.0 : 1.0;
  const double largest_cutoff = 2.0 * largest + range(largest, largest) + skin;
  const double edge = 2.0 * largest_cutoff + 0.5;
  const LeesEdwardsBox box(edge);
  for (std::uint64_t seed : {1u, 2u}) {
    const Sample s = random_sample(bi ? 600 : 500, edge, bi ? 0.2 : 0.0, seed, poly);
    NeighbourList list(NeighbourSettings{skin}, range);
    list.build(s.position, s.radius, box, strain);
    const auto expected = brute_force_pairs(s.position, s.radius, box, strain, range, skin);
    ASSERT_GT(expected.size(), 100u);
    EXPECT_GT(pairs_across_z(expected, s, box, strain), 10u);  // the LE images are exercised
    EXPECT_EQ(list.pairs(), expected) << describe_difference(list.pairs(), expected);
    EXPECT_EQ(list.build_count(), 1u);
  }
}

INSTANTIATE_TEST_SUITE_P(StrainsAndRanges, NeighbourListMatchesBruteForce,
                         ::testing::Combine(::testing::Values(Mix::bidisperse, Mix::monodisperse,
                                                              Mix::polydisperse),
                                            ::testing::Values(Range::contact, Range::lubrication),
                                            ::testing::Values(0.0, 0.3, 1.0, 7.5, 2.718281828)),
                         case_name);

TEST(NeighbourList, BruteForceDependsOnTheStrain) {
  // Guards the comparison above: a list that ignored the Lees-Edwards shift would differ.
  const double edge = 20.0;
  const LeesEdwardsBox box(edge);
  const Sample s = random_sample(600, edge, 0.2, 3);
  const auto at0 = brute_force_pairs(s.position, s.radius, box, 0.0, contact_range, 0.7);
  const auto at3 = brute_force_pairs(s.position, s.radius, box, 0.3, contact_range, 0.7);
  EXPECT_NE(at0, at3);
  NeighbourList list(NeighbourSettings{0.7}, contact_range);
  list.build(s.position, s.radius, box, 0.3);
  EXPECT_EQ(list.pairs(), at3);
}

TEST(NeighbourList, NewRadiiGetNewCutoffs) {
  // The list keeps its per-radius cutoffs between builds: a build with other radii must not use
  // the old ones (here all spheres grow, so the old cutoffs would miss pairs).
  const double edge = 30.0;
  const LeesEdwardsBox box(edge);
  Sample s = random_sample(500, edge, 0.0, 3, true);
  NeighbourList list(NeighbourSettings{0.7}, lubrication_range);
  list.build(s.position, s.radius, box, 0.3);
  for (double& a : s.radius) a *= 1.5;
  list.build(s.position, s.radius, box, 0.3);
  const auto expected = brute_force_pairs(s.position, s.radius, box, 0.3, lubrication_range, 0.7);
  EXPECT_EQ(list.pairs(), expected) << describe_difference(list.pairs(), expected);
}

TEST(NeighbourList, ListIsSortedAndUnique) {
  const double edge = 24.0;
  const LeesEdwardsBox box(edge);
  const Sample s = random_sample(800, edge, 0.2, 4);
  NeighbourList list(NeighbourSettings{1.0}, lubrication_range);
  list.build(s.position, s.radius, box, 0.45);
  const auto& pairs = list.pairs();
  EXPECT_TRUE(std::is_sorted(pairs.begin(), pairs.end()));
  EXPECT_EQ(std::adjacent_find(pairs.begin(), pairs.end()), pairs.end());
  for (const NeighbourPair& p : pairs) EXPECT_LT(p.i, p.j);
}

TEST(NeighbourList, RejectsABoxTooSmallForTheCutoff) {
  const double cutoff = 8.0 + 2.0 + 1.0;  // two large spheres, lubrication range, skin
  const Sample s = random_sample(50, 2.0 * cutoff, 0.5, 5);
  NeighbourList list(NeighbourSettings{1.0}, lubrication_range);
  try {
    list.build(s.position, s.radius, LeesEdwardsBox(2.0 * cutoff - 0.01), 0.0);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    // The message names the scene keys that set the box and the cutoff, not an internal name.
    for (const char* key : {"particles.count", "particles.volume_fraction", "particles.size_ratio",
                            "terms.lubrication.max_gap", "neighbours.skin", "neighbours.slot_skin"})
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << key << ": " << e.what();
  }
  EXPECT_NO_THROW(list.build(s.position, s.radius, LeesEdwardsBox(2.0 * cutoff + 0.01), 0.0));
}

TEST(NeighbourList, RejectsANonPositiveSkin) {
  EXPECT_THROW(NeighbourList(NeighbourSettings{0.0}, contact_range), InputError);
  EXPECT_THROW(NeighbourList(NeighbourSettings{-1.0}, contact_range), InputError);
}

TEST(NeighbourList, HandlesEmptyAndSingleParticleConfigurations) {
  const LeesEdwardsBox box(10.0);
  NeighbourList list(NeighbourSettings{1.0}, contact_range);
  list.build({}, {}, box, 0.0);
  EXPECT_TRUE(list.pairs().empty());
  const std::vector<Vec3> one = {Vec3(0.1, 0.1, 0.1)};
  const std::vector<double> radius = {1.0};
  list.build(one, radius, box, 0.3);  // its own ghosts must not pair with it
  EXPECT_TRUE(list.pairs().empty());
}

// --- needs_rebuild ---------------------------------------------------------------------------

class NeedsRebuild : public ::testing::Test {
 protected:
  static constexpr double kSkin = 1.0;
  static constexpr double kEdge = 24.0;
  static constexpr double kStrain = 0.3;
  static constexpr double kLargestCutoff = 8.0 + 2.0 + kSkin;  // large pair, lubrication range

  NeedsRebuild() : box_(kEdge), sample_(random_sample(400, kEdge, 0.2, 7)) {}

  // Adds the affine displacement of U_inf = gamma_dot (z - L/2) e_x over a strain increment.
  std::vector<Vec3> sheared(double dstrain) const {
    std::vector<Vec3> r = sample_.position;
    for (Vec3& p : r) p.x() += dstrain * (p.z() - 0.5 * kEdge);
    return r;
  }

  LeesEdwardsBox box_;
  Sample sample_;
};

TEST_F(NeedsRebuild, TrueBeforeTheFirstBuildFalseRightAfter) {
  NeighbourList list(NeighbourSettings{kSkin}, lubrication_range);
  EXPECT_TRUE(list.needs_rebuild(sample_.position, kStrain));
  list.build(sample_.position, sample_.radius, box_, kStrain);
  EXPECT_FALSE(list.needs_rebuild(sample_.position, kStrain));
}

TEST_F(NeedsRebuild, TrueOnceOneParticleMovedMoreThanHalfTheSkin) {
  NeighbourList list(NeighbourSettings{kSkin}, lubrication_range);
  list.build(sample_.position, sample_.radius, box_, kStrain);
  // Particles first and last in the blocks the check is made over, and one inside.
  for (const std::size_t k :
       {std::size_t{0}, std::size_t{17}, std::size_t{255}, std::size_t{256}, std::size_t{399}}) {
    std::vector<Vec3> r = sample_.position;
    r[k] += 0.45 * kSkin * Vec3(0.0, 0.6, 0.8);
    EXPECT_FALSE(list.needs_rebuild(r, kStrain)) << "particle " << k;
    r[k] = sample_.position[k] + 0.55 * kSkin * Vec3(0.0, 0.6, 0.8);
    EXPECT_TRUE(list.needs_rebuild(r, kStrain)) << "particle " << k;
  }
}

TEST_F(NeedsRebuild, LargestPairDriftIsTwiceTheLargestNonaffineMoveAndTheShear) {
  NeighbourList list(NeighbourSettings{kSkin}, lubrication_range);
  list.build(sample_.position, sample_.radius, box_, kStrain);
  EXPECT_EQ(list.largest_pair_drift(sample_.position, kStrain), 0.0);
  const double dstrain = 0.01;
  auto r = sheared(dstrain);
  r[300] += Vec3(0.03, 0.0, 0.04);  // 0.05 nonaffine, in the second block
  r[10] += Vec3(0.0, 0.02, 0.0);
  EXPECT_NEAR(list.largest_pair_drift(r, kStrain + dstrain), 2.0 * 0.05 + dstrain * kLargestCutoff,
              1e-12);
}

TEST_F(NeedsRebuild, TrueWhenTheParticleCountChanged) {
  NeighbourList list(NeighbourSettings{kSkin}, lubrication_range);
  list.build(sample_.position, sample_.radius, box_, kStrain);
  std::vector<Vec3> r = sample_.position;
  r.pop_back();
  EXPECT_TRUE(list.needs_rebuild(r, kStrain));
}

TEST_F(NeedsRebuild, AffineShearWithinTheSkinKeepsTheListValid) {
  NeighbourList list(NeighbourSettings{kSkin}, lubrication_range);
  list.build(sample_.position, sample_.radius, box_, kStrain);
  // The unwrapped positions reach |z - L/2| ~ 2.5 L: their affine displacement (~ 5 here) is far
  // above the skin, yet it is no reason to rebuild (relative to z instead of z - L/2 it would be).
  const double small = 0.9 * kSkin / kLargestCutoff;
  const auto r = sheared(small);
  EXPECT_FALSE(list.needs_rebuild(r, kStrain + small));
  EXPECT_FALSE(list.needs_rebuild(sheared(-small), kStrain - small));
  const auto needed =
      brute_force_pairs(r, sample_.radius, box_, kStrain + small, lubrication_range, 0.0);
  EXPECT_TRUE(
      std::includes(list.pairs().begin(), list.pairs().end(), needed.begin(), needed.end()));
  // A strain increment whose shear alone can bring a pair in from beyond the skin.
  const double large = 1.1 * kSkin / kLargestCutoff;
  EXPECT_TRUE(list.needs_rebuild(sheared(large), kStrain + large));
  EXPECT_TRUE(list.needs_rebuild(sheared(-large), kStrain - large));
}

TEST_F(NeedsRebuild, StrainAndNonaffineMotionAddUp) {
  NeighbourList list(NeighbourSettings{kSkin}, lubrication_range);
  list.build(sample_.position, sample_.radius, box_, kStrain);
  const double dstrain = 0.5 * kSkin / kLargestCutoff;  // uses half the skin
  auto r = sheared(dstrain);
  r[3] += Vec3(0.0, 0.2 * kSkin, 0.0);  // 2 * 0.2 = 0.4 of the skin: still valid
  EXPECT_FALSE(list.needs_rebuild(r, kStrain + dstrain));
  r[3] += Vec3(0.0, 0.1 * kSkin, 0.0);  // 2 * 0.3 = 0.6: together above the skin
  EXPECT_TRUE(list.needs_rebuild(r, kStrain + dstrain));
}

// While needs_rebuild is false the old list must contain every pair within the interaction range
// (brute force with skin 0), whatever the small random moves and strain increments did.
TEST_F(NeedsRebuild, ValidListIsASupersetOfTheInteractingPairs) {
  for (const PairRange& range : {PairRange(contact_range), PairRange(lubrication_range)}) {
    std::mt19937_64 rng(42);
    std::normal_distribution<double> kick(0.0, 0.03);
    const Sample s = random_sample(300, kEdge, 0.2, 8);
    std::vector<Vec3> r = s.position;
    double strain = kStrain;
    NeighbourList list(NeighbourSettings{kSkin}, range);
    list.build(r, s.radius, box_, strain);
    auto at_build = brute_force_pairs(r, s.radius, box_, strain, range, 0.0);
    int checked = 0;
    int changed = 0;  // checks where the interacting pairs differed from those at the build
    for (int step = 0; step < 150; ++step) {
      const double dstrain = 0.004;
      for (Vec3& p : r) {
        p.x() += dstrain * (p.z() - 0.5 * kEdge);
        p += Vec3(kick(rng), kick(rng), kick(rng));
      }
      strain += dstrain;
      if (list.needs_rebuild(r, strain)) {
        list.build(r, s.radius, box_, strain);
        at_build = brute_force_pairs(r, s.radius, box_, strain, range, 0.0);
        continue;
      }
      const auto needed = brute_force_pairs(r, s.radius, box_, strain, range, 0.0);
      ASSERT_TRUE(
          std::includes(list.pairs().begin(), list.pairs().end(), needed.begin(), needed.end()))
          << "step " << step << ": " << describe_difference(list.pairs(), needed);
      ++checked;
      if (needed != at_build) ++changed;
    }
    // The test is only worth something if lists lived for several steps and pairs came and went.
    EXPECT_GT(list.build_count(), 3u);
    EXPECT_GT(checked, 50);
    EXPECT_GT(changed, 20);
  }
}

// largest_pair_drift bounds how far every listed pair's centre distance has moved since the build
// (the root functions rely on it to skip pairs that cannot have come into contact), and is tight
// to within a factor of a few.
TEST_F(NeedsRebuild, PairDriftBoundsEveryListedPairsChangeOfDistance) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> kick(0.0, 0.02);
  NeighbourList list(NeighbourSettings{kSkin}, lubrication_range);
  list.build(sample_.position, sample_.radius, box_, kStrain);
  std::vector<double> built;
  for (const NeighbourPair& p : list.pairs())
    built.push_back(box_.separation(sample_.position[p.i], sample_.position[p.j], kStrain).norm());
  EXPECT_DOUBLE_EQ(list.largest_pair_drift(sample_.position, kStrain), 0.0);
  for (const double dstrain : {0.002, -0.01, 0.03}) {
    auto r = sheared(dstrain);
    for (Vec3& p : r) p += Vec3(kick(rng), kick(rng), kick(rng));
    const double drift = list.largest_pair_drift(r, kStrain + dstrain);
    double largest = 0.0;
    for (std::size_t k = 0; k < list.pairs().size(); ++k) {
      const NeighbourPair& p = list.pairs()[k];
      const double now = box_.separation(r[p.i], r[p.j], kStrain + dstrain).norm();
      largest = std::max(largest, std::abs(now - built[k]));
    }
    EXPECT_LE(largest, drift) << "dstrain " << dstrain;
    EXPECT_GT(largest, 0.2 * drift) << "dstrain " << dstrain;
  }
}

}  // namespace
}  // namespace thicken
