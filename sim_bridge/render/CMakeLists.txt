# react_render: the pictures of a recorded run (demo.mp4, demo.png, formation_error.png) drawn
# and encoded with OpenCV. OpenCV is a private dependency: render.hpp includes none of its
# headers, and its imported targets bring their include directories as SYSTEM includes.
react_library(react_render
  SOURCES src/render.cpp
  DEPS react_core Eigen3::Eigen
  PRIVATE_DEPS ${OpenCV_LIBS})
