# A vehicle file whose indentation is broken (tests/config/reader_test.cpp).
limits:
  max_speed: 1.0
 max_acceleration: 2.0
