#pragma once
// Internal (not API): a 4-ary min-heap of nodes keyed by distance, with decrease-key, so
// that each node sits in the heap at most once. Keys live inline with the node
// ids (no indirection while sifting); `slot` maps a node to its heap position.

#include <cstdint>
#include <vector>

namespace dgpc::detail {

class IndexedHeap {
 public:
  void resize(int n_nodes) { slot_.assign(n_nodes, -1); }
  bool empty() const { return entries_.empty(); }
  /// The node with the smallest key (the heap must not be empty).
  int top() const { return entries_[0].node; }
  /// The smallest key (the heap must not be empty).
  double top_key() const { return entries_[0].key; }

  /// Insert `node` or lower its key. Callers only ever lower keys.
  void push_or_decrease(int node, double key) {
    int at = slot_[node];
    if (at < 0) {
      at = static_cast<int>(entries_.size());
      entries_.push_back({key, node});
    } else {
      entries_[at].key = key;
    }
    sift_up(at);
  }

  bool contains(int node) const { return slot_[node] >= 0; }

  /// Remove and return the node with the smallest key.
  int pop() {
    const int top = entries_[0].node;
    slot_[top] = -1;
    const Entry last = entries_.back();
    entries_.pop_back();
    if (!entries_.empty()) {
      entries_[0] = last;
      sift_down(0);
    }
    return top;
  }

  /// Empty the heap; costs what it holds, not the node count.
  void clear() {
    for (const Entry& e : entries_) slot_[e.node] = -1;
    entries_.clear();
  }

 private:
  struct Entry {
    double key;
    int node;
  };
  static constexpr int kArity = 4;

  void sift_up(int at) {
    const Entry e = entries_[at];
    while (at > 0) {
      const int parent = (at - 1) / kArity;
      if (!(e.key < entries_[parent].key)) break;
      entries_[at] = entries_[parent];
      slot_[entries_[at].node] = at;
      at = parent;
    }
    entries_[at] = e;
    slot_[e.node] = at;
  }

  void sift_down(int at) {
    const Entry e = entries_[at];
    const int n = static_cast<int>(entries_.size());
    for (;;) {
      const int first = kArity * at + 1;
      if (first >= n) break;
      int best = first;
      if (first + kArity <= n) {
        // All four children: a tournament of selects, not a chain of
        // unpredictable branches.
        const Entry* c = entries_.data() + first;
        const int low = c[1].key < c[0].key ? 1 : 0;
        const int high = c[3].key < c[2].key ? 3 : 2;
        best = first + (c[high].key < c[low].key ? high : low);
      } else {
        for (int c = first + 1; c < n; ++c)
          if (entries_[c].key < entries_[best].key) best = c;
      }
      if (!(entries_[best].key < e.key)) break;
      entries_[at] = entries_[best];
      slot_[entries_[at].node] = at;
      at = best;
    }
    entries_[at] = e;
    slot_[e.node] = at;
  }

  std::vector<Entry> entries_;
  std::vector<int> slot_;
};

}  // namespace dgpc::detail
