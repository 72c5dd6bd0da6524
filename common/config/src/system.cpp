#include "react/config/system.hpp"

#include "reader.hpp"

namespace react::config {
namespace {

using detail::MapReader;

SystemConfig read_system(const detail::Document& document) {
  SystemConfig system;
  system.source = document.source.name;
  MapReader root = detail::root_map(document);

  // The named files are checked here so a wrong path is reported against react.yaml.
  root.required("fleet_file", system.fleet_file, detail::existing_file());
  root.required("vehicle_file", system.vehicle_file, detail::existing_file());
  root.required("planner_file", system.planner_file, detail::existing_file());

  MapReader dds = root.optional_map("dds");
  dds.optional("domain_id", system.dds.domain_id, detail::in_closed(0, kMaxDdsDomainId));
  dds.optional("profiles_file", system.dds.profiles_file, detail::existing_file());
  dds.optional("participant_profile", system.dds.participant_profile, detail::not_empty());
  dds.optional("security", system.dds.security, detail::existing_directory());
  dds.finish();
  root.finish();

  system.fleet = load_fleet(system.fleet_file);
  system.vehicle = load_vehicle(system.vehicle_file);
  system.planner = load_planner(system.planner_file);
  return system;
}

}  // namespace

SystemConfig load_system(const std::filesystem::path& file) {
  return read_system(detail::read_document(file));
}

SystemConfig parse_system(std::string_view yaml, std::string_view source_name) {
  return read_system(detail::parse_document(yaml, source_name));
}

}  // namespace react::config
