#pragma once
// FNV-1a, 64 bit (Fowler, Noll, Vo): h = (h xor byte) * 1099511628211, offset basis 14695981039346656037.
// Header-only, so that the engines (dem/state_io) use it without linking lbde_io.
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace lbde::io {

// Incremental form: add() the bytes of each piece in order; `h` is the hash of all of them.
struct Fnv1a64 {
  static constexpr std::uint64_t kOffsetBasis = 14695981039346656037ull;
  static constexpr std::uint64_t kPrime = 1099511628211ull;
  std::uint64_t h = kOffsetBasis;
  void add(const void* data, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < n; ++i) {
      h ^= b[i];
      h *= kPrime;
    }
  }
};

// FNV-1a 64 of `data`.
inline std::uint64_t fnv1a64(std::string_view data) {
  Fnv1a64 f;
  f.add(data.data(), data.size());
  return f.h;
}

}  // namespace lbde::io
