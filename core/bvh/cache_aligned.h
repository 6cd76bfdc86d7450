#pragma once
/// A std::vector whose storage starts on a 64-byte cache line. BVH nodes (32 bytes) then sit
/// two to a line with sibling pairs never straddling a line (bvh.h), and 48-byte records
/// pack four to three lines. Thread safety: as std::vector.
#include <cstddef>
#include <new>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace tripla {

/// 64 bytes: the line size of every x86-64-v3 CPU we target.
inline constexpr std::size_t cache_line_bytes = 64;

/// Arrays of at least this size start on a 2 MiB boundary and are advised to the kernel as
/// transparent huge pages: a large BVH's nodes and packs then take a few TLB entries instead
/// of one per 4 KiB.
inline constexpr std::size_t huge_page_bytes = std::size_t{2} << 20;

template <class T>
struct CacheAlignedAllocator {
    static constexpr std::size_t round_up(std::size_t bytes) noexcept {
        return (bytes + huge_page_bytes - 1) / huge_page_bytes * huge_page_bytes;
    }
    using value_type = T;
    CacheAlignedAllocator() noexcept = default;
    template <class U>
    CacheAlignedAllocator(const CacheAlignedAllocator<U>&) noexcept {}

    T* allocate(std::size_t n) {
        const std::size_t bytes = n * sizeof(T);
        if (bytes < huge_page_bytes)
            return static_cast<T*>(::operator new(bytes, std::align_val_t{cache_line_bytes}));
        void* p = ::operator new(round_up(bytes), std::align_val_t{huge_page_bytes});
#if defined(__linux__) && defined(MADV_HUGEPAGE)
        // Only advice (ignored without transparent huge pages).
        (void)madvise(p, round_up(bytes), MADV_HUGEPAGE);
#endif
        return static_cast<T*>(p);
    }
    void deallocate(T* p, std::size_t n) noexcept {
        const std::size_t bytes = n * sizeof(T);
        if (bytes < huge_page_bytes)
            ::operator delete(p, std::align_val_t{cache_line_bytes});
        else
            ::operator delete(p, std::align_val_t{huge_page_bytes});
    }
    template <class U>
    friend bool operator==(const CacheAlignedAllocator&, const CacheAlignedAllocator<U>&) {
        return true;
    }
};

template <class T>
using CacheAlignedVector = std::vector<T, CacheAlignedAllocator<T>>;

}  // namespace tripla
