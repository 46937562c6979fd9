// BoxTree construction (see box_tree.h): nodes in depth-first preorder, so a
// node's left child follows it and only the right child needs an index.
#include "fit/metric/box_tree.h"

#include <algorithm>
#include <array>

#include "format/iterator_at.h"

namespace csrbf::metric_internal {
namespace {

Box Union(const Box& a, const Box& b) {
  return {{std::min(a.lo.x, b.lo.x), std::min(a.lo.y, b.lo.y), std::min(a.lo.z, b.lo.z)},
          {std::max(a.hi.x, b.hi.x), std::max(a.hi.y, b.hi.y), std::max(a.hi.z, b.hi.z)}};
}

}  // namespace

BoxTree::BoxTree(std::span<const Box> boxes) {
  const size_t n = boxes.size();
  if (n == 0 || n >= kNone) return;
  // Box centres with their index, moved by the splits as one record (no
  // indirection in the partition's inner loop).
  struct Item {
    std::array<double, 3> c;
    uint32_t id;
  };
  std::vector<Item> items(n);
  for (size_t i = 0; i < n; ++i) {
    const Box& b = boxes[i];
    items[i] = {{0.5 * (b.lo.x + b.hi.x), 0.5 * (b.lo.y + b.hi.y), 0.5 * (b.lo.z + b.hi.z)},
                uint32_t(i)};
  }
  nodes_.reserve(2 * (n / kLeafSize + 1));
  // Recursion depth is the tree depth (< 40, box_tree.h). A node's box is
  // the union of its children's, filled in after them.
  auto build = [&](auto&& self, uint32_t first, uint32_t count) -> void {
    const uint32_t index = uint32_t(nodes_.size());
    nodes_.push_back({});
    if (count <= kLeafSize) {
      Box box = boxes[items[first].id];
      for (uint32_t k = first + 1; k < first + count; ++k) box = Union(box, boxes[items[k].id]);
      nodes_[index] = {box, first, count};
      return;
    }
    double lo[3], hi[3];
    for (size_t a = 0; a < 3; ++a) lo[a] = hi[a] = items[first].c[a];
    for (uint32_t k = first + 1; k < first + count; ++k) {
      const auto& c = items[k].c;
      for (size_t a = 0; a < 3; ++a) {
        lo[a] = std::min(lo[a], c[a]);
        hi[a] = std::max(hi[a], c[a]);
      }
    }
    size_t axis = 0;
    for (size_t a = 1; a < 3; ++a) {
      if (hi[a] - lo[a] > hi[axis] - lo[axis]) axis = a;
    }
    const uint32_t half = count / 2;
    std::nth_element(IteratorAt(items, first), IteratorAt(items, first + half),
                     IteratorAt(items, first + count), [axis](const Item& x, const Item& y) {
      return x.c[axis] < y.c[axis] || (x.c[axis] == y.c[axis] && x.id < y.id);
    });
    self(self, first, half);
    const uint32_t right = uint32_t(nodes_.size());
    self(self, first + half, count - half);
    nodes_[index] = {Union(nodes_[index + 1].box, nodes_[right].box), right, 0};
  };
  build(build, 0, uint32_t(n));
  order_.resize(n);
  for (size_t k = 0; k < n; ++k) order_[k] = items[k].id;
}

}  // namespace csrbf::metric_internal
