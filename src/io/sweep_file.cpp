#include "thicken/io/sweep_file.hpp"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>
#include <utility>

#include <toml++/toml.h>

#include "thicken/core/error.hpp"
#include "thicken/io/bounded_read.hpp"
#include "thicken/io/number_text.hpp"
#include "thicken/io/scene_file.hpp"
#include "toml_text.hpp"

namespace thicken {
namespace {

struct Alias {
  const char* name;
  const char* key;    // dotted scene key
  const char* label;  // in run names
  const char* mode;   // control mode it implies, or nullptr
  const char* other;  // the control key it replaces, or nullptr
};
constexpr Alias aliases[] = {
    {"shear_stress", "control.shear_stress", "stress", "stress", "shear_rate"},
    {"shear_rate", "control.shear_rate", "rate", "rate", "shear_stress"},
    {"xi", "particles.small_fraction", "xi", nullptr, nullptr},
    {"phi", "particles.volume_fraction", "phi", nullptr, nullptr},
    {"seed", "particles.seed", "seed", nullptr, nullptr},
};

const Alias* alias_of_key(const std::string& key) {
  for (const auto& a : aliases)
    if (key == a.name || key == a.key) return &a;
  return nullptr;
}

// More runs than any campaign needs, few enough to validate in seconds.
constexpr std::size_t max_runs = 10000;

struct Variable {
  std::string key;    // dotted scene key
  std::string label;  // in run names
  const Alias* alias = nullptr;
  const toml::array* array = nullptr;
};

std::string read_text(const std::filesystem::path& path, const char* what) {
  const BoundedText file = read_bounded(path, kSceneFileLimit);
  if (!file.refusal.empty())
    throw InputError("cannot read " + std::string(what) + " \"" + path.string() +
                     "\": " + file.refusal);
  return file.text;
}

std::vector<std::string> split_dots(const std::string& key) {
  std::vector<std::string> parts;
  std::stringstream ss(key);
  std::string p;
  while (std::getline(ss, p, '.')) parts.push_back(p);
  return parts;
}

void set_value(toml::table& root, const std::string& key, const toml::node& value) {
  const auto parts = split_dots(key);
  toml::table* t = &root;
  for (std::size_t k = 0; k + 1 < parts.size(); ++k) {
    auto* next = (*t)[parts[k]].as_table();
    if (!next) {
      t->insert_or_assign(parts[k], toml::table{});
      next = (*t)[parts[k]].as_table();
    }
    t = next;
  }
  value.visit([&](const auto& v) { t->insert_or_assign(parts.back(), v); });
}

std::string value_text(const toml::node& v) {
  if (const auto* i = v.as_integer()) return std::to_string(i->get());
  if (const auto* d = v.as_floating_point()) return exact_text(d->get());
  return toml_text(v);
}

// Every array under [vary], with its dotted key.
// In a [[vary]] table (own_keys), "base" and "name" are the table's own keys, not lists.
void collect(const toml::table& t, const std::string& prefix, std::vector<Variable>& out,
             const std::filesystem::path& path, bool own_keys = false) {
  for (const auto& [k, node] : t) {
    if (own_keys && prefix.empty() && (k.str() == "base" || k.str() == "name")) continue;
    const std::string key =
        prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    // An empty part ("", "a..b", "a.") names no scene key (and "" left no part to set).
    if (k.str().empty() || key.front() == '.' || key.back() == '.' ||
        key.find("..") != std::string::npos)
      throw InputError(path.string() + ": vary.\"" + key + "\"", value_text(node),
                       "a scene key or an alias, each part non-empty, e.g. \"run.strain\"");
    if (const auto* sub = node.as_table()) {
      collect(*sub, key, out, path);
      continue;
    }
    const auto* array = node.as_array();
    if (!array || array->empty())
      throw InputError(path.string() + ": vary." + key, value_text(node),
                       "a non-empty list of values, e.g. [0.1, 1, 10]");
    Variable v;
    v.alias = alias_of_key(key);
    v.key = v.alias ? v.alias->key : key;
    v.label = v.alias ? v.alias->label : split_dots(key).back();
    v.array = array;
    out.push_back(std::move(v));
  }
}

// One product of lists: a [vary] table or one of the [[vary]] tables, with its base scene and
// the label its runs' names start with ("" for none).
struct Group {
  std::vector<Variable> vars;
  std::filesystem::path base_path;
  toml::table base_table;
  std::string label;
};

// The base scene at path, read and checked, its relative particle and radii files made absolute
// (run scenes live in another directory).
toml::table read_base(const std::filesystem::path& base_path) {
  const std::string text = read_text(base_path, "base scene");
  read_scene_file(base_path);  // the base itself must be valid (its errors name its own file)
  toml::table table = parse_toml(text, base_path.string());
  for (const char* key : {"file", "radii_file"}) {
    if (auto file = table["particles"][key].value<std::string>()) {
      std::filesystem::path p(*file);
      if (p.is_relative()) {
        table["particles"].as_table()->insert_or_assign(
            key,
            std::filesystem::absolute(base_path.parent_path() / p).lexically_normal().string());
      }
    }
  }
  return table;
}

// A [[vary]] table's own base scene and label (string keys "base" and "name"), taken out of the
// table's lists.
void take_group_keys(const toml::table& table, Group& group, const std::filesystem::path& path) {
  const auto here = path.parent_path();
  if (const toml::node* base = table.get("base")) {
    const auto value = base->value<std::string>();
    if (!value || value->empty())
      throw InputError(
          path.string() + ": vary.base", value_text(*base),
          "the path of this table's base scene (a string, relative to the sweep file)");
    group.base_path = here / *value;
    group.base_table = read_base(group.base_path);
  }
  if (const toml::node* name = table.get("name")) {
    const auto value = name->value<std::string>();
    const bool usable =
        value && !value->empty() && std::all_of(value->begin(), value->end(), [](char c) {
          return std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '+';
        });
    if (!usable)
      throw InputError(path.string() + ": vary.name", value_text(*name),
                       "a label its runs' names start with: letters, digits, '.', '-' or '+'");
    group.label = *value;
  }
}

void add_product(SweepPlan& plan, const Group& group, const std::filesystem::path& path);

}  // namespace

SweepPlan read_sweep_file(const std::filesystem::path& path) {
  return parse_sweep(read_text(path, "sweep file"), path);
}

SweepPlan parse_sweep(std::string_view text, const std::filesystem::path& path) {
  toml::table root;
  try {
    root = parse_toml(text, path.string());
  } catch (const toml::parse_error& e) {
    throw InputError(path.string() + ", line " + std::to_string(e.source().begin.line) +
                     ": TOML syntax error: " + std::string(e.description()));
  }
  for (const auto& [k, node] : root) {
    const std::string key(k.str());
    if (key != "base" && key != "directory" && key != "jobs" && key != "vary")
      throw InputError(path.string() + ": " + key, value_text(node),
                       "one of the keys base, directory, jobs, [vary]");
  }
  SweepPlan plan;
  plan.sweep_file = path;
  const auto here = path.parent_path();
  // The sweep's base scene: required unless every [[vary]] table has its own.
  std::optional<std::filesystem::path> base_path;
  if (root.contains("base")) {
    const auto base = root["base"].value<std::string>();
    if (!base || base->empty())
      throw InputError(path.string() + ": base", value_text(*root.get("base")),
                       "the path of the base scene file (a string, relative to the sweep file)");
    base_path = here / *base;
  }
  if (root.contains("directory")) {
    const auto d = root["directory"].value<std::string>();
    if (!d || d->empty())
      throw InputError(path.string() + ": directory", value_text(*root.get("directory")),
                       "a non-empty path (a string)");
    plan.directory = here / *d;
  } else {
    plan.directory = here / path.stem();
  }
  if (root.contains("jobs")) {
    const auto j = root["jobs"].value<std::int64_t>();
    if (!j || *j < 1 || *j > 1024)
      throw InputError(path.string() + ": jobs", value_text(*root.get("jobs")),
                       "an integer in [1, 1024]");
    plan.jobs = static_cast<int>(*j);
  }
  // One product ([vary]) or the union of several ([[vary]] tables).
  std::vector<Group> groups;
  if (const auto* vary = root["vary"].as_table()) {
    collect(*vary, "", groups.emplace_back().vars, path);
  } else if (const auto* list = root["vary"].as_array()) {
    for (const auto& node : *list) {
      const auto* table = node.as_table();
      if (!table)
        throw InputError(path.string() + ": vary", value_text(node),
                         "tables [[vary]], each with lists of values");
      Group& group = groups.emplace_back();
      take_group_keys(*table, group, path);
      collect(*table, "", group.vars, path, true);
    }
  }
  if (groups.empty() ||
      std::any_of(groups.begin(), groups.end(), [](const auto& g) { return g.vars.empty(); }))
    throw InputError(path.string() + ": vary", "(missing or empty)",
                     "a table [vary] (or tables [[vary]]) with at least one list of values");
  const bool every_group_has_a_base =
      std::all_of(groups.begin(), groups.end(), [](const auto& g) { return !g.base_path.empty(); });
  if (!base_path && !every_group_has_a_base)
    throw InputError(path.string() + ": base", "(missing)",
                     "the path of the base scene file (a string, relative to the sweep file), "
                     "unless every [[vary]] table names its own base");
  if (base_path) {
    const toml::table base_table = read_base(*base_path);
    for (Group& g : groups)
      if (g.base_path.empty()) {
        g.base_path = *base_path;
        g.base_table = base_table;
      }
  }
  // Counted before any run is made: a few short lists can ask for more runs than fit in memory.
  std::size_t count = 0;
  for (const auto& g : groups) {
    std::size_t product = 1;
    for (const auto& v : g.vars) product = std::min(product * v.array->size(), max_runs + 1);
    count = std::min(count + product, max_runs + 1);
  }
  if (count > max_runs)
    throw InputError(path.string() + ": vary", "more than " + std::to_string(max_runs) + " runs",
                     "at most " + std::to_string(max_runs) + " runs in one sweep file");
  for (const auto& g : groups) add_product(plan, g, path);
  std::set<std::string> names;
  for (const auto& run : plan.runs)
    if (!names.insert(run.name).second)
      throw InputError(path.string() + ": vary", run.name,
                       "each run once (a value repeated in one list, or two [[vary]] tables "
                       "that give the same run)");
  return plan;
}

namespace {

// The Cartesian product of one group's lists, the last variable fastest.
void add_product(SweepPlan& plan, const Group& group, const std::filesystem::path& path) {
  const std::vector<Variable>& vars = group.vars;
  const std::filesystem::path& base_path = group.base_path;
  std::vector<std::size_t> index(vars.size(), 0);
  while (true) {
    toml::table t = group.base_table;
    std::string name = group.label;
    for (std::size_t v = 0; v < vars.size(); ++v) {
      const toml::node& value = *vars[v].array->get(index[v]);
      if (!value.is_number())
        throw InputError(path.string() + ": vary." + vars[v].key, value_text(value), "numbers");
      if (const Alias* a = vars[v].alias; a && a->mode) {
        auto* control = t["control"].as_table();
        if (!control) {
          t.insert_or_assign("control", toml::table{});
          control = t["control"].as_table();
        }
        control->insert_or_assign("mode", a->mode);
        control->erase(a->other);
      }
      set_value(t, vars[v].key, value);
      name += (name.empty() ? "" : "_") + vars[v].label + value_text(value);
    }
    std::ostringstream scene;
    scene << "# Written by thicken sweep from " << path.filename().string() << " (base "
          << base_path.filename().string() << ")\n";
    write_toml(scene, t);
    SweepRun run{name, scene.str()};
    parse_scene(run.scene_text, path.string() + " (run " + name + ")", base_path.parent_path());
    plan.runs.push_back(std::move(run));
    std::size_t v = vars.size();
    while (v > 0 && ++index[v - 1] == vars[v - 1].array->size()) index[--v] = 0;
    if (v == 0) break;
  }
}

}  // namespace

}  // namespace thicken
