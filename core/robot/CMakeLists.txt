# core/robot: DH models, FK, analytic IK, Jacobian, singularity measures, mecanum base kinematics,
# link geometry. Eigen and std only.
labmm_add_library(NAME labmm_robot DEPS Eigen3::Eigen)
# The project is C++20, but ViSP's CMake config (found in LabmmDependencies) resets
# CMAKE_CXX_STANDARD to 17 for every later target; ask for 20 on this target and its users.
target_compile_features(labmm_robot PUBLIC cxx_std_20)
