#include "vantage/coverage/view_graph.hpp"

#include <gtest/gtest.h>

using namespace vantage::coverage;

using Edges = std::vector<std::pair<std::uint32_t, std::uint32_t>>;

// Two triangles apart: two blocks, no bridge (every edge lies on a cycle); camera 6 is alone.
TEST(ViewGraph, TwoSeparateTrianglesAreTwoBlocks) {
  const Edges edges = {{0, 1}, {1, 2}, {2, 0}, {3, 4}, {5, 4}, {3, 5}};
  const ViewGraphBlocks g = view_graph_blocks(7, edges);
  ASSERT_EQ(g.blocks.size(), 2u);
  EXPECT_EQ(g.blocks[0], (std::vector<std::uint32_t>{0, 1, 2}));
  EXPECT_EQ(g.blocks[1], (std::vector<std::uint32_t>{3, 4, 5}));
  EXPECT_EQ(g.unlinked, (std::vector<std::uint32_t>{6}));
  EXPECT_TRUE(g.weak_links.empty());
}

// A chain 2 - 7 - 8 - 3 joins them: one block, and exactly the chain's three edges are bridges.
TEST(ViewGraph, ChainJoiningTwoBlocksIsItsWeakLinks) {
  const Edges edges = {{0, 1}, {1, 2}, {2, 0}, {3, 4}, {5, 4}, {3, 5}, {7, 2}, {7, 8}, {3, 8}};
  const ViewGraphBlocks g = view_graph_blocks(9, edges);
  ASSERT_EQ(g.blocks.size(), 1u);
  EXPECT_EQ(g.blocks[0], (std::vector<std::uint32_t>{0, 1, 2, 3, 4, 5, 7, 8}));
  EXPECT_EQ(g.unlinked, (std::vector<std::uint32_t>{6}));
  EXPECT_EQ(g.weak_links, (Edges{{2, 7}, {3, 8}, {7, 8}}));
}

// A second path between the triangles closes a cycle through the chain: no bridge left.
TEST(ViewGraph, SecondPathRemovesTheWeakLinks) {
  const Edges edges = {{0, 1}, {1, 2}, {2, 0}, {3, 4}, {5, 4}, {3, 5}, {7, 2}, {7, 8}, {3, 8}, {0, 5}};
  const ViewGraphBlocks g = view_graph_blocks(9, edges);
  ASSERT_EQ(g.blocks.size(), 1u);
  EXPECT_TRUE(g.weak_links.empty());
}

// A long path (deeper than any recursion would like): every edge is a bridge.
TEST(ViewGraph, LongPathIsAllBridges) {
  Edges edges;
  const std::uint32_t n = 200'000;
  for (std::uint32_t v = 0; v + 1 < n; ++v) edges.emplace_back(v + 1, v);
  const ViewGraphBlocks g = view_graph_blocks(n, edges);
  ASSERT_EQ(g.blocks.size(), 1u);
  EXPECT_EQ(g.blocks[0].size(), n);
  ASSERT_EQ(g.weak_links.size(), n - 1);
  EXPECT_EQ(g.weak_links.front(), (std::pair<std::uint32_t, std::uint32_t>{0, 1}));
  EXPECT_EQ(g.weak_links.back(), (std::pair<std::uint32_t, std::uint32_t>{n - 2, n - 1}));
}
