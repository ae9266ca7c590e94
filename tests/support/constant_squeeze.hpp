#pragma once
// A test-only pair force: pushes every pair within range together along the line of centres with
// a constant force, whatever their distance. Drives known-answer tests of squeeze flow and of
// loads crossing F*.
#include "thicken/terms/interaction_term.hpp"

namespace thicken::testing {

class ConstantSqueeze final : public InteractionTerm {
 public:
  ConstantSqueeze(double force, double range) : force_(force), range_(range) {}
  std::string_view name() const override { return "constant_squeeze"; }
  bool is_pair_term() const override { return true; }
  double range(double, double) const override { return range_; }
  void add_pair_force(const PairGeometry& pair, PairForce& out) const override {
    out.force_on_i += force_ * pair.normal;  // towards j
  }

 private:
  double force_;
  double range_;
};

}  // namespace thicken::testing
