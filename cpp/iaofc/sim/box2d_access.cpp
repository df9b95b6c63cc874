#include "iaofc/sim/box2d_access.hpp"

namespace iaofc::sim::detail {
namespace {

// Box2D 2.4 keeps its broad-phase tree private (b2BroadPhase::m_tree, b2DynamicTree::m_root and
// m_nodes). The explicit-instantiation rule ([temp.spec]: access is not checked in the template
// arguments of an explicit instantiation) gives this file read access to them, so that the
// tree can be copied once into the flat layout of flat_tree.hpp. Nothing writes through them:
// only these three functions, read-only, use them.
template <typename Tag, typename Tag::type M>
struct Expose {
  friend typename Tag::type member(Tag) { return M; }
};
struct BroadPhaseTree {
  using type = b2DynamicTree b2BroadPhase::*;
  friend type member(BroadPhaseTree);
};
struct TreeRoot {
  using type = int32 b2DynamicTree::*;
  friend type member(TreeRoot);
};
struct TreeNodes {
  using type = b2TreeNode* b2DynamicTree::*;
  friend type member(TreeNodes);
};
template struct Expose<BroadPhaseTree, &b2BroadPhase::m_tree>;
template struct Expose<TreeRoot, &b2DynamicTree::m_root>;
template struct Expose<TreeNodes, &b2DynamicTree::m_nodes>;

}  // namespace

const b2DynamicTree& broad_phase_tree(const b2World& world) {
  return world.GetContactManager().m_broadPhase.*member(BroadPhaseTree{});
}
int32 tree_root(const b2DynamicTree& tree) { return tree.*member(TreeRoot{}); }
const b2TreeNode* tree_nodes(const b2DynamicTree& tree) { return tree.*member(TreeNodes{}); }

}  // namespace iaofc::sim::detail
