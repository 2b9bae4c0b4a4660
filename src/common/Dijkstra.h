#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <queue>
#include <utility>
#include <vector>

namespace hitmap {

// Multi-source Dijkstra over a graph of n nodes given by a function: neighbours(v, relax) calls relax(w, length)
// for every edge v -> w. starts: (node, cost already paid) pairs (out-of-range nodes are ignored). Fills cost
// (infinity where unreachable) and, when given, parent (the previous node on the cheapest path, kNoParent at a
// start). One implementation for the planning graphs (LocalArea's costs, ComponentGraph's routes).
constexpr std::uint32_t kNoParent = 0xffffffffu;

template <typename Neighbours>
void dijkstra(std::size_t n, const std::vector<std::pair<std::uint32_t, double>>& starts, Neighbours&& neighbours,
              std::vector<double>& cost, std::vector<std::uint32_t>* parent = nullptr) {
  cost.assign(n, std::numeric_limits<double>::infinity());
  if (parent != nullptr) parent->assign(n, kNoParent);
  using Item = std::pair<double, std::uint32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  for (const auto& [node, paid] : starts)
    if (node < n && paid < cost[node]) {
      cost[node] = paid;
      open.push({paid, node});
    }
  while (!open.empty()) {
    const auto [c, v] = open.top();
    open.pop();
    if (c > cost[v]) continue;
    neighbours(v, [&, c = c, v = v](std::uint32_t w, double length) {
      if (c + length < cost[w]) {
        cost[w] = c + length;
        if (parent != nullptr) (*parent)[w] = v;
        open.push({cost[w], w});
      }
    });
  }
}

}  // namespace hitmap
