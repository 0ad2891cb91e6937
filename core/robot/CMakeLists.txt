# core/robot: DH models, FK, analytic IK, Jacobian, singularity measures, mecanum base kinematics,
# link geometry. Eigen and std only.
labmm_add_library(NAME labmm_robot DEPS Eigen3::Eigen)
