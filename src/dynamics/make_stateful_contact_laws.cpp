#include "thicken/dynamics/make_stateful_contact_laws.hpp"

#include "thicken/core/error.hpp"
#include "thicken/dynamics/friction_contacts.hpp"

namespace thicken {

std::vector<std::unique_ptr<StatefulContactLaw>> make_stateful_contact_laws(
    std::span<const TermParams> terms, const ContactSpring* contact, const Particles& particles,
    const LeesEdwardsBox& box, double strain, double slot_skin) {
  std::vector<std::unique_ptr<StatefulContactLaw>> laws;
  for (const TermParams& t : terms) {
    const auto* friction = std::get_if<FrictionParams>(&t);
    if (!friction || !(friction->mu > 0.0)) continue;
    if (!contact || !(contact->params().normal_stiffness > 0.0))
      throw InputError("terms.friction", "(a table)",
                       "used together with [terms.contact_spring]: the critical load is a normal "
                       "contact force");
    laws.push_back(
        std::make_unique<FrictionContacts>(*friction, *contact, particles, box, strain, slot_skin));
  }
  return laws;
}

}  // namespace thicken
