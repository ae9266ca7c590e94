#pragma once
// What a protocol's run reports per stage ([[control.stage]]): each stage's window summarised as
// the run's own is (simulation/window_statistics), from the rows of timeseries.csv that the stage
// made, and stages.csv, one row per stage: the protocol's flow curve.
#include <filesystem>
#include <string>
#include <vector>

#include "thicken/io/run_summary.hpp"
#include "thicken/scene/control_protocol.hpp"

namespace thicken {

// From the run's timeseries.csv (its full record: the stage column and the strain, which starts
// at strain0); done: the strain the run has sheared, for each stage's `complete`.
std::vector<StageSummary> stage_summaries(const ControlProtocol& protocol,
                                          const std::filesystem::path& timeseries, double strain0,
                                          double done);

// stages.csv at path (written whole, then renamed into place): stage, control_value, from, to,
// window_from, samples, complete, steady, then the mean and _sem of every averaged column of the
// time series' columns.
void write_stage_table(const std::filesystem::path& path,
                       const std::vector<std::string>& timeseries_columns,
                       const std::vector<StageSummary>& stages);

}  // namespace thicken
