# planners/grasp: canonical grasps (recorded or defined, with their symmetry families), their
# adaptation to a detected object pose, and the NLopt selection that keeps the arm away from
# singularities, clear of planners/collision's scene. NLopt stays inside src/.
labmm_add_library(NAME labmm_grasp DEPS labmm_robot labmm_collision Eigen3::Eigen
  PRIVATE_DEPS NLopt::nlopt_cxx)
