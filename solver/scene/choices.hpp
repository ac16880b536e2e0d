#pragma once
// The scene's choices (one of a fixed set of words in the file), decoded once by the loader. Each
// enum has its words in enum order: name() gives the word the scene file, the resolved scene and
// the run summary spell; parse_choice() the value of a word (the loader has checked it is one).
#include <array>
#include <string>
#include <vector>

namespace lbde::scene {

enum class CollisionModel { bgk, trt };
enum class SideType { periodic, wall, moving_wall, pressure, velocity };
enum class Profile { uniform, parabolic };
enum class MassConvention { disk, sphere };
enum class Motion { free, fixed, imposed };
enum class BondGap { paper, stress_free };
enum class BounceBack { simple, bouzidi };

template <class E>
struct ChoiceWords;
template <>
struct ChoiceWords<CollisionModel> {
  static constexpr std::array<const char*, 2> words{"bgk", "trt"};
};
template <>
struct ChoiceWords<SideType> {
  static constexpr std::array<const char*, 5> words{"periodic", "wall", "moving_wall", "pressure", "velocity"};
};
template <>
struct ChoiceWords<Profile> {
  static constexpr std::array<const char*, 2> words{"uniform", "parabolic"};
};
template <>
struct ChoiceWords<MassConvention> {
  static constexpr std::array<const char*, 2> words{"disk", "sphere"};
};
template <>
struct ChoiceWords<Motion> {
  static constexpr std::array<const char*, 3> words{"free", "fixed", "imposed"};
};
template <>
struct ChoiceWords<BondGap> {
  static constexpr std::array<const char*, 2> words{"paper", "stress_free"};
};
template <>
struct ChoiceWords<BounceBack> {
  static constexpr std::array<const char*, 2> words{"simple", "bouzidi"};
};

template <class E>
const char* name(E e) {
  return ChoiceWords<E>::words[static_cast<std::size_t>(e)];
}

// Every word of E, in enum order (the `allowed` list of TomlReader::string).
template <class E>
std::vector<std::string> choice_words() {
  return {ChoiceWords<E>::words.begin(), ChoiceWords<E>::words.end()};
}

// The value whose word is `w`; false if `w` is none of them.
template <class E>
bool parse_choice(const std::string& w, E& out) {
  for (std::size_t k = 0; k < ChoiceWords<E>::words.size(); ++k)
    if (w == ChoiceWords<E>::words[k]) {
      out = static_cast<E>(k);
      return true;
    }
  return false;
}

}  // namespace lbde::scene
