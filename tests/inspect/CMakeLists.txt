# react_inspect_tests: the formatting and bookkeeping of react_inspect as pure functions, and the
# real binary as a child process against samples this process publishes (hence the DDS lock).
react_test(react_inspect_tests
  SOURCES
    commands_test.cpp
    format_test.cpp
    inspect_process_test.cpp
    rate_meter_test.cpp
    topic_graph_test.cpp
  DEPS react_inspect_core react_dds react_test_support nlohmann_json::nlohmann_json
  LABELS inspect
  RESOURCE_LOCK dds_domain)
target_compile_definitions(react_inspect_tests PRIVATE REACT_INSPECT="$<TARGET_FILE:react_inspect>")
add_dependencies(react_inspect_tests react_inspect)
