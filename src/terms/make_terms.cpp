#include "thicken/terms/make_terms.hpp"

#include "thicken/terms/contact_spring.hpp"
#include "thicken/terms/lubrication.hpp"
#include "thicken/terms/stokes_drag.hpp"

namespace thicken {
namespace {

struct TermFactory {
  std::unique_ptr<InteractionTerm> operator()(const StokesDragParams&) const {
    return std::make_unique<StokesDrag>();
  }
  std::unique_ptr<InteractionTerm> operator()(const ContactSpringParams& p) const {
    return std::make_unique<ContactSpring>(p);
  }
  std::unique_ptr<InteractionTerm> operator()(const LubricationParams& p) const {
    return std::make_unique<Lubrication>(p);
  }
};

}  // namespace

std::vector<std::unique_ptr<InteractionTerm>> make_terms(const std::vector<TermParams>& params) {
  std::vector<std::unique_ptr<InteractionTerm>> terms;
  for (const auto& p : params) terms.push_back(std::visit(TermFactory{}, p));
  return terms;
}

}  // namespace thicken
