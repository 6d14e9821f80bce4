#pragma once
/// A scene file parsed at the edge: every key checked against the Schema, units converted to
/// SI once, defaults filled in. Modules turn a Scene into their own plain option structs.
#include <filesystem>
#include <map>
#include <string>

#include "silo/core/error.hpp"
#include "silo/core/schema.hpp"

namespace silo {

struct SceneEntry {
  Value value;   ///< in SI units (angles in degrees, as in files)
  int line = 0;  ///< line in the file, 0 for a default, -1 for a command-line --set
  bool from_file = false;
};

class Scene {
 public:
  /// Parse and validate a TOML scene. Throws InputError naming file, line, key, value, range.
  /// `overrides` are "key=value" settings from the command line (`--set geometry.width=4`),
  /// applied on top of the file and validated like it; a value that is not TOML is a string.
  static Scene from_file(const std::filesystem::path& file, const Schema& schema,
                         const std::vector<std::string>& overrides = {});
  /// Same, from text (embedded defaults, tests); `origin` names it in messages.
  static Scene from_text(const std::string& text, const std::string& origin, const Schema& schema,
                         const std::vector<std::string>& overrides = {});

  const std::string& origin() const { return origin_; }
  const std::string& kind() const { return kind_; }
  const std::string& source_text() const { return source_text_; }

  /// A value, given or the schema's default (a key without a default and not given has none).
  bool has(const std::string& key) const { return entries_.count(key) != 0; }
  /// Set by the scene file or a --set override, not a default.
  bool given(const std::string& key) const {
    const auto it = entries_.find(key);
    return it != entries_.end() && it->second.line != 0;
  }
  double number(const std::string& key) const;
  std::int64_t integer(const std::string& key) const;
  bool boolean(const std::string& key) const;
  const std::string& string(const std::string& key) const;
  const std::vector<double>& number_list(const std::string& key) const;
  const std::vector<std::string>& string_list(const std::string& key) const;
  /// Angle key in radians (files hold degrees).
  double angle_rad(const std::string& key) const;
  /// The file a string key names, a relative path taken from the folder of the scene file, so
  /// that a scene and the files it names move together. Empty if the key is empty.
  std::filesystem::path file_path(const std::string& key) const;

  /// An InputError for a cross-key check ("fill height exceeds the silo height"), naming the
  /// file, the key's line, the value and what is allowed.
  InputError error(const std::string& key, const std::string& what_is_allowed) const;

  /// The effective configuration as TOML: every key of the kind's tables, defaults included,
  /// in SI units, each with a comment giving its unit and where it came from.
  std::string effective_toml() const;

  const std::map<std::string, SceneEntry>& entries() const { return entries_; }

 private:
  const SceneEntry& entry(const std::string& key) const;
  std::string origin_;
  std::string kind_;
  std::string source_text_;
  const Schema* schema_ = nullptr;
  std::map<std::string, SceneEntry> entries_;
};

}  // namespace silo
