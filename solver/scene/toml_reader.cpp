#include "scene/toml_reader.hpp"

#include <cmath>
#include <sstream>

#include "scene/key_registry.hpp"

namespace lbde::scene {
namespace {

std::vector<std::string> split_path(const std::string& path) {
  std::vector<std::string> out;
  std::stringstream ss(path);
  for (std::string seg; std::getline(ss, seg, '.');) out.push_back(seg);
  return out;
}

bool is_index(const std::string& s) {
  return !s.empty() && s.find_first_not_of("0123456789") == std::string::npos;
}

const char* type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::table: return "a table";
    case toml::node_type::array: return "an array";
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a float";
    case toml::node_type::boolean: return "a boolean";
    default: return "a date/time";
  }
}

std::optional<double> as_double(const toml::node& n) {
  if (auto v = n.value_exact<double>()) return *v;
  if (auto v = n.value_exact<int64_t>()) return double(*v);
  return std::nullopt;
}

}  // namespace

const toml::node* TomlReader::lookup(const std::string& path) const {
  const toml::node* node = &root_;
  for (const auto& seg : split_path(path)) {
    if (auto* t = node->as_table()) {
      node = t->get(seg);
    } else if (auto* a = node->as_array(); a && is_index(seg)) {
      node = a->get(std::stoul(seg));
    } else {
      return nullptr;
    }
    if (!node) return nullptr;
  }
  return node;
}

void TomlReader::check_registered(const std::string& path) const {
  if (!find_key(path)) throw std::logic_error("scene key read but not in the registry: " + path);
}

void TomlReader::record(const std::string& path, nlohmann::json value) {
  nlohmann::json* j = &resolved_;
  for (const auto& seg : split_path(path)) j = &(*j)[seg];
  *j = std::move(value);
}

void TomlReader::fail(const std::string& path, const std::string& reason) const {
  throw SceneError(file_, path, reason);
}

void TomlReader::require(bool ok, const std::string& path, const std::string& reason) const {
  if (!ok) fail(path, reason);
}

bool TomlReader::has(const std::string& path) const { return lookup(path) != nullptr; }

std::size_t TomlReader::table_count(const std::string& path) const {
  const toml::node* n = lookup(path);
  if (!n) return 0;
  const toml::array* a = n->as_array();
  if (!a || !a->is_array_of_tables()) fail(path, "expected an array of tables ([[" + path + "]])");
  return a->size();
}

std::optional<double> TomlReader::number(const std::string& path) {
  check_registered(path);
  const toml::node* n = lookup(path);
  if (!n) return std::nullopt;
  used_.insert(path);
  auto v = as_double(*n);
  if (!v) fail(path, std::string("expected a number, got ") + type_name(*n));
  if (!std::isfinite(*v)) fail(path, "must be finite (got " + std::to_string(*v) + ")");
  record(path, *v);
  return v;
}

double TomlReader::number(const std::string& path, double fallback) {
  auto v = number(path);
  if (!v) record(path, fallback);
  return v.value_or(fallback);
}

double TomlReader::required_number(const std::string& path) {
  auto v = number(path);
  if (!v) fail(path, "missing (required)");
  return *v;
}

std::optional<long long> TomlReader::integer(const std::string& path) {
  check_registered(path);
  const toml::node* n = lookup(path);
  if (!n) return std::nullopt;
  used_.insert(path);
  auto v = n->value_exact<int64_t>();
  if (!v) fail(path, std::string("expected an integer, got ") + type_name(*n));
  record(path, *v);
  return *v;
}

long long TomlReader::integer(const std::string& path, long long fallback) {
  auto v = integer(path);
  if (!v) record(path, fallback);
  return v.value_or(fallback);
}

std::string TomlReader::string(const std::string& path, const std::string& fallback,
                               const std::vector<std::string>& allowed) {
  check_registered(path);
  const toml::node* n = lookup(path);
  std::string v = fallback;
  if (n) {
    used_.insert(path);
    auto s = n->value_exact<std::string>();
    if (!s) fail(path, std::string("expected a string, got ") + type_name(*n));
    v = *s;
  }
  if (!allowed.empty()) {
    bool ok = false;
    std::string list;
    for (const auto& a : allowed) {
      ok = ok || a == v;
      list += (list.empty() ? "\"" : ", \"") + a + "\"";
    }
    if (!ok) fail(path, "\"" + v + "\" is not one of " + list);
  }
  record(path, v);
  return v;
}

std::string TomlReader::required_string(const std::string& path, const std::vector<std::string>& allowed) {
  if (!lookup(path)) {
    check_registered(path);
    fail(path, "missing (required)");
  }
  return string(path, "", allowed);
}

bool TomlReader::boolean(const std::string& path, bool fallback) {
  check_registered(path);
  const toml::node* n = lookup(path);
  bool v = fallback;
  if (n) {
    used_.insert(path);
    auto b = n->value_exact<bool>();
    if (!b) fail(path, std::string("expected true or false, got ") + type_name(*n));
    v = *b;
  }
  record(path, v);
  return v;
}

std::optional<std::array<double, 2>> TomlReader::vec2(const std::string& path) {
  check_registered(path);
  const toml::node* n = lookup(path);
  if (!n) return std::nullopt;
  used_.insert(path);
  const toml::array* a = n->as_array();
  if (!a || a->size() != 2) fail(path, "expected an array of two numbers [x, y]");
  std::array<double, 2> v{};
  for (int k = 0; k < 2; ++k) {
    auto d = as_double(*a->get(k));
    if (!d) fail(path, "expected an array of two numbers [x, y]");
    if (!std::isfinite(*d)) fail(path, "must be finite");
    v[k] = *d;
  }
  record(path, {v[0], v[1]});
  return v;
}

std::vector<double> TomlReader::numbers(const std::string& path) {
  check_registered(path);
  const toml::node* n = lookup(path);
  std::vector<double> v;
  if (n) {
    used_.insert(path);
    const toml::array* a = n->as_array();
    if (!a) fail(path, "expected an array of numbers");
    for (std::size_t k = 0; k < a->size(); ++k) {
      auto d = as_double(*a->get(k));
      if (!d) fail(path, "expected an array of numbers (element " + std::to_string(k) + " is not a number)");
      if (!std::isfinite(*d)) fail(path, "must be finite (element " + std::to_string(k) + ")");
      v.push_back(*d);
    }
  }
  record(path, v);
  return v;
}

std::array<double, 2> TomlReader::vec2(const std::string& path, std::array<double, 2> fallback) {
  auto v = vec2(path);
  if (!v) record(path, {fallback[0], fallback[1]});
  return v.value_or(fallback);
}

namespace {
// Depth-first walk over every leaf (an array of numbers counts as one leaf); stops at the first
// leaf for which `bad(path)` holds and returns its path, or "" if none.
template <class Pred>
std::string first_leaf(const toml::node& node, const std::string& path, const Pred& bad) {
  if (auto* t = node.as_table()) {
    if (t->empty() && !path.empty() && !is_known_table(path)) return path;  // an empty unknown table
    for (auto&& [k, v] : *t) {
      const std::string key(k.str());
      auto found = first_leaf(v, path.empty() ? key : path + "." + key, bad);
      if (!found.empty()) return found;
    }
    return "";
  }
  if (auto* a = node.as_array(); a && a->is_array_of_tables()) {
    for (std::size_t i = 0; i < a->size(); ++i) {
      auto found = first_leaf(*a->get(i), path + "." + std::to_string(i), bad);
      if (!found.empty()) return found;
    }
    return "";
  }
  return bad(path) ? path : "";
}
}  // namespace

void TomlReader::check_known_keys() const {
  const std::string bad = first_leaf(root_, "", [](const std::string& p) { return find_key(p) == nullptr; });
  if (bad.empty()) return;
  // A table (or inline table) where the registry has a value, e.g. `[fluid.nu]` or `nu = {a = 1}`:
  // the key the user got wrong is the value's, not the unknown one inside the table.
  for (auto dot = bad.find('.'); dot != std::string::npos; dot = bad.find('.', dot + 1)) {
    const std::string prefix = bad.substr(0, dot);
    if (const KeySpec* k = find_key(prefix)) {
      const toml::node* n = lookup(prefix);
      fail(prefix, std::string("expected ") + k->type + " (" + k->unit + "), got " + (n ? type_name(*n) : "a table"));
    }
  }
  fail(bad, "unknown key (see solver/scene/SCENE_KEYS.md for the keys)");
}

void TomlReader::finish() const {
  const std::string bad = first_leaf(root_, "", [&](const std::string& p) { return !used_.count(p); });
  if (bad.empty()) return;
  if (find_key(bad)) fail(bad, "not used by this scene's configuration (see solver/scene/SCENE_KEYS.md)");
  fail(bad, "unknown key (see solver/scene/SCENE_KEYS.md for the keys)");
}

toml::table parse_toml_text(const std::string& text, const std::string& name) {
  try {
    return toml::parse(text, name);
  } catch (const toml::parse_error& e) {
    std::ostringstream o;
    const auto& b = e.source().begin;
    o << name << ":" << b.line << ":" << b.column << ": TOML syntax error: " << e.description();
    throw SceneError(o.str());
  }
}

toml::table parse_toml_file(const std::string& file) {
  try {
    return toml::parse_file(file);
  } catch (const toml::parse_error& e) {
    std::ostringstream o;
    const auto& b = e.source().begin;
    o << file << ":" << b.line << ":" << b.column << ": TOML syntax error: " << e.description();
    throw SceneError(o.str());
  }
}

void apply_override(toml::table& root, const std::string& assignment, const std::string& file) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw SceneError(file + ": --set '" + assignment + "': expected key=value");
  const std::string key = assignment.substr(0, eq), text = assignment.substr(eq + 1);
  toml::table holder;
  try {
    holder = toml::parse("v = " + text);
  } catch (const toml::parse_error&) {
    holder = toml::table{{"v", text}};  // a bare word is a string
  }
  const auto segs = split_path(key);
  toml::node* node = &root;
  for (std::size_t s = 0; s < segs.size(); ++s) {
    const bool last = s + 1 == segs.size();
    if (auto* t = node->as_table()) {
      if (last) {
        t->insert_or_assign(segs[s], *holder.get("v"));
        return;
      }
      if (!t->get(segs[s])) t->insert(segs[s], toml::table{});
      node = t->get(segs[s]);
    } else if (auto* a = node->as_array(); a && is_index(segs[s])) {
      const auto i = std::stoul(segs[s]);
      if (i >= a->size())
        throw SceneError(file, key, "--set: index " + segs[s] + " is past the end (" +
                                        std::to_string(a->size()) + " elements)");
      if (last) {
        a->replace(a->begin() + long(i), *holder.get("v"));
        return;
      }
      node = a->get(i);
    } else {
      throw SceneError(file, key, "--set: '" + segs[s - 1] + "' is not a table");
    }
  }
}

void remove_key(toml::table& root, const std::string& key, const std::string& file) {
  const auto segs = split_path(key);
  toml::table* t = &root;
  for (std::size_t s = 0; s + 1 < segs.size(); ++s) {
    t = t->get_as<toml::table>(segs[s]);
    if (!t) break;
  }
  if (!t || !t->erase(segs.back())) throw SceneError(file, key, "--unset: the scene has no such key");
}

}  // namespace lbde::scene
