#include "react/formation/interlaced.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "errors.hpp"

namespace react::formation {
namespace {

// Tolerance of the width comparison [m]: a width that equals required_width(C) up to rounding
// holds C columns.
constexpr double kWidthTolerance = 1e-9;

using detail::format;
using detail::invalid;

std::optional<Error> check_robots(int num_robots) {
  if (num_robots < 1) {
    return Error{ErrorCode::kNoRobots,
                 "formation: the number of robots must be >= 1, got " + std::to_string(num_robots)};
  }
  return std::nullopt;
}

// Column counts and the row of each column's first robot (0 or 1) for N robots in C columns.
struct ColumnPlan {
  std::vector<int> counts;
  std::vector<int> first_row;
  int back_row = 0;
};

// Columns ordered from the centre outwards, in mirror pairs, left before right:
// C odd: m, m-1, m+1, m-2, m+2, ...; C even: C/2-1, C/2, C/2-2, C/2+1, ...
std::vector<int> centre_out(int columns) {
  std::vector<int> order;
  order.reserve(static_cast<std::size_t>(columns));
  int left = (columns - 1) / 2;
  int right = columns / 2;
  if (left == right) {
    order.push_back(left);
    --left;
    ++right;
  }
  for (; left >= 0; --left, ++right) {
    order.push_back(left);
    order.push_back(right);
  }
  return order;
}

ColumnPlan plan_columns(int num_robots, int columns) {
  ColumnPlan plan;
  const int base = num_robots / columns;
  int extra = num_robots % columns;
  plan.counts.assign(static_cast<std::size_t>(columns), base);
  const std::vector<int> order = centre_out(columns);
  std::size_t next = 0;
  if (columns % 2 == 1) {
    // The centre column takes an extra robot only if their number is odd; the others go in
    // mirror pairs.
    if (extra % 2 == 1) {
      ++plan.counts[static_cast<std::size_t>(order[0])];
      --extra;
    }
    next = 1;
  }
  for (; extra > 0; ++next, --extra) {
    ++plan.counts[static_cast<std::size_t>(order[next])];
  }
  // The leading parity: that of the first column, centre outwards, with the most robots.
  const int most = *std::max_element(plan.counts.begin(), plan.counts.end());
  int leading = order[0];
  for (const int c : order) {
    if (plan.counts[static_cast<std::size_t>(c)] == most) {
      leading = c;
      break;
    }
  }
  plan.first_row.resize(static_cast<std::size_t>(columns));
  for (int c = 0; c < columns; ++c) {
    const auto i = static_cast<std::size_t>(c);
    plan.first_row[i] = (c % 2 == leading % 2) ? 0 : 1;
    plan.back_row = std::max(plan.back_row, plan.first_row[i] + 2 * (plan.counts[i] - 1));
  }
  return plan;
}

}  // namespace

std::optional<Error> validate(const InterlacedOptions& options) {
  const auto positive = [](double value) { return std::isfinite(value) && value > 0.0; };
  if (!positive(options.lateral_spacing)) {
    return invalid("formation: lateral_spacing must be finite and > 0, got " +
                   format(options.lateral_spacing));
  }
  if (!positive(options.longitudinal_spacing)) {
    return invalid("formation: longitudinal_spacing must be finite and > 0, got " +
                   format(options.longitudinal_spacing));
  }
  if (!positive(options.robot_width)) {
    return invalid("formation: robot_width must be finite and > 0, got " +
                   format(options.robot_width));
  }
  if (!std::isfinite(options.safety_margin) || options.safety_margin < 0.0) {
    return invalid("formation: safety_margin must be finite and >= 0, got " +
                   format(options.safety_margin));
  }
  if (options.max_columns < 1) {
    return invalid("formation: max_columns must be >= 1, got " +
                   std::to_string(options.max_columns));
  }
  return std::nullopt;
}

Eigen::Matrix2Xd InterlacedLayout::offsets() const {
  Eigen::Matrix2Xd result(2, static_cast<Eigen::Index>(slots.size()));
  for (std::size_t i = 0; i < slots.size(); ++i) {
    result.col(static_cast<Eigen::Index>(i)) = slots[i].offset;
  }
  return result;
}

double InterlacedGenerator::required_width(int columns) const {
  return (columns - 1) * options_.lateral_spacing + options_.robot_width +
         2.0 * options_.safety_margin;
}

Result<int> InterlacedGenerator::fit_columns(int num_robots, double navigable_width) const {
  if (auto error = validate(options_)) {
    return *error;
  }
  if (auto error = check_robots(num_robots)) {
    return *error;
  }
  if (std::isnan(navigable_width) || navigable_width < 0.0 || std::isinf(navigable_width)) {
    return invalid("formation: the navigable width must be finite and >= 0, got " +
                   format(navigable_width));
  }
  const double single = required_width(1);
  if (navigable_width + kWidthTolerance < single) {
    return Error{ErrorCode::kTooNarrow,
                 "formation: the navigable width " + format(navigable_width) +
                     " m does not hold one column (robot_width + 2 * safety_margin = " +
                     format(single) + " m)"};
  }
  const int cap = std::min(num_robots, options_.max_columns);
  // (C - 1) * lateral_spacing <= width - single, compared in double before any conversion.
  const double more =
      std::floor((navigable_width - single + kWidthTolerance) / options_.lateral_spacing);
  if (more >= static_cast<double>(cap - 1)) {
    return cap;
  }
  return 1 + static_cast<int>(more);
}

Result<double> InterlacedGenerator::length(int num_robots, int columns) const {
  if (auto error = validate(options_)) {
    return *error;
  }
  if (auto error = check_robots(num_robots)) {
    return *error;
  }
  if (columns < 1 || columns > num_robots || columns > options_.max_columns) {
    return invalid("formation: the number of columns must be in [1, min(robots = " +
                   std::to_string(num_robots) + ", max_columns = " +
                   std::to_string(options_.max_columns) + ")], got " + std::to_string(columns));
  }
  return plan_columns(num_robots, columns).back_row * options_.longitudinal_spacing;
}

Result<InterlacedLayout> InterlacedGenerator::layout(int num_robots, int columns) const {
  const Result<double> checked = length(num_robots, columns);
  if (!checked) {
    return checked.error();
  }
  const ColumnPlan plan = plan_columns(num_robots, columns);
  const double h = options_.longitudinal_spacing;
  InterlacedLayout result;
  result.columns = columns;
  result.column_counts = plan.counts;
  result.length = plan.back_row * h;
  result.span = (columns - 1) * options_.lateral_spacing;
  result.slots.reserve(static_cast<std::size_t>(num_robots));
  // Row by row, left to right: the slot order.
  for (int row = 0; row <= plan.back_row; ++row) {
    for (int c = 0; c < columns; ++c) {
      const auto i = static_cast<std::size_t>(c);
      const int k = row - plan.first_row[i];
      if (k < 0 || k % 2 != 0 || k / 2 >= plan.counts[i]) {
        continue;
      }
      InterlacedSlot slot;
      slot.column = c;
      slot.row = row;
      slot.offset.x() = 0.5 * result.length - row * h;
      slot.offset.y() = (0.5 * (columns - 1) - c) * options_.lateral_spacing;
      result.slots.push_back(slot);
    }
  }
  return result;
}

Result<InterlacedLayout> InterlacedGenerator::generate(int num_robots,
                                                       double navigable_width) const {
  const Result<int> columns = fit_columns(num_robots, navigable_width);
  if (!columns) {
    return columns.error();
  }
  return layout(num_robots, columns.value());
}

}  // namespace react::formation
