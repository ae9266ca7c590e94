#pragma once
// The stateful contact laws of a scene's terms (dynamics/stateful_contact_law): today the
// critical-load friction, for a friction term of mu > 0 (mu = 0 is no friction at all: no state,
// no root functions). A new stateful law is constructed here from its scene parameters.
#include <memory>
#include <span>
#include <vector>

#include "thicken/core/lees_edwards_box.hpp"
#include "thicken/dynamics/stateful_contact_law.hpp"
#include "thicken/scene/particles.hpp"
#include "thicken/scene/scene.hpp"
#include "thicken/terms/contact_spring.hpp"

namespace thicken {

// contact: the scene's contact spring, or nullptr; a law acting on contact forces needs one.
// The layouts are built at the particles' positions and the strain; slot_skin is how far beyond
// contact their pairs reach.
std::vector<std::unique_ptr<StatefulContactLaw>> make_stateful_contact_laws(
    std::span<const TermParams> terms, const ContactSpring* contact, const Particles& particles,
    const LeesEdwardsBox& box, double strain, double slot_skin);

}  // namespace thicken
