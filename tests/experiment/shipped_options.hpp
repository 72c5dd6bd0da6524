#pragma once

#include <filesystem>

#include "react/config/planner.hpp"
#include "react/config/vehicle.hpp"
#include "react/experiment/experiment.hpp"

// What the harness tests run with: the shipped config/ (planner.yaml, vehicle.yaml).
namespace react::experiment::test {

inline const std::filesystem::path kConfig = std::filesystem::path(REACT_SOURCE_DIR) / "config";

inline ExperimentOptions shipped_options() {
  ExperimentOptions o;
  o.planner = config::load_planner(kConfig / "planner.yaml");
  o.vehicle = config::load_vehicle(kConfig / "vehicle.yaml");
  return o;
}

}  // namespace react::experiment::test
