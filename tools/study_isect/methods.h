#pragma once
// The list of intersectors the study compares, in report order. A method is any
// TriangleRecord; adding one here adds it to every table and the plot.
#include "geom/all_records.h"

namespace tripla::study {

template <class... Rs>
struct MethodList {
    template <class F>
    static void for_each(F&& f) {
        (f.template operator()<Rs>(), ...);
    }
    /// Calls f.template operator()<Rs...>() once with the whole list.
    template <class F>
    static decltype(auto) apply(F&& f) {
        return f.template operator()<Rs...>();
    }
};

using Methods = MethodList<PlanesTri, PlanesDeferredTri, ProjectionTri, MollerTri, WatertightTri>;

}  // namespace tripla::study
