#include "leaf_order.h"

#include <algorithm>
#include <numeric>
#include <random>
#include <utility>
#include <vector>

namespace tripla::bench {

void shuffle_leaves(WideBvh<8>& wide, std::uint32_t seed) {
    const auto is_leaf = [](std::uint32_t packs) { return packs != WideNode<8>::empty_slot && packs > 0; };
    std::vector<std::pair<std::uint32_t, std::uint32_t>> leaves;  // first pack, pack count
    for (const WideNode<8>& node : wide.nodes)
        for (int i = 0; i < 8; ++i)
            if (is_leaf(node.packs[i])) leaves.emplace_back(node.child[i], node.packs[i]);
    std::vector<std::size_t> order(leaves.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::mt19937 rng(seed);
    std::shuffle(order.begin(), order.end(), rng);
    std::vector<std::uint32_t> moved_to(wide.pack_count(), 0);
    std::vector<std::uint32_t> slots(wide.lane_slots.size());
    std::uint32_t next = 0;
    for (const std::size_t k : order) {
        const auto [first, count] = leaves[k];
        moved_to[first] = next;
        std::copy_n(wide.lane_slots.begin() + std::ptrdiff_t{first} * 8, std::size_t{count} * 8,
                    slots.begin() + std::ptrdiff_t{next} * 8);
        next += count;
    }
    wide.lane_slots = std::move(slots);
    for (WideNode<8>& node : wide.nodes)
        for (int i = 0; i < 8; ++i)
            if (is_leaf(node.packs[i])) node.child[i] = moved_to[node.child[i]];
}

}  // namespace tripla::bench
