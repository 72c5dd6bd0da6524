# react_render_tests: frames checked pixel by pixel on a synthetic run, and the video, strip and
# plot files read back with OpenCV.
react_test(react_render_tests
  SOURCES render_test.cpp
  DEPS react_render ${OpenCV_LIBS}
  LABELS render)
