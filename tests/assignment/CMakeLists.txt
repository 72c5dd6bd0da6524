react_test(react_assignment_tests
  SOURCES
    baseline_test.cpp
    conflict_checker_test.cpp
    exhaustive.cpp
    grid_problem_test.cpp
    hungarian_test.cpp
    lemon_reference.cpp
    tcf_r2t_test.cpp
  DEPS react_assignment
  LABELS assignment)
# LEMON is the independent second min-cost-flow solver of the TCF-R2T tests.
target_include_directories(react_assignment_tests SYSTEM PRIVATE ${LEMON_INCLUDE_DIRS})
target_link_libraries(react_assignment_tests PRIVATE ${LEMON_LIBRARIES})
