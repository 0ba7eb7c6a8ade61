// Scene files: strict TOML parameters shared by every stage.
//
// Precedence, lowest first: the defaults of the key table (scene_keys.cpp),
// the parameters stored in the input file, the --config file, the --set
// overrides. Every key must be in the table; its type and range are checked
// where it is set, and the error names the key and the file.
#pragma once
#include <cstdint>
#include <map>
#include <string>
#include <variant>
#include <vector>

namespace dustsph {

enum class KeyType { Real, Integer, Boolean, String, RealList };

struct KeySpec {
  const char* name;
  KeyType type;
  const char* default_value;  // TOML literal; "" when default_ref is used
  const char* default_ref;    // key whose value is the default ("" if none)
  double min, max;            // numeric range (for RealList: each element)
  bool min_open, max_open;    // true: the bound itself is excluded
  const char* choices;        // for String: '|'-separated; "" = any
  const char* unit;
  const char* doc;
};

using Value = std::variant<double, std::int64_t, bool, std::string, std::vector<double>>;

// Where a value came from, lowest precedence first.
enum class Source { Default, Stored, Config, Set };

// The known key (or, for a section, the known section) nearest to `name`,
// or "" when none is close: the "did you mean" of an unknown key.
std::string nearest_key(const std::string& name);

class Scene {
 public:
  Scene();  // every key at its default

  static const std::vector<KeySpec>& keys();
  static const KeySpec& spec(const std::string& name);  // throws on unknown

  // Merge a TOML document; `origin` names it in errors (a path, "input file").
  void merge_file(const std::string& path);
  void merge_text(const std::string& text, const std::string& origin, Source source = Source::Config);
  // One `key=value` override from the command line.
  void set(const std::string& assignment);

  double real(const std::string& key) const;
  std::int64_t integer(const std::string& key) const;
  bool boolean(const std::string& key) const;
  const std::string& string(const std::string& key) const;
  const std::vector<double>& reals(const std::string& key) const;
  bool is_default(const std::string& key) const;
  const std::string& origin(const std::string& key) const;
  // Where the value was set: "file:line", "--set", "INPUT:/parameters".
  const std::string& location(const std::string& key) const;
  Source source(const std::string& key) const;
  // For an error that involves several keys: the location of the one set
  // last in precedence (a --set before the scene file before the stored
  // parameters), where a change is likeliest to have been made.
  std::string location_of(const std::vector<std::string>& keys) const;

  // Effective parameters, every key, as TOML text (round-trips via merge_text).
  std::string to_toml() const;
  // The value of one key as a TOML literal.
  std::string literal(const std::string& key) const;

 private:
  struct Entry {
    Value value;
    std::string origin;    // "default", a file name or "--set"
    std::string location;  // origin with the line: "file:line"
    Source source = Source::Default;
  };
  const Value& get(const std::string& key, KeyType type) const;
  void assign(const KeySpec& spec, Value v, const std::string& origin, const std::string& location, Source source);
  std::map<std::string, Entry> values_;
};

}  // namespace dustsph
