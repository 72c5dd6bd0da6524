# A 2 x 2 pixel map for tests/config/map_test.cpp (the image path is relative to this file).
image: tiny.png
resolution: 0.1
origin: [-1.0, 2.0, 0.5]
negate: 1
occupied_thresh: 0.7
free_thresh: 0.2
mode: scale
