#include "thicken/dynamics/contributions.hpp"

#include <algorithm>
#include <cmath>

namespace thicken {

void Contributions::reset(std::size_t particles, std::size_t pair_terms,
                          bool split_virial_by_type) {
  force.assign(particles, Vec3::Zero());
  torque.assign(particles, Vec3::Zero());
  virial.assign(pair_terms, Mat3::Zero());
  virial_by_type.assign(split_virial_by_type ? pair_terms : 0, zero_stress_by_type());
  hydrodynamics.clear();
  hydrodynamics_term.clear();
  contacts = 0;
  contacts_by_type = {};
  largest_overlap = 0.0;
}

void accumulate_pair_forces(std::span<const InteractionTerm* const> pair_terms,
                            std::span<const NeighbourPair> pairs, const PairInputs& in,
                            bool want_virial, Contributions& out, bool skip_resistance,
                            std::span<const double> reach_squared) {
  const bool screened = reach_squared.size() == pairs.size();
  PairGeometry g;
  const LeesEdwardsBox::Images images = in.box->images(in.strain);
  // The screen keeps a pair's index and separation without a branch: listed pairs pass it at
  // random, and the mispredicted branch had cost as much as the test.
  auto& kept = out.within_reach;
  auto& separation = out.within_reach_separation;
  kept.resize(pairs.size());
  separation.resize(pairs.size());
  std::size_t count = 0;
  for (std::size_t n = 0; n < pairs.size(); ++n) {
    const NeighbourPair& p = pairs[n];
    separation[count] = images.separation(in.position[p.i], in.position[p.j]);
    kept[count] = static_cast<std::uint32_t>(n);
    count += !screened || separation[count].squaredNorm() < reach_squared[n];
  }
  for (std::size_t m = 0; m < count; ++m) {
    const std::size_t n = kept[m];
    const NeighbourPair& p = pairs[n];
    g.separation = separation[m];
    const double distance2 = g.separation.squaredNorm();
    g.i = p.i;
    g.j = p.j;
    g.radius_i = in.radius[p.i];
    g.radius_j = in.radius[p.j];
    g.distance = std::sqrt(distance2);
    g.gap = g.distance - (g.radius_i + g.radius_j);
    bool acted_on = false;
    for (const InteractionTerm* term : pair_terms)
      acted_on = acted_on || g.gap < term->range(g.radius_i, g.radius_j);
    if (!acted_on) continue;
    g.normal = g.separation / g.distance;
    g.species_i = in.species[p.i];
    g.species_j = in.species[p.j];
    if (g.gap < 0.0) {
      ++out.contacts;
      ++out.contacts_by_type[contact_type(g.species_i, g.species_j)];
      out.largest_overlap = std::max(out.largest_overlap, -g.gap);
    }
    for (std::size_t k = 0; k < pair_terms.size(); ++k) {
      if (!(g.gap < pair_terms[k]->range(g.radius_i, g.radius_j))) continue;
      if (pair_terms[k]->has_pair_resistance()) {
        if (skip_resistance) continue;
        pair_terms[k]->pair_hydrodynamics(g, out.hydrodynamics.emplace_back());
        out.hydrodynamics_term.push_back(static_cast<std::uint32_t>(k));
        continue;
      }
      PairForce f;
      pair_terms[k]->add_pair_force(g, f);
      out.force[p.i] += f.force_on_i;
      out.force[p.j] -= f.force_on_i;  // third law
      out.torque[p.i] += f.torque_on_i;
      out.torque[p.j] += f.torque_on_j;
      // M7: r_ij (x) F_ij with r_ij = r_j - r_i and F_ij the force on i from j.
      if (want_virial) {
        out.virial[k].noalias() += g.separation * f.force_on_i.transpose();
        if (!out.virial_by_type.empty())
          out.virial_by_type[k][contact_type(g.species_i, g.species_j)].noalias() +=
              g.separation * f.force_on_i.transpose();
      }
    }
  }
}

}  // namespace thicken
