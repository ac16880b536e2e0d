#include "io/checkpoint_file.hpp"

#include <cstring>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include "io/atomic_file.hpp"

namespace lbde::io {
namespace {
constexpr char kMagic[8] = {'L', 'B', 'D', 'E', 'C', 'K', 'P', 'T'};
constexpr std::uint32_t kByteOrder = 0x01020304u;
constexpr std::size_t kHeader = sizeof kMagic + 2 * sizeof(std::uint32_t) + 2 * sizeof(std::uint64_t);
}  // namespace

void write_checkpoint_file(const std::string& path, const std::string& payload) {
  AtomicFile f(path);
  auto& o = f.stream();
  const std::uint32_t version = kCheckpointVersion, bom = kByteOrder;
  const std::uint64_t size = payload.size(), hash = fnv1a64(payload);
  o.write(kMagic, sizeof kMagic);
  o.write(reinterpret_cast<const char*>(&version), sizeof version);
  o.write(reinterpret_cast<const char*>(&bom), sizeof bom);
  o.write(reinterpret_cast<const char*>(&size), sizeof size);
  o.write(reinterpret_cast<const char*>(&hash), sizeof hash);
  o.write(payload.data(), std::streamsize(payload.size()));
  f.commit();
}

std::string read_checkpoint_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("no checkpoint to resume from (cannot read the file)");
  const std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (all.size() < kHeader || std::memcmp(all.data(), kMagic, sizeof kMagic) != 0)
    throw std::runtime_error("not an lbde checkpoint (bad header)");
  std::uint32_t version, bom;
  std::uint64_t size, hash;
  const char* p = all.data() + sizeof kMagic;
  std::memcpy(&version, p, sizeof version), p += sizeof version;
  std::memcpy(&bom, p, sizeof bom), p += sizeof bom;
  std::memcpy(&size, p, sizeof size), p += sizeof size;
  std::memcpy(&hash, p, sizeof hash);
  if (bom != kByteOrder) throw std::runtime_error("checkpoint written with another byte order");
  if (version != kCheckpointVersion)
    throw std::runtime_error("checkpoint format version " + std::to_string(version) + ", this build reads version " +
                             std::to_string(kCheckpointVersion));
  if (all.size() - kHeader != size) throw std::runtime_error("truncated checkpoint (length does not match its header)");
  std::string payload = all.substr(kHeader);
  if (fnv1a64(payload) != hash) throw std::runtime_error("corrupt checkpoint (checksum mismatch)");
  return payload;
}

}  // namespace lbde::io
