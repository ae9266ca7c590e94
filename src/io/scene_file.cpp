#include "thicken/io/scene_file.hpp"

#include <algorithm>
#include <array>
#include <cassert>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <functional>
#include <limits>
#include <optional>
#include <sstream>
#include <system_error>
#include <type_traits>
#include <utility>
#include <vector>

#include <toml++/toml.h>

#include "thicken/core/error.hpp"
#include "thicken/io/bounded_read.hpp"
#include "thicken/scene/initial_configuration.hpp"
#include "thicken/scene/particles.hpp"
#include "toml_text.hpp"

namespace thicken {
namespace {

// ---------------------------------------------------------------------------------------------
// Rules: what a value may be, with the words an error message uses for it.

template <class T>
struct Rule {
  std::function<bool(const T&)> accepts;
  std::string allowed;  // e.g. "a number in (0, 0.74)"
};

constexpr double infinity = std::numeric_limits<double>::infinity();
// Most rows a run's timeseries.csv may have (about 200 MB).
constexpr long max_output_rows = 1'000'000;

struct Interval {
  double lo = -infinity;
  double hi = infinity;
  bool lo_closed = false;
  bool hi_closed = false;

  bool contains(double x) const {
    return (lo_closed ? x >= lo : x > lo) && (hi_closed ? x <= hi : x < hi);
  }
};

Interval above(double lo) {
  return {lo, infinity, false, false};
}
Interval at_least(double lo) {
  return {lo, infinity, true, false};
}
Interval open(double lo, double hi) {
  return {lo, hi, false, false};
}
Interval closed(double lo, double hi) {
  return {lo, hi, true, true};
}
Interval open_closed(double lo, double hi) {
  return {lo, hi, false, true};
}
Interval closed_open(double lo, double hi) {
  return {lo, hi, true, false};
}

// Shortest text that reads back to x: 0.74, not 0.740000.
std::string format_number(double x) {
  std::array<char, 32> buffer{};
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), x);
  return std::string(buffer.data(), result.ptr);
}

std::string describe(const Interval& i) {
  if (i.hi == infinity) return (i.lo_closed ? ">= " : "> ") + format_number(i.lo);
  return std::string("in ") + (i.lo_closed ? "[" : "(") + format_number(i.lo) + ", " +
         format_number(i.hi) + (i.hi_closed ? "]" : ")");
}

Rule<double> number(Interval i) {
  // An open upper end would let inf through: say "finite" where the bound does not.
  return {[i](double x) { return std::isfinite(x) && i.contains(x); },
          std::string(i.hi == infinity ? "a finite number " : "a number ") + describe(i)};
}

Rule<double> number(Interval i, std::string_view note) {
  Rule<double> rule = number(i);
  rule.allowed += " (" + std::string(note) + ")";
  return rule;
}

Rule<std::int64_t> integer(Interval i) {
  return {[i](std::int64_t x) { return i.contains(static_cast<double>(x)); },
          "an integer " + describe(i)};
}

std::string in_quotes(std::string_view s) {
  return nlohmann::json(std::string(s)).dump();
}

std::string joined(const std::vector<std::string_view>& items, std::string_view separator,
                   bool quote = false) {
  std::string out;
  for (const auto& item : items) {
    if (!out.empty()) out += separator;
    out += quote ? in_quotes(item) : std::string(item);
  }
  return out;
}

Rule<std::string> one_of(std::vector<std::string_view> choices) {
  std::string allowed =
      choices.size() == 1 ? in_quotes(choices.front()) : "one of " + joined(choices, ", ", true);
  return {[choices](const std::string& s) {
            for (const auto& c : choices)
              if (s == c) return true;
            return false;
          },
          std::move(allowed)};
}

Rule<std::string> non_empty_path() {
  // A NUL would end the path the system sees there, not where the scene says.
  return {[](const std::string& s) { return !s.empty() && s.find('\0') == std::string::npos; },
          "a non-empty path (a string, without NUL)"};
}

// ---------------------------------------------------------------------------------------------
// Reading values out of toml++ nodes.

// The TOML type a C++ field is read from: integers as int64 (then narrowed), floats and strings
// as themselves.
template <class T>
using Stored =
    std::conditional_t<std::is_integral_v<T> && !std::is_same_v<T, bool>, std::int64_t, T>;

template <class S>
std::optional<S> read(const toml::node& node) {
  if constexpr (std::is_same_v<S, double>) {
    // A float key accepts a TOML integer: `strain = 2` means 2.0.
    if (const auto* f = node.as_floating_point()) return f->get();
    if (const auto* n = node.as_integer()) return static_cast<double>(n->get());
    return std::nullopt;
  } else if constexpr (std::is_same_v<S, std::int64_t>) {
    if (const auto* n = node.as_integer()) return n->get();
    return std::nullopt;
  } else if constexpr (std::is_same_v<S, bool>) {
    if (const auto* b = node.as_boolean()) return b->get();
    return std::nullopt;
  } else {
    static_assert(std::is_same_v<S, std::string>);
    if (const auto* s = node.as_string()) return s->get();
    return std::nullopt;
  }
}

std::string type_name(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::table:
      return "a table";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a floating-point number";
    case toml::node_type::boolean:
      return "a boolean";
    case toml::node_type::date:
      return "a date";
    case toml::node_type::time:
      return "a time";
    case toml::node_type::date_time:
      return "a date-time";
    case toml::node_type::none:
      break;
  }
  return "nothing";
}

// Byte offset of a 1-based column, counted in code points as toml++ counts them.
std::size_t byte_of_column(std::string_view line, std::size_t column) {
  std::size_t byte = 0;
  for (std::size_t c = 1; c < column && byte < line.size(); ++c) {
    ++byte;
    while (byte < line.size() && (static_cast<unsigned char>(line[byte]) & 0xC0u) == 0x80u) ++byte;
  }
  return byte;
}

std::string_view line_of(std::string_view text, std::size_t number) {
  std::size_t begin = 0;
  for (std::size_t n = 1; n < number; ++n) {
    begin = text.find('\n', begin);
    if (begin == std::string_view::npos) return {};
    ++begin;
  }
  return text.substr(begin, text.find('\n', begin) - begin);
}

// A value as the user wrote it (1e4, not 10000.0), cut out of the text through toml++'s source
// region; formatted by toml_text when the value spans lines.
std::string as_written(std::string_view text, const toml::node& node) {
  if (node.is_table()) return "(a table)";
  const toml::source_region& region = node.source();
  if (region.begin.line > 0 && region.begin.line == region.end.line) {
    const std::string_view line = line_of(text, region.begin.line);
    const std::size_t first = byte_of_column(line, region.begin.column);
    const std::size_t last = byte_of_column(line, region.end.column);
    if (first < last) return std::string(line.substr(first, last - first));
  }
  return toml_text(node);
}

// TOML's dotted-key syntax: bare keys as they are, anything else quoted.
std::string dotted(std::string_view path, std::string_view key) {
  const bool bare = !key.empty() && key.find_first_not_of(
                                        "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz"
                                        "0123456789_-") == std::string_view::npos;
  const std::string k = bare ? std::string(key) : in_quotes(key);
  return path.empty() ? k : std::string(path) + "." + k;
}

// ---------------------------------------------------------------------------------------------
// One TOML table of the scene: refuses keys it does not know on construction, then hands out
// checked values. Every error names the dotted key, the value as written and what is allowed,
// followed by where it is (origin and line).

struct Source {
  std::string_view text;
  std::string_view origin;
};

class TableReader {
 public:
  // noun says what the keys of this table are ("key", "table", "term") in the unknown-key error.
  TableReader(const Source& source, const toml::table& table, std::string path,
              std::vector<std::string_view> known, std::string_view noun = "key")
      : source_(source), table_(table), path_(std::move(path)), known_(std::move(known)) {
    for (const auto& [key, node] : table_) {
      if (is_known(key.str())) continue;
      const std::string here = path_.empty() ? "the scene file" : "[" + path_ + "]";
      const std::string allowed = known_.empty() ? "nothing: " + here + " takes no keys"
                                                 : "one of the " + std::string(noun) + "s of " +
                                                       here + ": " + joined(known_, ", ");
      refuse(key.str(), as_written(source_.text, node), allowed);
    }
  }

  const std::string& path() const { return path_; }
  bool has(std::string_view key) const { return node(key) != nullptr; }

  // The value of key checked against rule, or fallback when the key is absent (nullopt: required).
  template <class T>
  T get(std::string_view key, const Rule<Stored<T>>& rule,
        std::optional<T> fallback = std::nullopt) const {
    const toml::node* found = node(key);
    if (found == nullptr) {
      if (fallback) return *fallback;
      refuse(key, "(missing)", rule.allowed);
    }
    const std::optional<Stored<T>> value = read<Stored<T>>(*found);
    if (!value) refuse(key, wrong_type(*found), rule.allowed);
    if (!rule.accepts(*value)) refuse(key, as_written(source_.text, *found), rule.allowed);
    if constexpr (std::is_integral_v<T> && !std::is_same_v<T, bool>) {
      if (!std::in_range<T>(*value))
        refuse(key, as_written(source_.text, *found),
               rule.allowed + ", at most " + std::to_string(std::numeric_limits<T>::max()));
      return static_cast<T>(*value);
    } else {
      return *value;
    }
  }

  // An array of numbers, each checked against rule; empty when absent.
  std::vector<double> get_numbers(std::string_view key, const Rule<double>& rule) const {
    const toml::node* found = node(key);
    if (found == nullptr) return {};
    const toml::array* array = found->as_array();
    const std::string allowed = "an array of numbers, each " + rule.allowed;
    if (array == nullptr) refuse(key, wrong_type(*found), allowed);
    std::vector<double> out;
    for (const toml::node& element : *array) {
      const std::optional<double> value = read<double>(element);
      if (!value || !rule.accepts(*value)) refuse(key, as_written(source_.text, element), allowed);
      out.push_back(*value);
    }
    return out;
  }

  // A sub-table and the keys it may hold; nullopt when absent.
  std::optional<TableReader> table(std::string_view key, std::vector<std::string_view> known,
                                   std::string_view noun = "key") const {
    const toml::node* found = node(key);
    if (found == nullptr) return std::nullopt;
    const toml::table* sub = found->as_table();
    if (sub == nullptr) refuse(key, wrong_type(*found), "a table");
    return TableReader(source_, *sub, dotted(path_, key), std::move(known), noun);
  }

  // An array of tables ([[key]]), each with the keys it may hold; empty when absent. Each
  // reader's path names its element: key[1], key[2], ...
  std::vector<TableReader> tables(std::string_view key, std::vector<std::string_view> known,
                                  std::string_view allowed) const {
    const toml::node* found = node(key);
    if (found == nullptr) return {};
    const toml::array* array = found->as_array();
    if (array == nullptr || array->empty() || !array->is_array_of_tables())
      refuse(key, wrong_type(*found), std::string(allowed));
    std::vector<TableReader> out;
    for (std::size_t k = 0; k < array->size(); ++k)
      out.emplace_back(source_, *array->get(k)->as_table(),
                       dotted(path_, key) + "[" + std::to_string(k + 1) + "]", known);
    return out;
  }
  bool is_array(std::string_view key) const {
    const toml::node* found = node(key);
    return found != nullptr && found->is_array();
  }

  // As table(), but absence is an error; allowed says what is expected there.
  TableReader required_table(std::string_view key, std::vector<std::string_view> known,
                             std::string_view allowed, std::string_view noun = "key") const {
    auto sub = table(key, std::move(known), noun);
    if (!sub) refuse(key, "(missing)", std::string(allowed));
    return std::move(*sub);
  }

  // Throws the InputError for key; the place is the key's line, or for a missing key the line of
  // this table's header.
  [[noreturn]] void refuse(std::string_view key, std::string value,
                           const std::string& allowed) const {
    const toml::node* found = table_.get(key);
    const toml::source_position where = found != nullptr ? found->source().begin : own_position();
    std::string place = " (" + std::string(source_.origin);
    if (where.line > 0) place += ", line " + std::to_string(where.line);
    throw InputError(dotted(path_, key), std::move(value), allowed + place + ")");
  }

  std::string written(std::string_view key) const {
    const toml::node* found = node(key);
    if (found == nullptr) return "(missing)";
    // A long value (a radii array of thousands) is shown by its start: the message names the key.
    constexpr std::size_t kShown = 60;
    std::string text = as_written(source_.text, *found);
    if (text.size() > 2 * kShown) {
      const std::size_t size = text.size();
      text.resize(kShown);
      text += "... (" + std::to_string(size) + " characters)";
    }
    return text;
  }

 private:
  bool is_known(std::string_view key) const {
    for (const auto& k : known_)
      if (k == key) return true;
    return false;
  }

  const toml::node* node(std::string_view key) const {
    assert(is_known(key) && "every key read must be listed as known");
    return table_.get(key);
  }

  std::string wrong_type(const toml::node& found) const {
    if (found.is_table()) return "(a table)";
    return as_written(source_.text, found) + " (" + type_name(found) + ")";
  }

  // Where a key missing from this table should have been: the table's header. The root table has
  // no header, so no line is given for it.
  toml::source_position own_position() const {
    return path_.empty() ? toml::source_position{} : table_.source().begin;
  }

  Source source_;
  const toml::table& table_;
  std::string path_;
  std::vector<std::string_view> known_;
};

// ---------------------------------------------------------------------------------------------
// The names the file uses, shared by the parser and to_json.

constexpr std::string_view stokes_drag_name = "stokes_drag";
constexpr std::string_view contact_spring_name = "contact_spring";
constexpr std::string_view lubrication_name = "lubrication";
constexpr std::string_view friction_name = "friction";

constexpr std::array<std::pair<std::string_view, CoulombBound>, 2> bound_names = {{
    {"mu_fn", CoulombBound::normal_load},
    {"mu_fn_minus_fstar", CoulombBound::excess_load},
}};
constexpr std::string_view rate_mode_name = "rate";
constexpr std::string_view stress_mode_name = "stress";

constexpr std::array<std::pair<std::string_view, LinearSolverKind>, 2> linear_solver_names = {{
    {"ldlt", LinearSolverKind::ldlt},
    {"cg", LinearSolverKind::cg},
}};

constexpr std::array<std::pair<std::string_view, ProbeSolve>, 2> probe_solve_names = {{
    {"lagged_factor", ProbeSolve::lagged_factor},
    {"cg", ProbeSolve::cg},
}};

constexpr std::array<std::pair<std::string_view, IntegrationMethod>, 4> method_names = {{
    {"bdf", IntegrationMethod::bdf},
    {"adams", IntegrationMethod::adams},
    {"euler", IntegrationMethod::euler},
    {"midpoint", IntegrationMethod::midpoint},
}};

constexpr std::array<std::pair<std::string_view, RestartPolicy>, 4> restart_names = {{
    {"on_state_jumps", RestartPolicy::on_state_jumps},
    {"on_force_jumps", RestartPolicy::on_force_jumps},
    {"on_jumps", RestartPolicy::on_jumps},
    {"every_event", RestartPolicy::every_event},
}};

// A closed set of named choices (an enum spelled as strings in the file): name <-> value.
template <class Enum, std::size_t N>
using Names = std::array<std::pair<std::string_view, Enum>, N>;

template <class Enum, std::size_t N>
std::string_view name_of(const Names<Enum, N>& names, Enum value) {
  for (const auto& [name, v] : names)
    if (v == value) return name;
  return "unknown";
}

// The value of a string key that must be one of names, or fallback when absent.
template <class Enum, std::size_t N>
Enum get_choice(const TableReader& t, std::string_view key, const Names<Enum, N>& names,
                Enum fallback) {
  std::vector<std::string_view> allowed;
  for (const auto& [name, v] : names) allowed.push_back(name);
  const std::string chosen =
      t.get<std::string>(key, one_of(allowed), std::string(name_of(names, fallback)));
  for (const auto& [name, v] : names)
    if (name == chosen) return v;
  return fallback;
}

std::string_view method_name(IntegrationMethod method) {
  return name_of(method_names, method);
}

// ---------------------------------------------------------------------------------------------
// The tables of a scene file.

// Each parse_* reads one table of the scene file (top is the root table).

// A line of a file as an error shows it: at most 40 characters, unprintable bytes as '?'.
std::string shown_line(const std::string& line) {
  std::string out;
  for (char c : line.substr(0, 40)) out += (c >= 32 && c < 127) ? c : '?';
  return line.size() > 40 ? out + "..." : out;
}

// One radius per line ('#' starts a comment), in a; the line that is not one is named.
std::vector<double> read_radii_file(const std::filesystem::path& path) {
  const std::string key = "particles.radii_file";
  const std::string shown = "\"" + path.string() + "\"";
  const BoundedText read = read_bounded(path, kConfigurationFileLimit);
  if (!read.refusal.empty()) throw InputError(key, shown, "a readable file (" + read.refusal + ")");
  std::vector<double> radii;
  std::istringstream lines(read.text);
  std::string line;
  for (int number = 1; std::getline(lines, line); ++number) {
    const std::string text = line.substr(0, line.find('#'));
    std::istringstream fields(text);
    double a = 0.0;
    std::string rest;
    if (text.find_first_not_of(" \t\r") == std::string::npos) continue;  // blank or comment
    if (!(fields >> a) || fields >> rest || !(a >= kSmallestRadius && a <= kLargestRadius))
      throw InputError(key,
                       shown + ", line " + std::to_string(number) + " \"" + shown_line(line) + "\"",
                       "one radius per line, " + std::string(kRadiusRange));
    radii.push_back(a);
  }
  if (radii.empty())
    throw InputError(key, shown, "a file with at least one radius (this one holds none)");
  return radii;
}

struct ParsedParticles {
  ParticleSource source;
  std::vector<double> size_class_edges;
};

ParsedParticles parse_particles(const TableReader& top, const std::filesystem::path& base_directory,
                                std::span<const double> known_radii) {
  const std::vector<std::string_view> generator_keys = {
      "count", "volume_fraction", "size_ratio", "small_fraction",   "polydispersity",
      "radii", "radii_file",      "seed",       "overlap_tolerance"};
  std::vector<std::string_view> known = generator_keys;
  known.push_back("file");
  known.push_back("size_class_edges");
  const TableReader t = top.required_table(
      "particles", known, "a table [particles] with count and volume_fraction, or file");
  ParsedParticles parsed;
  parsed.size_class_edges = t.get_numbers("size_class_edges", number(at_least(0.0)));
  if (t.has("size_class_edges")) {
    const std::vector<double>& e = parsed.size_class_edges;
    const std::string written = t.written("size_class_edges");
    const std::string allowed = "between 2 and " + std::to_string(kMostSizeClassEdges) +
                                " ascending radii (histogram bin edges: 1 to " +
                                std::to_string(kMostSizeClasses) + " size classes)";
    if (e.size() < 2 || e.size() > kMostSizeClassEdges)
      t.refuse("size_class_edges", written, allowed);
    for (std::size_t k = 1; k < e.size(); ++k)
      if (!(e[k] > e[k - 1])) t.refuse("size_class_edges", written, allowed);
  }
  if (t.has("file")) {
    for (const auto& key : generator_keys) {
      if (!t.has(key)) continue;
      t.refuse("file", t.written("file"),
               "either file or the generator keys (" + joined(generator_keys, ", ") +
                   "), not both; " + dotted(t.path(), key) + " is set too");
    }
    std::filesystem::path path = t.get<std::string>("file", non_empty_path());
    if (path.is_relative() && !base_directory.empty()) path = base_directory / path;
    parsed.source = ParticlesFromFile{path.string()};
    return parsed;
  }
  // The radii: bidisperse (size_ratio, small_fraction), lognormal (polydispersity), or given.
  const std::vector<std::string_view> radius_keys = {"polydispersity", "radii", "radii_file"};
  std::vector<std::string_view> chosen;
  for (const auto& key : radius_keys)
    if (t.has(key)) chosen.push_back(key);
  if (chosen.size() > 1)
    t.refuse(chosen[1], t.written(chosen[1]),
             "one of " + joined(radius_keys, ", ") + ", not both; " + dotted(t.path(), chosen[0]) +
                 " is set too");
  if (!chosen.empty()) {
    for (const std::string_view key : {"size_ratio", "small_fraction"})
      if (t.has(key))
        t.refuse(key, t.written(key),
                 "absent with " + dotted(t.path(), chosen[0]) +
                     " (size_ratio and small_fraction make bidisperse radii)");
  }
  const GeneratedParticles defaults;
  GeneratedParticles p;
  p.volume_fraction = t.get<double>("volume_fraction", number(open(0.0, 0.74)));
  p.polydispersity = t.get<double>("polydispersity", number(open(0.0, 1.0)), 0.0);
  if (t.has("radii")) {
    p.radii = t.get_numbers("radii", number(closed(kSmallestRadius, kLargestRadius)));
    if (p.radii.empty())
      t.refuse("radii", t.written("radii"),
               "an array of at least one " + std::string(kRadiusRange));
  } else if (t.has("radii_file")) {
    std::filesystem::path path = t.get<std::string>("radii_file", non_empty_path());
    if (path.is_relative() && !base_directory.empty()) path = base_directory / path;
    p.radii = known_radii.empty() ? read_radii_file(path)
                                  : std::vector<double>(known_radii.begin(), known_radii.end());
    p.radii_file = path.string();
  }
  // Given radii fix the count; a count beside them must agree.
  const auto given = static_cast<int>(p.radii.size());
  if (given > 0) {
    p.count = t.get<int>("count", integer(at_least(1)), given);
    if (p.count != given)
      t.refuse("count", std::to_string(p.count),
               "the number of radii given (" + std::to_string(given) + "), or absent");
  } else {
    p.count = t.get<int>("count", integer(at_least(1)));
  }
  p.size_ratio = t.get<double>("size_ratio", number(open_closed(0.0, 1.0)), defaults.size_ratio);
  p.small_fraction =
      t.get<double>("small_fraction", number(closed(0.0, 1.0)), defaults.small_fraction);
  if (chosen.empty() && p.count < smallest_mixture_count(p.size_ratio, p.small_fraction))
    t.refuse("count", std::to_string(p.count),
             species_count_allowed(p.size_ratio, p.small_fraction));
  p.seed = t.get<std::uint64_t>("seed", integer(at_least(0)), defaults.seed);
  p.overlap_tolerance =
      t.get<double>("overlap_tolerance", number(open_closed(0.0, 0.1)), defaults.overlap_tolerance);
  parsed.source = p;
  return parsed;
}

// A stage as written: its value (a ramp's are log-spaced), its strain and window, each per stage.
struct StageEntry {
  std::vector<double> values;
  double strain = 0.0;
  double average_from = 0.0;
};

struct ParsedControl {
  Control first;
  std::vector<StageEntry> stages;  // empty without [[control.stage]]
};

Control with_value(bool rate, double value) {
  if (rate) return RateControl{value};
  return StressControl{value};
}

ParsedControl parse_control(const TableReader& top) {
  const TableReader t = top.required_table(
      "control", {"mode", "shear_rate", "shear_stress", "stage"}, "a table [control] with mode");
  const std::string mode = t.get<std::string>("mode", one_of({rate_mode_name, stress_mode_name}));
  // Each mode takes its own key and refuses the other's.
  const bool rate = mode == rate_mode_name;
  const std::string_view own = rate ? "shear_rate" : "shear_stress";
  const std::string_view other = rate ? "shear_stress" : "shear_rate";
  if (t.has(other))
    t.refuse(other, t.written(other),
             "absent with mode = \"" + mode + "\" (it takes " + std::string(own) + ")");
  // Beyond these the run fails or overflows for want of range rather than physics (1e-300 gave
  // NaN, 1e300 a zero viscosity); both ends were run on the default scene.
  const Rule<double> range = number(closed(1e-6, 1e6));
  ParsedControl parsed;
  const std::vector<TableReader> stages = t.tables(
      "stage", {own, "steps", "strain", "average_from"},
      "an array of tables [[control.stage]], each with " + std::string(own) + " and strain");
  if (stages.empty()) {
    parsed.first = with_value(rate, t.get<double>(own, range));
    return parsed;
  }
  if (t.has(own))
    t.refuse(own, t.written(own),
             "absent with [[control.stage]] (each stage gives its own " + std::string(own) + ")");
  for (const TableReader& stage : stages) {
    StageEntry entry;
    if (stage.is_array(own)) {  // a log ramp: steps stages from the first value to the second
      entry.values = stage.get_numbers(own, range);
      if (entry.values.size() != 2)
        stage.refuse(own, stage.written(own),
                     "a number, or [first, last] of a ramp of `steps` log-spaced stages");
      const int steps = stage.get<int>("steps", integer(closed(2, 1000)));
      const double first = entry.values[0], last = entry.values[1];
      entry.values.clear();
      for (int k = 0; k < steps; ++k)
        entry.values.push_back(first *
                               std::pow(last / first, static_cast<double>(k) / (steps - 1)));
      entry.values.back() = last;
    } else {
      entry.values = {stage.get<double>(own, range)};
      if (stage.has("steps"))
        stage.refuse(
            "steps", stage.written("steps"),
            "absent for one value (a ramp gives " + std::string(own) + " = [first, last])");
    }
    entry.strain = stage.get<double>("strain", number(above(0.0)));
    entry.average_from = stage.get<double>(
        "average_from", number(closed_open(0.0, entry.strain), "below the stage's strain"),
        entry.strain / 2);
    parsed.stages.push_back(entry);
  }
  parsed.first = with_value(rate, parsed.stages.front().values.front());
  return parsed;
}

// The stages laid end to end from the run's start (strain 0).
ControlProtocol lay_out(const ParsedControl& parsed) {
  ControlProtocol protocol;
  const bool rate = std::holds_alternative<RateControl>(parsed.first);
  double at = 0.0;
  for (const StageEntry& entry : parsed.stages)
    for (double value : entry.values) {
      protocol.stages.push_back(
          {with_value(rate, value), at, at + entry.strain, at + entry.average_from});
      at += entry.strain;
    }
  return protocol;
}

std::vector<TermParams> parse_terms(const TableReader& top, const Source& source) {
  const std::vector<std::string_view> names = {stokes_drag_name, contact_spring_name,
                                               lubrication_name, friction_name};
  // A missing [terms] is reported as a missing [terms.stokes_drag], the table actually needed.
  const toml::table no_terms;
  const auto present = top.table("terms", names, "term");
  const TableReader t = present ? *present : TableReader(source, no_terms, "terms", names, "term");
  std::vector<TermParams> terms;
  // Drag first: it is the resistance every force balance needs.
  t.required_table(stokes_drag_name, {},
                   "an empty table [terms.stokes_drag]: without Stokes drag the force balance "
                   "has no resistance");
  terms.emplace_back(StokesDragParams{});
  if (const auto spring = t.table(contact_spring_name, {"normal_stiffness"})) {
    const ContactSpringParams defaults;
    terms.emplace_back(ContactSpringParams{spring->get<double>(
        "normal_stiffness", number(open_closed(0.0, 1e8)), defaults.normal_stiffness)});
  }
  if (const auto lub = t.table(lubrication_name, {"delta", "max_gap", "contact_relaxation_time"})) {
    const LubricationParams defaults;
    LubricationParams p;
    p.delta = lub->get<double>("delta", number(open(0.0, 1.0)), defaults.delta);
    p.max_gap = lub->get<double>("max_gap", number(above(0.0)), defaults.max_gap);
    p.contact_relaxation_time = lub->get<double>(
        "contact_relaxation_time", number(closed(0.0, 1.0)), defaults.contact_relaxation_time);
    if (p.contact_relaxation_time > 0.0 && !t.has(contact_spring_name))
      t.refuse(lubrication_name, "(contact_relaxation_time > 0)",
               "used together with [terms.contact_spring]: the contact dashpot is 4 k_n t_r");
    terms.emplace_back(p);
  }
  if (const auto fr = t.table(friction_name, {"mu", "critical_load", "tangential_stiffness",
                                              "coulomb_bound", "hysteresis"})) {
    if (!t.has(contact_spring_name))
      t.refuse(friction_name, "(a table)",
               "used together with [terms.contact_spring]: the critical load is a normal contact "
               "force");
    const FrictionParams defaults;
    FrictionParams p;
    p.mu = fr->get<double>("mu", number(at_least(0.0)), defaults.mu);
    p.critical_load = fr->get<double>("critical_load", number(above(0.0)), defaults.critical_load);
    p.tangential_stiffness = fr->get<double>("tangential_stiffness", number(at_least(0.0)),
                                             defaults.tangential_stiffness);
    p.bound = get_choice(*fr, "coulomb_bound", bound_names, defaults.bound);
    p.hysteresis =
        fr->get<double>("hysteresis", number(closed_open(0.0, 0.1)), defaults.hysteresis);
    // mu = 0 is the frictionless model: no term at all, so no spring slots and no events.
    if (p.mu > 0.0) terms.emplace_back(p);
  }
  return terms;
}

NeighbourSettings parse_neighbours(const TableReader& top) {
  const auto t = top.table("neighbours", {"skin", "slot_skin"});
  NeighbourSettings settings;
  if (t) settings.skin = t->get<double>("skin", number(above(0.0)), settings.skin);
  if (t) settings.slot_skin = t->get<double>("slot_skin", number(above(0.0)), settings.slot_skin);
  return settings;
}

IntegratorSettings parse_integrator(const TableReader& top) {
  const auto t = top.table("integrator", {"method", "rtol", "atol", "max_steps", "max_step",
                                          "restart", "disp_max", "linear_convergence"});
  IntegratorSettings s;
  if (!t) return s;
  s.method = get_choice(*t, "method", method_names, s.method);
  s.rtol = t->get<double>("rtol", number(open(0.0, 1.0)), s.rtol);
  // atol adds to rtol times each component's scale (of order one: a radius, the strain).
  s.atol = t->get<double>("atol", number(closed(0.0, 1e-2)), s.atol);
  s.max_steps = t->get<long>("max_steps", integer(at_least(1)), s.max_steps);
  s.max_step = t->get<double>("max_step", number(at_least(0.0)), s.max_step);
  s.restart = get_choice(*t, "restart", restart_names, s.restart);
  s.disp_max = t->get<double>("disp_max", number(open(0.0, 1.0)), s.disp_max);
  s.linear_convergence =
      t->get<double>("linear_convergence", number(open_closed(0.0, 1.0)), s.linear_convergence);
  return s;
}

ForceBalanceSettings parse_force_balance(const TableReader& top) {
  const auto t = top.table("force_balance",
                           {"solver", "cg_tolerance", "cg_probe_tolerance", "cg_max_iterations",
                            "cg_refresh_iterations", "probe_solve", "factor_drop_coupling"});
  ForceBalanceSettings s;
  s.cg_tolerance = s.cg_probe_tolerance = 0.0;  // not given: parse_scene derives them from rtol
  if (!t) return s;
  s.solver = get_choice(*t, "solver", linear_solver_names, s.solver);
  s.cg_tolerance = t->get<double>("cg_tolerance", number(open(0.0, 1.0)), 0.0);
  s.cg_probe_tolerance = t->get<double>("cg_probe_tolerance", number(open(0.0, 1.0)), 0.0);
  s.cg_max_iterations = t->get<int>("cg_max_iterations", integer(at_least(1)), s.cg_max_iterations);
  s.cg_refresh_iterations =
      t->get<int>("cg_refresh_iterations", integer(at_least(1)), s.cg_refresh_iterations);
  s.probe_solve = get_choice(*t, "probe_solve", probe_solve_names, s.probe_solve);
  s.factor_drop_coupling =
      t->get<double>("factor_drop_coupling", number(closed_open(0.0, 1.0)), s.factor_drop_coupling);
  return s;
}

// A number rule whose bounds come from other keys; the note says which.
// Whether `part` is a whole number of intervals.
bool is_whole_multiple(double part, double interval) {
  const double n = part / interval;
  return std::abs(n - std::round(n)) <= 1e-9 * std::max(1.0, n);
}

void parse_run(const TableReader& top, RunSetup& setup) {
  const TableReader t = top.required_table(
      "run",
      {"strain", "output_interval", "average_from", "average_to", "trajectory_interval",
       "contact_strains", "checkpoint_interval", "max_overlap", "jammed_viscosity"},
      setup.protocol.empty() ? "a table [run] with strain" : "a table [run]");
  const std::vector<ControlStage>& stages = setup.protocol.stages;
  // With stages, the strain and the windows are theirs.
  if (!stages.empty())
    for (const char* key : {"strain", "average_from", "average_to"})
      if (t.has(key))
        t.refuse(key, t.written(key),
                 "absent with [[control.stage]] (the stages give the strain and the windows)");
  const double strain =
      stages.empty() ? t.get<double>("strain", number(above(0.0))) : stages.back().to;
  setup.strain = strain;
  // The default interval is the whole fraction of the strain nearest to 0.01 (at most the
  // strain), so that leaving the key out is always valid; with stages, of the shortest stage.
  const OutputSettings defaults;
  double shortest = strain;
  for (const ControlStage& stage : stages) shortest = std::min(shortest, stage.to - stage.from);
  const double whole = std::clamp(std::round(shortest / defaults.interval), 1.0,
                                  static_cast<double>(max_output_rows));
  const double interval = shortest / whole;
  setup.output.interval = t.get<double>(
      "output_interval", number(open_closed(0.0, strain), "at most run.strain"), interval);
  // The last output sits at run.strain, and every output interval spans the same strain (the
  // window viscosity is their plain mean, M9); the row count is bounded so that a run cannot
  // spend its life writing rows, or overflow the count.
  const double outputs = strain / setup.output.interval;
  if (outputs > static_cast<double>(max_output_rows))
    t.refuse("output_interval", format_number(setup.output.interval),
             "at least run.strain / " + std::to_string(max_output_rows) + " (at most " +
                 std::to_string(max_output_rows) + " rows of timeseries.csv)");
  if (!is_whole_multiple(strain, setup.output.interval))
    t.refuse("output_interval", format_number(setup.output.interval),
             "a whole fraction of run.strain = " + format_number(strain) +
                 " (the last row sits at run.strain)");
  // A stage starts and ends on an output, where the run restarts with its value.
  for (const ControlStage& stage : stages)
    if (!is_whole_multiple(stage.to - stage.from, setup.output.interval))
      t.refuse("output_interval", format_number(setup.output.interval),
               "a whole fraction of every stage's strain (one is " +
                   format_number(stage.to - stage.from) + ")");
  setup.output.trajectory_interval =
      t.get<double>("trajectory_interval", number(at_least(0.0)), defaults.trajectory_interval);
  if (!stages.empty()) {  // the run's own window is its last stage's
    setup.average.from = stages.back().average_from;
    setup.average.to = stages.back().to;
  } else {
    // The window must be non-empty: from < to <= strain, hence from < strain.
    setup.average.from = t.get<double>(
        "average_from", number(closed_open(0.0, strain), "below run.strain"), strain / 2);
    setup.average.to = t.get<double>("average_to",
                                     number(open_closed(setup.average.from, strain),
                                            "above run.average_from, at most run.strain"),
                                     strain);
  }
  setup.output.contact_strains =
      t.get_numbers("contact_strains", number(closed(0.0, strain), "within [0, run.strain]"));
  setup.output.checkpoint_interval =
      t.get<double>("checkpoint_interval", number(above(0.0)), defaults.checkpoint_interval);
  setup.output.max_overlap =
      t.get<double>("max_overlap", number(open(0.0, 2.0)), defaults.max_overlap);
  setup.output.jammed_viscosity =
      t.get<double>("jammed_viscosity", number(above(1.0)), defaults.jammed_viscosity);
  std::sort(setup.output.contact_strains.begin(), setup.output.contact_strains.end());
}

// ---------------------------------------------------------------------------------------------
// to_json pieces.

nlohmann::json particles_json(const Scene& scene) {
  nlohmann::json out = nlohmann::json::object();
  if (!scene.size_class_edges.empty()) out["size_class_edges"] = scene.size_class_edges;
  if (const auto* file = std::get_if<ParticlesFromFile>(&scene.particles)) {
    out["file"] = file->path;
    return out;
  }
  const auto& p = std::get<GeneratedParticles>(scene.particles);
  out.update({{"count", p.count}, {"volume_fraction", p.volume_fraction}});
  if (!p.radii_file.empty())
    out["radii_file"] = p.radii_file;
  else if (!p.radii.empty())
    out["radii"] = p.radii;
  else if (p.polydispersity > 0.0)
    out["polydispersity"] = p.polydispersity;
  else
    out.update({{"size_ratio", p.size_ratio}, {"small_fraction", p.small_fraction}});
  out.update({{"seed", p.seed}, {"overlap_tolerance", p.overlap_tolerance}});
  return out;
}

nlohmann::json control_json(const Control& control, const ControlProtocol& protocol) {
  const bool rate = std::holds_alternative<RateControl>(control);
  const std::string key = rate ? "shear_rate" : "shear_stress";
  nlohmann::json out = {{"mode", std::string(rate ? rate_mode_name : stress_mode_name)},
                        {key, control_value(control)}};
  // With stages, [control]'s value is the first stage's; each stage as laid out, ramps expanded.
  if (!protocol.empty()) {
    out["stages"] = nlohmann::json::array();
    for (const ControlStage& stage : protocol.stages)
      out["stages"].push_back({{key, control_value(stage.control)},
                               {"from", stage.from},
                               {"to", stage.to},
                               {"average_from", stage.average_from}});
  }
  return out;
}

nlohmann::json terms_json(const std::vector<TermParams>& terms) {
  nlohmann::json out = nlohmann::json::object();
  for (const auto& term : terms) {
    if (std::holds_alternative<StokesDragParams>(term)) {
      out[std::string(stokes_drag_name)] = nlohmann::json::object();
    } else if (const auto* spring = std::get_if<ContactSpringParams>(&term)) {
      out[std::string(contact_spring_name)] = {{"normal_stiffness", spring->normal_stiffness}};
    } else if (const auto* lub = std::get_if<LubricationParams>(&term)) {
      out[std::string(lubrication_name)] = {{"delta", lub->delta}, {"max_gap", lub->max_gap}};
      if (lub->contact_relaxation_time > 0.0)
        out[std::string(lubrication_name)]["contact_relaxation_time"] =
            lub->contact_relaxation_time;
    } else {
      const auto& f = std::get<FrictionParams>(term);
      out[std::string(friction_name)] = {
          {"mu", f.mu},
          {"critical_load", f.critical_load},
          {"tangential_stiffness", f.tangential_stiffness},
          {"coulomb_bound", std::string(name_of(bound_names, f.bound))},
          {"hysteresis", f.hysteresis}};
    }
  }
  return out;
}

}  // namespace

RunSetup parse_scene(std::string_view text, std::string_view origin,
                     const std::filesystem::path& base_directory,
                     std::span<const double> known_radii) {
  toml::table root;
  try {
    root = parse_toml(text, origin);
  } catch (const toml::parse_error& e) {
    const toml::source_position where = e.source().begin;
    throw InputError(std::string(origin) + ", line " + std::to_string(where.line) + ", column " +
                     std::to_string(where.column) +
                     ": TOML syntax error: " + std::string(e.description()));
  }

  const Source source{text, origin};
  const TableReader top(
      source, root, "",
      {"particles", "control", "terms", "neighbours", "integrator", "force_balance", "run"},
      "table");
  RunSetup setup;
  setup.base_directory = base_directory;
  ParsedParticles particles = parse_particles(top, base_directory, known_radii);
  setup.scene.particles = std::move(particles.source);
  setup.scene.size_class_edges = std::move(particles.size_class_edges);
  const ParsedControl control = parse_control(top);
  setup.scene.control = control.first;
  setup.protocol = lay_out(control);
  setup.scene.terms = parse_terms(top, source);
  setup.neighbours = parse_neighbours(top);
  setup.integrator = parse_integrator(top);
  setup.force_balance = parse_force_balance(top);
  // A velocity error of 0.01 rtol moves a particle by 0.01 rtol of its step: far inside the error
  // test (the accuracy study finds the same errors as with 1e-8, docs/accuracy.md). Probes need
  // no more than that either (docs/performance.md).
  if (setup.force_balance.cg_tolerance == 0.0)
    setup.force_balance.cg_tolerance = 0.01 * setup.integrator.rtol;
  if (setup.force_balance.cg_probe_tolerance == 0.0)
    setup.force_balance.cg_probe_tolerance =
        std::max(setup.force_balance.cg_tolerance, 0.01 * setup.integrator.rtol);
  parse_run(top, setup);
  setup.source_text = std::string(text);
  setup.source_origin = std::string(origin);
  return setup;
}

RunSetup read_scene_file(const std::filesystem::path& path) {
  const auto cannot_read = [&path](const std::string& why) {
    return InputError("cannot read scene file " + in_quotes(path.string()) + ": " + why);
  };
  const BoundedText file = read_bounded(path, kSceneFileLimit);
  if (!file.refusal.empty()) throw cannot_read(file.refusal);
  return parse_scene(file.text, path.string(), path.parent_path());
}

nlohmann::json to_json(const RunSetup& setup) {
  const IntegratorSettings& integrator = setup.integrator;
  return {
      {"particles", particles_json(setup.scene)},
      {"control", control_json(setup.scene.control, setup.protocol)},
      {"terms", terms_json(setup.scene.terms)},
      {"neighbours", {{"skin", setup.neighbours.skin}, {"slot_skin", setup.neighbours.slot_skin}}},
      {"integrator",
       {{"method", std::string(method_name(integrator.method))},
        {"rtol", integrator.rtol},
        {"atol", integrator.atol},
        {"max_steps", integrator.max_steps},
        {"max_step", integrator.max_step},
        {"restart", std::string(name_of(restart_names, integrator.restart))},
        {"disp_max", integrator.disp_max},
        {"linear_convergence", integrator.linear_convergence}}},
      {"force_balance",
       {{"solver", std::string(linear_solver_name(setup.force_balance.solver))},
        {"cg_tolerance", setup.force_balance.cg_tolerance},
        {"cg_probe_tolerance", setup.force_balance.cg_probe_tolerance},
        {"cg_max_iterations", setup.force_balance.cg_max_iterations},
        {"cg_refresh_iterations", setup.force_balance.cg_refresh_iterations},
        {"probe_solve", std::string(probe_solve_name(setup.force_balance.probe_solve))},
        {"factor_drop_coupling", setup.force_balance.factor_drop_coupling}}},
      {"run",
       {{"strain", setup.strain},
        {"output_interval", setup.output.interval},
        {"average_from", setup.average.from},
        {"average_to", setup.average.to},
        {"trajectory_interval", setup.output.trajectory_interval},
        {"contact_strains", setup.output.contact_strains},
        {"checkpoint_interval", setup.output.checkpoint_interval},
        {"max_overlap", setup.output.max_overlap},
        {"jammed_viscosity", setup.output.jammed_viscosity}}},
  };
}

}  // namespace thicken
