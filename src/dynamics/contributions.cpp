#include "thicken/dynamics/contributions.hpp"

#include <algorithm>
#include <cmath>

#include "thicken/core/parallel.hpp"

namespace thicken {

void Contributions::reset(std::size_t particles, std::size_t pair_terms) {
  force.assign(particles, Vec3::Zero());
  torque.assign(particles, Vec3::Zero());
  virial.assign(pair_terms, Mat3::Zero());
  contacts = 0;
  contacts_by_type = {};
  largest_overlap = 0.0;
}

void accumulate_pair_forces(std::span<const InteractionTerm* const> pair_terms,
                            std::span<const NeighbourPair> pairs, const PairInputs& in,
                            bool want_virial, Contributions& out, bool skip_resistance,
                            std::span<const double> reach_squared) {
  const bool screened = reach_squared.size() == pairs.size();
  const LeesEdwardsBox::Images images = in.box->images(in.strain);
  // First, on all threads: the geometry of every listed pair, kept for those some term acts on
  // (the screen is most of the work: most listed pairs lie in the list's skin).
  out.acted_on.resize(parallel_part_count(pairs.size(), kParallelMinimum));
  parallel_parts(pairs.size(), kParallelMinimum,
                 [&](std::size_t part, std::size_t begin, std::size_t end) {
                   std::vector<PairGeometry>& acted_on = out.acted_on[part];
                   acted_on.clear();
                   PairGeometry g;
                   for (std::size_t n = begin; n < end; ++n) {
                     const NeighbourPair& p = pairs[n];
                     g.separation = images.separation(in.position[p.i], in.position[p.j]);
                     const double distance2 = g.separation.squaredNorm();
                     if (screened && !(distance2 < reach_squared[n])) continue;
                     g.i = p.i;
                     g.j = p.j;
                     g.radius_i = in.radius[p.i];
                     g.radius_j = in.radius[p.j];
                     g.distance = std::sqrt(distance2);
                     g.gap = g.distance - (g.radius_i + g.radius_j);
                     bool acts = false;
                     for (const InteractionTerm* term : pair_terms)
                       acts = acts || g.gap < term->range(g.radius_i, g.radius_j);
                     if (!acts) continue;
                     g.normal = g.separation / g.distance;
                     g.species_i = in.species[p.i];
                     g.species_j = in.species[p.j];
                     acted_on.push_back(g);
                   }
                 });
  // Then in the list's order, as one thread would: the sums over pairs.
  if (!skip_resistance) {
    out.hydrodynamics_term.clear();
    out.hydrodynamics_geometry.clear();
  }
  for (const auto& acted_on : out.acted_on) {
    for (const PairGeometry& g : acted_on) {
      if (g.gap < 0.0) {
        ++out.contacts;
        ++out.contacts_by_type[contact_type(g.species_i, g.species_j)];
        out.largest_overlap = std::max(out.largest_overlap, -g.gap);
      }
      for (std::size_t k = 0; k < pair_terms.size(); ++k) {
        if (!(g.gap < pair_terms[k]->range(g.radius_i, g.radius_j))) continue;
        if (pair_terms[k]->has_pair_resistance()) {
          if (skip_resistance) continue;
          out.hydrodynamics_geometry.push_back(&g);
          out.hydrodynamics_term.push_back(static_cast<std::uint32_t>(k));
          continue;
        }
        PairForce f;
        pair_terms[k]->add_pair_force(g, f);
        out.force[g.i] += f.force_on_i;
        out.force[g.j] -= f.force_on_i;  // third law
        out.torque[g.i] += f.torque_on_i;
        out.torque[g.j] += f.torque_on_j;
        // M7: r_ij (x) F_ij with r_ij = r_j - r_i and F_ij the force on i from j.
        if (want_virial) out.virial[k].noalias() += g.separation * f.force_on_i.transpose();
      }
    }
  }
  // Last, on all threads: the resistance terms' pair hydrodynamics (the lubrication functions),
  // independent per pair. The entries are overwritten, not made anew: constructing 6 000 of them
  // (1.3 KB each) was 8 % of a run on the paper's N = 2000 scene.
  if (skip_resistance) return;
  out.hydrodynamics.resize(out.hydrodynamics_geometry.size());
  parallel_for(out.hydrodynamics.size(), kParallelMinimum, [&](std::size_t n) {
    pair_terms[out.hydrodynamics_term[n]]->pair_hydrodynamics(*out.hydrodynamics_geometry[n],
                                                              out.hydrodynamics[n]);
  });
}

}  // namespace thicken
