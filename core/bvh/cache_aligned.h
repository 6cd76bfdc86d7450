#pragma once
/// A std::vector whose storage starts on a 64-byte cache line. BVH nodes (32 bytes) then sit
/// two to a line with sibling pairs never straddling a line (bvh.h), and 48-byte records
/// pack four to three lines. Thread safety: as std::vector.
#include <cstddef>
#include <new>
#include <vector>

namespace tripla {

/// 64 bytes: the line size of every x86-64-v3 CPU we target.
inline constexpr std::size_t cache_line_bytes = 64;

template <class T>
struct CacheAlignedAllocator {
    using value_type = T;
    CacheAlignedAllocator() noexcept = default;
    template <class U>
    CacheAlignedAllocator(const CacheAlignedAllocator<U>&) noexcept {}

    T* allocate(std::size_t n) {
        return static_cast<T*>(
            ::operator new(n * sizeof(T), std::align_val_t{cache_line_bytes}));
    }
    void deallocate(T* p, std::size_t) noexcept {
        ::operator delete(p, std::align_val_t{cache_line_bytes});
    }
    template <class U>
    friend bool operator==(const CacheAlignedAllocator&, const CacheAlignedAllocator<U>&) {
        return true;
    }
};

template <class T>
using CacheAlignedVector = std::vector<T, CacheAlignedAllocator<T>>;

}  // namespace tripla
