#pragma once
// Resistance matrices of dense random configurations, assembled as the dynamics does, and their
// dense form, for tests of the force balance and its solvers.
#include <Eigen/Dense>

#include <cstdint>
#include <vector>

#include "thicken/dynamics/contributions.hpp"
#include "thicken/dynamics/resistance_matrix.hpp"
#include "thicken/neighbours/neighbour_list.hpp"
#include "thicken/scene/initial_configuration.hpp"
#include "thicken/terms/lubrication.hpp"
#include "thicken/terms/stokes_drag.hpp"

namespace thicken {

inline Configuration dense_configuration(int count, double size_ratio, std::uint64_t seed) {
  GeneratedParticles g;
  g.count = count;
  g.volume_fraction = 0.55;
  g.size_ratio = size_ratio;
  g.small_fraction = 0.5;
  g.seed = seed;
  return generate_configuration(g);
}

// R_FU of a configuration with drag and lubrication, as the dynamics assembles it.
inline ResistanceMatrix assemble(const Configuration& c, double strain) {
  const Lubrication lub(LubricationParams{});
  const InteractionTerm* terms[] = {&lub};
  NeighbourList list(NeighbourSettings{0.5},
                     [&](double ai, double aj) { return lub.range(ai, aj); });
  list.build(c.particles.position, c.particles.radius, c.box, strain);
  Contributions out;
  out.reset(c.particles.size(), 1);
  accumulate_pair_forces(
      terms, list.pairs(),
      {c.particles.position, c.particles.radius, c.particles.species, &c.box, strain}, false, out);
  std::vector<double> t(c.particles.size(), 0.0), r(c.particles.size(), 0.0);
  StokesDrag().add_diagonal_resistance(c.particles.radius, t, r);
  ResistanceMatrix m;
  m.reset(t, r);
  for (const auto& h : out.hydrodynamics) m.add_pair(h);
  return m;
}

inline Eigen::MatrixXd dense(const ResistanceMatrix& m) {
  const auto n = static_cast<Eigen::Index>(m.dimension());
  Eigen::MatrixXd d(n, n);
  Eigen::VectorXd e = Eigen::VectorXd::Zero(n), col;
  for (Eigen::Index k = 0; k < n; ++k) {
    e[k] = 1.0;
    m.multiply(e, col);
    d.col(k) = col;
    e[k] = 0.0;
  }
  return d;
}

}  // namespace thicken
