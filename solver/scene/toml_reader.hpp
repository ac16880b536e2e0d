#pragma once
// Typed, checked access to a parsed TOML scene. Every getter validates the key against the registry,
// checks type and range, records the effective value (defaults included) for summary.json, and
// marks the key as used; `finish()` then rejects any key the scene gave that nothing used.
#include <array>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <toml++/toml.h>

#include "scene/choices.hpp"
#include "scene/scene_error.hpp"

namespace lbde::scene {

class TomlReader {
 public:
  TomlReader(const toml::table& root, std::string file) : root_(root), file_(std::move(file)) {}

  bool has(const std::string& path) const;
  // Number of tables in the array of tables at `path` (0 if absent); a non-array is an error.
  std::size_t table_count(const std::string& path) const;
  std::optional<double> number(const std::string& path);
  double number(const std::string& path, double fallback);
  double required_number(const std::string& path);
  std::optional<long long> integer(const std::string& path);
  long long integer(const std::string& path, long long fallback);
  std::string string(const std::string& path, const std::string& fallback,
                     const std::vector<std::string>& allowed);
  std::string required_string(const std::string& path, const std::vector<std::string>& allowed);
  // A choice (scene/choices.hpp): string() over the words of E, decoded once here.
  template <class E>
  E choice(const std::string& path, E fallback) {
    E e = fallback;
    parse_choice(string(path, name(fallback), choice_words<E>()), e);
    return e;
  }
  template <class E>
  E required_choice(const std::string& path) {
    E e{};
    parse_choice(required_string(path, choice_words<E>()), e);
    return e;
  }
  bool boolean(const std::string& path, bool fallback);
  std::optional<std::array<double, 2>> vec2(const std::string& path);
  std::array<double, 2> vec2(const std::string& path, std::array<double, 2> fallback);
  // An array of finite numbers (empty if absent).
  std::vector<double> numbers(const std::string& path);

  // Range checks on values already read, with the key named in the error.
  void require(bool ok, const std::string& path, const std::string& reason) const;
  [[noreturn]] void fail(const std::string& path, const std::string& reason) const;

  // Throws for the first key present in the file that the registry does not know.
  void check_known_keys() const;
  // Throws for the first key present in the file that no getter used.
  void finish() const;
  const nlohmann::json& resolved() const { return resolved_; }
  const std::string& file() const { return file_; }

 private:
  const toml::node* lookup(const std::string& path) const;
  void record(const std::string& path, nlohmann::json value);
  void check_registered(const std::string& path) const;

  const toml::table& root_;
  std::string file_;
  std::set<std::string> used_;
  nlohmann::json resolved_ = nlohmann::json::object();
};

// Parses a TOML file, turning syntax errors into one-line SceneErrors with line and column.
toml::table parse_toml_file(const std::string& file);
// The same for text in memory; `name` stands for the file in the messages.
toml::table parse_toml_text(const std::string& text, const std::string& name);
// Applies `key=value` (value a TOML literal, or a bare word taken as a string) to the table.
void apply_override(toml::table& root, const std::string& assignment, const std::string& file);
// Removes a key (dotted path) from the table; a key that is not there is an error.
void remove_key(toml::table& root, const std::string& key, const std::string& file);

}  // namespace lbde::scene
