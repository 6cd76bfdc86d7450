#pragma once
/// The registry of triangle records: the one list everything that enumerates records derives
/// from (`--isect` and its help, the render's dispatch, the bench's `--isect`, the study's
/// methods and packs, every typed test). Adding a record is: write the record with its
/// traits (geom/record_concept.h) and, if the BVH is to store it, its pack; then add it to
/// one list below. A record's name is spelled only in its own file.
///
/// - ShippedRecords: what `--isect` offers, in the order of its help. The first is the
///   default (RenderOptions::isect).
/// - YardstickRecords: the records the shipped ones are measured against (study, bench,
///   typed tests), never rendered with.
/// ExactTri (tri_exact.h) is the ground truth those are checked against, not a method.
///
/// Thread safety: types only.
#include <array>
#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <utility>

#include "geom/record_concept.h"
#include "geom/tri_exact.h"
#include "geom/tri_moller.h"
#include "geom/tri_planes.h"
#include "geom/tri_planes_local.h"
#include "geom/tri_planes_robust.h"
#include "geom/tri_planes_robust_simd.h"
#include "geom/tri_planes_simd.h"
#include "geom/tri_projection.h"
#include "geom/tri_projection_simd.h"
#include "geom/tri_watertight.h"

namespace tripla {

/// A list of record types, with the operations the enumerating code needs.
template <class... Rs>
struct RecordList {
    static constexpr std::size_t size = sizeof...(Rs);
    static constexpr std::array<std::string_view, size> names{Rs::name()...};

    /// f.template operator()<R>() for every R, in list order.
    template <class F>
    static void for_each(F&& f) {
        (f.template operator()<Rs>(), ...);
    }
    /// f.template operator()<Rs...>() once with the whole list.
    template <class F>
    static constexpr decltype(auto) apply(F&& f) {
        return f.template operator()<Rs...>();
    }
    /// f.template operator()<R>() for the `index`-th R: the once-per-render choice of a
    /// template from a runtime value. Every instantiation must return the same type.
    template <class F>
    static decltype(auto) visit(std::size_t index, F&& f) {
        static_assert(size > 0);
        if (index >= size) throw std::out_of_range("record index out of range");
        return visit_from<0>(index, f);
    }
    /// The index of the record named `name`; nullopt when none is.
    static constexpr std::optional<std::size_t> index_of(std::string_view name) noexcept {
        for (std::size_t i = 0; i < size; ++i)
            if (names[i] == name) return i;
        return std::nullopt;
    }
    /// The list as another variadic template, e.g. ::testing::Types.
    template <template <class...> class T>
    using into = T<Rs...>;
    /// M<R> for every R.
    template <template <class> class M>
    using map = RecordList<M<Rs>...>;

    /// The I-th record.
    template <std::size_t I>
    using at = std::tuple_element_t<I, std::tuple<Rs...>>;

private:
    template <std::size_t I, class F>
    static decltype(auto) visit_from(std::size_t index, F& f) {
        if constexpr (I + 1 == size) {
            return f.template operator()<at<I>>();
        } else {
            if (index == I) return f.template operator()<at<I>>();
            return visit_from<I + 1>(index, f);
        }
    }
};

namespace detail {
template <class... Lists>
struct ConcatRecords;
template <class... As>
struct ConcatRecords<RecordList<As...>> {
    using type = RecordList<As...>;
};
template <class... As, class... Bs, class... Rest>
struct ConcatRecords<RecordList<As...>, RecordList<Bs...>, Rest...> {
    using type = typename ConcatRecords<RecordList<As..., Bs...>, Rest...>::type;
};

template <template <class> class Keep, class List>
struct FilterRecords;
template <template <class> class Keep>
struct FilterRecords<Keep, RecordList<>> {
    using type = RecordList<>;
};
template <template <class> class Keep, class A, class... Rs>
struct FilterRecords<Keep, RecordList<A, Rs...>> {
    using rest = typename FilterRecords<Keep, RecordList<Rs...>>::type;
    using type = std::conditional_t<Keep<A>::value,
                                    typename ConcatRecords<RecordList<A>, rest>::type, rest>;
};
}  // namespace detail

template <class... Lists>
using ConcatRecords = typename detail::ConcatRecords<Lists...>::type;
/// The records R of List with Keep<R>::value.
template <template <class> class Keep, class List>
using FilterRecords = typename detail::FilterRecords<Keep, List>::type;

using ShippedRecords =
    RecordList<PlanesTri, PlanesRobustTri, PlanesLocalTri, PlanesLocalRobustTri, ProjectionTri>;
using YardstickRecords = RecordList<PlanesDeferredTri, PlanesDppsTri, MollerTri, WatertightTri>;
using AllRecords = ConcatRecords<ShippedRecords, YardstickRecords>;

/// The stand-alone TriangleRecord form of R: R itself for a global record, OwnFrame<R> (a
/// frame per triangle) for a per-pack one. What the binary BVH, brute force, the study and
/// the scalar typed tests run.
template <RegisteredRecord R>
using ScalarForm = std::conditional_t<R::frame == RecordFrame::per_pack, OwnFrame<R>, R>;

template <class R>
struct IsPacked : std::bool_constant<PackedRecord<R>> {};
template <class R>
struct IsGlobalPacked : std::bool_constant<PackedRecord<R> && R::frame == RecordFrame::global> {};

/// Records the wide BVH stores (every shipped record has a pack form).
using PackedRecords = FilterRecords<IsPacked, AllRecords>;
/// Packed records whose pack is tested on world-space rays (the pack tests' and the
/// study's SoA forms; a per-pack record reuses one of their packs).
using GlobalPackedRecords = FilterRecords<IsGlobalPacked, AllRecords>;

namespace detail {
template <class List>
struct AllRegistered;
template <class... Rs>
struct AllRegistered<RecordList<Rs...>>
    : std::bool_constant<((RegisteredRecord<Rs> && TriangleRecord<ScalarForm<Rs>>) && ...)> {};
}  // namespace detail
static_assert(detail::AllRegistered<AllRecords>::value);
static_assert(ShippedRecords::apply([]<class... Rs>() { return (PackedRecord<Rs> && ...); }),
              "every shipped record has a pack form");
static_assert(TriangleRecord<ExactTri>);

}  // namespace tripla
