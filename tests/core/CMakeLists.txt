react_test(react_core_tests SOURCES trajectory_test.cpp log_test.cpp DEPS react_core react_log
           LABELS core)
