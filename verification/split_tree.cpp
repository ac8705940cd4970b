#include "verification/split_tree.hpp"

#include <stdexcept>

namespace auvform {
namespace verification {

double SplitPoint(double lo, double hi) { return 0.5 * lo + 0.5 * hi; }

bool CanSplit(const Box& box, int dim) {
  const Interval& side = box[static_cast<std::size_t>(dim)];
  const double mid = SplitPoint(side.lower(), side.upper());
  return side.lower() < mid && mid < side.upper();
}

std::pair<Box, Box> SplitBox(const Box& box, int dim) {
  if (dim < 0 || dim >= static_cast<int>(box.size()) || !CanSplit(box, dim)) {
    throw std::invalid_argument("cannot split dimension " + std::to_string(dim) + " of the box");
  }
  const Interval& side = box[static_cast<std::size_t>(dim)];
  const double mid = SplitPoint(side.lower(), side.upper());
  std::pair<Box, Box> halves{box, box};
  halves.first[static_cast<std::size_t>(dim)] = Interval(side.lower(), mid);
  halves.second[static_cast<std::size_t>(dim)] = Interval(mid, side.upper());
  return halves;
}

std::vector<Leaf> ReplayTree(const Box& domain, const std::string& tree) {
  std::vector<Leaf> leaves;
  struct Frame {
    Box box;
    int depth;
  };
  std::vector<Frame> stack{{domain, 0}};
  std::size_t pos = 0;
  while (!stack.empty()) {
    if (pos >= tree.size()) {
      throw std::invalid_argument("split tree truncated at character " + std::to_string(pos));
    }
    const char c = tree[pos];
    Frame frame = std::move(stack.back());
    stack.pop_back();
    if (SplitDimOf(c) >= 0) {
      const int dim = SplitDimOf(c);
      if (dim >= static_cast<int>(frame.box.size()) || !CanSplit(frame.box, dim)) {
        throw std::invalid_argument("split tree: invalid split '" + std::string(1, c) +
                                    "' at character " + std::to_string(pos));
      }
      auto halves = SplitBox(frame.box, dim);
      stack.push_back({std::move(halves.second), frame.depth + 1});
      stack.push_back({std::move(halves.first), frame.depth + 1});
    } else if (c == 'T' || c == 'H' || c == 'F' || c == 'U') {
      leaves.push_back({std::move(frame.box), static_cast<LeafKind>(c), 0.0, frame.depth});
    } else {
      throw std::invalid_argument("split tree: unknown character '" + std::string(1, c) +
                                  "' at character " + std::to_string(pos));
    }
    ++pos;
  }
  if (pos != tree.size()) {
    throw std::invalid_argument("split tree has " + std::to_string(tree.size() - pos) +
                                " trailing characters after the last leaf");
  }
  return leaves;
}

}  // namespace verification
}  // namespace auvform
