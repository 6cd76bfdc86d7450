// Accel<R>'s builds and traversals, compiled once for every shipped record
// (render/accel_members.h).
#include "render/accel_members.h"

namespace tripla {

TRIPLA_ACCEL_SHIPPED()

}  // namespace tripla
