#pragma once
// A sequence of imposed stresses or rates in one run ([[control.stage]], docs/user-guide.md):
// each stage holds its value for its strain, and is averaged over a window of its own. A flow
// curve up and down (hysteresis) comes from one run this way.
#include <cstddef>
#include <vector>

#include "thicken/scene/scene.hpp"

namespace thicken {

struct ControlStage {
  Control control;            // the mode of [control], this stage's value
  double from = 0.0;          // strain since the start of the run where the stage starts
  double to = 0.0;            // and ends
  double average_from = 0.0;  // its averaging window [average_from, to], in the run's strain
};

struct ControlProtocol {
  std::vector<ControlStage> stages;  // empty: the run holds [control]'s one value

  bool empty() const { return stages.empty(); }
  // The stage that shears the run on from strain `done` (since the run's start): a stage's end
  // belongs to the next one, which takes over there.
  std::size_t stage_at(double done) const {
    std::size_t k = 0;
    while (k + 1 < stages.size() && done >= stages[k].to - 1e-9) ++k;
    return k;
  }
  // The stage whose output a row at strain `done` is: a stage's end is its own last row.
  std::size_t stage_of_row(double done) const {
    std::size_t k = 0;
    while (k + 1 < stages.size() && done > stages[k].to + 1e-9) ++k;
    return k;
  }
};

// The imposed value of a control: the shear stress (sigma0) or the shear rate (1/t*).
inline double control_value(const Control& c) {
  if (const auto* stress = std::get_if<StressControl>(&c)) return stress->shear_stress;
  return std::get<RateControl>(c).shear_rate;
}

}  // namespace thicken
