# planners/collision: the robot as capsules, the scene as boxes and meshes, FCL narrow phase for
# meshes (inside .cpp files only), own exact capsule-box and capsule-capsule tests.
labmm_add_library(NAME labmm_collision DEPS labmm_robot Eigen3::Eigen PRIVATE_DEPS fcl)
