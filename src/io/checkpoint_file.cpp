#include "thicken/io/checkpoint_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <bit>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

#include "thicken/core/error.hpp"
#include "thicken/io/bounded_read.hpp"
#include "thicken/io/statistics_json.hpp"

namespace thicken {
namespace {

using json = nlohmann::json;
static_assert(std::endian::native == std::endian::little,
              "checkpoints store doubles as little-endian bytes");

constexpr std::string_view kMagic = "thicken checkpoint\n";

std::uint64_t fnv1a64(std::string_view bytes) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const char c : bytes) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ULL;
  }
  return h;
}

std::string hex(std::uint64_t v) {
  static const char* digits = "0123456789abcdef";
  std::string s(16, '0');
  for (int k = 15; k >= 0; --k, v >>= 4) s[static_cast<std::size_t>(k)] = digits[v & 0xf];
  return s;
}

// Arrays of numbers go in as byte strings: 8 bytes per double, no per-element overhead.
template <class T>
json blob(const std::vector<T>& v) {
  std::vector<std::uint8_t> bytes(v.size() * sizeof(T));
  if (!v.empty()) std::memcpy(bytes.data(), v.data(), bytes.size());
  return json::binary(std::move(bytes));
}

json dynamics_json(const DynamicsSnapshot& d) {
  std::vector<std::uint32_t> pairs;
  for (const auto& p : d.frictional_pairs) pairs.insert(pairs.end(), {p.i, p.j});
  std::vector<std::uint8_t> states;
  for (const auto s : d.frictional_states) states.push_back(static_cast<std::uint8_t>(s));
  return {{"coordinates", blob(d.coordinates)},    {"frictional_pairs", blob(pairs)},
          {"frictional_states", blob(states)},     {"springs", blob(d.springs)},
          {"events", to_json(d.events)},           {"time_split", to_json(d.time_split)},
          {"neighbour_builds", d.neighbour_builds}};
}

// ---------------------------------------------------------------------------------------------
// Reading: every field is checked, so that no file, however damaged, gets past with nonsense.

class Reader {
 public:
  Reader(const json& j, std::string name, std::string path) : j_(j), name_(std::move(name)) {
    path_ = path.empty() ? std::string() : path + ".";
    if (!j_.is_object()) fail(path.empty() ? "(document)" : path, "an object");
  }
  Reader sub(const char* key) const { return Reader(at(key), name_, path_ + key); }
  bool has(const char* key) const { return j_.contains(key); }
  const json& at(const char* key) const {
    const auto it = j_.find(key);
    if (it == j_.end()) fail(key, "present");
    return *it;
  }
  double number(const char* key) const {
    const json& v = at(key);
    if (!v.is_number()) fail(key, "a number");
    return v.get<double>();
  }
  long integer(const char* key, long lo = 0) const {
    const json& v = at(key);
    if (!v.is_number_integer() || v.get<long long>() < lo)
      fail(key, "an integer >= " + std::to_string(lo));
    return static_cast<long>(v.get<long long>());
  }
  bool boolean(const char* key) const {
    const json& v = at(key);
    if (!v.is_boolean()) fail(key, "true or false");
    return v.get<bool>();
  }
  std::string text(const char* key) const {
    const json& v = at(key);
    if (!v.is_string()) fail(key, "a string");
    return v.get<std::string>();
  }
  template <class T>
  std::vector<T> array(const char* key) const {
    const json& v = at(key);
    if (!v.is_binary() || v.get_binary().size() % sizeof(T) != 0)
      fail(key, "a byte string of " + std::to_string(sizeof(T)) + "-byte values");
    const auto& bytes = v.get_binary();
    std::vector<T> out(bytes.size() / sizeof(T));
    if (!out.empty()) std::memcpy(out.data(), bytes.data(), bytes.size());
    return out;
  }
  // Positions, springs and radii: a NaN or Inf there would only surface later as a failed run.
  std::vector<double> finite_array(const char* key) const {
    std::vector<double> out = array<double>(key);
    for (const double x : out)
      if (!std::isfinite(x)) fail(key, "finite values");
    return out;
  }
  double finite_number(const char* key) const {
    const double x = number(key);
    if (!std::isfinite(x)) fail(key, "a finite number");
    return x;
  }
  const json& object() const { return j_; }
  [[noreturn]] void fail(const std::string& key, const std::string& allowed) const {
    throw InputError(name_ + ": checkpoint field " + path_ + key, "(damaged or missing)", allowed);
  }

 private:
  const json& j_;
  std::string name_;
  std::string path_;
};

// A statistics record, field by field as its declaration lists them (core/fields.hpp).
template <class S>
S read_fields(const Reader& r) {
  S s;
  for_each_field<S>([&](const auto& field) {
    using T = std::remove_reference_t<decltype(s.*field.member)>;
    if constexpr (std::is_floating_point_v<T>)
      s.*field.member = r.number(field.name);
    else
      s.*field.member = static_cast<T>(r.integer(field.name));
  });
  return s;
}

// Checkpoints written before matrix_setups and pattern_analyses existed counted matrix setups as
// "factorizations" and, in "symbolic_analyses", the direct solvers' pattern analyses or cg's
// factor refreshes: only cg iterates, so its iterations tell the two apart.
ResistanceSolverStatistics read_solver(const Reader& r) {
  if (r.has("matrix_setups")) return read_fields<ResistanceSolverStatistics>(r);
  ResistanceSolverStatistics s;
  s.matrix_setups = r.integer("factorizations");
  s.solves = r.integer("solves");
  s.cg_iterations = r.integer("cg_iterations");
  const long symbolic = r.integer("symbolic_analyses");
  s.factorizations = s.cg_iterations > 0 ? symbolic : s.matrix_setups;
  s.pattern_analyses = s.cg_iterations > 0 ? 0 : symbolic;
  s.matrix_non_zeros = static_cast<std::size_t>(r.integer("matrix_non_zeros"));
  s.factor_non_zeros = static_cast<std::size_t>(r.integer("factor_non_zeros"));
  s.factorize_seconds = r.number("factorize_seconds");
  s.solve_seconds = r.number("solve_seconds");
  return s;
}

DynamicsSnapshot read_dynamics(const Reader& r) {
  DynamicsSnapshot d;
  d.coordinates = r.finite_array("coordinates");
  const auto pairs = r.array<std::uint32_t>("frictional_pairs");
  const auto states = r.array<std::uint8_t>("frictional_states");
  d.springs = r.finite_array("springs");
  if (pairs.size() != 2 * states.size() || d.springs.size() != 3 * states.size())
    r.fail("frictional_pairs", "two indices, one state and three springs per contact");
  for (std::size_t k = 0; k < states.size(); ++k) {
    d.frictional_pairs.push_back({pairs[2 * k], pairs[2 * k + 1]});
    if (states[k] > static_cast<std::uint8_t>(FrictionState::sliding))
      r.fail("frictional_states", "0, 1 or 2 (frictionless, sticking, sliding)");
    d.frictional_states.push_back(static_cast<FrictionState>(states[k]));
  }
  d.events = read_fields<FrictionEventCounts>(r.sub("events"));
  d.time_split = read_fields<DynamicsTimeSplit>(r.sub("time_split"));
  d.neighbour_builds = r.integer("neighbour_builds");
  return d;
}

[[noreturn]] void refuse(const std::string& name, const std::string& why) {
  throw InputError(name + " is not a usable checkpoint: " + why);
}

}  // namespace

std::string encode_checkpoint(const Checkpoint& c) {
  std::vector<double> radius = c.configuration.particles.radius;
  std::vector<std::uint8_t> species;
  for (const auto s : c.configuration.particles.species)
    species.push_back(static_cast<std::uint8_t>(s));
  json samples = json::object();
  for (const auto& [column, values] : c.window_samples) samples[column] = blob(values);
  const json doc = {{"format", checkpoint_format_version},
                    {"scene",
                     {{"text", c.scene_text},
                      {"origin", c.scene_origin},
                      {"base_directory", c.scene_base_directory.string()}}},
                    {"initial_report", c.initial_report},
                    {"configuration",
                     {{"radius", blob(radius)},
                      {"species", blob(species)},
                      {"box_edge", c.configuration.box.edge()},
                      {"strain", c.configuration.strain},
                      {"time", c.configuration.time}}},
                    {"dynamics", dynamics_json(c.dynamics)},
                    {"driver",
                     {{"run_start_strain", c.run_start_strain},
                      {"next_output", c.next_output},
                      {"next_frame", c.next_frame},
                      {"next_contact_snapshot", c.next_contact_snapshot},
                      {"last_output_time", c.last_output_time},
                      {"window_samples", samples},
                      {"integrator", to_json(c.integrator)},
                      {"force_balance", to_json(c.force_balance)},
                      {"wall_seconds", c.wall_seconds},
                      {"timeseries_bytes", c.timeseries_bytes},
                      {"trajectory_bytes", c.trajectory_bytes},
                      {"timeseries_header", c.timeseries_header},
                      {"complete", c.complete}}}};
  const std::vector<std::uint8_t> cbor = json::to_cbor(doc);
  const std::string_view body(reinterpret_cast<const char*>(cbor.data()), cbor.size());
  std::string out(kMagic);
  out += "format " + std::to_string(checkpoint_format_version) + "\n";
  out += "bytes " + std::to_string(body.size()) + "\n";
  out += "fnv1a64 " + hex(fnv1a64(body)) + "\n";
  out += body;
  return out;
}

Checkpoint decode_checkpoint(std::string_view bytes, const std::string& name) {
  if (bytes.substr(0, kMagic.size()) != kMagic)
    refuse(name, "it does not start with \"thicken checkpoint\" (another kind of file?)");
  std::size_t pos = kMagic.size();
  auto header_line = [&](std::string_view key) {
    const std::size_t end = bytes.find('\n', pos);
    if (end == std::string_view::npos || end - pos > 64)
      refuse(name, "its header is cut short (a truncated file?)");
    const std::string_view line = bytes.substr(pos, end - pos);
    pos = end + 1;
    if (line.substr(0, key.size() + 1) != std::string(key) + " ")
      refuse(name, "header line \"" + std::string(line) + "\" where \"" + std::string(key) +
                       " ...\" belongs");
    return std::string(line.substr(key.size() + 1));
  };
  const std::string format = header_line("format");
  if (format != std::to_string(checkpoint_format_version))
    refuse(name, "format " + format + ", while this build reads format " +
                     std::to_string(checkpoint_format_version));
  const std::string length = header_line("bytes");
  const std::string checksum = header_line("fnv1a64");
  const std::string_view body = bytes.substr(pos);
  if (length.empty() || length.find_first_not_of("0123456789") != std::string::npos ||
      length.size() > 15)
    refuse(name, "its length field \"" + length + "\" is not a number");
  if (std::stoull(length) != body.size())
    refuse(name, "it holds " + std::to_string(body.size()) + " bytes of data where its header " +
                     "says " + length + " (a truncated or partly written file)");
  if (hex(fnv1a64(body)) != checksum)
    refuse(name, "its checksum does not match its contents (the file is damaged)");

  json doc;
  try {
    doc = json::from_cbor(body.begin(), body.end());
  } catch (const json::exception& e) {
    refuse(name, std::string("its data cannot be decoded: ") + e.what());
  }
  try {
    const Reader r(doc, name, "");
    if (r.integer("format") != checkpoint_format_version) r.fail("format", "1");
    Checkpoint c;
    const Reader scene = r.sub("scene");
    c.scene_text = scene.text("text");
    c.scene_origin = scene.text("origin");
    c.scene_base_directory = scene.text("base_directory");
    c.initial_report = r.at("initial_report");
    const Reader conf = r.sub("configuration");
    const auto radius = conf.finite_array("radius");
    const auto species = conf.array<std::uint8_t>("species");
    const double edge = conf.number("box_edge");
    if (!(edge > 0.0) || !std::isfinite(edge)) conf.fail("box_edge", "a finite length > 0");
    if (species.size() != radius.size()) conf.fail("species", "one per radius");
    c.configuration.box = LeesEdwardsBox(edge);
    c.configuration.strain = conf.finite_number("strain");
    c.configuration.time = conf.finite_number("time");
    c.dynamics = read_dynamics(r.sub("dynamics"));
    const std::vector<double>& y = c.dynamics.coordinates;
    if (y.size() != 3 * radius.size() + 1)
      r.sub("dynamics").fail("coordinates", "3 per particle and the strain");
    for (std::size_t i = 0; i < radius.size(); ++i) {
      if (!(radius[i] > 0.0) || !std::isfinite(radius[i])) conf.fail("radius", "finite, > 0");
      if (species[i] < 1 || species[i] > kMostSizeClasses)
        conf.fail("species", "a label from 1 (large) to " + std::to_string(kMostSizeClasses));
      c.configuration.particles.add(Vec3(y[3 * i], y[3 * i + 1], y[3 * i + 2]), radius[i],
                                    static_cast<Species>(species[i]));
    }
    const Reader d = r.sub("driver");
    c.run_start_strain = d.finite_number("run_start_strain");
    c.next_output = d.integer("next_output", 1);
    c.next_frame = d.number("next_frame");
    c.next_contact_snapshot = static_cast<std::size_t>(d.integer("next_contact_snapshot"));
    c.last_output_time = d.finite_number("last_output_time");
    const Reader samples = d.sub("window_samples");
    for (const auto& [column, values] : samples.object().items())
      c.window_samples[column] = samples.array<double>(column.c_str());
    c.integrator = read_fields<IntegratorStatistics>(d.sub("integrator"));
    c.force_balance = read_solver(d.sub("force_balance"));
    c.wall_seconds = d.number("wall_seconds");
    c.timeseries_bytes = static_cast<std::uintmax_t>(d.integer("timeseries_bytes"));
    c.trajectory_bytes = static_cast<std::uintmax_t>(d.integer("trajectory_bytes"));
    if (d.has("timeseries_header")) c.timeseries_header = d.text("timeseries_header");
    c.complete = d.boolean("complete");
    return c;
  } catch (const json::exception& e) {
    refuse(name, std::string("a field has the wrong type: ") + e.what());
  }
}

void write_checkpoint_file(const std::filesystem::path& path, const Checkpoint& checkpoint) {
  const std::string bytes = encode_checkpoint(checkpoint);
  const std::filesystem::path tmp = path.string() + ".partial";
  auto failed = [&](const std::string& what) {
    const std::string reason = std::strerror(errno);
    ::unlink(tmp.c_str());
    throw Error("writing checkpoint " + path.string() + " failed: " + what + ": " + reason +
                (errno == ENOSPC ? " (the disk is full)" : "") +
                "; the previous checkpoint, if any, is unchanged");
  };
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) failed("cannot create " + tmp.string());
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      ::close(fd);
      failed("write");
    }
    done += static_cast<std::size_t>(n);
  }
  // On disk before the rename: a power cut never leaves a renamed but empty file.
  if (::fsync(fd) != 0) {
    ::close(fd);
    failed("fsync");
  }
  if (::close(fd) != 0) failed("close");
  // The old checkpoint stays as .previous (a second name for the same file), and the rename
  // replaces path atomically: at every instant path is a complete checkpoint or absent.
  const std::string previous = path.string() + ".previous";
  ::unlink(previous.c_str());
  if (::link(path.c_str(), previous.c_str()) != 0 && errno != ENOENT) failed("link " + previous);
  if (::rename(tmp.c_str(), path.c_str()) != 0) failed("rename");
}

Checkpoint read_checkpoint_file(const std::filesystem::path& path) {
  const BoundedText file = read_bounded(path, kCheckpointFileLimit);
  if (!file.refusal.empty())
    throw InputError("cannot read checkpoint " + path.string() + ": " + file.refusal +
                     (file.refusal == "no such file"
                          ? "; a run writes checkpoint.bin into its output directory"
                          : ""));
  return decode_checkpoint(file.text, path.string());
}

}  // namespace thicken
