#include "thicken/core/lees_edwards_box.hpp"

#include <cmath>
#include <string>

#include "thicken/core/error.hpp"

namespace thicken {
namespace {

// x mod L into [0, L), robust to x a tiny negative number rounding up to L.
double wrap_into(double x, double edge) {
  double w = x - edge * std::floor(x / edge);
  return w >= edge ? 0.0 : w;
}

}  // namespace

LeesEdwardsBox::LeesEdwardsBox(double edge) : edge_(edge) {
  if (!(edge > 0.0) || !std::isfinite(edge))
    throw InputError("box.edge", std::to_string(edge), "a finite length > 0");
}

double LeesEdwardsBox::shift(double strain) const {
  return wrap_into(strain * edge_, edge_);
}

Vec3 LeesEdwardsBox::wrap(const Vec3& r, double strain) const {
  const double images = std::floor(r.z() / edge_);
  Vec3 w;
  w.z() = r.z() - images * edge_;
  if (w.z() >= edge_) w.z() = 0.0;  // r.z a tiny negative number
  w.x() = wrap_into(r.x() - images * shift(strain), edge_);
  w.y() = wrap_into(r.y(), edge_);
  return w;
}

}  // namespace thicken
