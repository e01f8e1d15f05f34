#pragma once
// Small file helpers shared by the writers of run directories and tables (take-off history and
// checkpoints, snapshot index, sweep tables, JSON summaries). Host code only.
#include <cstddef>
#include <cstdint>
#include <string>

namespace liftoff {

/// 64-bit FNV-1a of n bytes: cheap, and any flipped byte changes it (checksums, case digests).
std::uint64_t fnv1a(const void* data, std::size_t n);

/// Writes text (any bytes) to path through path + ".tmp" and a rename, so that a reader, or a
/// run killed half-way, never sees half a file. Throws liftoff::Error naming the path.
void write_file_atomic(const std::string& path, const std::string& text);

}  // namespace liftoff
