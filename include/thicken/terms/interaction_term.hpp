#pragma once
// An interaction term: a small evaluator of one force law. The shared driver in
// dynamics/contributions loops over pairs, applies the third law and accumulates the stresslet
// r_ij (x) F_ij, so a term only says what one pair (or one particle) feels. Terms never see the
// integrator or the system.
#include <span>
#include <string_view>

#include "thicken/terms/pair_geometry.hpp"
#include "thicken/terms/pair_hydrodynamics.hpp"

namespace thicken {

class InteractionTerm {
 public:
  virtual ~InteractionTerm() = default;

  // Scene-file name of the term ("stokes_drag", ...).
  virtual std::string_view name() const = 0;
  // Name of the stress part this term's pair forces produce ("contact_normal", ...).
  virtual std::string_view stress_part() const { return name(); }

  // Pair terms act on pairs with surface gap h < range(a_i, a_j).
  virtual bool is_pair_term() const { return false; }
  virtual double range(double /*radius_i*/, double /*radius_j*/) const { return 0.0; }
  virtual void add_pair_force(const PairGeometry& /*pair*/, PairForce& /*out*/) const {}

  // Terms with a pair resistance (lubrication) add blocks to R_FU, forcing R_FE : E and a stresslet
  // (M3, M7) for pairs with h < range; they exert no direct force.
  virtual bool has_pair_resistance() const { return false; }
  virtual void pair_hydrodynamics(const PairGeometry& /*pair*/, PairHydrodynamics& /*out*/) const {}
  // The pair's stresslet S_i + S_j for non-affine velocities (U - U_inf, Omega - Omega_inf) of i
  // and j and rate of strain E.
  virtual Mat3 pair_stresslet(const PairHydrodynamics& /*pair*/, const Vec6& /*velocity_i*/,
                              const Vec6& /*velocity_j*/, const Mat3& /*strain_rate*/) const {
    return Mat3::Zero();
  }

  // Terms with a one-body resistance (Stokes drag) add to the diagonal of R_FU (M3).
  virtual bool has_diagonal_resistance() const { return false; }
  virtual void add_diagonal_resistance(std::span<const double> /*radius*/,
                                       std::span<double> /*translational*/,
                                       std::span<double> /*rotational*/) const {}
};

}  // namespace thicken
