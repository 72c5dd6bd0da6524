# Test support: deterministic sample messages, child processes, a systemd notify socket.
add_library(react_test_support STATIC samples.cpp child_process.cpp notify_socket.cpp)
    target_include_directories(react_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
        target_link_libraries(react_test_support PUBLIC react_core PRIVATE react_warnings)

# Heap-allocation counting for "does not allocate" tests (interposes malloc; link only where
# needed).
add_library(react_allocation_counter STATIC allocation_counter.cpp)
target_include_directories(react_allocation_counter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(react_allocation_counter PRIVATE react_warnings)
