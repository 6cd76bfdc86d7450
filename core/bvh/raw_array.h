#pragma once
/// Uninitialised, aligned storage for the builder's large arrays (build_sah.cpp).

#include <algorithm>
#include <cstddef>

#include "bvh/cache_aligned.h"

namespace tripla::detail::sah {

/// Uninitialised storage for `n` objects of an implicit-lifetime type, from allocate_aligned
/// (64-byte aligned; huge pages from 2 MiB up, cache_aligned.h). std::vector
/// value-initialises: for stanford-dragon the refs, the spare refs and the node slots are
/// 140 MB, and clearing them (with the page faults it triggers for slots never used) costs
/// ~5 % of the build.
template <class T>
class RawArray {
public:
    explicit RawArray(std::size_t n)
        : bytes_(std::max<std::size_t>(n, 1) * sizeof(T)), data_(static_cast<T*>(allocate_aligned(bytes_))) {}
    ~RawArray() { deallocate_aligned(data_, bytes_); }
    RawArray(const RawArray&) = delete;
    RawArray& operator=(const RawArray&) = delete;
    T* get() const noexcept { return data_; }

private:
    std::size_t bytes_;
    T* data_;
};

}  // namespace tripla::detail::sah
