#include "render/render_options.h"

#include "geom/records.h"

namespace tripla {

static_assert(ShippedRecords::size <= 256, "IsectKind holds the index in 8 bits");

std::string_view isect_name(IsectKind kind) noexcept {
    return kind.index < ShippedRecords::size ? ShippedRecords::names[kind.index] : "?";
}

std::optional<IsectKind> parse_isect(std::string_view name) noexcept {
    if (const auto i = ShippedRecords::index_of(name)) return IsectKind{static_cast<std::uint8_t>(*i)};
    return std::nullopt;
}

std::vector<IsectKind> isect_kinds() {
    std::vector<IsectKind> kinds;
    for (std::size_t i = 0; i < ShippedRecords::size; ++i) kinds.push_back({static_cast<std::uint8_t>(i)});
    return kinds;
}

std::string isect_help() {
    std::string help;
    ShippedRecords::for_each([&]<class R>() {
        if (!help.empty()) help += "; ";
        help += std::string(R::name()) + ": " + std::string(R::summary());
    });
    return help;
}

}  // namespace tripla
