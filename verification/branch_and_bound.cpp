#include "verification/branch_and_bound.hpp"

#include "common/interrupt.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <thread>

namespace auvform {
namespace verification {
namespace {

using Clock = std::chrono::steady_clock;

struct Node {
  Box box;
  int depth{0};
  int first_child{-1};  // the two children are first_child, first_child + 1
  int split_dim{-1};
  char kind{0};         // 0 pending, or a LeafKind letter
  bool evaluated{false};
  bool loose{false};    // proved, but with a slack far below the midpoint's
  BoxVerdict verdict;
};

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

int WidestRelative(const Box& box, const Box& domain) {
  int best = -1;
  double best_ratio = -1.0;
  for (std::size_t d = 0; d < box.size(); ++d) {
    const double scale = domain[d].width() > 0 ? domain[d].width() : 1.0;
    const double ratio = box[d].width() / scale;
    if (ratio > best_ratio && CanSplit(box, static_cast<int>(d))) {
      best_ratio = ratio;
      best = static_cast<int>(d);
    }
  }
  return best;
}

bool AllSidesBelow(const Box& box, double width) {
  for (const Interval& side : box) {
    if (side.width() >= width) return false;
  }
  return true;
}


/// Evaluates one node: the predicate, then the tangent handler on unknown boxes.
void EvaluateNode(const Predicate& predicate, double tightness, Node* node) {
  node->evaluated = true;
  node->verdict = predicate.evaluate(node->box);
  if (node->verdict.value == Tribool::kTrue) {
    node->kind = 'T';
    if (tightness > 0.0 && predicate.point_slack && std::isfinite(node->verdict.slack)) {
      node->loose = node->verdict.slack < tightness * predicate.point_slack(Midpoint(node->box));
    }
  } else if (node->verdict.value == Tribool::kFalse) {
    node->kind = 'F';
  } else if (predicate.tangent) {
    if (auto t = predicate.tangent(node->box); t && t->value == Tribool::kTrue) {
      node->verdict = *t;
      node->kind = 'H';
    }
  }
}

class Search {
 public:
  Search(const Box& domain, const Predicate& predicate, const BnbOptions& options)
      : domain_(domain), predicate_(predicate), options_(options), start_(Clock::now()) {
    nodes_.push_back({domain, 0});
    const auto own = start_ + std::chrono::duration_cast<Clock::duration>(
                                  std::chrono::duration<double>(std::max(0.0, options.time_budget)));
    end_ = options.deadline ? std::min(own, *options.deadline) : own;
  }

  BnbResult Run();

 private:
  void EvaluateLevel(const std::vector<int>& level);
  std::vector<int> Expand(const std::vector<int>& level);
  void TryWitness(int index);
  void Progress(std::size_t pending);
  BnbResult Collect();

  const Box& domain_;
  const Predicate& predicate_;
  const BnbOptions& options_;
  Clock::time_point start_;
  Clock::time_point end_;  // own time budget or the shared deadline, whichever is first
  std::vector<Node> nodes_;
  std::optional<Witness> witness_;
  long evaluations_{0};
  int parallel_levels_{0};
  bool exhausted_{false};
  double last_progress_{0.0};
};

void Search::EvaluateLevel(const std::vector<int>& level) {
  std::atomic<std::size_t> next{0};
  std::atomic<bool> out_of_time{false};
  auto worker = [&]() {
    for (std::size_t i = next++; i < level.size(); i = next++) {
      // Ctrl-C ends the search like the time budget (common/interrupt.hpp).
      if (out_of_time.load() || Clock::now() >= end_ || InterruptRequested()) {
        out_of_time = true;
        continue;  // left pending: becomes undecided
      }
      EvaluateNode(predicate_, options_.slack_tightness, &nodes_[static_cast<std::size_t>(level[i])]);
    }
  };
  const int threads = level.size() < 16 ? 1 : std::max(1, options_.threads);
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  if (threads > 1) ++parallel_levels_;
  worker();
  for (auto& th : pool) th.join();
  if (out_of_time) exhausted_ = true;
  for (int index : level) evaluations_ += nodes_[static_cast<std::size_t>(index)].evaluated;
}

void Search::TryWitness(int index) {
  if (witness_) return;
  Node& node = nodes_[static_cast<std::size_t>(index)];
  const Point mid = Midpoint(node.box);
  if (node.kind != 'F' && (!predicate_.point_slack || !(predicate_.point_slack(mid) < 0.0))) {
    return;
  }
  witness_ = ConfirmWitness(predicate_, mid);
  if (witness_ && node.kind != 'F' && witness_->reason.empty()) {
    witness_->reason = kUndecidedWitnessReason;
  }
}

std::vector<int> Search::Expand(const std::vector<int>& level) {
  std::vector<int> next;
  for (int index : level) {
    Node& node = nodes_[static_cast<std::size_t>(index)];
    if (node.kind == 'F') TryWitness(index);
    if (node.kind == 'T' && node.loose && !exhausted_ && node.depth < options_.max_depth) {
      node.kind = 0;  // split a loosely proved box once more; it stays proved if it cannot be
    }
    if (node.kind != 0) continue;
    const bool evaluated = node.evaluated;
    const int dim = predicate_.split_dimension ? predicate_.split_dimension(node.box)
                                               : WidestRelative(node.box, domain_);
    const bool stop = !evaluated || exhausted_ || (witness_ && options_.stop_on_refutation) ||
                      node.depth >= options_.max_depth || dim < 0 || !CanSplit(node.box, dim) ||
                      AllSidesBelow(node.box, options_.min_width) ||
                      static_cast<long>(nodes_.size()) + 2 > options_.max_boxes;
    if (stop && node.loose) {
      node.kind = 'T';
      continue;
    }
    if (stop) {
      node.kind = 'U';
      if (evaluated) TryWitness(index);
      continue;
    }
    auto halves = SplitBox(node.box, dim);
    node.split_dim = dim;
    node.first_child = static_cast<int>(nodes_.size());
    const int depth = node.depth + 1;  // `node` is invalidated by the push_backs below
    nodes_.push_back({std::move(halves.first), depth});
    nodes_.push_back({std::move(halves.second), depth});
    next.push_back(static_cast<int>(nodes_.size()) - 2);
    next.push_back(static_cast<int>(nodes_.size()) - 1);
  }
  if (static_cast<long>(nodes_.size()) + 2 > options_.max_boxes) exhausted_ = true;
  return next;
}

void Search::Progress(std::size_t pending) {
  const double t = Seconds(start_);
  if (t < options_.progress_after || t - last_progress_ < 1.0) return;
  last_progress_ = t;
  std::fprintf(stderr, "auvform verify: %s: %zu boxes, %zu pending, %.1f s\n",
               options_.label.c_str(), nodes_.size(), pending, t);
}

BnbResult Search::Run() {
  for (const Interval& side : domain_) {
    if (!std::isfinite(side.lower()) || !std::isfinite(side.upper())) {
      throw std::invalid_argument("branch and bound needs a bounded domain");
    }
  }
  if (domain_.size() > static_cast<std::size_t>(kMaxTreeDimensions)) {
    throw std::invalid_argument("branch and bound supports at most " + std::to_string(kMaxTreeDimensions) + " dimensions");
  }
  std::vector<int> level{0};
  while (!level.empty()) {
    EvaluateLevel(level);
    level = Expand(level);
    Progress(level.size());
  }
  return Collect();
}

BnbResult Search::Collect() {
  BnbResult r;
  r.domain = domain_;
  r.margin = std::numeric_limits<double>::infinity();
  double widest_undecided = -1.0;
  std::vector<int> stack{0};
  while (!stack.empty()) {
    const Node& node = nodes_[static_cast<std::size_t>(stack.back())];
    stack.pop_back();
    r.max_depth = std::max(r.max_depth, node.depth);
    if (node.first_child >= 0) {
      r.tree.push_back(SplitChar(node.split_dim));
      stack.push_back(node.first_child + 1);
      stack.push_back(node.first_child);
      continue;
    }
    r.tree.push_back(node.kind);
    r.leaves.push_back({node.box, static_cast<LeafKind>(node.kind), node.verdict.slack, node.depth});
    switch (node.kind) {
      case 'T': ++r.proved; r.margin = std::min(r.margin, node.verdict.slack); break;
      case 'H': ++r.tangent; r.margin = std::min(r.margin, node.verdict.slack); break;
      case 'F': ++r.refuted; break;
      default:
        ++r.undecided;
        r.undecided_volume += Volume(node.box);
        if (Volume(node.box) > widest_undecided) {
          widest_undecided = Volume(node.box);
          r.blocking = !node.verdict.blocking.empty() ? node.verdict.blocking
                       : InterruptRequested()       ? kNotEvaluatedTerms[1]
                                                    : kNotEvaluatedTerms[0];
          r.blocking_box = node.box;
        }
    }
  }
  r.witness = witness_;
  r.evaluations = evaluations_;
  r.parallel_levels = parallel_levels_;
  r.budget_exhausted = exhausted_;
  r.seconds = Seconds(start_);
  if (witness_) {
    r.verdict = Verdict::kRefuted;
  } else if (r.undecided == 0 && r.refuted == 0) {
    r.verdict = Verdict::kProved;
  } else {
    r.verdict = Verdict::kInconclusive;
  }
  return r;
}

}  // namespace

Point Midpoint(const Box& box) {
  Point p;
  for (const Interval& side : box) p.push_back(SplitPoint(side.lower(), side.upper()));
  return p;
}

double Volume(const Box& box) {
  double v = 1.0;
  for (const Interval& side : box) v *= side.width();
  return v;
}

std::optional<Witness> ConfirmWitness(const Predicate& predicate, const Point& point) {
  Box box;
  for (double x : point) box.emplace_back(x);
  const BoxVerdict at_point = predicate.evaluate(box);
  if (at_point.value != Tribool::kFalse) return std::nullopt;
  Witness w;
  w.point = point;
  w.float_slack = predicate.point_slack ? predicate.point_slack(point)
                                        : -std::numeric_limits<double>::infinity();
  if (!(w.float_slack < 0.0)) return std::nullopt;  // floating and interval must agree
  w.reason = at_point.blocking;
  return w;
}

BnbResult RunBranchAndBound(const Box& domain, const Predicate& predicate,
                            const BnbOptions& options) {
  if (!predicate.evaluate) throw std::invalid_argument("branch and bound: no predicate");
  Search search(domain, predicate, options);
  return search.Run();
}

}  // namespace verification
}  // namespace auvform
