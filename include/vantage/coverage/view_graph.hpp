#pragma once
/// The view graph of a survey: cameras are nodes, an edge joins two cameras whose photos a
/// structure-from-motion run can match (coverage/reconstruction.hpp decides which). Its
/// connected components are the blocks such a run would likely reconstruct apart, and its
/// bridges (edges whose loss splits a block) the weak links between parts of a block.
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace vantage::coverage {

struct ViewGraphBlocks {
  /// Components of two or more cameras, each ascending, ordered by their lowest camera.
  std::vector<std::vector<std::uint32_t>> blocks;
  std::vector<std::uint32_t> unlinked;  ///< cameras with no edge (nothing to match with), ascending
  /// Bridges (Tarjan): pairs (i < j), ascending.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> weak_links;
};

/// Blocks and bridges of the graph on `cameras` nodes with these undirected edges (i != j, each
/// pair at most once, any order). Iterative (no recursion depth limit). O(cameras + edges).
ViewGraphBlocks view_graph_blocks(std::size_t cameras, const std::vector<std::pair<std::uint32_t, std::uint32_t>>& edges);

}  // namespace vantage::coverage
