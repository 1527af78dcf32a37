#include "polygon.h"

#include <algorithm>
#include <array>
#include <unordered_map>

namespace dgpc::detail {

namespace {

using glm::dvec2;

// A corner counts as reflex when it turns clockwise by more than this sine:
// chords past straighter corners leave the face by a negligible amount.
constexpr double kReflexSine = 1e-12;

// Sight lines cost up to O(n) per corner pair: larger faces keep the chords.
constexpr int kMaxSplitCorners = 2048;

double cross(const dvec2& a, const dvec2& b) { return a.x * b.y - a.y * b.x; }
double orient(const dvec2& a, const dvec2& b, const dvec2& c) { return cross(b - a, c - a); }

bool turns_right(const dvec2& a, const dvec2& b, const dvec2& c) {
  const dvec2 u = b - a, v = c - b;
  return cross(u, v) < -kReflexSine * glm::length(u) * glm::length(v);
}

bool opposite(double x, double y) { return (x > 0.0 && y < 0.0) || (x < 0.0 && y > 0.0); }

bool on_segment(const dvec2& a, const dvec2& b, const dvec2& p) {  // p collinear with a, b
  return std::min(a.x, b.x) <= p.x && p.x <= std::max(a.x, b.x) && std::min(a.y, b.y) <= p.y &&
         p.y <= std::max(a.y, b.y);
}

// Closed segments [a, b] and [c, d] share a point.
bool segments_touch(const dvec2& a, const dvec2& b, const dvec2& c, const dvec2& d) {
  const double d1 = orient(c, d, a), d2 = orient(c, d, b), d3 = orient(a, b, c), d4 = orient(a, b, d);
  if (opposite(d1, d2) && opposite(d3, d4)) return true;
  return (d1 == 0.0 && on_segment(c, d, a)) || (d2 == 0.0 && on_segment(c, d, b)) ||
         (d3 == 0.0 && on_segment(a, b, c)) || (d4 == 0.0 && on_segment(a, b, d));
}

bool is_simple(const std::vector<dvec2>& q) {
  const int n = static_cast<int>(q.size());
  for (int i = 0; i < n; ++i) {
    const dvec2 a = q[i], b = q[(i + 1) % n], c = q[(i + 2) % n];
    if (a == b) return false;
    const dvec2 u = b - a, v = c - b;
    if (cross(u, v) == 0.0 && glm::dot(u, v) < 0.0) return false;  // folds back on itself
    for (int j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) continue;  // adjacent through corner 0
      if (segments_touch(a, b, q[j], q[(j + 1) % n])) return false;
    }
  }
  return true;
}

// Ear clipping: triangles with counter-clockwise corners. False if it gets stuck
// (only possible on input that is not simple after all, e.g. by rounding).
bool triangulate(const std::vector<dvec2>& q, std::vector<std::array<int, 3>>& triangles) {
  std::vector<int> chain(q.size());
  for (size_t k = 0; k < chain.size(); ++k) chain[k] = static_cast<int>(k);
  // Corners that may lie inside an ear: those not strictly convex in the chain.
  auto blocking = [&](size_t t) {
    const size_t m = chain.size();
    return !(orient(q[chain[(t + m - 1) % m]], q[chain[t]], q[chain[(t + 1) % m]]) > 0.0);
  };
  std::vector<char> block(chain.size());
  for (size_t t = 0; t < chain.size(); ++t) block[t] = blocking(t);
  size_t t = 0, misses = 0;
  while (chain.size() > 3) {
    const size_t m = chain.size();
    if (misses > m) return false;
    t %= m;
    const size_t tp = (t + m - 1) % m, tn = (t + 1) % m;
    const dvec2 a = q[chain[tp]], b = q[chain[t]], c = q[chain[tn]];
    bool ear = !block[t];
    for (size_t w = 0; ear && w < m; ++w) {
      if (w == tp || w == t || w == tn || !block[w]) continue;
      const dvec2 p = q[chain[w]];
      if (orient(a, b, p) >= 0.0 && orient(b, c, p) >= 0.0 && orient(c, a, p) >= 0.0) ear = false;
    }
    if (!ear) {
      ++t;
      ++misses;
      continue;
    }
    triangles.push_back({chain[tp], chain[t], chain[tn]});
    chain.erase(chain.begin() + static_cast<long>(t));
    block.erase(block.begin() + static_cast<long>(t));
    const size_t mm = chain.size();
    const size_t left = (t + mm - 1) % mm, right = t % mm;
    block[left] = blocking(left);
    block[right] = blocking(right);
    t = left;
    misses = 0;
  }
  triangles.push_back({chain[0], chain[1], chain[2]});
  return true;
}

}  // namespace

bool polygon_sees(const std::vector<dvec2>& q, const dvec2& p, int p_corner, int p_edge, int target) {
  const int n = static_cast<int>(q.size());
  const dvec2 t = q[target];
  const dvec2 d = t - p;
  if (d == dvec2(0.0)) return true;
  // The segment must leave p and arrive at the target inside the polygon's angle there.
  auto in_cone = [&](int k, const dvec2& dir) {
    const dvec2 to_next = q[(k + 1) % n] - q[k], to_prev = q[(k + n - 1) % n] - q[k];
    if (cross(to_next, to_prev) > 0.0) return cross(to_next, dir) >= 0.0 && cross(dir, to_prev) >= 0.0;
    return !(cross(to_prev, dir) > 0.0 && cross(dir, to_next) > 0.0);
  };
  if (!in_cone(target, -d)) return false;
  if (p_corner >= 0) {
    if (!in_cone(p_corner, d)) return false;
  } else if (p_edge >= 0 && cross(q[(p_edge + 1) % n] - q[p_edge], d) < 0.0) {
    return false;
  }
  // It must not cross an edge, nor pass through a corner.
  for (int e = 0; e < n; ++e) {
    const int e2 = e + 1 < n ? e + 1 : 0;
    if (e == p_edge || e == target || e2 == target || e == p_corner || e2 == p_corner) continue;
    const dvec2 a = q[e], b = q[e2];
    if (opposite(orient(p, t, a), orient(p, t, b)) && opposite(orient(a, b, p), orient(a, b, t))) return false;
  }
  for (int w = 0; w < n; ++w) {
    if (w == target || w == p_corner) continue;
    const dvec2 a = q[w];
    if (orient(p, t, a) == 0.0 && glm::dot(a - p, d) > 0.0 && glm::dot(t - a, d) > 0.0) return false;
  }
  return true;
}

bool split_polygon(const std::vector<dvec2>& q, FaceSplit& split) {
  const int n = static_cast<int>(q.size());
  if (n > kMaxSplitCorners) return false;
  bool convex = true;
  for (int k = 0; k < n && convex; ++k)
    if (turns_right(q[(k + n - 1) % n], q[k], q[(k + 1) % n])) convex = false;
  if (convex || !is_simple(q)) return false;
  std::vector<std::array<int, 3>> triangles;
  if (!triangulate(q, triangles)) return false;

  // === Hertel-Mehlhorn: drop each diagonal whose two pieces merge into a convex one.
  std::vector<std::vector<int>> pieces;
  for (const auto& t : triangles) pieces.push_back({t[0], t[1], t[2]});
  auto is_edge = [&](int a, int b) { return (a + 1) % n == b || (b + 1) % n == a; };
  // The piece holding the directed edge a -> b, and that edge's position in it.
  auto find = [&](int a, int b, int& at) {
    for (size_t p = 0; p < pieces.size(); ++p) {
      const std::vector<int>& c = pieces[p];
      for (size_t k = 0; k < c.size(); ++k)
        if (c[k] == a && c[(k + 1) % c.size()] == b) {
          at = static_cast<int>(k);
          return static_cast<int>(p);
        }
    }
    return -1;
  };
  for (const auto& t : triangles) {
    for (int s = 0; s < 3; ++s) {
      const int u = t[s], v = t[(s + 1) % 3];
      if (is_edge(u, v) || u > v) continue;  // each diagonal once
      int at_p = 0, at_q = 0;
      const int p = find(u, v, at_p), r = find(v, u, at_q);
      if (p < 0 || r < 0 || p == r) continue;
      // Merged cycle: v, then p's corners after v up to u, then r's corners after u up to v.
      const std::vector<int>& P = pieces[p];
      const std::vector<int>& R = pieces[r];
      std::vector<int> merged;
      for (size_t k = 1; k <= P.size(); ++k) merged.push_back(P[(at_p + k) % P.size()]);  // v ... u
      for (size_t k = 2; k < R.size(); ++k) merged.push_back(R[(at_q + k) % R.size()]);   // after u, before v
      const size_t m = merged.size();
      // Merge only into strictly convex junctions: a straight one would chain
      // collinear corners into one long piece, and a piece's corners update
      // each other (a fan of slivers costs less than one piece of n corners).
      auto convex_at = [&](size_t k) {
        const dvec2 a = q[merged[(k + m - 1) % m]], b = q[merged[k]], c = q[merged[(k + 1) % m]];
        return cross(b - a, c - b) > kReflexSine * glm::length(b - a) * glm::length(c - b);
      };
      const size_t at_u = P.size() - 1;  // merged[0] = v, merged[P.size() - 1] = u
      if (!convex_at(0) || !convex_at(at_u)) continue;
      pieces[p] = std::move(merged);
      pieces.erase(pieces.begin() + r);
    }
  }

  split.piece_offsets.assign(1, 0);
  std::vector<std::vector<int>> member(n);  // pieces of each corner
  for (size_t p = 0; p < pieces.size(); ++p) {
    for (const int c : pieces[p]) {
      split.piece_corners.push_back(c);
      member[c].push_back(static_cast<int>(p));
    }
    split.piece_offsets.push_back(static_cast<int>(split.piece_corners.size()));
  }
  // === Sight across pieces: the pairs a chord joins inside the face but no
  // piece holds. The chord is followed from piece to piece across diagonals
  // (the pieces form a tree): visible when it reaches a piece holding the far
  // corner, hidden when it leaves through a polygon edge or meets a corner.
  std::unordered_map<long long, int> piece_of;  // directed piece edge a -> b: its piece
  for (size_t p = 0; p < pieces.size(); ++p)
    for (size_t k = 0; k < pieces[p].size(); ++k)
      piece_of[static_cast<long long>(pieces[p][k]) * n + pieces[p][(k + 1) % pieces[p].size()]] = static_cast<int>(p);
  auto holds = [&](int p, int c) { return std::find(pieces[p].begin(), pieces[p].end(), c) != pieces[p].end(); };
  auto sees = [&](int k, int l) {
    const dvec2 o = q[k], d = q[l] - o;
    auto side = [&](int c) { return cross(d, q[c] - o); };  // > 0: left of the chord
    // The piece at k whose angle there holds the chord's direction.
    int piece = -1;
    for (const int p : member[k]) {
      const std::vector<int>& c = pieces[p];
      const size_t m = c.size(), t = static_cast<size_t>(std::find(c.begin(), c.end(), k) - c.begin());
      if (cross(q[c[(t + 1) % m]] - o, d) >= 0.0 && cross(d, q[c[(t + m - 1) % m]] - o) >= 0.0) piece = p;
    }
    int entry_a = k, entry_b = k;  // the edge the chord entered `piece` by (none at k itself)
    for (size_t steps = 0; piece >= 0 && steps <= pieces.size(); ++steps) {
      if (holds(piece, l)) return true;
      const std::vector<int>& c = pieces[piece];
      const size_t m = c.size();
      int next = -1;
      for (size_t t = 0; t < m && next < 0; ++t) {
        const int a = c[t], b = c[(t + 1) % m];
        if (a == k || b == k || (a == entry_a && b == entry_b)) continue;
        const double sa = side(a), sb = side(b);
        if (sa == 0.0 && glm::dot(q[a] - o, d) > 0.0) return false;  // through a corner
        if (!(sa < 0.0 && sb > 0.0)) continue;                         // not the exit edge
        if (is_edge(a, b)) return false;                               // leaves the face
        const auto it = piece_of.find(static_cast<long long>(b) * n + a);
        if (it == piece_of.end()) return false;
        next = it->second;
        entry_a = b;
        entry_b = a;
      }
      piece = next;
    }
    return false;
  };
  std::vector<std::vector<int>> sight(n);
  for (int k = 0; k < n; ++k)
    for (int l = k + 1; l < n; ++l) {
      if (is_edge(k, l)) continue;
      bool shared = false;
      for (const int p : member[k])
        if (std::find(member[l].begin(), member[l].end(), p) != member[l].end()) shared = true;
      if (shared || !sees(k, l)) continue;
      sight[k].push_back(l);
      sight[l].push_back(k);
    }
  split.corner_piece_offsets.assign(1, 0);
  for (int k = 0; k < n; ++k) {
    split.corner_pieces.insert(split.corner_pieces.end(), member[k].begin(), member[k].end());
    split.corner_piece_offsets.push_back(static_cast<int>(split.corner_pieces.size()));
  }
  split.sight_offsets.assign(1, 0);
  for (int k = 0; k < n; ++k) {
    std::sort(sight[k].begin(), sight[k].end());
    split.sight_corners.insert(split.sight_corners.end(), sight[k].begin(), sight[k].end());
    split.sight_offsets.push_back(static_cast<int>(split.sight_corners.size()));
  }
  return true;
}

}  // namespace dgpc::detail
