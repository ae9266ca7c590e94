#pragma once
// A strain interval [from, to] over which a run is averaged (steady state, model M9).

namespace thicken {

struct StrainWindow {
  double from = 0.5;
  double to = 1.0;
  bool contains(double strain) const { return strain >= from && strain <= to; }
};

}  // namespace thicken
