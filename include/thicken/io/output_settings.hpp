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
  // Strain between checkpoints (checkpoint.bin, at the first output at or after each multiple),
  // > 0; a checkpoint is also written at the end and when the run is stopped or fails.
  double checkpoint_interval = 0.1;
  // Largest overlap of two surfaces allowed, in a (the small radius), in (0, 2): beyond it the
  // contact springs are too soft for the load and the run stops with an explanation.
  double max_overlap = 0.5;
  // Under stress control: the run stops as shear-jammed (status "jammed") when the strain takes
  // longer to advance by one output interval than a fluid of this relative viscosity would;
  // > 1.
  double jammed_viscosity = 1e5;
};

}  // namespace thicken
