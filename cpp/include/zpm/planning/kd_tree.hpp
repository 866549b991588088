/// @file
/// Exact nearest neighbours in Euclidean coordinates: a k-d tree behind OMPL's
/// NearestNeighbors interface, for the planners' trees over joint angles.
#pragma once

#include <ompl/datastructures/NearestNeighbors.h>
#include <ompl/util/Exception.h>

#include <algorithm>
#include <cstddef>
#include <functional>
#include <limits>
#include <numeric>
#include <utility>
#include <vector>

namespace zpm {

/**
   Nearest neighbours by the Euclidean distance between the coordinates
   `coordinates(element)` gives (`dimension` doubles that do not change while
   the element is held), for elements added one at a time. The distance
   function of the interface is not called: the structure is for state spaces
   whose distance is this one (ompl::base::RealVectorStateSpace's).

   Bentley and Saxe's logarithmic method: the elements lie in static,
   balanced k-d trees of at most kBuffer 2^i elements (the i-th level),
   plus a buffer of the newest fewer than kBuffer, searched one by one; a
   full buffer is merged with the lower levels into the first empty one.
   Adding costs O(log^2 n) amortised, a nearest query O(log^2 n) on spread
   data, and no insertion order unbalances a tree (the planners add vertices
   along curves). Queries are exact; results are sorted nearest first.
   remove() is linear (the planners remove nothing); not thread-safe.
*/
template <typename T>
class NearestNeighborsKdTree : public ompl::NearestNeighbors<T> {
 public:
  using Coordinates = std::function<const double*(const T&)>;

  NearestNeighborsKdTree(int dimension, Coordinates coordinates)
      : dimension_(static_cast<std::size_t>(dimension)), coordinates_(std::move(coordinates)) {
    if (dimension <= 0) throw ompl::Exception("NearestNeighborsKdTree: the dimension must be positive");
  }

  bool reportsSortedResults() const override { return true; }

  void clear() override {
    buffer_ = Level{};
    levels_.clear();
    size_ = 0;
  }

  void add(const T& data) override {
    push(buffer_, data, coordinates_(data));
    ++size_;
    if (buffer_.items.size() >= kBuffer) mergeBuffer();
  }

  void add(const std::vector<T>& data) override {
    for (const T& element : data) add(element);
  }

  bool remove(const T& data) override {
    if (removeFrom(buffer_, data)) return true;
    for (Level& level : levels_)
      if (removeFrom(level, data)) return true;
    return false;
  }

  T nearest(const T& data) const override {
    run(Search{coordinates_(data), 1, std::numeric_limits<double>::infinity(), found_});
    if (found_.empty()) throw ompl::Exception("No elements found in nearest neighbors data structure");
    return found_.front().second;
  }

  void nearestK(const T& data, std::size_t k, std::vector<T>& nbh) const override {
    nbh.clear();
    if (k == 0) return;
    run(Search{coordinates_(data), k, std::numeric_limits<double>::infinity(), found_});
    std::sort_heap(found_.begin(), found_.end(), nearer);
    for (const auto& candidate : found_) nbh.push_back(candidate.second);
  }

  void nearestR(const T& data, double radius, std::vector<T>& nbh) const override {
    nbh.clear();
    run(Search{coordinates_(data), std::numeric_limits<std::size_t>::max(), radius * radius, found_});
    std::sort(found_.begin(), found_.end(), nearer);
    for (const auto& candidate : found_) nbh.push_back(candidate.second);
  }

  std::size_t size() const override { return size_; }

  void list(std::vector<T>& data) const override {
    data.clear();
    data.reserve(size_);
    const auto held = [&](const Level& level) {
      for (std::size_t i = 0; i < level.items.size(); ++i)
        if (!level.removed[i]) data.push_back(level.items[i]);
    };
    held(buffer_);
    for (const Level& level : levels_) held(level);
  }

  /// Elements below which the newest are searched one by one.
  static constexpr std::size_t kBuffer = 32;
  /// Elements per leaf of a static tree.
  static constexpr std::size_t kLeaf = 8;

 private:
  /// A node of a static tree: its elements are [begin, end) of its level, inside the box [lo, hi].
  struct Node {
    std::size_t begin, end;
    int left{-1}, right{-1};  // a leaf if left < 0
  };
  /// The buffer (no nodes) or one static tree, its elements' coordinates row by row.
  struct Level {
    std::vector<T> items;
    std::vector<double> points;
    std::vector<bool> removed;
    std::vector<Node> nodes;
    std::vector<double> boxes;  // per node: lo then hi, dimension_ each
    bool empty() const { return items.empty(); }
  };
  /// A query: the best candidates so far as a max-heap on squared distance, at most `capacity` of them
  /// and within `bound` (squared).
  struct Search {
    Search(const double* query, std::size_t capacity, double bound, std::vector<std::pair<double, T>>& found)
        : x(query), capacity(capacity), bound(bound), found(found) {
      found.clear();
    }
    const double* x;
    std::size_t capacity;
    double bound;
    std::vector<std::pair<double, T>>& found;
    double worst() const { return found.size() < capacity ? bound : found.front().first; }
    void offer(double squared, const T& element) {
      if (found.size() < capacity) {
        if (squared > bound) return;
        found.emplace_back(squared, element);
        std::push_heap(found.begin(), found.end(), nearer);
      } else if (squared < found.front().first) {
        std::pop_heap(found.begin(), found.end(), nearer);
        found.back() = {squared, element};
        std::push_heap(found.begin(), found.end(), nearer);
      }
    }
  };
  static bool nearer(const std::pair<double, T>& a, const std::pair<double, T>& b) { return a.first < b.first; }

  void push(Level& level, const T& element, const double* x) const {
    level.items.push_back(element);
    level.points.insert(level.points.end(), x, x + dimension_);
    level.removed.push_back(false);
  }

  bool removeFrom(Level& level, const T& data) {
    for (std::size_t i = 0; i < level.items.size(); ++i)
      if (!level.removed[i] && level.items[i] == data) {
        level.removed[i] = true;
        --size_;
        return true;
      }
    return false;
  }

  double squaredDistance(const double* a, const double* b) const {
    double sum = 0.0;
    for (std::size_t j = 0; j < dimension_; ++j) sum += (a[j] - b[j]) * (a[j] - b[j]);
    return sum;
  }

  double boxDistance(const Level& level, int node, const double* x) const {
    const double* lo = &level.boxes[2 * dimension_ * static_cast<std::size_t>(node)];
    const double* hi = lo + dimension_;
    double sum = 0.0;
    for (std::size_t j = 0; j < dimension_; ++j) {
      const double out = x[j] < lo[j] ? lo[j] - x[j] : (x[j] > hi[j] ? x[j] - hi[j] : 0.0);
      sum += out * out;
    }
    return sum;
  }

  void scan(const Level& level, std::size_t begin, std::size_t end, Search& search) const {
    for (std::size_t i = begin; i < end; ++i)
      if (!level.removed[i]) search.offer(squaredDistance(&level.points[i * dimension_], search.x), level.items[i]);
  }

  void descend(const Level& level, int node, Search& search) const {
    const Node& here = level.nodes[static_cast<std::size_t>(node)];
    if (here.left < 0) return scan(level, here.begin, here.end, search);
    double near = boxDistance(level, here.left, search.x), far = boxDistance(level, here.right, search.x);
    int first = here.left, second = here.right;
    if (far < near) std::swap(near, far), std::swap(first, second);
    if (near <= search.worst()) descend(level, first, search);
    if (far <= search.worst()) descend(level, second, search);
  }

  void run(Search&& search) const {
    scan(buffer_, 0, buffer_.items.size(), search);
    for (auto level = levels_.rbegin(); level != levels_.rend(); ++level)  // the largest first: the best bound
      if (!level->empty() && boxDistance(*level, 0, search.x) <= search.worst()) descend(*level, 0, search);
  }

  /// Merges the buffer and the levels below the first empty one into it, without the removed elements.
  void mergeBuffer() {
    Level merged;
    const auto take = [&](Level& level) {
      for (std::size_t k = 0; k < level.items.size(); ++k)
        if (!level.removed[k]) push(merged, level.items[k], &level.points[k * dimension_]);
      level = Level{};
    };
    take(buffer_);
    std::size_t i = 0;
    for (; i < levels_.size() && !levels_[i].empty(); ++i) take(levels_[i]);
    if (i == levels_.size()) levels_.emplace_back();
    levels_[i] = build(std::move(merged));
  }

  /// A balanced tree over the elements of `elements`: median splits along the widest side of each box.
  Level build(Level elements) const {
    const std::size_t count = elements.items.size();
    std::vector<std::size_t> order(count);
    std::iota(order.begin(), order.end(), std::size_t{0});
    Level level;
    level.nodes.reserve(2 * (count / kLeaf + 1));
    level.boxes.reserve(level.nodes.capacity() * 2 * dimension_);
    buildNode(elements, order, 0, count, level);
    level.items.reserve(count);
    level.points.reserve(count * dimension_);
    for (std::size_t k : order) push(level, elements.items[k], &elements.points[k * dimension_]);
    return level;
  }

  int buildNode(const Level& elements, std::vector<std::size_t>& order, std::size_t begin, std::size_t end,
                Level& level) const {
    const int node = static_cast<int>(level.nodes.size());
    level.nodes.push_back({begin, end});
    const std::size_t box = level.boxes.size();
    level.boxes.resize(box + 2 * dimension_);
    double* lo = &level.boxes[box];
    double* hi = lo + dimension_;
    std::fill(lo, hi, std::numeric_limits<double>::infinity());
    std::fill(hi, hi + dimension_, -std::numeric_limits<double>::infinity());
    for (std::size_t i = begin; i < end; ++i)
      for (std::size_t j = 0; j < dimension_; ++j) {
        const double v = elements.points[order[i] * dimension_ + j];
        lo[j] = std::min(lo[j], v);
        hi[j] = std::max(hi[j], v);
      }
    std::size_t widest = 0;
    for (std::size_t j = 1; j < dimension_; ++j)
      if (hi[j] - lo[j] > hi[widest] - lo[widest]) widest = j;
    if (end - begin <= kLeaf || hi[widest] <= lo[widest]) return node;
    const std::size_t middle = begin + (end - begin) / 2;
    std::nth_element(order.begin() + static_cast<std::ptrdiff_t>(begin), order.begin() + static_cast<std::ptrdiff_t>(middle),
                     order.begin() + static_cast<std::ptrdiff_t>(end), [&](std::size_t a, std::size_t b) {
                       return elements.points[a * dimension_ + widest] < elements.points[b * dimension_ + widest];
                     });
    const int left = buildNode(elements, order, begin, middle, level);
    const int right = buildNode(elements, order, middle, end, level);
    level.nodes[static_cast<std::size_t>(node)].left = left;
    level.nodes[static_cast<std::size_t>(node)].right = right;
    return node;
  }

  std::size_t dimension_;
  Coordinates coordinates_;
  Level buffer_;
  std::vector<Level> levels_;  ///< levels_[i]: empty, or a static tree of at most kBuffer 2^i elements
  std::size_t size_{0};
  mutable std::vector<std::pair<double, T>> found_;  ///< the query under way's candidates (no allocation per query)
};

}  // namespace zpm
