#pragma once
// What a run writes and how often (docs/user-guide.md, [run]).

#include <vector>

namespace thicken {

struct OutputSettings {
  double interval = 0.01;            // strain between rows of timeseries.csv, > 0
  double trajectory_interval = 0.0;  // strain between trajectory frames, 0 = no trajectory
  // Strains (since the start of the run) at which every contact is written to
  // contacts_<k>.csv: at the first output at or after each.
  std::vector<double> contact_strains;
};

}  // namespace thicken
