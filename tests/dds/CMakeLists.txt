add_library(react_dds_test_support STATIC all_topics.cpp)
target_include_directories(react_dds_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(react_dds_test_support PUBLIC react_dds react_test_support
                      PRIVATE react_warnings)

# The other process of the multi-process tests.
react_executable(react_dds_peer SOURCES dds_peer.cpp DEPS react_dds_test_support)

react_test(react_dds_tests
  SOURCES conversion_test.cpp validation_test.cpp participant_test.cpp sample_file_test.cpp
  DEPS react_dds react_config react_test_support
  LABELS dds
  RESOURCE_LOCK dds_domain)

react_test(react_dds_discovery_tests
  SOURCES discovery_test.cpp
  DEPS react_dds_test_support
  LABELS dds
  RESOURCE_LOCK dds_domain)

react_test(react_dds_multiprocess_tests
  SOURCES multiprocess_test.cpp
  DEPS react_dds_test_support
  LABELS "dds;multiprocess"
  RESOURCE_LOCK dds_domain)
target_compile_definitions(react_dds_multiprocess_tests
                           PRIVATE REACT_DDS_PEER="$<TARGET_FILE:react_dds_peer>")
add_dependencies(react_dds_multiprocess_tests react_dds_peer)
