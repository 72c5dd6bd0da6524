#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "react/config/fleet.hpp"
#include "react/config/planner.hpp"
#include "react/config/vehicle.hpp"

// What every executable's --config FILE loads (config/react.yaml; reference in
// docs/configuration.md): the fleet, vehicle and planner files it names, and the DDS settings.
namespace react::config {

// Highest DDS domain id the standard port mapping allows.
inline constexpr int kMaxDdsDomainId = 232;

// react.yaml dds (optional).
struct DdsSettings {
  // domain_id, 0..232; default none: the process then uses the environment variable
  // REACT_DOMAIN_ID, else domain 0.
  std::optional<int> domain_id;
  // profiles_file: Fast DDS XML profiles, resolved against react.yaml's directory, must exist;
  // default none (Fast DDS defaults).
  std::optional<std::filesystem::path> profiles_file;
  // participant_profile: profile name in that file, non-empty; default "react_participant".
  std::string participant_profile = "react_participant";
  // security: DDS Security on for every process; the directory deploy/security/make_security.sh
  // wrote (the CA, the governance and one directory per identity), resolved against
  // react.yaml's directory, must exist; default none (security off).
  std::optional<std::filesystem::path> security;

  bool operator==(const DdsSettings&) const = default;
};

// config/react.yaml with the files it names already loaded.
struct SystemConfig {
  std::string source;                  // file it was loaded from (for messages); not a key
  std::filesystem::path fleet_file;    // fleet_file: required, resolved against react.yaml's
                                       //   directory
  std::filesystem::path vehicle_file;  // vehicle_file: required, resolved likewise
  std::filesystem::path planner_file;  // planner_file: required, resolved likewise
  FleetConfig fleet;                   // loaded from fleet_file
  VehicleConfig vehicle;               // loaded from vehicle_file
  PlannerConfig planner;               // loaded from planner_file
  DdsSettings dds;                     // dds: optional

  // Compares every field, `source` included.
  bool operator==(const SystemConfig&) const = default;
};

// Reads react.yaml and the files it names. Throws ConfigError; an error inside a named file
// names that file.
SystemConfig load_system(const std::filesystem::path& file);
// The same from text (paths are resolved against the current directory); `source_name` names it
// in errors. Throws ConfigError.
SystemConfig parse_system(std::string_view yaml, std::string_view source_name);

}  // namespace react::config
