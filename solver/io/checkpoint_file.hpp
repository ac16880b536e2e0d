#pragma once
// The checkpoint container: a header (magic, format version, byte-order mark, payload length), the
// payload, and an FNV-1a 64 checksum of the payload. Written atomically (temporary file, rename),
// so a reader finds the previous complete checkpoint or the new one, never a mix.
#include <cstdint>
#include <string>

#include "io/fnv1a.hpp"  // fnv1a64, the checksum

namespace lbde::io {

inline constexpr std::uint32_t kCheckpointVersion = 5;  // 3: two-step steady check; 4: coupler timers per phase;
                                                        // 5: the steady-state monitor (run.steady_quantity)


void write_checkpoint_file(const std::string& path, const std::string& payload);
// The payload of a checkpoint file; throws std::runtime_error with the reason (missing, not a
// checkpoint, other version or byte order, truncated, checksum mismatch).
std::string read_checkpoint_file(const std::string& path);

}  // namespace lbde::io
