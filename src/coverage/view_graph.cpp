#include "vantage/coverage/view_graph.hpp"

#include <algorithm>

namespace vantage::coverage {

ViewGraphBlocks view_graph_blocks(std::size_t n, const std::vector<std::pair<std::uint32_t, std::uint32_t>>& edges) {
  // Adjacency in CSR, neighbours with their edge id (a bridge test must not walk back along the
  // edge it came by).
  std::vector<std::size_t> offset(n + 1, 0);
  for (const auto& [a, b] : edges) ++offset[a + 1], ++offset[b + 1];
  for (std::size_t v = 0; v < n; ++v) offset[v + 1] += offset[v];
  std::vector<std::pair<std::uint32_t, std::uint32_t>> adj(offset[n]);  // (neighbour, edge)
  {
    std::vector<std::size_t> fill(offset.begin(), offset.end() - 1);
    for (std::uint32_t e = 0; e < edges.size(); ++e) {
      const auto [a, b] = edges[e];
      adj[fill[a]++] = {b, e};
      adj[fill[b]++] = {a, e};
    }
  }
  ViewGraphBlocks out;
  constexpr std::uint32_t kUnvisited = UINT32_MAX;
  std::vector<std::uint32_t> order(n, kUnvisited), low(n, 0);
  std::uint32_t time = 0;
  struct Frame {
    std::uint32_t v, parent_edge;
    std::size_t next;
  };
  std::vector<Frame> stack;
  for (std::uint32_t root = 0; root < n; ++root) {
    if (order[root] != kUnvisited) continue;
    if (offset[root] == offset[root + 1]) {
      out.unlinked.push_back(root);
      order[root] = time++;
      continue;
    }
    std::vector<std::uint32_t> block;
    order[root] = low[root] = time++;
    stack.push_back({root, UINT32_MAX, offset[root]});
    block.push_back(root);
    while (!stack.empty()) {
      Frame& f = stack.back();
      if (f.next < offset[f.v + 1]) {
        const auto [w, e] = adj[f.next++];
        if (e == f.parent_edge) continue;
        if (order[w] == kUnvisited) {
          order[w] = low[w] = time++;
          block.push_back(w);
          stack.push_back({w, e, offset[w]});
        } else {
          low[f.v] = std::min(low[f.v], order[w]);
        }
        continue;
      }
      const Frame done = f;
      stack.pop_back();
      if (stack.empty()) break;
      const std::uint32_t parent = stack.back().v;
      low[parent] = std::min(low[parent], low[done.v]);
      // No back edge from done's subtree climbs above it: the tree edge to it is a bridge.
      if (low[done.v] > order[parent]) out.weak_links.emplace_back(std::min(parent, done.v), std::max(parent, done.v));
    }
    std::sort(block.begin(), block.end());
    out.blocks.push_back(std::move(block));
  }
  std::sort(out.weak_links.begin(), out.weak_links.end());
  return out;
}

}  // namespace vantage::coverage
