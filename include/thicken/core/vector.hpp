#pragma once
// Small fixed-size linear algebra used everywhere: Eigen aliases, so that the
// physics code reads like the formulas in docs/model.md.
#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products

namespace thicken {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

// Axes (model M1): flow x, vorticity y, gradient z.
inline constexpr int kFlow = 0;
inline constexpr int kVorticity = 1;
inline constexpr int kGradient = 2;

}  // namespace thicken
