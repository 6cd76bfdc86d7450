#pragma once
/// A diagnostic of memory locality (`tripla_bench_rays --wide8-leaf-order shuffled`): the
/// wide8 leaves moved to a random order in the pack array, each leaf's packs still
/// contiguous, the nodes and the tree unchanged. The collapse lays out packs depth first
/// (collapse_wide.cpp, Layout), so a node's leaves sit together and near the leaves of
/// its subtrees; the shuffled order keeps every visit and test and takes that away, so the
/// time difference is what the layout's locality is worth. Deterministic for a seed.
#include <cstdint>

#include "bvh/collapse_wide.h"

namespace tripla::bench {

void shuffle_leaves(WideBvh<8>& wide, std::uint32_t seed);

}  // namespace tripla::bench
