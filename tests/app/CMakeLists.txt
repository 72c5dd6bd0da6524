# react_app_tests: the systemd notifications (a notify socket the test owns) and the participant
# options react.yaml gives a process (DDS Security identities).
react_test(react_app_tests SOURCES service_test.cpp process_test.cpp DEPS react_app react_test_support
           LABELS app)
