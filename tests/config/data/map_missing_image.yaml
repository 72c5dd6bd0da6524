# The image this map names does not exist (tests/config/map_test.cpp).
image: missing.png
resolution: 0.05
origin: [0.0, 0.0, 0.0]
