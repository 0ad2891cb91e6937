# planners/motion: RRT-Connect, RRT*, shortcutting and time-optimal parameterisation in joint
# space, generic over a state validator; deterministic for a seed; bounded slices.
labmm_add_library(NAME labmm_motion DEPS labmm_collision labmm_robot Eigen3::Eigen)
