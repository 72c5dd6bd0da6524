#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "react/core/ids.hpp"
#include "react/formation/result.hpp"

// Formation structure generation (paper Sec. II-B): the classical interlaced (staggered) scheme
// with uniform longitudinal spacing, as many columns as the navigable width holds, the robots
// allocated uniformly and symmetrically across the columns.
//
// Layout convention (formation frame: x forward along the reference path, y to the left):
//
//  - Columns c = 0 .. C-1 from left to right, at y_c = ((C-1)/2 - c) * lateral_spacing.
//  - Rows k = 0, 1, 2, ... from front to back, at x_k = x_0 - k * longitudinal_spacing.
//    A column occupies every other row: adjacent columns are staggered by one row
//    (longitudinal_spacing), so consecutive robots of one column are 2 * longitudinal_spacing
//    apart. This is the meaning of the scenario's formation.longitudinal_spacing ("between
//    consecutive (interlaced) rows"): pass it through unchanged.
//  - Column counts differ by at most one. With N = q C + r, r columns get q + 1 robots, chosen
//    from the centre outwards in mirror pairs (c, C-1-c); with C odd and r odd the centre column
//    takes one of them. The y offsets are then symmetric about the x axis, except when C is even
//    and r odd (e.g. 7 robots in 2 columns), where the one unpaired extra robot goes to the left
//    column of the next free pair (so column C/2 - 1 when r = 1).
//  - The columns of one parity lead (start at row 0), the others start at row 1. The leading
//    parity is that of the first column, from the centre outwards (centre, or left of centre,
//    first), holding the most robots; e.g. 7 robots in 3 columns: 2 | 3 | 2 with the centre
//    column at rows 0, 2, 4 and the outer ones at rows 1, 3.
//  - The virtual centre (origin) is the centre of the slots' bounding box: the front row is at
//    x = +length/2, the back row at -length/2, the outer columns at y = +-span/2.
//  - Slots are ordered front to back (by row), then left to right (by column).
//
// Spacing: no two slots are closer than min(2 * longitudinal_spacing (same column),
// hypot(lateral_spacing, longitudinal_spacing) (adjacent columns), 2 * lateral_spacing (same
// row, >= 3 columns)), hence never closer than min(lateral_spacing, 2 * longitudinal_spacing).
namespace react::formation {

// Scenario formation.* and the vehicle's width.
struct InterlacedOptions {
  double lateral_spacing = 0.6;       // between adjacent columns [m], finite, > 0; default 0.6
  double longitudinal_spacing = 0.3;  // between consecutive interlaced rows [m], finite, > 0;
                                      //   default 0.3 (robots of one column: twice that)
  double robot_width = 0.19;          // vehicle dimensions.width [m], finite, > 0; default 0.19
  double safety_margin = 0.1;         // on each side when fitting columns into the width [m],
                                      //   finite, >= 0; default 0.1
  int max_columns = static_cast<int>(kMaxRobots);  // cap on the column count, >= 1; default
                                                   //   256 (no cap beyond the robot count)
};

// Error::kInvalidArgument naming the first bad option, or nothing.
std::optional<Error> validate(const InterlacedOptions& options);

// One target position of the formation structure.
struct InterlacedSlot {
  Eigen::Vector2d offset = Eigen::Vector2d::Zero();  // formation frame, see the convention [m]
  int column = 0;                                    // 0 = leftmost (largest y)
  int row = 0;                                       // 0 = front row

  bool operator==(const InterlacedSlot&) const = default;
};

struct InterlacedLayout {
  int columns = 0;
  std::vector<int> column_counts;     // robots per column, left to right
  std::vector<InterlacedSlot> slots;  // front to back, then left to right
  double length = 0.0;                // x extent of the slot positions (front row to back row) [m]
  double span = 0.0;  // y extent of the slot positions: (columns - 1) * lateral_spacing [m]

  // The slot offsets as one column per slot, in slot order (desired positions for
  // FormationError).
  Eigen::Matrix2Xd offsets() const;

  bool operator==(const InterlacedLayout&) const = default;
};

class InterlacedGenerator {
 public:
  explicit InterlacedGenerator(const InterlacedOptions& options = {}) : options_(options) {}

  const InterlacedOptions& options() const { return options_; }

  // The width that `columns` columns need:
  //   (columns - 1) * lateral_spacing + robot_width + 2 * safety_margin.
  double required_width(int columns) const;

  // The most columns that fit: the largest C with required_width(C) <= navigable_width (to
  // within 1e-9 m), capped by num_robots and max_columns. Errors: kNoRobots (num_robots < 1),
  // kInvalidArgument (bad option, non-finite or negative width), kTooNarrow (not even one
  // column fits).
  Result<int> fit_columns(int num_robots, double navigable_width) const;

  // The interlaced layout of num_robots robots in `columns` columns (see the convention).
  // Errors: kNoRobots, kInvalidArgument (bad option, columns < 1, > num_robots or > max_columns).
  Result<InterlacedLayout> layout(int num_robots, int columns) const;

  // fit_columns() then layout().
  Result<InterlacedLayout> generate(int num_robots, double navigable_width) const;

  // The layout's length (front row to back row) without building it; same errors as layout().
  Result<double> length(int num_robots, int columns) const;

 private:
  InterlacedOptions options_;
};

}  // namespace react::formation
