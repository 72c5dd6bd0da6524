# react_planning_tests: the sampled JSTP penalty terms P_obs, P_inter, P_dyn, P_form (paper
# Sec. IV-C: analytic partials against central differences, inactive and empty cases, ended
# trajectories, low-speed curvature, non-finite input, no allocation), the JSTP objective's
# total gradient and solver, the safety verification, the guide path search, RobotPlanner over
# cycles, a 7-robot formation kept on free road, and which new plans are sent.
react_test(react_planning_tests
  SOURCES terms_test.cpp jstp_test.cpp jstp_behaviour_test.cpp safety_test.cpp planner_test.cpp
          guide_path_test.cpp formation_keeping_test.cpp plan_publication_test.cpp
  DEPS react_planning react_allocation_counter
  LABELS planning)
