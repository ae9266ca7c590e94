#pragma once
// What a run writes and how often (docs/user-guide.md, [run]).

namespace thicken {

struct OutputSettings {
  double interval = 0.01;            // strain between rows of timeseries.csv, > 0
  double trajectory_interval = 0.0;  // strain between trajectory frames, 0 = no trajectory
};

}  // namespace thicken
