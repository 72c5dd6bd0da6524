#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <vector>

#include "react/core/obstacles.hpp"
#include "react/core/occupancy_grid.hpp"
#include "react/core/result.hpp"
#include "react/core/time.hpp"
#include "react/formation/column_selector.hpp"
#include "react/formation/route_reference.hpp"

// The navigable width across the route (paper Sec. II-B: the formation structure follows "the
// navigable area"). At arc length s the line through the route point perpendicular to the
// tangent is sampled both ways up to max_half_width; a sample is blocked if it lies in an
// occupied grid cell (value >= occupied_threshold; unknown cells and points outside the map
// count as occupied unless told otherwise), in a tracked obstacle's disc predicted with constant
// velocity to the time the formation gets there, or in a static disc. The free interval is the
// run of free samples around the route point; if the route point itself is blocked, the widest
// free run on the line (so that an obstacle on the centre line leaves the wider side); every
// free run is given too (WidthAt::free), for the side of an obstacle that suits what follows.
// Bounds lie half a sample beyond the last free samples, so the width is exact to one sample.
namespace react::manager {

// The formation reference lives with the formation (the agents and the simulator read it from
// react/formation too); the manager owns the one that moves.
using formation::RouteReference;

// A static obstacle: a disc (radius 0 for a point).
struct DiscObstacle {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  double radius = 0.0;  // [m], finite, >= 0
};

struct NavigableWidthOptions {
  double max_half_width = 2.5;           // how far each way the line is sampled [m], > 0
  std::uint8_t occupied_threshold = 50;  // grid cells >= this are occupied (0..100); default 50
  bool unknown_is_occupied = true;       // OccupancyGrid::kUnknown cells block; default true
  std::optional<double> sample_step;     // along the line [m], > 0; default: a quarter of the
                                         //   grid resolution, 0.01 m without a grid
  std::vector<DiscObstacle> static_obstacles;  // world frame; default none
};

// The free interval across the route at one arc length.
struct WidthAt {
  double s = 0.0;              // absolute arc length along the route [m]
  double width = 0.0;          // left + right [m]
  double left = 0.0;           // free extent to the left of the route point (may be < 0 when
                               //   the route point is blocked and the free run lies right) [m]
  double right = 0.0;          // free extent to the right (likewise) [m]
  double center_offset = 0.0;  // lateral offset of the interval's centre, positive left [m]
  // Every free run on the line, ascending, [lo, hi] positive left (the interval, [-right, left],
  // among them).
  std::vector<formation::LateralInterval> free;
};

// What profile() samples: relative arc lengths from `from` to `to` every `step`, relative to
// the formation's front at absolute arc length `front`; the sample at relative s >= 0 is
// evaluated at the time the front gets there, now + s / speed (obstacles moving meanwhile).
struct ProfileRequest {
  double front = 0.0;  // absolute arc length of the formation's front [m]
  double from = 0.0;   // first relative s [m] (e.g. minus the formation length: beside it)
  double to = 3.0;     // last relative s [m] (the lookahead), >= from
  double step = 0.1;   // [m], > 0
  TimeNs now = 0;
  double speed = 0.0;  // [m/s], > 0 (the reference speed)
};

class NavigableWidth {
 public:
  explicit NavigableWidth(const RouteReference& route, NavigableWidthOptions options = {});

  const NavigableWidthOptions& options() const { return options_; }

  // The free interval at absolute arc length s (points beyond the route's ends extrapolated
  // along its first or last segment), tracked obstacles predicted to `when`. grid and obstacles
  // may be null. Errors: bad options, a malformed grid (resolution, size), a non-finite
  // tracked obstacle or static disc.
  Result<WidthAt> at(double s, TimeNs when, const OccupancyGrid* grid,
                     const TrackedObstacles* obstacles) const;

  // WidthSample list (s relative to the front, as formation::ColumnSelector expects; the free
  // interval's width and center_offset, and every free run, for
  // formation::lateral_shift_ranges). The last
  // sample is at exactly `to`. Arc lengths beyond the route's ends are measured at the end
  // points (the formation waits before the start and stops at the end). Errors: those of at(), bad
  // request.
  Result<std::vector<formation::WidthSample>> profile(const ProfileRequest& request,
                                                      const OccupancyGrid* grid,
                                                      const TrackedObstacles* obstacles) const;

 private:
  RouteReference route_;
  NavigableWidthOptions options_;
};

}  // namespace react::manager
