#pragma once
// The particles of a scene: species, radius and position (model M2).
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "thicken/core/vector.hpp"

namespace thicken {

// The paper's labels: 1 = large (radius a1), 2 = small (radius a2 = 1). Scenes split into more
// size classes (Scene::size_class_edges) label them 1 (the largest) to K (the smallest): a
// Species holds any label from 1 to kMostSizeClasses.
enum class Species : std::uint8_t { large = 1, small = 2 };

inline constexpr int kMostSizeClasses = 4;
// The pair types of kMostSizeClasses labels: 11, 12, 22, 13, 23, 33, 14, 24, 34, 44.
inline constexpr int kMostContactTypes = kMostSizeClasses * (kMostSizeClasses + 1) / 2;

inline constexpr int species_label(Species s) {
  return static_cast<int>(s);
}

// The contact type of labels i <= j, numbered so that the first types keep their index as labels
// are added: 0 = "11" large-large, 1 = "12" large-small, 2 = "22" small-small (the paper's, M9),
// then 3 = "13", 4 = "23", 5 = "33", ... (j (j - 1) / 2 + i - 1).
inline constexpr int contact_type(Species a, Species b) {
  const int i = species_label(a) < species_label(b) ? species_label(a) : species_label(b);
  const int j = species_label(a) < species_label(b) ? species_label(b) : species_label(a);
  return j * (j - 1) / 2 + i - 1;
}
// The number of contact types among labels 1..labels.
inline constexpr int contact_types(int labels) {
  return labels * (labels + 1) / 2;
}
// "11", "12", ...: the labels of a type.
inline constexpr const char* contact_type_name(int type) {
  constexpr const char* names[kMostContactTypes] = {"11", "12", "22", "13", "23",
                                                    "33", "14", "24", "34", "44"};
  return type >= 0 && type < kMostContactTypes ? names[type] : "?";
}

// Structure of arrays; all three have the same length.
struct Particles {
  std::vector<Vec3> position;  // centre, in a (wrapped into the box or not: see LeesEdwardsBox)
  std::vector<double> radius;  // in a, > 0
  std::vector<Species> species;

  std::size_t size() const { return radius.size(); }
  void add(const Vec3& r, double a, Species s) {
    position.push_back(r);
    radius.push_back(a);
    species.push_back(s);
  }
  double largest_radius() const;
  double total_volume() const;    // sum of 4/3 pi a^3
  double polydispersity() const;  // the radii's standard deviation over their mean
  // The labels the outputs are split by: the largest label, at least 2 (the paper's two species).
  int labels() const;
};

// The radii a scene may give, in a: beyond these the torque drag 4/3 a^3 and the box leave the
// range of a double long before any physics is lost (1e-120 made the drag 0).
inline constexpr double kSmallestRadius = 1e-6;
inline constexpr double kLargestRadius = 1e6;
inline constexpr const char* kRadiusRange = "a radius in [1e-6, 1e6] a";

// The most size-class edges Scene::size_class_edges takes: kMostSizeClasses classes.
inline constexpr std::size_t kMostSizeClassEdges = kMostSizeClasses + 1;

// Sets each sphere's label from its size class (Scene::size_class_edges, ascending): the K
// classes [e_k, e_k+1) (the last closed) get labels K (the smallest) to 1 (the largest), so two
// classes are the paper's small and large; one class is labelled small. Throws InputError naming
// particles.size_class_edges for a radius outside [e_0, e_K].
void label_size_classes(Particles& particles, std::span<const double> edges);

}  // namespace thicken
