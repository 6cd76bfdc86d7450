#include "io/memory_budget.h"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cstdio>

namespace tripla {

std::uint64_t physical_memory_bytes() noexcept {
    const long pages = ::sysconf(_SC_PHYS_PAGES);
    const long page = ::sysconf(_SC_PAGESIZE);
    if (pages <= 0 || page <= 0) return 0;
    return static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(page);
}

std::uint64_t default_memory_limit() noexcept {
    const std::uint64_t physical = physical_memory_bytes();
    if (physical == 0) return std::uint64_t{16} << 30;
    return physical / 4 * 3;
}

std::string format_bytes(std::uint64_t bytes) {
    const char* units[] = {"B", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
    double v = static_cast<double>(bytes);
    int u = 0;
    while (v >= 1024 && u < 6) {
        v /= 1024;
        ++u;
    }
    char text[32];
    if (u == 0) std::snprintf(text, sizeof text, "%llu B", static_cast<unsigned long long>(bytes));
    else std::snprintf(text, sizeof text, v < 10 ? "%.2f %s" : "%.0f %s", v, units[u]);
    return text;
}

bool parse_byte_size(const std::string& text, std::uint64_t& bytes) {
    std::size_t i = 0;
    std::uint64_t value = 0;
    while (i < text.size() && std::isdigit(static_cast<unsigned char>(text[i]))) {
        if (__builtin_mul_overflow(value, 10u, &value) ||
            __builtin_add_overflow(value, static_cast<std::uint64_t>(text[i] - '0'), &value))
            return false;
        ++i;
    }
    if (i == 0) return false;
    // The suffix: none or B (bytes), else K, M, G or T, optionally followed by B or iB.
    const std::string suffix = text.substr(i);
    int shift = 0;
    if (!suffix.empty() && suffix != "B") {
        const std::string prefixes = "KMGT";
        const auto at = prefixes.find(static_cast<char>(std::toupper(static_cast<unsigned char>(suffix[0]))));
        const std::string rest = suffix.substr(1);
        if (at == std::string::npos || !(rest.empty() || rest == "B" || rest == "iB")) return false;
        shift = 10 * static_cast<int>(at + 1);
    }
    if (shift > 0 && value > (~std::uint64_t{0} >> shift)) return false;
    bytes = value << shift;
    return bytes > 0;
}

void MemoryBudget::reserve(std::uint64_t bytes, const std::string& what) {
    std::uint64_t total = 0;
    if (__builtin_add_overflow(used_, bytes, &total) || total > limit_)
        throw MemoryBudgetError(what + " needs an estimated " + format_bytes(bytes) +
                                ", bringing the total to " +
                                (total < used_ ? std::string("more than 16 EiB") : format_bytes(total)) +
                                ", over the memory limit of " + format_bytes(limit_) +
                                " (--max-memory)");
    used_ = total;
    peak_ = std::max(peak_, used_);
}

}  // namespace tripla
