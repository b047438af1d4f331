#include "vantage/plan/tour/etsp.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <deque>
#include <limits>
#include <numeric>
#include <string>
#include <utility>

#include "vantage/core/budget.hpp"
#include "vantage/core/error.hpp"
#include "vantage/core/rng.hpp"

namespace vantage::plan::tour {

namespace {

using Index = int;  // city numbers; the search is array-based, n < 2^31

// Automatic kick budget: kKicksPerCity · n, but at most kKickWork / n kicks so that the O(n)
// tour copy per kick stays bounded for large n. Measured on TSPLIB (issue 11's report, one core
// of the development machine): pr1002 in 0.18 s at 0.7 % over the optimum, every instance up to
// 1000 cities within 1.2 %; without kicks the gap is up to 11.5 % (pr439).
constexpr long kKicksPerCity = 25;
constexpr double kKickWork = 3.0e7;
// The kick swaps two adjacent tour segments of 1..kKickSegment cities each, a local
// double-bridge: 2-opt and Or-opt cannot undo it in one move, yet it only disturbs one place.
constexpr int kKickSegment = 30;

/// The k nearest other points of every point (sorted by distance, ties by index), from a
/// uniform grid of about two points per cell searched in growing rings.
std::vector<std::vector<Index>> nearest_neighbours(const std::vector<Vec2>& pts, int k) {
  const Index n = static_cast<Index>(pts.size());
  k = std::min(k, n - 1);
  Vec2 lo = pts[0], hi = pts[0];
  for (const Vec2& p : pts) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const Vec2 ext = (hi - lo).cwiseMax(1e-12);
  double cell = std::sqrt(ext.x() * ext.y() * 2.0 / n);
  if (!(cell > 0.0)) cell = std::max(ext.x(), ext.y()) / n;
  const int gx = std::max(1, std::min(n, static_cast<int>(ext.x() / cell) + 1));
  const int gy = std::max(1, std::min(n, static_cast<int>(ext.y() / cell) + 1));
  const double cx = ext.x() / gx, cy = ext.y() / gy;
  auto cell_of = [&](const Vec2& p, int& ix, int& iy) {
    ix = std::clamp(static_cast<int>((p.x() - lo.x()) / cx), 0, gx - 1);
    iy = std::clamp(static_cast<int>((p.y() - lo.y()) / cy), 0, gy - 1);
  };
  // Counting sort of the points into cells.
  std::vector<Index> start(static_cast<std::size_t>(gx) * gy + 1, 0), items(n);
  std::vector<int> cell_index(n);
  for (Index i = 0; i < n; ++i) {
    int ix, iy;
    cell_of(pts[i], ix, iy);
    cell_index[i] = iy * gx + ix;
    ++start[cell_index[i] + 1];
  }
  std::partial_sum(start.begin(), start.end(), start.begin());
  {
    std::vector<Index> fill(start.begin(), start.end() - 1);
    for (Index i = 0; i < n; ++i) items[fill[cell_index[i]]++] = i;
  }
  const double step = std::min(cx, cy);
  std::vector<std::vector<Index>> out(n);
  std::vector<std::pair<double, Index>> cand;
  for (Index i = 0; i < n; ++i) {
    cand.clear();
    int ix, iy;
    cell_of(pts[i], ix, iy);
    for (int r = 0;; ++r) {
      // Ring r: the cells at Chebyshev distance r from the point's cell.
      for (int y = iy - r; y <= iy + r; ++y) {
        if (y < 0 || y >= gy) continue;
        const bool edge_row = (y == iy - r || y == iy + r);
        for (int x = ix - r; x <= ix + r; x += (edge_row ? 1 : 2 * r)) {
          if (x >= 0 && x < gx)
            for (Index s = start[y * gx + x]; s < start[y * gx + x + 1]; ++s)
              if (items[s] != i) cand.emplace_back((pts[items[s]] - pts[i]).squaredNorm(), items[s]);
          if (r == 0) break;
        }
      }
      const bool whole_grid = ix - r <= 0 && iy - r <= 0 && ix + r >= gx - 1 && iy + r >= gy - 1;
      if (static_cast<int>(cand.size()) >= k) {
        std::nth_element(cand.begin(), cand.begin() + (k - 1), cand.end());
        // Cells beyond ring r are at least r·step away from the point.
        const double reach = r * step;
        if (whole_grid || cand[k - 1].first <= reach * reach) break;
      }
      if (whole_grid) break;
    }
    std::sort(cand.begin(), cand.end());
    for (int j = 0; j < k && j < static_cast<int>(cand.size()); ++j) out[i].push_back(cand[j].second);
  }
  return out;
}

/// The array tour and its moves. City `n` is a dummy at distance 0 from every city when the
/// tour is open: a closed tour through it is an open path with free ends.
class Search {
 public:
  Search(const std::vector<Vec2>& pts, bool closed, int k, const Budget& budget)
      : pts_(pts), n_(static_cast<Index>(pts.size())), budget_(budget) {
    dummy_ = closed ? -1 : n_;
    size_ = closed ? n_ : n_ + 1;
    neigh_ = nearest_neighbours(pts, k);
    if (!closed) {
      for (auto& list : neigh_) list.insert(list.begin(), dummy_);  // distance 0: first
      neigh_.emplace_back();
    }
    double diag = 0.0;
    Vec2 lo = pts[0], hi = pts[0];
    for (const Vec2& p : pts) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    diag = (hi - lo).norm();
    eps_ = 1e-12 * std::max(diag, 1.0) * std::max(1.0, std::sqrt(static_cast<double>(n_)));
    pos_.assign(size_, 0);
    in_queue_.assign(size_, 0);
  }

  double dist(Index a, Index b) const {
    if (a == dummy_ || b == dummy_) return 0.0;
    return (pts_[a] - pts_[b]).norm();
  }
  Index succ(Index c) const { return tour_[pos_[c] + 1 == size_ ? 0 : pos_[c] + 1]; }
  Index pred(Index c) const { return tour_[pos_[c] == 0 ? size_ - 1 : pos_[c] - 1]; }

  double length() const {
    double s = 0.0;
    for (Index i = 0; i < size_; ++i) s += dist(tour_[i], tour_[i + 1 == size_ ? 0 : i + 1]);
    return s;
  }

  /// Greedy edge: the shortest candidate edges that keep degrees ≤ 2 and make no cycle, then the
  /// fragments chained end to nearest end.
  void construct_greedy() {
    std::vector<std::pair<double, std::pair<Index, Index>>> edges;
    for (Index i = 0; i < n_; ++i)
      for (Index j : neigh_[i])
        if (j != dummy_ && i < j) edges.push_back({dist(i, j), {i, j}});
        else if (j != dummy_ && std::find(neigh_[j].begin(), neigh_[j].end(), i) == neigh_[j].end())
          edges.push_back({dist(i, j), {j, i}});
    std::sort(edges.begin(), edges.end());
    std::vector<Index> parent(n_), deg(n_, 0);
    std::vector<std::array<Index, 2>> adj(n_, {-1, -1});
    std::iota(parent.begin(), parent.end(), 0);
    auto find = [&](Index x) {
      while (parent[x] != x) x = parent[x] = parent[parent[x]];
      return x;
    };
    auto link = [&](Index a, Index b) {
      adj[a][deg[a]++] = b;
      adj[b][deg[b]++] = a;
      parent[find(a)] = find(b);
    };
    for (const auto& e : edges) {
      const auto [a, b] = e.second;
      if (deg[a] < 2 && deg[b] < 2 && find(a) != find(b)) link(a, b);
    }
    // Chain the fragments: from the far end of the current one to the nearest free end of another.
    std::vector<Index> ends;
    for (Index i = 0; i < n_; ++i)
      if (deg[i] < 2) ends.push_back(i);
    auto other_end = [&](Index e) {  // walk the fragment from end e to its other end
      if (deg[e] == 0) return e;
      Index prev = e, cur = adj[e][0];
      while (deg[cur] == 2) {
        const Index next = adj[cur][0] == prev ? adj[cur][1] : adj[cur][0];
        prev = cur, cur = next;
      }
      return cur;
    };
    if (!ends.empty()) {
      Index first = ends[0];
      Index tail = other_end(first);
      std::vector<char> done(n_, 0);
      done[first] = done[tail] = 1;
      for (std::size_t joined = 1;; ++joined) {
        Index best = -1;
        double best_d = std::numeric_limits<double>::infinity();
        for (Index e : ends)
          if (!done[e] && dist(tail, e) < best_d) best_d = dist(tail, e), best = e;
        if (best < 0) break;
        const Index far = other_end(best);
        done[best] = done[far] = 1;
        link(tail, best);
        tail = far;
      }
      if (dummy_ < 0 && n_ > 2) link(tail, first);  // closed: the last leg
      // Open: the path runs first … tail; the dummy goes between them below.
      walk(adj, first);
    } else {
      walk(adj, 0);  // greedy closed no cycle, so this only happens for n ≤ 2
    }
  }

  /// 2-opt and Or-opt from every city in the queue until none improves.
  void local_search() {
    // --max-seconds: the tour as improved so far (every step keeps a valid tour).
    while (!queue_.empty() && !budget_.spent()) {
      const Index a = queue_.front();
      queue_.pop_front();
      in_queue_[a] = 0;
      while (improve_2opt(a) || improve_or_opt(a)) {
      }
    }
  }

  void push(Index c) {
    if (!in_queue_[c]) in_queue_[c] = 1, queue_.push_back(c);
  }
  void push_all() {
    for (Index i = 0; i < size_; ++i) push(tour_[i]);
  }

  /// Iterated local search: `kicks` segment swaps at random places, each repaired by the local
  /// search and kept only when the tour is then shorter.
  void iterate(long kicks, Rng& rng) {
    if (size_ < 8) return;
    double cur = length();
    std::vector<Index> saved_tour, saved_pos, buf;
    const int max_seg = std::max(1, std::min(kKickSegment, (size_ - 2) / 3));
    for (long k = 0; k < kicks && !budget_.spent(); ++k) {
      saved_tour = tour_;
      saved_pos = pos_;
      const Index i = static_cast<Index>(rng.below(size_));
      const int l1 = 1 + static_cast<int>(rng.below(max_seg)), l2 = 1 + static_cast<int>(rng.below(max_seg));
      auto at = [&](long p) { return tour_[p % size_]; };
      // Segments B = (i+1 … i+l1) and C = (i+l1+1 … i+l1+l2) swap: A C B D.
      const Index a = at(i), b0 = at(i + 1), b1 = at(i + l1), c0 = at(i + l1 + 1), c1 = at(i + l1 + l2), d0 = at(i + l1 + l2 + 1);
      const double delta = dist(a, c0) + dist(c1, b0) + dist(b1, d0) - dist(a, b0) - dist(b1, c0) - dist(c1, d0);
      buf.clear();
      for (int s = 0; s < l2; ++s) buf.push_back(at(i + l1 + 1 + s));
      for (int s = 0; s < l1; ++s) buf.push_back(at(i + 1 + s));
      for (int s = 0; s < l1 + l2; ++s) {
        const Index p = static_cast<Index>((i + 1 + s) % size_);
        tour_[p] = buf[s];
        pos_[buf[s]] = p;
      }
      gain_ = 0.0;
      for (Index c : {a, b0, b1, c0, c1, d0}) push(c);
      local_search();
      const double next = cur + delta - gain_;
      if (next < cur - eps_) {
        cur = next;
      } else {
        tour_.swap(saved_tour);
        pos_.swap(saved_pos);
      }
    }
  }

  /// The real cities in tour order: closed from city 0, open from one end to the other.
  std::vector<std::size_t> order() const {
    std::vector<std::size_t> out;
    const Index from = dummy_ >= 0 ? dummy_ : 0;
    Index c = dummy_ >= 0 ? succ(from) : from;
    for (Index s = 0; s < n_; ++s, c = succ(c)) out.push_back(static_cast<std::size_t>(c));
    return out;
  }

  Index size() const { return size_; }

 private:
  void walk(const std::vector<std::array<Index, 2>>& adj, Index first) {
    tour_.clear();
    Index prev = -1, cur = first;
    while (cur >= 0 && static_cast<Index>(tour_.size()) < n_) {
      tour_.push_back(cur);
      const Index next = adj[cur][0] != prev ? adj[cur][0] : adj[cur][1];
      prev = cur, cur = next;
    }
    if (dummy_ >= 0) tour_.push_back(dummy_);
    for (Index i = 0; i < size_; ++i) pos_[tour_[i]] = i;
  }

  /// Reverses the tour path from city a to city b (along succ), or the rest of the cycle when
  /// that is shorter: either gives the same cycle.
  void reverse_path(Index a, Index b) {
    Index i = pos_[a], j = pos_[b];
    Index len = j - i;
    if (len < 0) len += size_;
    ++len;
    if (2 * len > size_) {  // the complement succ(b) … pred(a)
      const Index na = succ(b), nb = pred(a);
      i = pos_[na], j = pos_[nb];
      len = size_ - len;
    }
    for (Index s = 0; s < len / 2; ++s) {
      std::swap(tour_[i], tour_[j]);
      pos_[tour_[i]] = i;
      pos_[tour_[j]] = j;
      i = i + 1 == size_ ? 0 : i + 1;
      j = j == 0 ? size_ - 1 : j - 1;
    }
  }

  /// Replaces tour edges (a, b) and (c, d) by (a, c) and (b, d); b follows a and d follows c in
  /// the same direction (either).
  void two_opt_move(Index a, Index b, Index c, Index d) {
    if (succ(a) == b) reverse_path(b, c);
    else reverse_path(a, d);
  }

  bool improve_2opt(Index a) {
    for (int dir = 0; dir < 2; ++dir) {
      const Index b = dir == 0 ? succ(a) : pred(a);
      const double dab = dist(a, b);
      for (Index c : neigh_[a]) {
        const double g1 = dab - dist(a, c);
        if (g1 <= eps_) break;
        const Index d = dir == 0 ? succ(c) : pred(c);
        if (c == b || d == a) continue;
        const double gain = g1 + dist(c, d) - dist(b, d);
        if (gain > eps_) {
          two_opt_move(a, b, c, d);
          gain_ += gain;
          for (Index x : {a, b, c, d}) push(x);
          return true;
        }
      }
    }
    return false;
  }

  /// Moves a segment of 1–3 cities with `a` at one end between two cities near either of its ends,
  /// in whichever orientation is shorter.
  bool improve_or_opt(Index a) {
    for (int dir = 0; dir < 2; ++dir) {
      auto fwd = [&](Index c) { return dir == 0 ? succ(c) : pred(c); };
      auto bwd = [&](Index c) { return dir == 0 ? pred(c) : succ(c); };
      Index s1 = a, s2 = a;
      for (int len = 1; len <= 3 && size_ - len >= 4; ++len) {
        if (len > 1) s2 = fwd(s2);
        const Index p = bwd(s1), nx = fwd(s2);
        const double g_remove = dist(p, s1) + dist(s2, nx) - dist(p, nx);
        if (g_remove <= eps_) continue;
        auto in_segment = [&](Index c) {
          for (Index x = s1;; x = fwd(x)) {
            if (x == c) return true;
            if (x == s2) return false;
          }
        };
        for (int end = 0; end < 2; ++end) {
          const Index x = end == 0 ? s1 : s2, y = end == 0 ? s2 : s1;
          for (Index c : neigh_[x]) {
            const double g1 = g_remove - dist(x, c);
            if (g1 <= eps_) break;
            if (in_segment(c)) continue;
            for (Index e : {succ(c), pred(c)}) {
              if (in_segment(e)) continue;
              const double gain = g1 + dist(c, e) - dist(y, e);
              if (gain > eps_) {
                insert_segment(dir, s1, s2, c, e, x);
                gain_ += gain;
                for (Index z : {p, nx, s1, s2, c, e}) push(z);
                return true;
              }
            }
          }
        }
      }
    }
    return false;
  }

  /// Moves the segment s1 … s2 (s2 reached from s1 in direction `dir`) between the adjacent
  /// cities c and e, with c next to `c_partner` (s1 or s2), as two or three 2-opt moves.
  void insert_segment(int dir, Index s1, Index s2, Index c, Index e, Index c_partner) {
    bool forward_is_succ = dir == 0;
    auto fwd = [&](Index z) { return forward_is_succ ? succ(z) : pred(z); };
    auto bwd = [&](Index z) { return forward_is_succ ? pred(z) : succ(z); };
    if (fwd(c) != e) std::swap(c, e), c_partner = (c_partner == s1 ? s2 : s1);
    if (e == bwd(s1)) {
      // Insertion just before p: the same move seen in the other direction, where it is just
      // after nx.
      forward_is_succ = !forward_is_succ;
      std::swap(s1, s2);
      const Index old_c = c;
      c = e, e = old_c;
      c_partner = (c_partner == s1 ? s2 : s1);
    }
    const Index p = bwd(s1), nx = fwd(s2);
    two_opt_move(p, s1, c, e);                        // p c … nx s2 … s1 e
    if (c != nx) two_opt_move(p, c, nx, s2);          // p nx … c s2 … s1 e
    if (c_partner == s1) two_opt_move(c, s2, s1, e);  // c s1 … s2 e
  }

  const std::vector<Vec2>& pts_;
  Index n_ = 0, size_ = 0, dummy_ = -1;
  Budget budget_;  // the local search and the kicks stop at it with the tour so far
  double eps_ = 0.0;
  double gain_ = 0.0;
  std::vector<std::vector<Index>> neigh_;
  std::vector<Index> tour_, pos_;
  std::vector<char> in_queue_;
  std::deque<Index> queue_;  // cities whose don't-look bit is off, first in first out
};

// n ≤ 4 closed or ≤ 3 open: every order (first point fixed when closed).
EtspTour exact_small(const std::vector<Vec2>& pts, bool closed) {
  std::vector<std::size_t> perm(pts.size());
  std::iota(perm.begin(), perm.end(), 0);
  EtspTour best{perm, tour_length(pts, perm, closed)};
  if (pts.size() < 2) return best;
  while (std::next_permutation(perm.begin() + (closed ? 1 : 0), perm.end())) {
    const double len = tour_length(pts, perm, closed);
    if (len < best.length_m) best = {perm, len};
  }
  return best;
}

}  // namespace

void EtspOptions::validate() const {
  if (neighbours < 2)
    throw Error(ErrorCategory::kUsage, "ETSP: neighbours must be at least 2, got " + std::to_string(neighbours));
}

double tour_length(const std::vector<Vec2>& points, const std::vector<std::size_t>& order, bool closed) {
  double s = 0.0;
  for (std::size_t i = 1; i < order.size(); ++i) s += (points[order[i]] - points[order[i - 1]]).norm();
  if (closed && order.size() > 2) s += (points[order.front()] - points[order.back()]).norm();
  return s;
}

EtspTour etsp_tour(const std::vector<Vec2>& points, const EtspOptions& options) {
  options.validate();
  for (std::size_t i = 0; i < points.size(); ++i)
    if (!points[i].allFinite())
      throw Error(ErrorCategory::kInput, "ETSP: point " + std::to_string(i) + " has a non-finite coordinate");
  const std::size_t n = points.size();
  if (n <= (options.closed ? 4u : 3u)) return exact_small(points, options.closed);
  Search search(points, options.closed, options.neighbours, options.budget);
  search.construct_greedy();
  search.push_all();
  search.local_search();
  long kicks = options.kicks;
  if (kicks < 0) kicks = std::min(kKicksPerCity * static_cast<long>(n), static_cast<long>(kKickWork / static_cast<double>(n)));
  Rng rng(options.seed);
  search.iterate(kicks, rng);
  EtspTour out;
  out.order = search.order();
  out.length_m = tour_length(points, out.order, options.closed);
  return out;
}

}  // namespace vantage::plan::tour
