#include "scene.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <toml++/toml.h>

#include "error.hpp"

namespace dustsph {
namespace {

std::string format_real(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  if (std::isnan(v)) return "nan";
  // The shortest form that reads back as the same double (15 to 17 digits).
  std::string t;
  for (int digits = 15; digits <= 17; ++digits) {
    std::ostringstream s;
    s.precision(digits);
    s << v;
    t = s.str();
    if (std::strtod(t.c_str(), nullptr) == v) break;
  }
  if (t.find_first_of(".eEn") == std::string::npos) t += ".0";
  return t;
}

const char* type_name(KeyType t) {
  switch (t) {
    case KeyType::Real: return "a number";
    case KeyType::Integer: return "an integer";
    case KeyType::Boolean: return "a boolean";
    case KeyType::String: return "a string";
    case KeyType::RealList: return "an array of numbers";
  }
  return "?";
}

std::string where(const std::string& origin, const toml::source_region& src) {
  if (src.begin.line == 0) return origin;
  return origin + ":" + std::to_string(src.begin.line);
}

void check_range(const KeySpec& k, double v, const std::string& at) {
  bool ok = std::isfinite(v) || (std::isinf(v) && std::isinf(k.max) && v > 0);
  if (ok) ok = k.min_open ? v > k.min : v >= k.min;
  if (ok) ok = k.max_open ? v < k.max : v <= k.max;
  if (!ok) {
    std::ostringstream s;
    s << "key '" << k.name << "' must be in " << (k.min_open ? "(" : "[") << format_real(k.min)
      << ", " << format_real(k.max) << (k.max_open ? ")" : "]") << ", got " << format_real(v);
    throw Error(s.str(), at);
  }
}

// Converts one TOML node to the key's type, checking type and range.
Value convert(const KeySpec& k, const toml::node& node, const std::string& at) {
  auto wrong_type = [&]() -> Error {
    return Error(std::string("key '") + k.name + "' must be " + type_name(k.type), at);
  };
  switch (k.type) {
    case KeyType::Real: {
      double v;
      if (auto f = node.as_floating_point()) v = f->get();
      else if (auto i = node.as_integer()) v = double(i->get());
      else throw wrong_type();
      check_range(k, v, at);
      return v;
    }
    case KeyType::Integer: {
      auto i = node.as_integer();
      if (!i) throw wrong_type();
      check_range(k, double(i->get()), at);
      return std::int64_t(i->get());
    }
    case KeyType::Boolean: {
      auto b = node.as_boolean();
      if (!b) throw wrong_type();
      return b->get();
    }
    case KeyType::String: {
      auto s = node.as_string();
      if (!s) throw wrong_type();
      std::string v = s->get();
      std::string choices = k.choices;
      if (!choices.empty()) {
        std::set<std::string> allowed;
        std::stringstream ss(choices);
        for (std::string c; std::getline(ss, c, '|');) allowed.insert(c);
        if (!allowed.count(v))
          throw Error(std::string("key '") + k.name + "' must be one of " + choices + ", got '" + v + "'", at);
      }
      return v;
    }
    case KeyType::RealList: {
      auto a = node.as_array();
      if (!a) throw wrong_type();
      std::vector<double> v;
      for (const auto& e : *a) {
        if (auto f = e.as_floating_point()) v.push_back(f->get());
        else if (auto i = e.as_integer()) v.push_back(double(i->get()));
        else throw wrong_type();
        check_range(k, v.back(), at);
      }
      return v;
    }
  }
  throw wrong_type();
}

std::string unknown_key(const std::string& name) {
  std::string near = nearest_key(name);
  return "unknown key '" + name + "'" + (near.empty() ? "" : "; did you mean '" + near + "'?");
}

// Flattens tables into dotted keys; every leaf must be a known key.
void flatten(const toml::table& t, const std::string& prefix, const std::string& origin,
             std::vector<std::pair<std::string, const toml::node*>>& out) {
  for (const auto& [name, node] : t) {
    std::string full = prefix.empty() ? std::string(name.str()) : prefix + "." + std::string(name.str());
    if (auto sub = node.as_table()) {
      bool is_section = false;
      for (const auto& k : Scene::keys())
        if (std::string(k.name).rfind(full + ".", 0) == 0) is_section = true;
      if (!is_section) throw Error(unknown_key(full), where(origin, node.source()));
      flatten(*sub, full, origin, out);
    } else {
      out.emplace_back(full, &node);
    }
  }
}

toml::table parse_toml(const std::string& text, const std::string& origin) {
  try {
    return toml::parse(text, origin);
  } catch (const toml::parse_error& e) {
    throw Error(std::string(e.description()), where(origin, e.source()));
  }
}

// Levenshtein distance.
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

}  // namespace

std::string nearest_key(const std::string& name) {
  // Candidates: every key, and every section (for "[latice]").
  std::vector<std::string> candidates;
  for (const auto& k : Scene::keys()) {
    std::string key = k.name;
    candidates.push_back(key);
    std::string section = key.substr(0, key.rfind('.'));
    if (std::find(candidates.begin(), candidates.end(), section) == candidates.end()) candidates.push_back(section);
  }
  const std::string leaf = name.substr(name.rfind('.') + 1);
  std::string best;
  std::size_t best_d = std::string::npos;
  for (const auto& c : candidates) {
    std::size_t d = edit_distance(name, c);
    if (d < best_d) best_d = d, best = c;
  }
  // Close enough to be a slip: a few letters, or the same name in another section.
  if (best_d <= std::max<std::size_t>(2, name.size() / 4)) return best;
  for (const auto& k : Scene::keys()) {
    std::string key = k.name;
    if (name.find('.') != std::string::npos && key.substr(key.rfind('.') + 1) == leaf) return key;
  }
  return "";
}

Scene::Scene() {
  for (const auto& k : keys()) {
    if (std::string(k.default_ref).empty()) {
      toml::table t = parse_toml(std::string("v = ") + k.default_value, "default");
      values_[k.name] = {convert(k, *t.get("v"), "default"), "default", "default", Source::Default};
    }
  }
}

const KeySpec& Scene::spec(const std::string& name) {
  for (const auto& k : keys())
    if (name == k.name) return k;
  throw Error(unknown_key(name));
}

void Scene::assign(const KeySpec& spec, Value v, const std::string& origin, const std::string& location,
                   Source source) {
  values_[spec.name] = {std::move(v), origin, location, source};
}

void Scene::merge_file(const std::string& path) {
  std::error_code ec;
  // A directory opens as an empty stream: it would read as an empty scene.
  if (std::filesystem::is_directory(path, ec)) throw Error("is a directory, not a scene file", path);
  if (std::filesystem::status(path, ec).type() == std::filesystem::file_type::not_found)
    throw Error("no such scene file", path);
  std::ifstream in(path);
  if (!in) {
    const int err = errno;
    throw Error(std::string("cannot read scene file: ") + (err ? std::strerror(err) : "unknown reason"), path);
  }
  std::stringstream ss;
  ss << in.rdbuf();
  merge_text(ss.str(), path);
}

void Scene::merge_text(const std::string& text, const std::string& origin, Source source) {
  toml::table t = parse_toml(text, origin);
  std::vector<std::pair<std::string, const toml::node*>> leaves;
  flatten(t, "", origin, leaves);
  for (const auto& [name, node] : leaves) {
    std::string at = where(origin, node->source());
    const KeySpec* k = nullptr;
    for (const auto& s : keys())
      if (name == s.name) k = &s;
    if (!k) throw Error(unknown_key(name), at);
    assign(*k, convert(*k, *node, at), origin, at, source);
  }
}

void Scene::set(const std::string& assignment) {
  auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw UsageError("--set takes key=value, got '" + assignment + "'", "--set");
  std::string name = assignment.substr(0, eq), value = assignment.substr(eq + 1);
  const KeySpec* k = nullptr;
  for (const auto& s : keys())
    if (name == s.name) k = &s;
  if (!k) throw Error(unknown_key(name), "--set");
  // Strings may be given bare: --set material.model=elastic.
  if (k->type == KeyType::String && (value.empty() || value[0] != '"')) {
    std::ostringstream quoted;
    quoted << toml::value<std::string>(value);
    value = quoted.str();
  }
  toml::table t;
  try {
    t = toml::parse(std::string_view("v = " + value), std::string_view("--set"));
  } catch (const toml::parse_error&) {
    throw Error("key '" + name + "' must be " + type_name(k->type) + ", got '" + value + "'", "--set");
  }
  assign(*k, convert(*k, *t.get("v"), "--set"), "--set", "--set", Source::Set);
}

const Value& Scene::get(const std::string& key, KeyType type) const {
  const KeySpec& k = spec(key);
  if (k.type != type) throw Error(std::string("internal: key '") + key + "' read as the wrong type");
  auto it = values_.find(key);
  if (it == values_.end()) {
    if (std::string(k.default_ref).empty()) throw Error("internal: key '" + key + "' has no value");
    return get(k.default_ref, type);
  }
  return it->second.value;
}

double Scene::real(const std::string& key) const { return std::get<double>(get(key, KeyType::Real)); }
std::int64_t Scene::integer(const std::string& key) const {
  return std::get<std::int64_t>(get(key, KeyType::Integer));
}
bool Scene::boolean(const std::string& key) const { return std::get<bool>(get(key, KeyType::Boolean)); }
const std::string& Scene::string(const std::string& key) const {
  return std::get<std::string>(get(key, KeyType::String));
}
const std::vector<double>& Scene::reals(const std::string& key) const {
  return std::get<std::vector<double>>(get(key, KeyType::RealList));
}

bool Scene::is_default(const std::string& key) const {
  auto it = values_.find(key);
  return it == values_.end() || it->second.origin == "default";
}

const std::string& Scene::origin(const std::string& key) const {
  static const std::string def = "default";
  auto it = values_.find(key);
  return it == values_.end() ? def : it->second.origin;
}

const std::string& Scene::location(const std::string& key) const {
  static const std::string def = "default";
  auto it = values_.find(key);
  return it == values_.end() ? def : it->second.location;
}

Source Scene::source(const std::string& key) const {
  auto it = values_.find(key);
  return it == values_.end() ? Source::Default : it->second.source;
}

std::string Scene::location_of(const std::vector<std::string>& keys) const {
  std::string at = "default";
  Source best = Source::Default;
  for (const auto& k : keys)
    if (source(k) > best) best = source(k), at = location(k);
  return at;
}

std::string Scene::literal(const std::string& key) const {
  const KeySpec& k = spec(key);
  switch (k.type) {
    case KeyType::Real: return format_real(real(key));
    case KeyType::Integer: return std::to_string(integer(key));
    case KeyType::Boolean: return boolean(key) ? "true" : "false";
    case KeyType::String: {
      std::ostringstream s;
      s << toml::value<std::string>(string(key));
      return s.str();
    }
    case KeyType::RealList: {
      std::string s = "[";
      for (size_t i = 0; i < reals(key).size(); ++i) s += (i ? ", " : "") + format_real(reals(key)[i]);
      return s + "]";
    }
  }
  return "";
}

std::string Scene::to_toml() const {
  // Group by section, sections in the order they first appear in the key
  // table: a section's keys need not be adjacent there, and TOML allows a
  // table header only once.
  auto section_of = [](const std::string& name) { return name.substr(0, name.rfind('.')); };
  std::vector<std::string> sections;
  for (const auto& k : keys())
    if (std::find(sections.begin(), sections.end(), section_of(k.name)) == sections.end())
      sections.push_back(section_of(k.name));
  std::string out;
  for (const auto& section : sections) {
    out += (out.empty() ? "" : "\n") + std::string("[") + section + "]\n";
    for (const auto& k : keys()) {
      std::string name = k.name;
      if (section_of(name) != section) continue;
      std::string leaf = name.substr(name.rfind('.') + 1);
      // A key that defaults to another key stays linked to it when re-read.
      bool linked = !std::string(k.default_ref).empty() && !values_.count(name);
      if (linked)
        out += "# " + leaf + " = " + literal(name) + "  (follows " + k.default_ref + ")\n";
      else
        out += leaf + " = " + literal(name) + "\n";
    }
  }
  return out;
}

}  // namespace dustsph
