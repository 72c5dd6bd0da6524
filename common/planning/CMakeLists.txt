# react_planning: JSTP, the joint spatio-temporal trajectory planner (paper Sec. IV). The
# sampled penalty terms P_obs, P_inter, P_dyn and P_form (terms.hpp) give pointwise values and
# partial derivatives; the sampler in jstp.cpp applies the trapezoidal weights and the chain
# rule and Ceres' line-search L-BFGS solves; safety.cpp verifies the result (Sec. IV-D);
# guide_path.cpp searches the grid path round obstacle points that seeds a blocked robot;
# plan_publication.cpp decides which new plans a robot sends (send on delta).
# Ceres stays private: its headers are only included in src/.
react_library(react_planning
  SOURCES
    src/guide_path.cpp
    src/jstp.cpp
    src/plan_publication.cpp
    src/planner.cpp
    src/safety.cpp
    src/terms_trajectory.cpp
    src/terms.cpp
  DEPS react_core react_formation react_trajectory Eigen3::Eigen
  PRIVATE_DEPS Ceres::ceres)
