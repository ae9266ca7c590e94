#include "thicken/scene/particles.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "thicken/core/error.hpp"

namespace thicken {

double Particles::largest_radius() const {
  return radius.empty() ? 0.0 : *std::max_element(radius.begin(), radius.end());
}

double Particles::total_volume() const {
  double v = 0.0;
  for (double a : radius) v += 4.0 / 3.0 * std::numbers::pi * a * a * a;
  return v;
}

double Particles::polydispersity() const {
  if (radius.empty()) return 0.0;
  double mean = 0.0;
  for (double a : radius) mean += a;
  mean /= static_cast<double>(radius.size());
  double variance = 0.0;
  for (double a : radius) variance += (a - mean) * (a - mean);
  variance /= static_cast<double>(radius.size());
  return std::sqrt(variance) / mean;
}

int Particles::labels() const {
  int most = 2;
  for (const Species s : species) most = std::max(most, species_label(s));
  return most;
}

namespace {

// All 17 digits: an edge and a radius that differ in the last place must look different.
std::string exact(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

}  // namespace

void label_size_classes(Particles& particles, std::span<const double> edges) {
  if (edges.empty()) return;
  for (std::size_t k = 0; k < particles.size(); ++k) {
    const double a = particles.radius[k];
    if (!(a >= edges.front() && a <= edges.back()))
      throw InputError("particles.size_class_edges",
                       "[" + exact(edges.front()) + ", ..., " + exact(edges.back()) + "]",
                       "edges whose classes hold every radius (sphere " + std::to_string(k) +
                           " has radius " + exact(a) + " a)");
    // The class counted from the smallest: the last edge closes the largest class.
    const auto upper = std::upper_bound(edges.begin() + 1, edges.end() - 1, a);
    const int from_smallest = static_cast<int>(upper - (edges.begin() + 1));
    const int classes = static_cast<int>(edges.size()) - 1;
    particles.species[k] = static_cast<Species>(std::max(classes, 2) - from_smallest);
  }
}

}  // namespace thicken
