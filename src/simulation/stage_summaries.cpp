#include "thicken/simulation/stage_summaries.hpp"

#include <system_error>

#include "thicken/core/error.hpp"
#include "thicken/io/csv_writer.hpp"
#include "thicken/io/flow_curve_file.hpp"
#include "thicken/simulation/window_statistics.hpp"

namespace thicken {
namespace {

// Each stage's window samples: its rows from its average_from on.
std::vector<WindowSamples> stage_samples(const ControlProtocol& protocol,
                                         const std::filesystem::path& path, double strain0) {
  const auto& stages = protocol.stages;
  std::vector<WindowSamples> samples(stages.size());
  const CsvTable table = read_csv(path);
  const int strain_column = table.column("strain"), stage_column = table.column("stage");
  if (strain_column < 0 || stage_column < 0)
    throw Error(path.string() + " has no strain or stage column: no stages to summarise");
  for (std::size_t r = 0; r < table.rows.size(); ++r) {
    const auto k =
        static_cast<std::size_t>(csv_number(table, path, r, stage_column, CsvCell::any_number));
    const double done = csv_number(table, path, r, strain_column, CsvCell::any_number) - strain0;
    if (k >= stages.size() || done < stages[k].average_from - 1e-12) continue;
    for (std::size_t c = 0; c < table.header.size(); ++c)
      if (is_sampled(table.header[c]))
        samples[k][table.header[c]].push_back(
            csv_number(table, path, r, static_cast<int>(c), CsvCell::any_number));
  }
  return samples;
}

}  // namespace

std::vector<StageSummary> stage_summaries(const ControlProtocol& protocol,
                                          const std::filesystem::path& timeseries, double strain0,
                                          double done) {
  std::vector<StageSummary> out;
  const std::vector<WindowSamples> samples = stage_samples(protocol, timeseries, strain0);
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const ControlStage& stage = protocol.stages[k];
    WindowStatistics w = window_statistics(samples[k]);
    out.push_back({control_value(stage.control), stage.from, stage.to, stage.average_from,
                   w.samples, done >= stage.to - 1e-9, std::move(w.means), w.steady,
                   std::move(w.steady_checks)});
  }
  return out;
}

void write_stage_table(const std::filesystem::path& path,
                       const std::vector<std::string>& timeseries_columns,
                       const std::vector<StageSummary>& stages) {
  std::vector<std::string> observables;
  for (const std::string& column : timeseries_columns)
    if (is_averaged(column)) observables.push_back(column);
  std::vector<std::string> columns = {"stage",       "control_value", "from",     "to",
                                      "window_from", "samples",       "complete", "steady"};
  for (const std::string& o : observables) {
    columns.push_back(o);
    columns.push_back(o + "_sem");
  }
  const auto partial = std::filesystem::path(path.string() + ".partial");
  {
    CsvWriter table(partial, columns);
    for (std::size_t k = 0; k < stages.size(); ++k) {
      const StageSummary& st = stages[k];
      std::vector<double> row = {static_cast<double>(k),
                                 st.control_value,
                                 st.from,
                                 st.to,
                                 st.window_from,
                                 static_cast<double>(st.window_samples),
                                 st.complete ? 1.0 : 0.0,
                                 st.steady ? 1.0 : 0.0};
      for (const std::string& o : observables) {
        const auto it = st.means.find(o);
        row.push_back(it == st.means.end() ? kNotMeasured : it->second.mean);
        row.push_back(it == st.means.end() ? kNotMeasured : it->second.sem);
      }
      table.write_row(row);
    }
    table.sync();
  }
  std::error_code ec;
  std::filesystem::rename(partial, path, ec);
  if (ec) throw Error("cannot write " + path.string() + ": " + ec.message());
}

}  // namespace thicken
