# An invalid vehicle file (tests/config/system_test.cpp).
wheelbase: 0
