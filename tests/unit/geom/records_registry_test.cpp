// The registry of triangle records (core/geom/records.h) and what is derived from it: the
// `--isect` names, their parsing and help (render/render_options.h), and the index the
// render dispatches on.
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "geom/records.h"
#include "render/render_options.h"

namespace tripla {
namespace {

TEST(RecordRegistry, NamesAreUniqueAndNonEmpty) {
    std::set<std::string_view> seen;
    for (const std::string_view name : AllRecords::names) {
        EXPECT_FALSE(name.empty());
        EXPECT_TRUE(seen.insert(name).second) << "duplicate record name " << name;
    }
    EXPECT_EQ(seen.size(), AllRecords::size);
}

TEST(RecordRegistry, EveryShippedRecordParsesBackToItsIndex) {
    ASSERT_EQ(isect_kinds().size(), ShippedRecords::size);
    for (const IsectKind k : isect_kinds()) {
        EXPECT_EQ(isect_name(k), ShippedRecords::names[k.index]);
        const auto parsed = parse_isect(isect_name(k));
        ASSERT_TRUE(parsed.has_value()) << isect_name(k);
        EXPECT_EQ(*parsed, k);
    }
    EXPECT_FALSE(parse_isect("").has_value());
    EXPECT_FALSE(parse_isect("no-such-record").has_value());
    // Yardsticks are measured against, never rendered with.
    YardstickRecords::for_each([]<class R>() { EXPECT_FALSE(parse_isect(R::name()).has_value()) << R::name(); });
}

TEST(RecordRegistry, DefaultIsTheFirstShippedRecord) {
    EXPECT_EQ(RenderOptions{}.isect, IsectKind{});
    EXPECT_EQ(isect_name(RenderOptions{}.isect), ShippedRecords::names[0]);
}

TEST(RecordRegistry, HelpNamesAndSummarisesEveryShippedRecord) {
    const std::string help = isect_help();
    ShippedRecords::for_each([&]<class R>() {
        EXPECT_NE(help.find(std::string(R::name()) + ": " + std::string(R::summary())), std::string::npos)
            << R::name();
    });
}

TEST(RecordRegistry, VisitCallsTheRecordAtTheIndex) {
    for (std::size_t i = 0; i < AllRecords::size; ++i)
        EXPECT_EQ(AllRecords::visit(i, []<class R>() { return R::name(); }), AllRecords::names[i]);
    EXPECT_THROW(AllRecords::visit(AllRecords::size, []<class R>() { return 0; }), std::out_of_range);
}

TEST(RecordRegistry, ScalarFormsAreStandAloneRecordsOfTheSameName) {
    AllRecords::for_each([]<class R>() {
        using S = ScalarForm<R>;
        static_assert(TriangleRecord<S>);
        EXPECT_EQ(S::name(), R::name());
        EXPECT_EQ(S::widens_edges, R::widens_edges);
        EXPECT_EQ(S::frame, RecordFrame::global) << R::name();
    });
}

}  // namespace
}  // namespace tripla
