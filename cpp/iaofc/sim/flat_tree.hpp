// The World's static broad-phase tree as a flat array walked in Box2D's own order (world.cpp's
// rays and box queries). Internal: only world.cpp includes it (not installed).
#pragma once
#include <box2d/box2d.h>

#include <cstddef>
#include <cstdint>
#include <vector>

#include "iaofc/sim/box2d_access.hpp"

namespace iaofc::sim::detail {

// The user data of the boundary's fixture (the static pieces' are their index + 1).
constexpr std::uintptr_t kBoundaryTag = ~std::uintptr_t{0};

// The World's static broad-phase tree (the static pieces and the boundary's four edges; the
// moving obstacles are not in it), copied after construction (nothing is added later) into an
// array in the order b2DynamicTree's Query and RayCast visit it: their stack pushes child1 then
// child2, so they walk the tree depth first, child2's subtree before child1's, which is the
// array's order. A node that fails a test jumps past its subtree (skip), one that passes goes on
// to the next entry, so a walk visits the same nodes in the same order with the same float
// tests (centre and extents precomputed by the same b2AABB functions) as Box2D's, hence the same
// hits, the same clipping and the same tie order, without the stack, the wrapper's virtual calls
// and the node indirections (tested against b2World::RayCast and QueryAABB).
struct FlatTree {
  struct Node {
    b2AABB aabb;  // fat
    b2Vec2 center, extents;
    int32 skip = 0;   // the entry after this node's subtree
    int32 leaf = -1;  // index into leaves, -1 for an inner node
  };
  struct Leaf {
    b2Fixture* fixture = nullptr;
    const b2Shape* shape = nullptr;
    const b2Transform* xf = nullptr;
    int32 child = 0;
    bool boundary = false;
  };
  std::vector<Node> nodes;
  std::vector<Leaf> leaves;   // in the walk's order
  std::vector<Node> leaf_nodes;  // leaves' nodes, in the walk's order (leaf_nodes[k].leaf == k)
  // Up to this many leaves a ray tests every leaf in order instead of descending the tree
  // (cheaper for small trees: the paper's maps have 10-40 leaves; box queries prune well
  // enough to keep the tree). The same hits in the same order: the overlap test against the
  // clipped segment is exact and monotone (an ancestor contains its leaves exactly: float
  // min / max unions), so a leaf culled by an ancestor's overlap test fails its own; a leaf the
  // tree would have culled by an ancestor's separating-axis test is tested, but it cannot report
  // a hit: its shape lies 0.1 Box2D units (the fat margin) inside the ancestor's box, and that
  // test errs only by float rounding (~1e-5) at the box's boundary, so the ray misses the shape.
  static constexpr std::size_t kLeafScanMax = 64;
  // The leaves' fat AABBs in blocks of four (walk order; the last block padded with boxes
  // that overlap nothing).
#if defined(__GNUC__)  // GCC and Clang: vector extensions
  using V4f = float __attribute__((vector_size(16)));
  using V4i = std::int32_t __attribute__((vector_size(16)));
  static unsigned lowest_bit(unsigned m) { return static_cast<unsigned>(__builtin_ctz(m)); }
#else
  using V4f = float[4];
  static unsigned lowest_bit(unsigned m) {
    unsigned j = 0;
    while (!(m & (1u << j))) ++j;
    return j;
  }
#endif
  struct Block {
    V4f lox, loy, hix, hiy;
  };
  std::vector<Block> blocks;

  void build(const b2World& world) {
    const b2DynamicTree& tree = broad_phase_tree(world);
    const b2TreeNode* tn = tree_nodes(tree);
    add(tn, tree_root(tree));
    for (const Node& n : nodes)
      if (n.leaf >= 0) leaf_nodes.push_back(n);
    blocks.resize((leaf_nodes.size() + 3) / 4);
    for (std::size_t k = 0; k < 4 * blocks.size(); ++k) {
      Block& b = blocks[k / 4];
      const bool real = k < leaf_nodes.size();
      b.lox[k % 4] = real ? leaf_nodes[k].aabb.lowerBound.x : 1e30f;
      b.loy[k % 4] = real ? leaf_nodes[k].aabb.lowerBound.y : 1e30f;
      b.hix[k % 4] = real ? leaf_nodes[k].aabb.upperBound.x : -1e30f;
      b.hiy[k % 4] = real ? leaf_nodes[k].aabb.upperBound.y : -1e30f;
    }
  }
  bool scan_leaves() const { return leaves.size() <= kLeafScanMax; }
  void add(const b2TreeNode* tn, int32 id) {
    if (id == b2_nullNode) return;
    const b2TreeNode& t = tn[id];
    const std::size_t k = nodes.size();
    Node n;
    n.aabb = t.aabb;
    n.center = t.aabb.GetCenter();
    n.extents = t.aabb.GetExtents();
    if (t.IsLeaf()) {
      const auto* proxy = static_cast<const b2FixtureProxy*>(t.userData);
      Leaf l;
      l.fixture = proxy->fixture;
      l.shape = proxy->fixture->GetShape();
      l.xf = &proxy->fixture->GetBody()->GetTransform();
      l.child = proxy->childIndex;
      l.boundary = proxy->fixture->GetUserData().pointer == kBoundaryTag;
      n.leaf = static_cast<int32>(leaves.size());
      leaves.push_back(l);
    }
    nodes.push_back(n);
    if (!t.IsLeaf()) {
      add(tn, t.child2);  // popped first by Box2D's stack
      add(tn, t.child1);
    }
    nodes[k].skip = static_cast<int32>(nodes.size());
  }

  // Lanes of leaf block b (bit j: leaf 4 b + j) whose fat AABB overlaps box: b2TestOverlap's
  // float subtractions and comparisons, four leaves at a time.
  unsigned overlap_mask(std::size_t b, const b2AABB& box) const {
#if !defined(__GNUC__)
    unsigned m = 0;
    for (std::size_t j = 0; j < 4; ++j)
      if (4 * b + j < leaf_nodes.size() && b2TestOverlap(leaf_nodes[4 * b + j].aabb, box)) m |= 1u << j;
    return m;
#else
    const Block& k = blocks[b];
    const V4f blx = {box.lowerBound.x, box.lowerBound.x, box.lowerBound.x, box.lowerBound.x};
    const V4f bly = {box.lowerBound.y, box.lowerBound.y, box.lowerBound.y, box.lowerBound.y};
    const V4f bux = {box.upperBound.x, box.upperBound.x, box.upperBound.x, box.upperBound.x};
    const V4f buy = {box.upperBound.y, box.upperBound.y, box.upperBound.y, box.upperBound.y};
    const V4f zero = {0.0f, 0.0f, 0.0f, 0.0f};
    // d1 = box.lower - leaf.upper, d2 = leaf.lower - box.upper; apart if any is > 0.
    const V4i apart = ((blx - k.hix) > zero) | ((bly - k.hiy) > zero) | ((k.lox - bux) > zero) | ((k.loy - buy) > zero);
#if defined(__SSE__)
    return ~static_cast<unsigned>(__builtin_ia32_movmskps(reinterpret_cast<V4f>(apart))) & 0xFu;
#else
    return (apart[0] ? 0u : 1u) | (apart[1] ? 0u : 2u) | (apart[2] ? 0u : 4u) | (apart[3] ? 0u : 8u);
#endif
#endif
  }

  // b2World::QueryAABB with a callback that collects the non-boundary fixtures: the same
  // fixtures in the same order.
  void query(const b2AABB& box, std::vector<b2Fixture*>& out) const {
    if (scan_leaves()) {
      for (std::size_t b = 0, nb = blocks.size(); b < nb; ++b)
        for (unsigned m = overlap_mask(b, box); m; m &= m - 1) {
          const Leaf& l = leaves[4 * b + lowest_bit(m)];
          if (!l.boundary) out.push_back(l.fixture);
        }
      return;
    }
    const Node* nd = nodes.data();
    for (std::size_t i = 0, n = nodes.size(); i < n;) {
      if (!b2TestOverlap(nd[i].aabb, box)) {
        i = static_cast<std::size_t>(nd[i].skip);
        continue;
      }
      if (nd[i].leaf >= 0 && !leaves[static_cast<std::size_t>(nd[i].leaf)].boundary)
        out.push_back(leaves[static_cast<std::size_t>(nd[i].leaf)].fixture);
      ++i;
    }
  }

  // b2World::RayCast(p1, p2) with a callback that keeps the closest hit (returns the hit's
  // fraction to clip the ray): the same shapes' RayCast calls with the same inputs in the same
  // order. Returns the fixture of the last reported hit (nullptr if none) and its fraction.
  b2Fixture* ray_cast(const b2Vec2& p1, const b2Vec2& p2, float* fraction) const {
    // As b2DynamicTree::RayCast.
    b2Vec2 r = p2 - p1;
    r.Normalize();
    const b2Vec2 v = b2Cross(1.0f, r);
    const b2Vec2 abs_v = b2Abs(v);
    float maxFraction = 1.0f;
    b2AABB seg;
    {
      const b2Vec2 t = p1 + maxFraction * (p2 - p1);
      seg.lowerBound = b2Min(p1, t);
      seg.upperBound = b2Max(p1, t);
    }
    b2Fixture* hit = nullptr;
    auto separated = [&](const Node& node) {
      return b2Abs(b2Dot(v, p1 - node.center)) - b2Dot(abs_v, node.extents) > 0.0f;
    };
    // A leaf that passes both tests: b2WorldRayCastWrapper's call of the fixture's RayCast (its
    // shape's, with its body's transform); on a hit the callback's return value (the fraction)
    // clips the ray. A miss returns maxFraction unchanged, which leaves the segment box as it
    // is. Returns 1 when the segment box changed, -1 when the cast ends, else 0.
    auto visit = [&](const Node& node) -> int {
      const Leaf& l = leaves[static_cast<std::size_t>(node.leaf)];
      b2RayCastInput in;
      in.p1 = p1;
      in.p2 = p2;
      in.maxFraction = maxFraction;
      b2RayCastOutput out;
      if (!l.shape->RayCast(&out, in, *l.xf, l.child)) return 0;
      const float value = out.fraction;
      hit = l.fixture;
      *fraction = value;
      if (value == 0.0f) return -1;  // Box2D ends the cast on 0
      if (!(value > 0.0f)) return 0;
      maxFraction = value;
      const b2Vec2 t = p1 + maxFraction * (p2 - p1);
      seg.lowerBound = b2Min(p1, t);
      seg.upperBound = b2Max(p1, t);
      return 1;
    };
    if (scan_leaves()) {
      for (std::size_t b = 0, nb = blocks.size(); b < nb; ++b) {
        for (unsigned m = overlap_mask(b, seg); m;) {
          const Node& node = leaf_nodes[4 * b + lowest_bit(m)];
          const int changed = separated(node) ? 0 : visit(node);
          if (changed < 0) return hit;
          m &= m - 1;
          if (changed) m &= overlap_mask(b, seg);  // the later lanes against the clipped segment
        }
      }
      return hit;
    }
    const Node* nd = nodes.data();
    for (std::size_t i = 0, n = nodes.size(); i < n;) {
      const Node& node = nd[i];
      if (!b2TestOverlap(node.aabb, seg)) {
        i = static_cast<std::size_t>(node.skip);
        continue;
      }
      if (separated(node)) {
        i = static_cast<std::size_t>(node.skip);
        continue;
      }
      if (node.leaf >= 0 && visit(node) < 0) return hit;
      ++i;
    }
    return hit;
  }
};

}  // namespace iaofc::sim::detail
