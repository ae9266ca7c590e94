#pragma once
// What a SuspensionDynamics holds besides its scene and its ODE state's coordinates: the friction
// states and springs of its contacts, and its running counters. With the coordinates it is
// everything a checkpoint needs to continue a run (io/checkpoint_file).
#include <vector>

#include "thicken/core/fields.hpp"
#include "thicken/neighbours/neighbour_list.hpp"
#include "thicken/terms/clm_friction.hpp"

namespace thicken {

// Friction events so far, by kind.
struct FrictionEventCounts {
  long friction_on = 0;     // F_n rose through F*
  long friction_off = 0;    // F_n fell below F* (1 - hysteresis): F_t dropped to zero
  long stick_to_slide = 0;  // k_t |xi| reached the Coulomb limit
  long slide_to_stick = 0;  // it fell back below
  long relayouts = 0;       // spring-slot layouts rebuilt (integrator re-created)
};

constexpr auto fields(std::type_identity<FrictionEventCounts>) {
  using S = FrictionEventCounts;
  return std::tuple{Field{"friction_on", &S::friction_on}, Field{"friction_off", &S::friction_off},
                    Field{"stick_to_slide", &S::stick_to_slide},
                    Field{"slide_to_stick", &S::slide_to_stick}, Field{"relayouts", &S::relayouts}};
}

// Wall seconds spent in each part of the right-hand sides, root functions and relayouts so far.
struct DynamicsTimeSplit {
  double neighbours = 0.0;  // neighbour-list checks and rebuilds
  double pair_terms = 0.0;  // the pair driver: contact forces, lubrication coefficients
  double friction = 0.0;    // tangential spring forces and spring rates
  double assembly = 0.0;    // building R_FU and its forcing
  double factorize = 0.0;   // factorisation (or preconditioner setup)
  double solve = 0.0;       // linear solves and the stress-control rate
  double events = 0.0;      // root functions and switches
  double relayout = 0.0;    // spring-slot layouts
  double total() const {
    return neighbours + pair_terms + friction + assembly + factorize + solve + events + relayout;
  }
};

constexpr auto fields(std::type_identity<DynamicsTimeSplit>) {
  using S = DynamicsTimeSplit;
  return std::tuple{Field{"neighbours", &S::neighbours}, Field{"pair_terms", &S::pair_terms},
                    Field{"friction", &S::friction},     Field{"assembly", &S::assembly},
                    Field{"factorize", &S::factorize},   Field{"solve", &S::solve},
                    Field{"events", &S::events},         Field{"relayout", &S::relayout}};
}

struct DynamicsSnapshot {
  // The head of the ODE state: unwrapped centres (3N) and the strain.
  std::vector<double> coordinates;
  // The contacts that are frictional (sticking or sliding), sorted, with their springs (3 each,
  // relative to their anchors). Frictionless contacts exert no tangential force and start afresh
  // at their next friction on, so they need no entry.
  std::vector<NeighbourPair> frictional_pairs;
  std::vector<FrictionState> frictional_states;
  std::vector<double> springs;
  FrictionEventCounts events;
  DynamicsTimeSplit time_split;
  long neighbour_builds = 0;
};

}  // namespace thicken
