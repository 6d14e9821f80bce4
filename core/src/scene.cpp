#include "silo/core/scene.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <map>
#include <numbers>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "silo/core/assert.hpp"
#include "silo/core/text_file.hpp"

namespace silo {
namespace {

std::string where(const std::string& origin, int line) {
  if (line < 0) return origin + " (--set on the command line)";
  return line > 0 ? fmt::format("{}:{}", origin, line) : origin;
}

// Applies "key=value" overrides onto the parsed tree; returns the keys they set.
std::set<std::string> apply_overrides(toml::table& root, const std::vector<std::string>& overrides,
                                      const std::string& origin) {
  std::set<std::string> keys;
  for (const auto& o : overrides) {
    const auto eq = o.find('=');
    if (eq == std::string::npos || eq == 0)
      throw InputError(fmt::format("{}: --set {}: expected KEY=VALUE, e.g. --set geometry.width=4.0", origin, o));
    const std::string key = o.substr(0, eq), value = o.substr(eq + 1);
    toml::table snippet;
    try {
      snippet = toml::parse("v = " + value);
    } catch (const toml::parse_error&) {
      snippet.insert("v", value);  // not TOML: a bare string, as a user types it
    }
    toml::table* t = &root;
    std::size_t start = 0;
    for (;;) {
      const auto dot = key.find('.', start);
      if (dot == std::string::npos) break;
      const std::string part = key.substr(start, dot - start);
      if (!t->contains(part)) t->insert(part, toml::table{});
      t = (*t)[part].as_table();
      if (!t) throw InputError(fmt::format("{}: --set {}: '{}' is a value, not a table", origin, o, part));
      start = dot + 1;
    }
    const std::string leaf = key.substr(start);
    t->insert_or_assign(leaf, *snippet["v"].node());
    keys.insert(key);
  }
  return keys;
}

std::string parent_of(const std::string& key) {
  const auto p = key.rfind('.');
  return p == std::string::npos ? std::string() : key.substr(0, p);
}
std::string leaf_of(const std::string& key) {
  const auto p = key.rfind('.');
  return p == std::string::npos ? key : key.substr(p + 1);
}
std::string top_table(const std::string& key) {
  const auto p = key.find('.');
  return p == std::string::npos ? key : key.substr(0, p);
}

struct RawLeaf {
  const toml::node* node;
  int line;
};

struct UnitDecl {
  std::string unit;
  int line;
};

// Walks the TOML tree once, separating unit declarations from values.
void collect(const toml::table& table, const std::string& prefix, std::map<std::string, RawLeaf>* leaves,
             std::map<std::string, UnitDecl>* units, const std::string& origin) {
  for (auto&& [k, v] : table) {
    const std::string key = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    const int line = static_cast<int>(v.source().begin.line);
    if (const auto* sub = v.as_table()) {
      collect(*sub, key, leaves, units, origin);
      continue;
    }
    if (v.is_array_of_tables())
      throw InputError(
          fmt::format("{}: key '{}' is an array of tables, which no scene key takes", where(origin, line), key));
    const std::string leaf(k.str());
    if (leaf.size() > 5 && leaf.ends_with("_unit")) {
      const auto* s = v.as_string();
      if (!s)
        throw InputError(
            fmt::format("{}: key '{}' must be a string naming a unit, e.g. \"kN/m/m\"", where(origin, line), key));
      (*units)[key] = {s->get(), line};
      continue;
    }
    (*leaves)[key] = {&v, line};
  }
}

std::string suggestion_text(const Schema& schema, const std::string& key) {
  const auto s = schema.suggestions(key);
  if (s.empty()) return "";
  std::string out = "; did you mean ";
  for (std::size_t i = 0; i < s.size(); ++i) out += (i ? " or '" : "'") + s[i] + "'";
  return out + "?";
}

std::string units_list(Dimension d) {
  std::string out;
  for (const auto& u : accepted_units(d)) out += (out.empty() ? "" : ", ") + u;
  return out;
}

toml::table parse_toml(const std::string& text, const std::string& origin) {
  try {
    return toml::parse(text, origin);
  } catch (const toml::parse_error& e) {
    throw InputError(fmt::format("{}: not valid TOML: {}", where(origin, static_cast<int>(e.source().begin.line)),
                                 std::string(e.description())));
  }
}

// The text a result records as the scene's input: the file, then the overrides as comments.
std::string recorded_source(const std::string& text, const std::vector<std::string>& overrides) {
  std::string out = text;
  if (!overrides.empty()) {
    out += "\n# command-line overrides (--set):\n";
    for (const auto& o : overrides) out += "#   " + o + "\n";
  }
  return out;
}

// The tree's values and unit declarations; an overridden key's line is -1 (--set).
struct RawScene {
  std::map<std::string, RawLeaf> leaves;
  std::map<std::string, UnitDecl> units;
};
RawScene collect_raw(const toml::table& root, const std::set<std::string>& overridden, const std::string& origin) {
  RawScene raw;
  collect(root, "", &raw.leaves, &raw.units, origin);
  for (auto& [key, leaf] : raw.leaves)
    if (overridden.count(key)) leaf.line = -1;
  for (auto& [key, u] : raw.units)
    if (overridden.count(key)) u.line = -1;
  return raw;
}

// The kind decides which tables the scene may use.
const SceneKindSpec& scene_kind(const Schema& schema, const std::map<std::string, RawLeaf>& leaves,
                                const std::string& origin) {
  std::string kinds_text;
  for (const auto& k : schema.kinds()) kinds_text += (kinds_text.empty() ? "" : ", ") + k.name;
  const auto kind_it = leaves.find("scene.kind");
  if (kind_it == leaves.end())
    throw InputError(fmt::format("{}: missing required key 'scene.kind' (allowed: one of: {})", origin, kinds_text));
  const auto* kind_str = kind_it->second.node->as_string();
  const SceneKindSpec* kind = kind_str ? schema.find_kind(kind_str->get()) : nullptr;
  if (!kind) {
    std::string hint;
    for (const auto& k : schema.kinds())
      if (kind_str && edit_distance(kind_str->get(), k.name) <= 2) hint = "; did you mean \"" + k.name + "\"?";
    throw InputError(
        fmt::format("{}: key 'scene.kind' = {} is not a scene kind this build knows "
                    "(allowed: one of: {}){}",
                    where(origin, kind_it->second.line), kind_str ? "\"" + kind_str->get() + "\"" : "a non-string",
                    kinds_text, hint));
  }
  return *kind;
}

// Unit declarations: "<key>_unit" for one key, "<dimension>_unit" for a table and its subtables.
struct UnitDeclarations {
  std::map<std::string, UnitDecl> key_units;                         // full key -> unit
  std::map<std::string, std::map<Dimension, UnitDecl>> table_units;  // table -> dim -> unit

  // The key's own unit, else the nearest enclosing table's unit of its dimension.
  const UnitDecl* unit_for(const std::string& key, Dimension d) const {
    if (auto it = key_units.find(key); it != key_units.end()) return &it->second;
    for (std::string t = parent_of(key);; t = parent_of(t)) {
      if (auto it = table_units.find(t); it != table_units.end()) {
        if (auto jt = it->second.find(d); jt != it->second.end()) return &jt->second;
      }
      if (t.empty()) break;
    }
    return nullptr;
  }
};

UnitDeclarations unit_declarations(const std::map<std::string, UnitDecl>& units, const Schema& schema,
                                   const std::string& origin) {
  UnitDeclarations out;
  for (const auto& [ukey, decl] : units) {
    const std::string table = parent_of(ukey);
    std::string stem = leaf_of(ukey);
    stem.resize(stem.size() - 5);  // drop "_unit"
    const std::string target = table.empty() ? stem : table + "." + stem;
    if (const KeySpec* spec = schema.find(target)) {
      if (spec->dimension == Dimension::kNone || spec->dimension == Dimension::kAngle) {
        throw InputError(
            fmt::format("{}: key '{}' sets a unit for '{}', which is {}", where(origin, decl.line), ukey, target,
                        spec->dimension == Dimension::kNone ? "dimensionless" : "an angle, always in degrees"));
      }
      out.key_units[target] = decl;
      continue;
    }
    bool is_dimension = false;
    for (Dimension d : {Dimension::kLength, Dimension::kTime, Dimension::kVelocity, Dimension::kAcceleration,
                        Dimension::kDensity, Dimension::kUnitWeight, Dimension::kPressure, Dimension::kStiffness,
                        Dimension::kDamping, Dimension::kMassRate, Dimension::kForce, Dimension::kTorque}) {
      if (stem == dimension_name(d)) {
        out.table_units[table][d] = decl;
        is_dimension = true;
      }
    }
    if (!is_dimension) {
      throw InputError(
          fmt::format("{}: unknown key '{}': a '_unit' key names either a key of its table "
                      "or a dimension (length, pressure, stiffness, damping, density, ...)",
                      where(origin, decl.line), ukey));
    }
  }
  return out;
}

// The schema's entry for a key of the file, or an error naming the key: unknown (with the
// closest keys), or of a table that scenes of this kind do not read.
const KeySpec& known_key(const Schema& schema, const SceneKindSpec& kind, const std::string& key,
                         const std::string& loc) {
  const KeySpec* spec = schema.find(key);
  if (!spec) throw InputError(fmt::format("{}: unknown key '{}'{}", loc, key, suggestion_text(schema, key)));
  if (std::find(kind.tables.begin(), kind.tables.end(), top_table(key)) == kind.tables.end()) {
    throw InputError(
        fmt::format("{}: key '{}' belongs to table [{}], which scenes of kind '{}' do not "
                    "read (they read: {})",
                    loc, key, top_table(key), kind.name, fmt::join(kind.tables, ", ")));
  }
  return *spec;
}

// The unit a value was written in: the factor to SI and its name (SI's when none was declared).
struct WrittenUnit {
  double factor = 1.0;
  std::string name;
};
WrittenUnit written_unit(const std::string& key, const KeySpec& spec, const UnitDeclarations& units,
                         const std::string& origin) {
  WrittenUnit w{1.0, std::string(si_unit(spec.dimension))};
  if (const UnitDecl* u = units.unit_for(key, spec.dimension)) {
    if (!unit_factor(spec.dimension, u->unit, &w.factor)) {
      throw InputError(fmt::format("{}: unit \"{}\" for key '{}' is not a known {} unit (allowed: {})",
                                   where(origin, u->line), u->unit, key, dimension_name(spec.dimension),
                                   units_list(spec.dimension)));
    }
    w.name = u->unit;
  }
  return w;
}

// Checks one written value against the key's range and choices; `loc` names the file and line.
struct ValueCheck {
  const std::string& loc;
  const std::string& key;
  const KeySpec& spec;
  const WrittenUnit& unit;

  void range(double si, double as_written) const {
    if (!spec.in_range(si)) {
      const std::string shown =
          unit.factor == 1.0 ? fmt::format("{}", as_written)
                             : fmt::format("{} {} (= {} {})", as_written, unit.name, si, si_unit(spec.dimension));
      throw InputError(fmt::format("{}: key '{}' = {} is out of range (allowed: {}){}", loc, key, shown,
                                   spec.allowed_text(), spec.help.empty() ? "" : "; " + spec.help));
    }
  }

  void choice(const std::string& v) const {
    if (spec.choices.empty() || std::find(spec.choices.begin(), spec.choices.end(), v) != spec.choices.end()) return;
    std::string hint;
    std::size_t best = 1000;
    for (const auto& c : spec.choices) {
      const std::size_t d = edit_distance(v, c);
      if (d < best && d <= std::max<std::size_t>(2, v.size() / 3)) {
        best = d;
        hint = "; did you mean \"" + c + "\"?";
      }
    }
    throw InputError(
        fmt::format("{}: key '{}' = \"{}\" is not allowed (allowed: {}){}", loc, key, v, spec.allowed_text(), hint));
  }

  InputError wrong_type(const toml::node& n) const {
    std::ostringstream written;
    n.visit([&written](auto&& v) { written << v; });
    return InputError(fmt::format("{}: key '{}' = {} has the wrong type: expected a {} (allowed: {})", loc, key,
                                  written.str(), value_type_name(spec.type), spec.allowed_text()));
  }
};

// One value of the file, converted to SI and checked against its key's type, range and choices.
SceneEntry read_entry(const std::string& key, const RawLeaf& raw, const KeySpec& spec, const UnitDeclarations& units,
                      const std::string& origin) {
  const std::string loc = where(origin, raw.line);
  const WrittenUnit unit = written_unit(key, spec, units, origin);
  const ValueCheck check{loc, key, spec, unit};
  const toml::node& n = *raw.node;
  SceneEntry e;
  e.line = raw.line;
  e.from_file = true;
  switch (spec.type) {
    case ValueType::kNumber: {
      if (!n.is_number()) throw check.wrong_type(n);
      const double w = n.value<double>().value();
      check.range(w * unit.factor, w);
      e.value = w * unit.factor;
      break;
    }
    case ValueType::kInteger: {
      if (!n.is_integer()) throw check.wrong_type(n);
      const std::int64_t w = n.value<std::int64_t>().value();
      check.range(static_cast<double>(w), static_cast<double>(w));
      e.value = w;
      break;
    }
    case ValueType::kBool:
      if (!n.is_boolean()) throw check.wrong_type(n);
      e.value = n.value<bool>().value();
      break;
    case ValueType::kString:
      if (!n.is_string()) throw check.wrong_type(n);
      check.choice(n.value<std::string>().value());
      e.value = n.value<std::string>().value();
      break;
    case ValueType::kNumberList: {
      const auto* a = n.as_array();
      if (!a) throw check.wrong_type(n);
      std::vector<double> out;
      for (const auto& el : *a) {
        if (!el.is_number()) throw check.wrong_type(n);
        const double w = el.value<double>().value();
        check.range(w * unit.factor, w);
        out.push_back(w * unit.factor);
      }
      e.value = std::move(out);
      break;
    }
    case ValueType::kStringList: {
      const auto* a = n.as_array();
      if (!a) throw check.wrong_type(n);
      std::vector<std::string> out;
      for (const auto& el : *a) {
        if (!el.is_string()) throw check.wrong_type(n);
        check.choice(el.value<std::string>().value());
        out.push_back(el.value<std::string>().value());
      }
      e.value = std::move(out);
      break;
    }
  }
  return e;
}

// scene.name names result files and report folders: keep it a plain file name.
void check_scene_name(const std::map<std::string, SceneEntry>& entries, const std::string& origin) {
  const auto it = entries.find("scene.name");
  if (it == entries.end()) return;
  const std::string& name = std::get<std::string>(it->second.value);
  const bool plain = !name.empty() && name != "." && name != ".." && std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
  });
  if (!plain)
    throw InputError(
        fmt::format("{}: key 'scene.name' = \"{}\" is not allowed (allowed: letters, digits, '_', "
                    "'-' and '.'; it names the result file)",
                    where(origin, it->second.line), name));
}

// Defaults, and required keys of the kind's tables.
void add_defaults(const Schema& schema, const SceneKindSpec& kind, std::map<std::string, SceneEntry>& entries,
                  const std::string& origin) {
  const std::set<std::string> tables(kind.tables.begin(), kind.tables.end());
  for (const auto& spec : schema.keys()) {
    if (!tables.count(top_table(spec.key)) || entries.count(spec.key)) continue;
    if (spec.default_value) {
      entries[spec.key] = SceneEntry{*spec.default_value, 0, false};
    } else if (!spec.optional) {
      const std::string unit(si_unit(spec.dimension));
      throw InputError(fmt::format("{}: missing required key '{}' ({}{}; allowed: {})", origin, spec.key, spec.help,
                                   unit.empty() ? "" : ", in " + unit, spec.allowed_text()));
    }
  }
}

}  // namespace

Scene Scene::from_file(const std::filesystem::path& file, const Schema& schema,
                       const std::vector<std::string>& overrides) {
  const auto text = read_text_file(file);
  if (!text) {
    throw InputError(fmt::format("cannot read scene file '{}': {}", file.string(),
                                 std::filesystem::exists(file) ? "permission denied or not a file" : "no such file"));
  }
  return from_text(*text, file.string(), schema, overrides);
}

Scene Scene::from_text(const std::string& text, const std::string& origin, const Schema& schema,
                       const std::vector<std::string>& overrides) {
  toml::table root = parse_toml(text, origin);
  const std::set<std::string> overridden = apply_overrides(root, overrides, origin);
  const RawScene raw = collect_raw(root, overridden, origin);
  const SceneKindSpec& kind = scene_kind(schema, raw.leaves, origin);
  const UnitDeclarations units = unit_declarations(raw.units, schema, origin);

  Scene scene;
  scene.origin_ = origin;
  scene.source_text_ = recorded_source(text, overrides);
  scene.schema_ = &schema;
  scene.kind_ = kind.name;
  for (const auto& [key, leaf] : raw.leaves) {
    const KeySpec& spec = known_key(schema, kind, key, where(origin, leaf.line));
    scene.entries_[key] = read_entry(key, leaf, spec, units, origin);
  }
  check_scene_name(scene.entries_, origin);
  add_defaults(schema, kind, scene.entries_, origin);
  return scene;
}

const SceneEntry& Scene::entry(const std::string& key) const {
  const auto it = entries_.find(key);
  SILO_ASSERT(it != entries_.end(), "scene key '" + key + "' was read but is neither set nor defaulted (schema bug)");
  return it->second;
}

double Scene::number(const std::string& key) const { return std::get<double>(entry(key).value); }
std::int64_t Scene::integer(const std::string& key) const { return std::get<std::int64_t>(entry(key).value); }
bool Scene::boolean(const std::string& key) const { return std::get<bool>(entry(key).value); }
const std::string& Scene::string(const std::string& key) const { return std::get<std::string>(entry(key).value); }
const std::vector<double>& Scene::number_list(const std::string& key) const {
  return std::get<std::vector<double>>(entry(key).value);
}
const std::vector<std::string>& Scene::string_list(const std::string& key) const {
  return std::get<std::vector<std::string>>(entry(key).value);
}
double Scene::angle_rad(const std::string& key) const { return number(key) * std::numbers::pi / 180.0; }

std::filesystem::path Scene::file_path(const std::string& key) const {
  std::filesystem::path p = string(key);
  if (!p.empty() && p.is_relative()) p = std::filesystem::path(origin_).parent_path() / p;
  return p;
}

InputError Scene::error(const std::string& key, const std::string& what_is_allowed) const {
  const auto it = entries_.find(key);
  const int line = it == entries_.end() ? 0 : it->second.line;
  if (it == entries_.end())
    return InputError(fmt::format("{}: key '{}' is not set: {}", origin_, key, what_is_allowed));
  std::string value = format_value(it->second.value);
  const KeySpec* spec = schema_ ? schema_->find(key) : nullptr;
  const std::string unit = spec ? std::string(si_unit(spec->dimension)) : "";
  if (!unit.empty()) value += " " + unit;
  if (!it->second.from_file) value += " (default)";
  return InputError(fmt::format("{}: key '{}' = {}: {}", where(origin_, line), key, value, what_is_allowed));
}

std::string Scene::effective_toml() const {
  // Group by table in order of first declaration, so that each table header appears once.
  std::vector<std::string> order;
  std::map<std::string, std::string> body;
  for (const auto& spec : schema_->keys()) {
    const auto it = entries_.find(spec.key);
    if (it == entries_.end()) continue;
    const std::string table = parent_of(spec.key);
    if (!body.count(table)) order.push_back(table);
    const std::string unit(si_unit(spec.dimension));
    body[table] += leaf_of(spec.key) + " = " + format_value(it->second.value) + "  # " +
                   (unit.empty() ? "" : unit + ", ") +
                   (!it->second.from_file ? std::string("default")
                    : it->second.line < 0 ? std::string("--set")
                                          : "line " + std::to_string(it->second.line)) +
                   "\n";
  }
  std::string out = "# effective configuration of " + origin_ + " (SI units; angles in degrees)\n";
  for (const auto& t : order) out += "\n[" + t + "]\n" + body[t];
  return out;
}

}  // namespace silo
