# react_bench: speed and memory of the algorithms, as tables and JSON (tests assert behaviour;
# numbers come from here).
react_executable(react_bench
  SOURCES main.cpp assignment_bench.cpp jstp_bench.cpp system_bench.cpp
  DEPS react_assignment react_formation react_planning react_log CLI11::CLI11 nlohmann_json::nlohmann_json
       react_app react_config react_dds react_core)
# `react_bench system` finds the repository's config/ by default.
target_compile_definitions(react_bench PRIVATE REACT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(react_bench SYSTEM PRIVATE ${LEMON_INCLUDE_DIRS})
target_link_libraries(react_bench PRIVATE ${LEMON_LIBRARIES})
