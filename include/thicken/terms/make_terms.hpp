#pragma once
// Builds the interaction terms a scene lists.
#include <memory>
#include <vector>

#include "thicken/scene/scene.hpp"
#include "thicken/terms/interaction_term.hpp"

namespace thicken {

std::vector<std::unique_ptr<InteractionTerm>> make_terms(const std::vector<TermParams>& params);

}  // namespace thicken
