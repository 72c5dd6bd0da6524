#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "react/config/scenario.hpp"
#include "react/core/result.hpp"
#include "react/experiment/experiment.hpp"

// Scenes nobody wrote down: a seeded generator of scenarios for the in-process harness, in
// families that cover what robots meet (react_experiment montecarlo). Every scene is a straight
// route along +x between two side walls, a fleet that starts in an interlaced formation of up to
// three columns at the route's start (poses perturbed), and the family's obstacles; every run
// also draws how well the robots sense (SensingOptions). Deterministic: the same family, seed
// and fleet size give the same scene (tests/experiment/montecarlo_test.cpp).
namespace react::experiment {

enum class Family {
  kField,       // static circles and boxes anywhere but a free lane that wiggles along the route
  kNarrowing,   // one or two passages that narrow to 0.9-1.9 m and widen again (column changes)
  kCrossing,    // a moving obstacle crossing the route at a random time, place, speed and angle
  kOvertaking,  // a slower obstacle ahead, driving the same way
  kHeadOn,      // an obstacle coming head-on along the route
  kMixed,       // a sparse field and one moving obstacle of a random kind
};

// Every family, in the order above.
std::span<const Family> all_families();
// "field", "narrowing", "crossing", "overtaking", "head_on", "mixed".
std::string_view name_of(Family family);
// The family of that name, or none.
std::optional<Family> family_named(std::string_view name);
// The names, comma separated (for --help and errors).
std::string family_names();

// How many robots a generated scene has: drawn uniformly from [min, max].
struct FleetSize {
  int min = 3;   // >= 1
  int max = 15;  // >= min, <= 64
};

// An error naming the fleet size unless 1 <= min <= max <= 64.
Result<bool> validate(const FleetSize& fleet);

struct GeneratedRun {
  config::ScenarioConfig scenario;
  SensingOptions sensing;
  double reference_time_s = 0.0;  // the route's length over its speed: the reference's time
};

// The scene of `family` for `seed`. The lane along the route that the obstacles leave free is at
// least 1.0 m wide (one column passes with d_thr_obs to spare), the start formation and the goal
// area are free, and moving obstacles stay between the walls. Errors: validate(fleet).
Result<GeneratedRun> generate(Family family, std::uint64_t seed, const FleetSize& fleet = {});

}  // namespace react::experiment
