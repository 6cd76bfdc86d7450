#pragma once
/// The memory budget of a run (`--max-memory`): a running estimate of the bytes a load,
/// render or merge will hold, checked *before* each large allocation, so that a small
/// hostile file (a 30M-count accessor, one 8K texture used four times, a mesh instanced
/// thousands of times, an EXR header claiming 30000²) is refused with the estimate instead
/// of exhausting the machine. The estimate counts what grows with the input (triangles
/// after instancing, accessor values, decoded texels, pixels); fixed overheads are not
/// counted. Not thread safe: one budget per load.
#include <cstdint>
#include <string>

#include "io/scene_error.h"

namespace tripla {

/// Thrown when an estimate exceeds the budget. A SceneError, so the loader's callers see
/// it like any other load failure; texture decoding does not turn it into a warning.
struct MemoryBudgetError : SceneError {
    using SceneError::SceneError;
};

/// Total physical memory (sysconf), 0 where unknown.
std::uint64_t physical_memory_bytes() noexcept;

/// The default `--max-memory`: 3/4 of physical memory, leaving a quarter to the system and
/// other processes (on the 24 GiB build machine, 18 GiB); 16 GiB when the size is unknown.
std::uint64_t default_memory_limit() noexcept;

/// "1.50 GiB", "640 MiB", "12 KiB", "100 B".
std::string format_bytes(std::uint64_t bytes);

/// Parses a `--max-memory` value: a number with an optional K, M, G or T suffix (powers of
/// 1024; "B" or "iB" may follow). Returns false on anything else, zero or overflow.
bool parse_byte_size(const std::string& text, std::uint64_t& bytes);

class MemoryBudget {
  public:
    explicit MemoryBudget(std::uint64_t limit_bytes) noexcept : limit_(limit_bytes) {}

    /// Adds `bytes` to the estimate; throws MemoryBudgetError naming `what`, the estimate
    /// and the limit when the sum exceeds the limit (or overflows).
    void reserve(std::uint64_t bytes, const std::string& what);
    /// Takes back bytes reserved for a temporary that has been freed.
    void release(std::uint64_t bytes) noexcept { used_ = bytes > used_ ? 0 : used_ - bytes; }

    std::uint64_t used() const noexcept { return used_; }
    /// The largest estimate so far (what the limit had to allow).
    std::uint64_t peak() const noexcept { return peak_; }
    std::uint64_t limit() const noexcept { return limit_; }

  private:
    std::uint64_t limit_;
    std::uint64_t used_ = 0;
    std::uint64_t peak_ = 0;
};

}  // namespace tripla
