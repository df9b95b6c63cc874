// Read access to Box2D 2.4's private broad-phase tree (b2BroadPhase::m_tree, b2DynamicTree::m_root
// and m_nodes), which Box2D offers no accessor for, so that World can copy the static tree once
// into its flat layout (flat_tree.hpp). The one place that reaches past Box2D's access control
// (box2d_access.cpp explains how); nothing writes through it. Internal (not installed).
#pragma once
#include <box2d/box2d.h>

namespace iaofc::sim::detail {

const b2DynamicTree& broad_phase_tree(const b2World& world);
int32 tree_root(const b2DynamicTree& tree);
const b2TreeNode* tree_nodes(const b2DynamicTree& tree);

}  // namespace iaofc::sim::detail
