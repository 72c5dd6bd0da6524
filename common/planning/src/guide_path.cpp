#include "react/planning/guide_path.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace react::planning {
namespace {

const GuidePathOptions& validated(const GuidePathOptions& o) {
  if (!std::isfinite(o.cell) || !(o.cell > 0.0)) {
    throw std::invalid_argument("GuidePathSearch: cell must be finite and > 0");
  }
  if (!std::isfinite(o.margin) || o.margin < 0.0) {
    throw std::invalid_argument("GuidePathSearch: margin must be finite and >= 0");
  }
  if (!std::isfinite(o.clearance)) {
    throw std::invalid_argument("GuidePathSearch: clearance must be finite");
  }
  if (o.max_cells_per_side < 2 || o.max_cells_per_side > 10000) {
    throw std::invalid_argument("GuidePathSearch: max_cells_per_side must be in [2, 10000]");
  }
  return o;
}

// The open list's heap order: the smallest (f, cell) on top.
constexpr std::greater<> kHeapOrder{};

}  // namespace

bool segment_near_points(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                         std::span<const Eigen::Vector2d> points, double radius) {
  const Eigen::Vector2d chord = b - a;
  const double chord_sq = chord.squaredNorm();
  for (const Eigen::Vector2d& q : points) {
    const double f = chord_sq > 0.0 ? std::clamp((q - a).dot(chord) / chord_sq, 0.0, 1.0) : 0.0;
    if ((a + f * chord - q).squaredNorm() < radius * radius) return true;
  }
  return false;
}

void resample_polyline(std::span<const Eigen::Vector2d> path,
                       Eigen::Ref<Eigen::Matrix2Xd> interior) {
  if (path.empty()) return;
  if (path.size() == 1) {
    interior.colwise() = path.front();
    return;
  }
  double length = 0.0;
  for (std::size_t k = 1; k < path.size(); ++k) length += (path[k] - path[k - 1]).norm();
  const int m = static_cast<int>(interior.cols()) + 1;
  std::size_t segment = 1;
  double done = 0.0;  // arc length at path[segment - 1]
  for (int k = 1; k < m; ++k) {
    const double target = length * k / m;
    while (segment + 1 < path.size() &&
           done + (path[segment] - path[segment - 1]).norm() < target) {
      done += (path[segment] - path[segment - 1]).norm();
      ++segment;
    }
    const Eigen::Vector2d a = path[segment - 1];
    const Eigen::Vector2d b = path[segment];
    const double span = (b - a).norm();
    const double f = span > 1e-12 ? std::clamp((target - done) / span, 0.0, 1.0) : 0.0;
    interior.col(k - 1) = (1.0 - f) * a + f * b;
  }
}

GuidePathSearch::GuidePathSearch(const GuidePathOptions& options) : options_(validated(options)) {}

int GuidePathSearch::index(const Eigen::Vector2d& p) const {
  const double cell = options_.cell;
  const int i = std::clamp(static_cast<int>(std::lround((p.x() - lo_.x()) / cell)), 0, nx_ - 1);
  const int j = std::clamp(static_cast<int>(std::lround((p.y() - lo_.y()) / cell)), 0, ny_ - 1);
  return j * nx_ + i;
}

Eigen::Vector2d GuidePathSearch::centre(int k) const {
  return Eigen::Vector2d(lo_.x() + (k % nx_) * options_.cell, lo_.y() + (k / nx_) * options_.cell);
}

void GuidePathSearch::rasterise(std::span<const Eigen::Vector2d> points) {
  // Blocked: closer than the clearance to a point (each point's disc rasterised).
  const double cell = options_.cell;
  const double r = options_.clearance;
  blocked_.assign(static_cast<std::size_t>(nx_ * ny_), 0);
  const int reach = static_cast<int>(std::ceil(r / cell));
  for (const Eigen::Vector2d& q : points) {
    if (!q.allFinite()) continue;
    const int ci = static_cast<int>(std::lround((q.x() - lo_.x()) / cell));
    const int cj = static_cast<int>(std::lround((q.y() - lo_.y()) / cell));
    for (int j = std::max(0, cj - reach); j <= std::min(ny_ - 1, cj + reach); ++j) {
      for (int i = std::max(0, ci - reach); i <= std::min(nx_ - 1, ci + reach); ++i) {
        const Eigen::Vector2d c(lo_.x() + i * cell, lo_.y() + j * cell);
        if ((c - q).squaredNorm() < r * r) blocked_[static_cast<std::size_t>(j * nx_ + i)] = 1;
      }
    }
  }
  // `from` may already be inside the grown discs (and the goal, when it was not moved out of
  // them): those cells stay usable.
  blocked_[static_cast<std::size_t>(start_)] = 0;
  blocked_[static_cast<std::size_t>(goal_)] = 0;
}

bool GuidePathSearch::find_cells() {
  // A*, 8-connected, Euclidean costs and heuristic.
  const auto n = static_cast<std::size_t>(nx_ * ny_);
  const double cell = options_.cell;
  cost_.assign(n, std::numeric_limits<double>::infinity());
  parent_.assign(n, -1);
  open_.clear();
  const Eigen::Vector2d goal_centre = centre(goal_);
  cost_[static_cast<std::size_t>(start_)] = 0.0;
  open_.emplace_back((centre(start_) - goal_centre).norm(), start_);
  std::push_heap(open_.begin(), open_.end(), kHeapOrder);
  while (!open_.empty()) {
    std::pop_heap(open_.begin(), open_.end(), kHeapOrder);
    const auto [f, k] = open_.back();
    open_.pop_back();
    if (k == goal_) return true;
    const double g = cost_[static_cast<std::size_t>(k)];
    if (f > g + (centre(k) - goal_centre).norm() + 1e-9) continue;  // stale entry
    const int i = k % nx_;
    const int j = k / nx_;
    for (int dj = -1; dj <= 1; ++dj) {
      for (int di = -1; di <= 1; ++di) {
        if ((di == 0 && dj == 0) || i + di < 0 || i + di >= nx_ || j + dj < 0 || j + dj >= ny_) {
          continue;
        }
        const int m = (j + dj) * nx_ + (i + di);
        if (blocked_[static_cast<std::size_t>(m)] != 0) continue;
        const double next = g + cell * ((di != 0 && dj != 0) ? std::numbers::sqrt2 : 1.0);
        if (next < cost_[static_cast<std::size_t>(m)]) {
          cost_[static_cast<std::size_t>(m)] = next;
          parent_[static_cast<std::size_t>(m)] = k;
          open_.emplace_back(next + (centre(m) - goal_centre).norm(), m);
          std::push_heap(open_.begin(), open_.end(), kHeapOrder);
        }
      }
    }
  }
  return false;
}

bool GuidePathSearch::free_line(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const {
  // The ends may lie in blocked cells: the line from or to them is checked only between its
  // ends (and the cells of `from` and `to` are free).
  const int steps = static_cast<int>(std::ceil((b - a).norm() / (0.5 * options_.cell)));
  for (int k = 1; k < steps; ++k) {
    const int c = index(a + (b - a) * (static_cast<double>(k) / steps));
    if (c != start_ && c != goal_ && blocked_[static_cast<std::size_t>(c)] != 0) return false;
  }
  return true;
}

void GuidePathSearch::pull_string(std::vector<Eigen::Vector2d>& path) const {
  // From each kept vertex straight to the farthest one in free line of sight.
  std::size_t kept = 0;
  for (std::size_t k = 0; k + 1 < path.size();) {
    std::size_t next = path.size() - 1;
    while (next > k + 1 && !free_line(path[k], path[next])) --next;
    path[++kept] = path[next];
    k = next;
  }
  path.resize(kept + 1);
}

bool GuidePathSearch::search(const Eigen::Vector2d& from, const Eigen::Vector2d& to,
                             std::span<const Eigen::Vector2d> points,
                             std::vector<Eigen::Vector2d>& path) {
  path.clear();
  const double cell = options_.cell;
  // Only when the straight line is blocked: elsewhere the straight line is the guide.
  if (points.empty() || !segment_near_points(from, to, points, options_.clearance)) return false;
  // The search box: the two ends plus the margin, at most max_cells_per_side on a side.
  const Eigen::Vector2d lo = from.cwiseMin(to).array() - options_.margin;
  const Eigen::Vector2d hi = from.cwiseMax(to).array() + options_.margin;
  const double nx = std::ceil((hi.x() - lo.x()) / cell) + 1.0;
  const double ny = std::ceil((hi.y() - lo.y()) / cell) + 1.0;
  const auto side = static_cast<double>(options_.max_cells_per_side);
  if (!(nx >= 2.0 && ny >= 2.0 && nx <= side && ny <= side)) return false;
  lo_ = lo;
  nx_ = static_cast<int>(nx);
  ny_ = static_cast<int>(ny);
  start_ = index(from);
  goal_ = index(to);
  rasterise(points);
  if (!find_cells()) return false;

  // The cells, `from` to `to` (the end points exact), then string pulling.
  for (int k = parent_[static_cast<std::size_t>(goal_)]; k >= 0 && k != start_;
       k = parent_[static_cast<std::size_t>(k)]) {
    path.push_back(centre(k));
  }
  path.push_back(from);
  std::reverse(path.begin(), path.end());
  path.push_back(to);
  pull_string(path);
  double length = 0.0;
  for (std::size_t k = 1; k < path.size(); ++k) length += (path[k] - path[k - 1]).norm();
  if (length < (to - from).norm() + 0.5 * cell) {
    path.clear();
    return false;
  }
  return true;
}

}  // namespace react::planning
