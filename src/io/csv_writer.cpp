#include "thicken/io/csv_writer.hpp"

#include <charconv>
#include <cmath>

#include "thicken/core/error.hpp"

namespace thicken {

CsvWriter::CsvWriter(const std::filesystem::path& path, std::vector<std::string> columns)
    : path_(path), out_(path), columns_(std::move(columns)) {
  if (!out_) throw Error("cannot open " + path.string() + " for writing");
  for (std::size_t k = 0; k < columns_.size(); ++k) out_ << (k ? "," : "") << columns_[k];
  out_ << '\n' << std::flush;
}

void CsvWriter::write_row(const std::vector<double>& values) {
  if (values.size() != columns_.size())
    throw Error("CsvWriter: " + std::to_string(values.size()) + " values for " +
                std::to_string(columns_.size()) + " columns of " + path_.string());
  char buf[32];
  for (std::size_t k = 0; k < values.size(); ++k) {
    if (k) out_ << ',';
    if (std::isnan(values[k])) {
      out_ << "nan";
      continue;
    }
    // Shortest representation that round-trips exactly.
    auto [end, ec] = std::to_chars(buf, buf + sizeof buf, values[k]);
    out_.write(buf, end - buf);
  }
  out_ << '\n' << std::flush;
  if (!out_) throw Error("writing " + path_.string() + " failed (disk full?)");
}

}  // namespace thicken
