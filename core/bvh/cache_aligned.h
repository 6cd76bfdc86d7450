#pragma once
/// Aligned storage for the BVH's arrays: a std::vector whose storage starts on a 64-byte cache
/// line (BVH nodes, 32 bytes, then sit two to a line with sibling pairs never straddling a
/// line, bvh.h, and 48-byte records pack four to three lines), and the raw allocation behind
/// it and the builder's RawArray (raw_array.h). Thread safety: as std::vector.
#include <cstddef>
#include <new>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace tripla {

/// 64 bytes: the line size of every x86-64-v3 CPU we target.
inline constexpr std::size_t cache_line_bytes = 64;

/// Blocks of at least this size start on a 2 MiB boundary, are rounded up to whole 2 MiB and
/// are advised to the kernel as transparent huge pages (Linux, THP in "madvise" mode as on
/// Debian): the memory is fresh for every BVH (glibc maps and unmaps such blocks), and faulting
/// it in as 4 KiB pages costs the builder ~50 ms of system time per stanford-dragon build (23k
/// faults, /usr/bin/time); traversal of a large tree on 4 KiB pages misses the TLB on most
/// node and pack loads (docs/performance.md: stanford-dragon's diffuse rays run at 0.75 of
/// Embree's speed on 4 KiB pages, 0.78-0.82 on huge pages).
inline constexpr std::size_t huge_page_bytes = std::size_t{2} << 20;

namespace detail {
inline std::size_t allocation_bytes(std::size_t bytes) noexcept {
    return bytes < huge_page_bytes ? bytes : (bytes + huge_page_bytes - 1) / huge_page_bytes * huge_page_bytes;
}
inline std::align_val_t allocation_alignment(std::size_t bytes) noexcept {
    return std::align_val_t{bytes < huge_page_bytes ? cache_line_bytes : huge_page_bytes};
}
}  // namespace detail

/// `bytes` of uninitialised storage, cache-line aligned, huge-page backed from 2 MiB up.
inline void* allocate_aligned(std::size_t bytes) {
    void* p = ::operator new(detail::allocation_bytes(bytes), detail::allocation_alignment(bytes));
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    // Only advice: without THP the pages are simply 4 KiB, so the result is ignored.
    if (bytes >= huge_page_bytes) (void)madvise(p, detail::allocation_bytes(bytes), MADV_HUGEPAGE);
#endif
    return p;
}
/// Frees what allocate_aligned(bytes) returned (the same `bytes`).
inline void deallocate_aligned(void* p, std::size_t bytes) noexcept {
    ::operator delete(p, detail::allocation_alignment(bytes));
}

template <class T>
struct CacheAlignedAllocator {
    using value_type = T;
    CacheAlignedAllocator() noexcept = default;
    template <class U>
    CacheAlignedAllocator(const CacheAlignedAllocator<U>&) noexcept {}

    T* allocate(std::size_t n) { return static_cast<T*>(allocate_aligned(n * sizeof(T))); }
    void deallocate(T* p, std::size_t n) noexcept { deallocate_aligned(p, n * sizeof(T)); }
    template <class U>
    friend bool operator==(const CacheAlignedAllocator&, const CacheAlignedAllocator<U>&) {
        return true;
    }
};

template <class T>
using CacheAlignedVector = std::vector<T, CacheAlignedAllocator<T>>;

}  // namespace tripla
