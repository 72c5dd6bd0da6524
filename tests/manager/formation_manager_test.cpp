#include "react/manager/formation_manager.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <optional>
#include <set>
#include <utility>

#include "corridor.hpp"
#include "react/config/scenario.hpp"
#include "react/formation/moving_formation.hpp"
#include "react/manager/from_config.hpp"
#include "react/manager/membership.hpp"

namespace react::manager {
namespace {

using Positions = std::map<RobotId, Eigen::Vector2d>;

// 20 m x 5 m map, route along y = 2.5 from x = 1 at 0.5 m/s. 2.4 m wide, except a 1.6 m
// narrowing for x in [8, 11], a short wide part [11, 12], 1.6 m again [12, 13], wide beyond.
OccupancyGrid transition_grid() {
  return test::corridor_grid(20.0, 5.0, 0.05,
                             {{0.0, 8.0, 1.3, 3.7},
                              {8.0, 11.0, 1.7, 3.3},
                              {11.0, 12.0, 1.3, 3.7},
                              {12.0, 13.0, 1.7, 3.3},
                              {13.0, 20.0, 1.3, 3.7}});
}

RouteReference route() { return RouteReference::create({{1.0, 2.5}, {19.0, 2.5}}, 0.5, 0).value(); }

FormationManager manager(const ManagerOptions& options = {}) {
  return FormationManager::create(options, route(), {1, 2, 3, 4, 5, 6, 7}).value();
}

// Scattered starts around the route start, inside the corridor.
Positions scattered() {
  return {{1, {0.3, 2.0}}, {2, {0.9, 3.3}}, {3, {1.5, 1.6}}, {4, {2.1, 2.9}},
          {5, {0.6, 1.5}}, {6, {1.8, 2.2}}, {7, {1.2, 3.0}}};
}

// Every robot exactly on its slot of `f` about the virtual centre at t.
Positions on_slots(const Formation& f, const RouteReference& r, TimeNs t) {
  const Pose2 c = r.pose_at(t);
  Positions p;
  for (const FormationSlot& slot : f.slots) {
    p[slot.robot_id] = c.position + Eigen::Rotation2Dd(c.heading) * slot.offset;
  }
  return p;
}

// A published decision and when.
struct Published {
  double t;
  ManagerDecision decision;
};

// A manager of `options` from the scattered starts, then every 0.5 s to `until` with the robots
// on their slots in `grid` and the tracked obstacles `obstacles_at` gives for t (none without
// it): the formations it publishes after the first. `each` sees every decision.
std::vector<Published> drive_on_slots(
    const ManagerOptions& options, const OccupancyGrid& grid, double until,
    const std::function<void(double, const ManagerDecision&)>& each = {},
    const std::function<TrackedObstacles(double)>& obstacles_at = {}) {
  FormationManager m = manager(options);
  std::vector<Published> published;
  const Result<ManagerDecision> first = m.update(0, scattered(), &grid, nullptr);
  EXPECT_TRUE(first) << first.error().message;
  if (!first) return published;
  Formation current = first->formation;
  for (double t = 0.5; t <= until; t += 0.5) {
    const TimeNs now = from_seconds(t);
    const std::optional<TrackedObstacles> obstacles =
        obstacles_at ? std::optional(obstacles_at(t)) : std::nullopt;
    const Result<ManagerDecision> d =
        m.update(now, on_slots(current, m.route(), now), &grid, obstacles ? &*obstacles : nullptr);
    EXPECT_TRUE(d) << "t = " << t << ": " << d.error().message;
    if (!d) break;
    if (each) each(t, *d);
    if (d->publish) {
      published.push_back({t, *d});
      current = d->formation;
    }
  }
  return published;
}

TEST(FormationManager, InitialFormationIsTheInterlacedLayoutWithConflictFreeSeeds) {
  FormationManager m = manager();
  const OccupancyGrid grid = transition_grid();
  const Positions starts = scattered();
  const ManagerDecision d = m.update(0, starts, &grid, nullptr).value();
  ASSERT_TRUE(d.publish);
  const Formation& f = d.formation;
  EXPECT_EQ(f.id, 1u);
  EXPECT_EQ(f.stamp, 0);
  EXPECT_EQ(f.columns, 3);

  formation::InterlacedGenerator generator(selector_options(m.options()).layout);
  const formation::InterlacedLayout layout = generator.layout(7, 3).value();
  ASSERT_EQ(f.slots.size(), layout.slots.size());
  std::set<RobotId> assigned;
  for (std::size_t j = 0; j < f.slots.size(); ++j) {
    EXPECT_EQ(f.slots[j].offset, layout.slots[j].offset) << "slot " << j;
    assigned.insert(f.slots[j].robot_id);
  }
  EXPECT_EQ(assigned, (std::set<RobotId>{1, 2, 3, 4, 5, 6, 7}));  // each exactly once

  EXPECT_EQ(f.reference_path, m.route().points());
  EXPECT_EQ(f.reference_speed, 0.5);
  EXPECT_EQ(f.reference_time, 0);
  EXPECT_EQ(f.reference_arc_length, 0.0);
  EXPECT_NEAR(f.seed_step, 0.3 / 0.5, 1e-12);  // one row per step at the reference speed

  // Seeds: one per robot, equally long, from the robot (to within half a cell) to its target,
  // and no two robots ever on one cell (the rigid motion of the frame keeps the grid's
  // separation: >= the smaller cell edge).
  ASSERT_EQ(f.seed_paths.size(), 7u);
  const std::size_t length = f.seed_paths.front().waypoints.size();
  EXPECT_EQ(static_cast<int>(length), d.makespan + 1);
  const double half_cell = std::hypot(0.15, 0.3) + 1e-9;
  for (const SeedPath& seed : f.seed_paths) {
    ASSERT_EQ(seed.waypoints.size(), length);
    EXPECT_LE((seed.waypoints.front() - starts.at(seed.robot_id)).norm(), half_cell)
        << "robot " << seed.robot_id;
    const TimeNs arrival = from_seconds(d.makespan * f.seed_step);
    const Positions targets = on_slots(f, m.route(), arrival);
    EXPECT_LE((seed.waypoints.back() - targets.at(seed.robot_id)).norm(), half_cell)
        << "robot " << seed.robot_id;
  }
  for (std::size_t k = 0; k < length; ++k) {
    for (std::size_t a = 0; a < 7; ++a) {
      for (std::size_t b = a + 1; b < 7; ++b) {
        EXPECT_GE((f.seed_paths[a].waypoints[k] - f.seed_paths[b].waypoints[k]).norm(), 0.3 - 1e-9)
            << "step " << k;
      }
    }
  }
  EXPECT_TRUE(m.current().has_value());
}

TEST(FormationManager, ThreeToTwoThroughTheNarrowingAndBackWhenTheWidePartIsLong) {
  FormationManager m = manager();
  const OccupancyGrid grid = transition_grid();
  ManagerDecision first = m.update(0, scattered(), &grid, nullptr).value();
  ASSERT_TRUE(first.publish);

  struct Change {
    double centre_x;
    int columns;
    std::uint32_t id;
  };
  std::vector<Change> changes;
  Formation current = first.formation;
  for (double t = 0.5; t <= 36.0; t += 0.5) {  // 2 Hz, the centre moving 0.25 m per update
    const TimeNs now = from_seconds(t);
    const auto d = m.update(now, on_slots(current, m.route(), now), &grid, nullptr);
    ASSERT_TRUE(d) << "t = " << t << ": " << d.error().message;
    if (d->publish) {
      changes.push_back(
          {m.route().pose_at(now).position.x(), d->formation.columns, d->formation.id});
      EXPECT_GT(d->formation.id, current.id);
      EXPECT_EQ(d->formation.stamp, now);
      EXPECT_NEAR(d->formation.reference_arc_length, m.route().arc_length_at(now), 1e-12);
      current = d->formation;
    } else {
      EXPECT_EQ(d->formation, current);
    }
  }
  // Exactly two changes: 3 -> 2 when the narrowing (x = 8) comes within the lookahead of the
  // front (centre + 0.6 + 2.5), and 2 -> 3 only once the whole two-column formation (1.8 m
  // long) has left the second narrow part (x = 13): the 1 m wide gap at [11, 12] is too short.
  ASSERT_EQ(changes.size(), 2u);
  EXPECT_EQ(changes[0].columns, 2);
  EXPECT_GE(changes[0].centre_x, 4.9 - 0.25);
  EXPECT_LE(changes[0].centre_x, 4.9 + 0.25);
  EXPECT_EQ(changes[1].columns, 3);
  EXPECT_GE(changes[1].centre_x, 13.9 - 1e-9);
  EXPECT_LE(changes[1].centre_x, 13.9 + 0.35);
  EXPECT_EQ(changes[0].id, 2u);
  EXPECT_EQ(changes[1].id, 3u);
}

TEST(FormationManager, NoFlappingWhileTheWidthStays) {
  FormationManager m = manager();
  const OccupancyGrid grid = transition_grid();
  ASSERT_TRUE(m.update(0, scattered(), &grid, nullptr));
  // Hold the centre where the narrowing is just within the lookahead: one change, then none.
  const TimeNs at = from_seconds(8.0);  // centre x = 5
  Formation f = m.update(at, on_slots(*m.current(), m.route(), at), &grid, nullptr)->formation;
  ASSERT_EQ(f.columns, 2);
  for (int i = 0; i < 20; ++i) {
    const auto d = m.update(at, on_slots(f, m.route(), at), &grid, nullptr);
    ASSERT_TRUE(d);
    EXPECT_FALSE(d->publish);
    EXPECT_EQ(d->formation.columns, 2);
  }
}

// A 4 m wide corridor along the route with a box on it, x in [6, 6.6], y in [2.3, 3.0]: the
// free interval beside it, y in [0.5, 2.3] (1.8 m), holds the three columns (1.69 m) only off
// the route. Once the box is within the profile the formation is shifted right as little as
// that allows, every column clear of the box, and once the box is behind it back on the route;
// a formation kept centred would run its middle column into the box.
TEST(FormationManager, AnObstacleOnTheRouteShiftsTheColumnsBesideIt) {
  const OccupancyGrid grid = test::corridor_grid(
      20.0, 5.0, 0.05,
      {{0.0, 6.0, 0.5, 4.5}, {6.0, 6.6, 0.5, 2.3}, {6.0, 6.6, 3.0, 4.5}, {6.6, 20.0, 0.5, 4.5}});
  const ManagerOptions options;
  const double half = 0.5 * options.robot_size + options.safety_margin;
  const auto drive = [&](bool lateral_shift) {
    ManagerOptions o = options;
    o.lateral_shift = lateral_shift;
    return drive_on_slots(o, grid, 20.0, [](double t, const ManagerDecision& d) {
      EXPECT_EQ(d.formation.columns, 3) << "t = " << t;
    });
  };

  const std::vector<Published> shifted = drive(true);
  ASSERT_EQ(shifted.size(), 2u);
  // Off the route while the box is within the profile (the front's lookahead, 0.6 + 2.5 m ahead
  // of the centre, reaches x = 6 at centre x = 2.9; the back, 0.6 m behind it, leaves x = 6.6 at
  // centre x = 7.2)...
  const ManagerDecision& beside = shifted[0].decision;
  EXPECT_TRUE(beside.shifted);
  // The range of shifts is narrower than twice shift_band: the middle of the free interval.
  EXPECT_NEAR(beside.shift, (0.5 + 2.3) / 2.0 - 2.5, 0.03);
  for (const FormationSlot& slot : beside.formation.slots) {
    EXPECT_LE(2.5 + slot.offset.y() + half, 2.3 + 0.03) << "robot " << slot.robot_id;
    EXPECT_GE(2.5 + slot.offset.y() - half, 0.5 - 0.03) << "robot " << slot.robot_id;
  }
  EXPECT_NEAR(1.0 + 0.5 * shifted[0].t, 2.9, 0.25 + 1e-9);
  // A manager restarted with it goes on with it (no new formation, no jump in id).
  FormationManager resumed = FormationManager::resume(options, route().points(), 0.5,
                                                      {1, 2, 3, 4, 5, 6, 7}, beside.formation)
                                 .value();
  const TimeNs later = from_seconds(shifted[0].t + 0.5);
  const ManagerDecision next =
      resumed.update(later, on_slots(beside.formation, resumed.route(), later), &grid, nullptr)
          .value();
  EXPECT_FALSE(next.publish);
  EXPECT_DOUBLE_EQ(next.shift, beside.shift);
  // ... and back on it once the box is behind.
  const ManagerDecision& back = shifted[1].decision;
  EXPECT_TRUE(back.shifted);
  EXPECT_EQ(back.shift, 0.0);
  EXPECT_NEAR(1.0 + 0.5 * shifted[1].t, 7.2, 0.25 + 1e-9);

  // Centred on the route (lateral_shift false) it stays as it is, its middle column on the box.
  EXPECT_TRUE(drive(false).empty());
}

// A chicane: a box below the route, then one above it, each leaving the width of three columns
// (2.7 m and 2.8 m, required 1.69 m) but only 1.5 m where the two free intervals overlap. No
// shift fits a rigid formation of three columns through both: it narrows to two, which pass
// shifted into the overlap, and widens again behind the chicane. Centred and by the widths alone
// (lateral_shift false) it keeps three, a column driving into each box.
TEST(FormationManager, AChicaneNarrowsTheFormationToColumnsThatLineUp) {
  const OccupancyGrid grid = test::corridor_grid(20.0, 5.0, 0.05,
                                                 {{0.0, 6.0, 0.5, 4.5},
                                                  {6.0, 6.6, 1.8, 4.5},
                                                  {6.6, 7.2, 0.5, 4.5},
                                                  {7.2, 7.8, 0.5, 3.3},
                                                  {7.8, 20.0, 0.5, 4.5}});
  const ManagerOptions options;
  const double half = 0.5 * options.robot_size + options.safety_margin;
  // In two columns, inside the overlap.
  const auto in_the_overlap = [&](double t, const ManagerDecision& d) {
    if (d.formation.columns != 2) return;
    for (const FormationSlot& slot : d.formation.slots) {
      EXPECT_GE(2.5 + slot.offset.y() - half, 1.8 - 0.03) << "t = " << t;
      EXPECT_LE(2.5 + slot.offset.y() + half, 3.3 + 0.03) << "t = " << t;
    }
  };
  const auto drive = [&](bool lateral_shift) {
    ManagerOptions o = options;
    o.lateral_shift = lateral_shift;
    return drive_on_slots(o, grid, 24.0, in_the_overlap);
  };

  // Shifted above the first box, two columns through both, three again shifted below the second
  // box, and back on the route.
  const std::vector<Published> aligned = drive(true);
  const auto narrowed = std::find_if(aligned.begin(), aligned.end(), [](const Published& p) {
    return p.decision.columns.change == formation::ColumnChange::kNarrow;
  });
  ASSERT_NE(narrowed, aligned.end());
  EXPECT_EQ(narrowed->decision.formation.columns, 2);
  // Before the front (0.6 m + lookahead 2.5 m ahead of the centre) passes the first box.
  EXPECT_LT(1.0 + 0.5 * narrowed->t + 0.6, 6.0);
  // Once narrowed and once widened, no flapping.
  int column_changes = 0;
  for (std::size_t k = 1; k < aligned.size(); ++k) {
    column_changes +=
        aligned[k].decision.formation.columns != aligned[k - 1].decision.formation.columns;
  }
  EXPECT_EQ(column_changes + (aligned.front().decision.formation.columns != 3), 2);
  EXPECT_EQ(aligned.back().decision.formation.columns, 3);
  EXPECT_EQ(aligned.back().decision.shift, 0.0);
  for (const Published& p : aligned) EXPECT_GE(p.decision.formation.columns, 2) << p.t;

  EXPECT_TRUE(drive(false).empty());
}

// Each slot of `d` (about the virtual centre at t) beside a post of radius 0.2 at `post` clears
// it by `half` (half a robot and the safety margin), to 3 cm.
void expect_slots_clear_of_post(double t, const ManagerDecision& d, const Eigen::Vector2d& post,
                                double half) {
  const Pose2 centre = route().pose_at(from_seconds(t));
  for (const FormationSlot& slot : d.formation.slots) {
    const Eigen::Vector2d p = centre.position + slot.offset;
    if (std::abs(p.x() - post.x()) < 0.2 + half) {
      EXPECT_GE(std::abs(p.y() - post.y()), 0.2 + half - 0.03)
          << "t = " << t << ", robot " << slot.robot_id;
    }
  }
}

// A post just left of the route (free runs beside it: right of it 2.1 m, left of it 1.5 m) and,
// 2 m on, a box on the right (free from 0.33 m right of the route). The wider run, right of
// the post, holds three columns, but no shift that does also clears the box: the formation
// passes left of the post, as many columns as fit there (two), every slot clear of both. With
// one run per sample (the one around the route at the post) no shift fitted, and slots on the
// route passed 0.3 m from the post's centre.
TEST(FormationManager, AnObstacleOnTheRouteIsPassedOnTheSideThatClearsWhatFollows) {
  const OccupancyGrid grid = test::corridor_grid(
      20.0, 5.0, 0.05, {{0.0, 9.0, 0.5, 4.5}, {9.0, 9.6, 2.17, 4.5}, {9.6, 20.0, 0.5, 4.5}});
  ManagerOptions options;
  options.width.static_obstacles.push_back({{7.0, 2.8}, 0.2});
  const double half = 0.5 * options.robot_size + options.safety_margin;
  int decisions_beside_the_post = 0;
  const auto clear = [&](double t, const ManagerDecision& d) {
    expect_slots_clear_of_post(t, d, {7.0, 2.8}, half);
    const Pose2 centre = route().pose_at(from_seconds(t));
    for (const FormationSlot& slot : d.formation.slots) {
      const Eigen::Vector2d p = centre.position + slot.offset;
      if (p.x() > 9.0 - half && p.x() < 9.6 + half) {
        EXPECT_GE(p.y() - half, 2.17 - 0.03) << "t = " << t << ", robot " << slot.robot_id;
      }
    }
    if (std::abs(centre.position.x() - 7.0) < 0.3) {
      ++decisions_beside_the_post;
      EXPECT_EQ(d.formation.columns, 2) << "t = " << t;
      EXPECT_GT(d.shift, 0.5) << "t = " << t;
    }
  };
  const std::vector<Published> published = drive_on_slots(options, grid, 30.0, clear);
  EXPECT_GE(decisions_beside_the_post, 2);
  ASSERT_FALSE(published.empty());
  EXPECT_EQ(published.back().decision.formation.columns, 3);  // widened again behind the box
  EXPECT_EQ(published.back().decision.shift, 0.0);
}

// A box on the right shifts the formation left; past it a post on the route, with room for two
// columns left of it (under a box on the left) and for three right of it. The formation stays on
// its side of the post in two columns, rather than going back to three across the post's way to
// the other side, and widens to three behind it. Choosing by column count alone, its slots
// jumped 1.8 m across (in montecarlo's mixed 701110160 the robots then drove across in front
// of a slow obstacle on the route, and one stood 1.4 m off its slot).
TEST(FormationManager, AFormationKeepsItsSideOfAnObstacleRatherThanCrossToWhereMoreColumnsFit) {
  const OccupancyGrid grid = test::corridor_grid(20.0, 5.0, 0.05,
                                                 {{0.0, 3.0, 0.5, 4.5},
                                                  {3.0, 5.0, 2.3, 4.5},
                                                  {5.0, 8.0, 0.5, 4.5},
                                                  {8.0, 8.6, 0.5, 3.8},
                                                  {8.6, 20.0, 0.5, 4.5}});
  ManagerOptions options;
  options.width.static_obstacles.push_back({{8.3, 2.5}, 0.2});
  const double half = 0.5 * options.robot_size + options.safety_margin;
  int beside_the_post = 0;
  const auto on_its_side = [&](double t, const ManagerDecision& d) {
    const Pose2 centre = route().pose_at(from_seconds(t));
    if (centre.position.x() > 4.0 && centre.position.x() < 8.9) {
      EXPECT_GT(d.shift, 0.0) << "t = " << t;  // left of the post
      beside_the_post += std::abs(centre.position.x() - 8.3) < 0.3;
    }
    expect_slots_clear_of_post(t, d, {8.3, 2.5}, half);
    for (const FormationSlot& slot : d.formation.slots) {
      const Eigen::Vector2d p = centre.position + slot.offset;
      if (std::abs(p.x() - 8.3) < 0.2 + half) {
        EXPECT_LE(p.y() + half, 3.8 + 0.03) << "t = " << t << ", robot " << slot.robot_id;
      }
    }
  };
  const std::vector<Published> published = drive_on_slots(options, grid, 34.0, on_its_side);
  EXPECT_GE(beside_the_post, 1);
  ASSERT_FALSE(published.empty());
  EXPECT_EQ(published.back().decision.formation.columns, 3);
}

// What lasts across the route counts for the shift: an obstacle meeting the formation head-on
// shifts it away from its lane until it is behind it (near the route's end, to the goal), one
// overtaken on the route's other side shifts it the other way, one crossing the route leaves it
// centred (it moves on: shifted away from it the formation would drive its robots across and
// back), and a robot left out standing on the route shifts the others beside it.
TEST(FormationManager, AnObstacleDrivingAlongTheRouteShiftsTheFormationOneCrossingItDoesNot) {
  const OccupancyGrid grid = test::corridor_grid(20.0, 5.0, 0.05, {{0.0, 20.0, 0.5, 4.5}});
  const ManagerOptions options;
  const double half = 0.5 * options.robot_size + options.safety_margin;
  // Every 0.5 s to `until` with the robots on their slots and obstacle 1 (radius 0.2) driving
  // from `from` at `velocity`: the decisions and the obstacle's position at each.
  struct Seen {
    double t;
    ManagerDecision decision;
    Eigen::Vector2d obstacle;
  };
  const auto drive = [&](Eigen::Vector2d from, Eigen::Vector2d velocity, double until) {
    std::vector<Seen> seen;
    const auto record = [&](double t, const ManagerDecision& d) {
      EXPECT_EQ(d.formation.columns, 3) << "t = " << t;
      seen.push_back({t, d, from + velocity * t});
    };
    const auto moving = [&](double t) {
      TrackedObstacles o;
      o.stamp = from_seconds(t);
      o.obstacles.push_back({1, from + velocity * t, velocity, 0.2});
      return o;
    };
    drive_on_slots(options, grid, until, record, moving);
    return seen;
  };
  // While the obstacle is beside the formation (whose centre is at x = 1 + 0.5 t, its front and
  // back 0.6 m ahead and behind), the formation is shifted to the `side` (+1 left, -1 right)
  // and each slot's robot, half its size and the safety margin around it, clear of the
  // obstacle's lane (y within 0.2 of `lane`). At least three such decisions.
  const auto shifted_away_beside = [&](const std::vector<Seen>& seen, double lane, double side) {
    int beside = 0;
    for (const Seen& s : seen) {
      if (std::abs(s.obstacle.x() - (1.0 + 0.5 * s.t)) >= 0.8) continue;
      ++beside;
      EXPECT_GT(side * s.decision.shift, 0.0) << "t = " << s.t;
      for (const FormationSlot& slot : s.decision.formation.slots) {
        EXPECT_GE(std::abs(2.5 + slot.offset.y() - lane) - half, 0.2 - 1e-9)
            << "t = " << s.t << ", robot " << slot.robot_id;
      }
    }
    EXPECT_GE(beside, 3);
  };

  // Head-on at 0.2 m/s, 0.4 m right of the route: they meet at t = 10.6 s, beside it for
  // t = 10.5 to 12.5 s.
  const std::vector<Seen> head_on = drive({9.0, 2.1}, {-0.2, 0.0}, 16.0);
  shifted_away_beside(head_on, 2.1, 1.0);
  // Two shift-only formations: away from it well before they meet (the obstacle enters the
  // profile's 2.5 m lookahead at about t = 5.5 s), and back once it is behind.
  int shifts = 0;
  std::optional<double> first_shift;
  for (const Seen& s : head_on) {
    shifts += s.decision.shifted;
    if (s.decision.shifted && !first_shift) first_shift = s.t;
  }
  EXPECT_EQ(shifts, 2);
  ASSERT_TRUE(first_shift);
  EXPECT_LE(*first_shift, 7.0);
  EXPECT_EQ(head_on.back().decision.shift, 0.0);

  // Met near the route's end (x = 19 at t = 36 s): past the formation with less of the route
  // left than the lookahead, the formation stays shifted to its goal.
  const std::vector<Seen> near_the_end = drive({24.0, 2.1}, {-0.2, 0.0}, 40.0);
  shifts = 0;
  for (const Seen& s : near_the_end) shifts += s.decision.shifted;
  EXPECT_EQ(shifts, 1);
  EXPECT_GT(near_the_end.back().decision.shift, 0.0);

  // Overtaken at 0.15 m/s, 0.4 m left of the route: shifted right while beside it.
  shifted_away_beside(drive({4.0, 2.9}, {0.15, 0.0}, 16.0), 2.9, -1.0);

  // Crossing the route at 0.3 m/s, or diagonally at 0.2 m/s (45 degrees, across it by more than
  // shift_band while the formation passes): never shifted.
  for (const auto& [from, velocity] :
       {std::pair{Eigen::Vector2d(6.0, 0.7), Eigen::Vector2d(0.0, 0.3)},
        std::pair{Eigen::Vector2d(9.0, 0.9), Eigen::Vector2d(-0.14, 0.14)}}) {
    const std::vector<Seen> crossing = drive(from, velocity, 16.0);
    ASSERT_EQ(crossing.size(), 32u);
    for (const Seen& s : crossing) {
      EXPECT_FALSE(s.decision.shifted) << "t = " << s.t << ", velocity " << velocity.transpose();
      EXPECT_EQ(s.decision.shift, 0.0) << "t = " << s.t << ", velocity " << velocity.transpose();
    }
  }

  FormationManager m = manager();
  const Formation first = m.update(0, scattered(), &grid, nullptr)->formation;
  // Robot 7 left out on the route ahead: the six others beside it, clear of its disc.
  const TimeNs now = from_seconds(4.5);
  Positions positions = on_slots(first, m.route(), now);
  positions[7] = {m.route().pose_at(now).position.x() + 1.5, 2.5};
  const Result<ManagerDecision> d = m.update(now, positions, &grid, nullptr, {7});
  ASSERT_TRUE(d) << d.error().message;
  ASSERT_TRUE(d->publish);
  EXPECT_GT(std::abs(d->shift), 0.3);
  for (const FormationSlot& slot : d->formation.slots) {
    EXPECT_GE(std::abs(slot.offset.y()) - half, 0.5 * m.options().robot_size - 0.03)
        << "robot " << slot.robot_id;
  }
}

TEST(FormationManager, RefusesBadInput) {
  FormationManager m = manager();
  const OccupancyGrid grid = transition_grid();
  Positions unknown = scattered();
  unknown[99] = {1.0, 2.5};
  auto d = m.update(0, unknown, &grid, nullptr);
  ASSERT_FALSE(d);
  EXPECT_NE(d.error().message.find("unknown robot id 99"), std::string::npos);

  Positions nan = scattered();
  nan[3].x() = std::numeric_limits<double>::quiet_NaN();
  d = m.update(0, nan, &grid, nullptr);
  ASSERT_FALSE(d);
  EXPECT_NE(d.error().message.find("robot 3 is not finite"), std::string::npos);

  d = m.update(0, {}, &grid, nullptr);
  ASSERT_FALSE(d);
  EXPECT_NE(d.error().message.find("no robot positions"), std::string::npos);

  Positions missing = scattered();
  missing.erase(5);
  d = m.update(0, missing, &grid, nullptr);
  ASSERT_FALSE(d);
  EXPECT_NE(d.error().message.find("no position for robot 5"), std::string::npos);
  EXPECT_FALSE(m.current().has_value());  // nothing published by failed calls

  EXPECT_FALSE(FormationManager::create({}, route(), {}));
  EXPECT_FALSE(FormationManager::create({}, route(), {1, 2, 2}));
  ManagerOptions bad;
  bad.sampling_step = 0.0;
  EXPECT_FALSE(FormationManager::create(bad, route(), {1}));
  bad = ManagerOptions{};
  bad.shift_band = -0.1;
  const Result<FormationManager> negative_band = FormationManager::create(bad, route(), {1});
  ASSERT_FALSE(negative_band);
  EXPECT_NE(negative_band.error().message.find("shift_band"), std::string::npos);
}

TEST(FormationManager, TooNarrowIsAnError) {
  FormationManager m = manager();
  // 0.3 m wide everywhere: not even one column (0.29 + 2 * 0.1).
  const OccupancyGrid grid = test::corridor_grid(20.0, 5.0, 0.05, {{0.0, 20.0, 2.35, 2.65}});
  ASSERT_TRUE(m.update(0, scattered(), &grid, nullptr));  // the initial formation is published
  const auto d = m.update(from_seconds(1.0), scattered(), &grid, nullptr);
  ASSERT_FALSE(d);
  EXPECT_NE(d.error().message.find("too_narrow"), std::string::npos) << d.error().message;
}

TEST(FormationManager, RobotsInOneCellAreResolvedByFinerCells) {
  FormationManager m = manager();
  Positions close = scattered();
  close[1] = {1.0, 2.5};
  close[6] = {1.02, 2.55};  // same 0.3 m x 0.6 m cell as robot 1
  const auto d = m.update(0, close, nullptr, nullptr);
  ASSERT_TRUE(d) << d.error().message;
  EXPECT_GE(d->grid_refinements, 1);
  EXPECT_EQ(d->formation.seed_paths.size(), 7u);
}

TEST(FormationManager, SetupFromTheTransitionScenario) {
  const config::ScenarioConfig scenario =
      config::load_scenario(std::string(REACT_SOURCE_DIR) + "/config/scenarios/transition.yaml");
  const ManagerSetup setup = setup_from_scenario(scenario);
  EXPECT_EQ(setup.robots.size(), 7u);
  EXPECT_EQ(setup.options.initial_columns, 3);
  EXPECT_EQ(setup.speed, 0.25);
  auto r = RouteReference::create(setup.route, setup.speed, 0);
  ASSERT_TRUE(r);
  auto created = FormationManager::create(setup.options, r.value(), setup.robots);
  ASSERT_TRUE(created) << created.error().message;
  FormationManager m = std::move(created).value();
  Positions starts;
  for (const config::ScenarioRobot& robot : scenario.robots) starts[robot.id] = robot.pose.position;
  const auto d = m.update(0, starts, nullptr, nullptr);
  ASSERT_TRUE(d) << d.error().message;
  EXPECT_EQ(d->formation.columns, 3);
  // The scenario's starts are the three-column layout about the route start: nobody moves.
  EXPECT_EQ(d->makespan, 0);
}

// Boxes as discs: every point of the box is in a disc, and no disc reaches more than 0.31 of a
// piece (kMaxBoxPiece, or the short side if shorter) beyond the box's faces. A thin wall, a
// thick block turned by 30 degrees (one disc per short side stuck out 0.28 m of each of its
// long faces and closed a 0.9 m passage between two), a small post.
TEST(FormationManager, BoxesAsDiscs) {
  for (const config::BoxObstacle& box :
       {config::BoxObstacle{{5.0, 2.6}, {10.0, 0.2}, 0.0},
        config::BoxObstacle{{1.0, -2.0}, {1.2, 1.0}, std::numbers::pi / 6.0},
        config::BoxObstacle{{0.0, 0.0}, {0.05, 0.08}, 1.0}}) {
    std::vector<DiscObstacle> discs;
    append_box_discs(box, discs);
    const double piece = std::min(kMaxBoxPiece, std::min(box.size.x(), box.size.y()));
    const Eigen::Rotation2Dd to_box(-box.yaw);
    const Eigen::Vector2d half = 0.5 * box.size;
    for (const DiscObstacle& d : discs) {
      const Eigen::Vector2d c = to_box * (d.center - box.center);
      EXPECT_LE(std::abs(c.x()) + d.radius, half.x() + 0.31 * piece + 1e-12);
      EXPECT_LE(std::abs(c.y()) + d.radius, half.y() + 0.31 * piece + 1e-12);
    }
    for (double u = -1.0; u <= 1.0; u += 0.05) {
      for (double v = -1.0; v <= 1.0; v += 0.05) {
        const Eigen::Vector2d p =
            box.center + Eigen::Rotation2Dd(box.yaw) * Eigen::Vector2d(u * half.x(), v * half.y());
        const bool covered = std::any_of(discs.begin(), discs.end(), [&](const DiscObstacle& d) {
          return (p - d.center).norm() <= d.radius + 1e-12;
        });
        EXPECT_TRUE(covered) << "(" << p.transpose() << ") of the box at "
                             << box.center.transpose();
      }
    }
  }
}

// A robot left out (its agent gone): the next update forms the formation among the six others
// at once (new id, the same reference), the robot left out is in no slot and stands in the
// navigable width; taken back, it has a slot again.
TEST(FormationManager, ARobotLeftOutIsReformedAroundAndTakenBack) {
  FormationManager m = manager();
  const OccupancyGrid grid = transition_grid();
  const Formation first = m.update(0, scattered(), &grid, nullptr).value().formation;
  const TimeNs t = from_seconds(4.0);
  Positions now = on_slots(first, m.route(), t);
  const ManagerDecision kept = m.update(t, now, &grid, nullptr).value();
  EXPECT_FALSE(kept.publish);

  const ManagerDecision without = m.update(t, now, &grid, nullptr, {4}).value();
  ASSERT_TRUE(without.publish);
  EXPECT_EQ(without.formation.id, first.id + 1);
  EXPECT_EQ(without.formation.slots.size(), 6u);
  EXPECT_EQ(without.formation.seed_paths.size(), 6u);
  for (const FormationSlot& slot : without.formation.slots) EXPECT_NE(slot.robot_id, 4u);
  EXPECT_EQ(without.formation.reference_path, first.reference_path);
  EXPECT_EQ(m.members(), (std::vector<RobotId>{1, 2, 3, 5, 6, 7}));
  EXPECT_EQ(formation::seed_path_conflicts(without.formation).total(), 0);
  // It stays out: nothing new.
  EXPECT_FALSE(m.update(t + from_seconds(0.5), now, &grid, nullptr, {4}).value().publish);

  const ManagerDecision back = m.update(t + from_seconds(1.0), now, &grid, nullptr).value();
  ASSERT_TRUE(back.publish);
  EXPECT_EQ(back.formation.slots.size(), 7u);
  EXPECT_EQ(m.members().size(), 7u);

  const auto all_out = m.update(t, now, &grid, nullptr, {1, 2, 3, 4, 5, 6, 7});
  ASSERT_FALSE(all_out.ok());
  EXPECT_NE(all_out.error().message.find("every robot"), std::string::npos);
  EXPECT_EQ(m.members().size(), 7u);  // unchanged on an error
}

// The robot left out narrows the width: standing on the route in a 2.4 m corridor, it leaves
// the others no room for three columns beside it.
TEST(FormationManager, ARobotLeftOutIsAnObstacleInTheNavigableWidth) {
  FormationManager m = manager();
  const OccupancyGrid grid = transition_grid();
  const Formation first = m.update(0, scattered(), &grid, nullptr).value().formation;
  const TimeNs t = from_seconds(4.0);
  Positions now = on_slots(first, m.route(), t);
  const Eigen::Vector2d ahead = m.route().pose_at(t).position + Eigen::Vector2d(1.5, 0.0);
  now[4] = ahead;  // stopped ahead of the formation, on the route
  const ManagerDecision d = m.update(t, now, &grid, nullptr, {4}).value();
  ASSERT_TRUE(d.publish);
  EXPECT_LT(d.min_width, 1.2 + 1e-9);  // the wider side: (2.4 - 0.29) / 2
  EXPECT_LT(d.formation.columns, 3);
}

// Robots 1 and 2 each on the other's slot, and staying there (a deadlock): after
// reassign_after_s the slots are assigned again from where the robots are, each keeping the
// slot it stands on. Robots that come closer to their slots are left alone.
TEST(FormationManager, RobotsHeldOffTheirSlotsGetThemAssignedAgain) {
  FormationManager m = manager();
  const OccupancyGrid grid = test::corridor_grid(20.0, 5.0, 0.05, {{0.0, 20.0, 1.3, 3.7}});
  const Formation first = m.update(0, scattered(), &grid, nullptr).value().formation;
  const auto swapped = [&](TimeNs t) {
    Positions p = on_slots(first, m.route(), t);
    std::swap(p[1], p[2]);
    return p;
  };
  ASSERT_GT((swapped(0)[1] - swapped(0)[2]).norm(), m.options().reassign_distance);
  // Closing in on their slots by 10 cm a second: no new assignment, however long it takes.
  for (int k = 0; k <= 8; ++k) {
    const TimeNs t = from_seconds(1.0 + k);
    Positions p = on_slots(first, m.route(), t);
    const Eigen::Vector2d slot1 = p[1];
    p[1] = p[2] + (slot1 - p[2]) * (0.1 * k);
    EXPECT_FALSE(m.update(t, p, &grid, nullptr).value().publish) << "t " << to_seconds(t);
  }
  // Held where they are: nothing until reassign_after_s has passed, then the slots swapped.
  const TimeNs t0 = from_seconds(10.0);
  EXPECT_FALSE(m.update(t0, swapped(t0), &grid, nullptr).value().publish);
  EXPECT_FALSE(m.update(t0 + from_seconds(4.5), swapped(t0 + from_seconds(4.5)), &grid, nullptr)
                   .value()
                   .publish);
  const TimeNs t1 = t0 + from_seconds(5.5);
  const ManagerDecision again = m.update(t1, swapped(t1), &grid, nullptr).value();
  ASSERT_TRUE(again.publish);
  EXPECT_TRUE(again.reassigned);
  EXPECT_EQ(again.formation.id, first.id + 1);
  EXPECT_EQ(again.formation.columns, first.columns);
  const auto slot_of = [](const Formation& f, RobotId id) {
    for (const FormationSlot& slot : f.slots) {
      if (slot.robot_id == id) return slot.offset;
    }
    return Eigen::Vector2d(std::numeric_limits<double>::quiet_NaN(), 0.0);
  };
  EXPECT_EQ(slot_of(again.formation, 1), slot_of(first, 2));
  EXPECT_EQ(slot_of(again.formation, 2), slot_of(first, 1));
  // On their new slots: nothing more.
  const TimeNs t2 = t1 + from_seconds(6.0);
  EXPECT_FALSE(
      m.update(t2, on_slots(again.formation, m.route(), t2), &grid, nullptr).value().publish);
}

// One robot left behind the others of its column (it yielded to an obstacle, and the robot of the
// next slot went on past it: Monte Carlo head_on 3506550201): swapping the two shortens their
// summed way by less than reassign_distance but the longest by more, and the slots are swapped.
TEST(FormationManager, ARobotLeftBehindInItsColumnGetsTheSlotItCanReach) {
  FormationManager m = manager();
  const OccupancyGrid grid = test::corridor_grid(20.0, 5.0, 0.05, {{0.0, 20.0, 1.3, 3.7}});
  const Formation first = m.update(0, scattered(), &grid, nullptr).value().formation;
  // The front two slots of one column: the same lateral offset, the largest forward ones.
  const FormationSlot* front = nullptr;
  const FormationSlot* next = nullptr;
  for (const FormationSlot& a : first.slots) {
    for (const FormationSlot& b : first.slots) {
      if (a.robot_id == b.robot_id || std::abs(a.offset.y() - b.offset.y()) > 1e-9 ||
          a.offset.x() <= b.offset.x()) {
        continue;
      }
      if (front == nullptr || a.offset.x() + b.offset.x() > front->offset.x() + next->offset.x()) {
        front = &a;
        next = &b;
      }
    }
  }
  ASSERT_NE(front, nullptr);
  const double spacing = front->offset.x() - next->offset.x();
  ASSERT_GT(spacing, 0.45);
  // The front robot 0.4 m behind the next slot, the next one 0.1 m ahead of its slot: their sum
  // 0.2 m longer than swapped, the longest spacing - 0.1 m shorter.
  const auto held = [&](TimeNs t) {
    Positions p = on_slots(first, m.route(), t);
    const Eigen::Vector2d next_slot = p[next->robot_id];
    p[front->robot_id] = next_slot - Eigen::Vector2d(0.4, 0.0);
    p[next->robot_id] = next_slot + Eigen::Vector2d(0.1, 0.0);
    return p;
  };
  EXPECT_FALSE(
      m.update(from_seconds(1.0), held(from_seconds(1.0)), &grid, nullptr).value().publish);
  const TimeNs t = from_seconds(7.0);
  const ManagerDecision again = m.update(t, held(t), &grid, nullptr).value();
  ASSERT_TRUE(again.publish);
  EXPECT_TRUE(again.reassigned);
  const auto slot_of = [](const Formation& f, RobotId id) {
    for (const FormationSlot& slot : f.slots) {
      if (slot.robot_id == id) return slot.offset;
    }
    return Eigen::Vector2d(std::numeric_limits<double>::quiet_NaN(), 0.0);
  };
  EXPECT_EQ(slot_of(again.formation, front->robot_id), next->offset);
  EXPECT_EQ(slot_of(again.formation, next->robot_id), front->offset);
}

// A manager restarted from the formation its previous life published last decides as the one
// that never stopped: the same reference, and the next formation with the next id.
TEST(FormationManager, ResumedItDecidesAsTheManagerThatNeverStopped) {
  FormationManager before = manager();
  const OccupancyGrid grid = transition_grid();
  const TimeNs t0 = from_seconds(2.0);
  const Formation last = before.update(t0, scattered(), &grid, nullptr).value().formation;
  FormationManager after =
      FormationManager::resume({}, route().points(), route().speed(), {1, 2, 3, 4, 5, 6, 7}, last)
          .value();
  EXPECT_EQ(after.current(), before.current());
  EXPECT_EQ(after.members(), before.members());
  EXPECT_NEAR(to_seconds(after.route().start_time() - before.route().start_time()), 0.0, 1e-9);

  const TimeNs t = from_seconds(4.0);
  const Positions now = on_slots(last, before.route(), t);
  const ManagerDecision kept_before = before.update(t, now, &grid, nullptr).value();
  const ManagerDecision kept_after = after.update(t, now, &grid, nullptr).value();
  EXPECT_FALSE(kept_after.publish);
  EXPECT_EQ(kept_after.formation, kept_before.formation);
  // Robot 4 left out: both re-form into formation 2, the same.
  const ManagerDecision next_before = before.update(t, now, &grid, nullptr, {4}).value();
  const ManagerDecision next_after = after.update(t, now, &grid, nullptr, {4}).value();
  ASSERT_TRUE(next_after.publish);
  EXPECT_EQ(next_after.formation.id, last.id + 1);
  EXPECT_EQ(next_after.formation, next_before.formation);

  // Not this scenario's formation: another route, or a robot the fleet does not have.
  EXPECT_FALSE(
      FormationManager::resume({}, {{1.0, 2.0}, {19.0, 2.0}}, 0.5, {1, 2, 3, 4, 5, 6, 7}, last)
          .ok());
  EXPECT_FALSE(
      FormationManager::resume({}, route().points(), 0.4, {1, 2, 3, 4, 5, 6, 7}, last).ok());
  EXPECT_FALSE(FormationManager::resume({}, route().points(), 0.5, {1, 2, 3, 4, 5, 6}, last).ok());
}

TEST(Membership, AgentsGoneOrInFaultTooLongAreLeftOutAndTakenBack) {
  Membership membership({1.5, 3.0});
  const auto status = [](RobotId id, TimeNs stamp, AgentMode mode) {
    AgentStatus s;
    s.robot_id = id;
    s.stamp = stamp;
    s.mode = mode;
    return std::optional<AgentStatus>(s);
  };
  const TimeNs t0 = from_seconds(100.0);
  std::map<RobotId, std::optional<AgentStatus>> statuses = {
      {1, status(1, t0, AgentMode::kFollowing)},
      {2, status(2, t0, AgentMode::kFault)},
      {3, std::nullopt}};  // never heard: left out once agent_timeout_s has passed
  EXPECT_TRUE(membership.update(t0, statuses).empty());
  // 2 s on: robot 1's agent fell silent 2 s ago (gone); robot 2 is in fault, for 2 s only.
  statuses[2] = status(2, t0 + from_seconds(2.0), AgentMode::kFault);
  // Robot 3 still unheard 2 s after the first update: left out.
  EXPECT_EQ(membership.update(t0 + from_seconds(2.0), statuses), (std::set<RobotId>{1, 3}));
  // 3.5 s on: robot 2 has been in fault for 3.5 s.
  statuses[2] = status(2, t0 + from_seconds(3.5), AgentMode::kFault);
  EXPECT_EQ(membership.update(t0 + from_seconds(3.5), statuses), (std::set<RobotId>{1, 2, 3}));
  // Robot 1's agent restarted (idle, no slot yet), robot 2's fault cleared, robot 3's agent
  // came: all back.
  statuses[1] = status(1, t0 + from_seconds(4.0), AgentMode::kIdle);
  statuses[2] = status(2, t0 + from_seconds(4.0), AgentMode::kFollowing);
  statuses[3] = status(3, t0 + from_seconds(4.0), AgentMode::kIdle);
  EXPECT_TRUE(membership.update(t0 + from_seconds(4.0), statuses).empty());
  EXPECT_FALSE(validate(MembershipOptions{0.0, 3.0}).ok());
}

}  // namespace
}  // namespace react::manager
