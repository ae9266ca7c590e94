#include "thicken/neighbours/neighbour_list.hpp"

#include <nanoflann.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <utility>

#include "thicken/core/error.hpp"

namespace thicken {
namespace {

std::string number_text(double v) {
  std::ostringstream out;
  out.precision(12);
  out << v;
  return out.str();
}

// x mod L into [0, L) (same convention as LeesEdwardsBox::wrap).
double wrap_coordinate(double x, double edge) {
  const double w = x - edge * std::floor(x / edge);
  return w >= edge ? 0.0 : w;
}

// --- nanoflann adaptor: the only place its types appear (they were renamed in 1.5) -------------

// Wrapped particles followed by their ghost images, in nanoflann's dataset interface.
struct PointCloud {
  std::vector<Vec3> points;
  std::size_t kdtree_get_point_count() const { return points.size(); }
  double kdtree_get_pt(std::size_t idx, std::size_t dim) const {
    return points[idx][static_cast<Eigen::Index>(dim)];
  }
  template <class BoundingBox>
  bool kdtree_get_bbox(BoundingBox&) const {
    return false;  // let nanoflann compute it
  }
};

class KdTree {
 public:
  explicit KdTree(const PointCloud& cloud)
      : index_(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(kLeafSize)) {}

  // Points strictly closer than radius to q: (index, squared distance), unsorted.
  void radius_search(const Vec3& q, double radius,
                     std::vector<std::pair<std::size_t, double>>& hits) const {
    index_.radiusSearch(q.data(), radius * radius, hits,
                        nanoflann::SearchParams(32, 0.0f, /*sorted=*/false));
  }

 private:
  static constexpr std::size_t kLeafSize = 10;
  using Index =
      nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, PointCloud>,
                                          PointCloud, 3, std::size_t>;
  Index index_;
};

}  // namespace

double NeighbourCutoffs::search_radius(double a) const {
  const auto it = std::lower_bound(radii.begin(), radii.end(), a);
  return search[static_cast<std::size_t>(it - radii.begin())];
}

namespace {

// --- cutoffs ----------------------------------------------------------------------------------

double pair_cutoff(double ai, double aj, const PairRange& range, double skin) {
  return ai + aj + range(ai, aj) + skin;
}

NeighbourCutoffs make_cutoffs(std::span<const double> radius, const PairRange& range, double skin) {
  NeighbourCutoffs c;
  c.radii.assign(radius.begin(), radius.end());
  std::sort(c.radii.begin(), c.radii.end());
  c.radii.erase(std::unique(c.radii.begin(), c.radii.end()), c.radii.end());
  c.search.assign(c.radii.size(), 0.0);
  // O(K^2) in the number K of distinct radii: trivial for the bidisperse scenes; a polydisperse
  // one has K = N, which is why a list keeps its cutoffs while the radii stay the same.
  for (std::size_t p = 0; p < c.radii.size(); ++p) {
    for (std::size_t q = 0; q < c.radii.size(); ++q) {
      const double cut = pair_cutoff(c.radii[p], c.radii[q], range, skin);
      if (!std::isfinite(cut) || !(cut > 0.0))
        throw Error("NeighbourList: pair range(" + number_text(c.radii[p]) + ", " +
                    number_text(c.radii[q]) + ") gives the cutoff " + number_text(cut) +
                    ", not a finite length > 0");
      c.search[p] = std::max(c.search[p], cut);
    }
    c.largest = std::max(c.largest, c.search[p]);
  }
  return c;
}

// Appends to the cloud every image of the wrapped point w (other than w itself) that lies within
// margin of the box [0, L)^3: only those can be the nearest image of a neighbour of a particle in
// the box. Across the z faces the image is shifted by +-shift in x (M2) and x is re-wrapped
// before the x and y images are taken, so edges and corners get the right Lees-Edwards offset.
void add_ghosts(const Vec3& w, std::uint32_t owner, double edge, double shift, double margin,
                PointCloud& cloud, std::vector<std::uint32_t>& owners) {
  auto inside = [&](double x) { return x > -margin && x < edge + margin; };
  // Interior points (the majority) have no image near the box.
  if (w.x() >= margin && w.x() <= edge - margin && w.y() >= margin && w.y() <= edge - margin &&
      w.z() >= margin && w.z() <= edge - margin)
    return;
  for (int k = -1; k <= 1; ++k) {
    const double z = w.z() + k * edge;
    if (!inside(z)) continue;
    const double xk = k == 0 ? w.x() : wrap_coordinate(w.x() + k * shift, edge);
    for (int m = -1; m <= 1; ++m) {
      const double x = xk + m * edge;
      if (!inside(x)) continue;
      for (int n = -1; n <= 1; ++n) {
        const double y = w.y() + n * edge;
        if (!inside(y) || (k == 0 && m == 0 && n == 0)) continue;
        cloud.points.emplace_back(x, y, z);
        owners.push_back(owner);
      }
    }
  }
}

}  // namespace

NeighbourList::NeighbourList(NeighbourSettings settings, PairRange range)
    : settings_(settings), range_(std::move(range)) {
  if (!(settings_.skin > 0.0) || !std::isfinite(settings_.skin))
    throw InputError("neighbours.skin", number_text(settings_.skin), "a finite length > 0");
  if (!range_) throw Error("NeighbourList: the pair range function is empty");
}

double NeighbourList::largest_cutoff(std::span<const double> radius, const PairRange& range,
                                     double skin) {
  return make_cutoffs(radius, range, skin).largest;
}

void NeighbourList::build(std::span<const Vec3> positions, std::span<const double> radius,
                          const LeesEdwardsBox& box, double strain) {
  const std::size_t n = positions.size();
  if (radius.size() != n)
    throw Error("NeighbourList::build: " + std::to_string(n) + " positions but " +
                std::to_string(radius.size()) + " radii");
  if (n > std::numeric_limits<std::uint32_t>::max())
    throw Error("NeighbourList::build: too many particles for 32-bit pair indices");

  const double edge = box.edge();
  const double skin = settings_.skin;
  if (!std::ranges::equal(radius, cutoff_radii_) || skin != cutoff_skin_) {
    cutoffs_ = make_cutoffs(radius, range_, skin);
    cutoff_radii_.assign(radius.begin(), radius.end());
    cutoff_skin_ = skin;
  }
  const NeighbourCutoffs& cutoffs = cutoffs_;
  // Two images of a particle are at least L apart, so below L/2 at most one of them can be in
  // range: the nearest image is unique and a pair cannot be listed twice.
  if (0.5 * edge < cutoffs.largest)
    throw InputError(
        "the box is too small for its neighbour cutoff: its edge L = " + number_text(edge) +
        " must be at least twice the largest cutoff a_i + a_j + range + skin = " +
        number_text(cutoffs.largest) +
        " (otherwise the nearest image is not unique). The box grows with "
        "particles.count and shrinks with particles.volume_fraction; the cutoff "
        "grows with the largest radius (1 / particles.size_ratio, or the largest drawn or given "
        "radius), "
        "terms.lubrication.max_gap, neighbours.skin and neighbours.slot_skin");

  PointCloud cloud;
  std::vector<std::uint32_t> owners;
  cloud.points.reserve(2 * n);
  owners.reserve(2 * n);
  for (std::size_t i = 0; i < n; ++i) {
    cloud.points.push_back(box.wrap(positions[i], strain));
    owners.push_back(static_cast<std::uint32_t>(i));
  }
  const double shift = box.shift(strain);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 w = cloud.points[i];  // copy: add_ghosts may reallocate
    add_ghosts(w, static_cast<std::uint32_t>(i), edge, shift, cutoffs.largest, cloud, owners);
  }

  const KdTree tree(cloud);
  pairs_.clear();
  std::vector<std::pair<std::size_t, double>> hits;
  hits.reserve(64);
  for (std::size_t i = 0; i < n; ++i) {
    const double ai = radius[i];
    tree.radius_search(cloud.points[i], cutoffs.search_radius(ai), hits);
    const std::size_t first = pairs_.size();
    for (const auto& [index, distance2] : hits) {
      const std::uint32_t j = owners[index];
      if (j <= i) continue;  // each pair once, from its lower index; never i with itself
      const double cut = pair_cutoff(ai, radius[j], range_, skin);
      if (distance2 < cut * cut) pairs_.push_back({static_cast<std::uint32_t>(i), j});
    }
    std::sort(pairs_.begin() + static_cast<std::ptrdiff_t>(first), pairs_.end());
  }
  // Unique images make duplicates impossible; this guards against rounding at the ghost margin.
  pairs_.erase(std::unique(pairs_.begin(), pairs_.end()), pairs_.end());
  reach_squared_.resize(pairs_.size());
  for (std::size_t p = 0; p < pairs_.size(); ++p) {
    const double ai = radius[pairs_[p].i], aj = radius[pairs_[p].j];
    const double reach = ai + aj + range_(ai, aj);
    reach_squared_[p] = reach * reach;
  }

  built_positions_.assign(positions.begin(), positions.end());
  built_strain_ = strain;
  largest_cutoff_ = cutoffs.largest;
  box_edge_ = edge;
  ++builds_;
}

bool NeighbourList::needs_rebuild(std::span<const Vec3> positions, double strain,
                                  double skin_fraction) const {
  if (builds_ == 0 || positions.size() != built_positions_.size()) return true;
  // A pair unlisted at the build (distance >= cutoff) can come within cutoff - skin only if the
  // shear brought it closer by |dgamma| |dz| <= |dgamma| * cutoff or the particles moved
  // nonaffinely by 2 max |n_i|.
  const double dstrain = strain - built_strain_;
  const double budget = skin_fraction * settings_.skin - std::abs(dstrain) * largest_cutoff_;
  if (budget <= 0.0) return true;
  const double limit2 = 0.25 * budget * budget;  // 2 |n_i| >= budget
  return largest_nonaffine_squared(positions, dstrain, limit2) >= limit2;
}

double NeighbourList::largest_pair_drift(std::span<const Vec3> positions, double strain) const {
  const double dstrain = strain - built_strain_;
  const double largest2 =
      largest_nonaffine_squared(positions, dstrain, std::numeric_limits<double>::infinity());
  return 2.0 * std::sqrt(largest2) + std::abs(dstrain) * largest_cutoff_;
}

// Nonaffine displacement since the build relative to U_inf = gamma_dot (z - L/2) e_x
// (lees_edwards_box.hpp), on the unwrapped positions, for which every image moves affinely. The
// maximum is taken over blocks of particles and tested between them: a loop that can leave at
// every particle does not vectorise, and took 8x as long.
double NeighbourList::largest_nonaffine_squared(std::span<const Vec3> positions, double dstrain,
                                                double stop_at) const {
  constexpr std::size_t kBlock = 256;
  const double centre = 0.5 * box_edge_;
  double largest2 = 0.0;
  for (std::size_t start = 0; start < positions.size(); start += kBlock) {
    const std::size_t end = std::min(positions.size(), start + kBlock);
    for (std::size_t i = start; i < end; ++i) {
      const Vec3& built = built_positions_[i];
      const double dx = positions[i].x() - built.x() - dstrain * (built.z() - centre);
      const double dy = positions[i].y() - built.y();
      const double dz = positions[i].z() - built.z();
      largest2 = std::max(largest2, dx * dx + dy * dy + dz * dz);
    }
    if (largest2 >= stop_at) break;
  }
  return largest2;
}

std::vector<NeighbourPair> brute_force_pairs(std::span<const Vec3> positions,
                                             std::span<const double> radius,
                                             const LeesEdwardsBox& box, double strain,
                                             const PairRange& range, double skin) {
  const std::size_t n = positions.size();
  if (radius.size() != n)
    throw Error("brute_force_pairs: " + std::to_string(n) + " positions but " +
                std::to_string(radius.size()) + " radii");
  std::vector<NeighbourPair> pairs;
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      const double cut = pair_cutoff(radius[i], radius[j], range, skin);
      const Vec3 d = box.separation(positions[i], positions[j], strain);
      if (d.squaredNorm() < cut * cut)
        pairs.push_back({static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j)});
    }
  }
  return pairs;
}

}  // namespace thicken
