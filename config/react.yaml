# What every executable's --config FILE loads. Reference: docs/configuration.md ("react.yaml").
# Relative paths are resolved against the directory of this file.

fleet_file: fleet.yaml         # required
vehicle_file: vehicle.yaml     # required
planner_file: planner.yaml     # required

dds:                           # optional
  # domain_id: 0               # 0..232; if absent: env REACT_DOMAIN_ID, else 0
  profiles_file: dds/udp_only.xml       # Fast DDS XML profiles; optional, must exist
  participant_profile: react_participant # profile name in profiles_file; the default
