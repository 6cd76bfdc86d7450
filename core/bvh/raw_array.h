#pragma once
/// Uninitialised, aligned storage for the builder's large arrays (build_sah.cpp).

#if defined(__linux__)
#include <sys/mman.h>
#endif

#include <algorithm>
#include <cstddef>
#include <new>

namespace tripla::detail::sah {

/// Uninitialised storage for `n` objects of an implicit-lifetime type, 64-byte aligned.
/// std::vector value-initialises: for stanford-dragon the refs, the spare refs and the node
/// slots are 140 MB, and clearing them (with the page faults it triggers for slots never
/// used) was ~5 % of the build. Arrays of 2 MiB or more are 2 MiB aligned and asked to be
/// backed by transparent huge pages (Linux, THP in "madvise" mode as on Debian): the memory
/// is fresh on every build (glibc maps and unmaps such blocks), and faulting it in 4 KiB
/// pages cost ~50 ms of system time per stanford-dragon build (23k faults; /usr/bin/time).
template <class T>
class RawArray {
public:
    explicit RawArray(std::size_t n) {
        const std::size_t bytes = std::max<std::size_t>(n, 1) * sizeof(T);
        if (bytes >= huge_page) {
            align_ = huge_page;
            bytes_ = (bytes + huge_page - 1) / huge_page * huge_page;
        } else {
            align_ = 64;
            bytes_ = bytes;
        }
        data_ = static_cast<T*>(::operator new(bytes_, std::align_val_t{align_}));
#if defined(__linux__) && defined(MADV_HUGEPAGE)
        // Only advice: without THP the pages are simply 4 KiB, so the result is ignored.
        if (align_ == huge_page) (void)madvise(data_, bytes_, MADV_HUGEPAGE);
#endif
    }
    ~RawArray() { ::operator delete(data_, bytes_, std::align_val_t{align_}); }
    RawArray(const RawArray&) = delete;
    RawArray& operator=(const RawArray&) = delete;
    T* get() const noexcept { return data_; }

private:
    static constexpr std::size_t huge_page = std::size_t{2} << 20;
    T* data_ = nullptr;
    std::size_t bytes_ = 0, align_ = 64;
};

}  // namespace tripla::detail::sah
