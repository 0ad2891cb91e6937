# Mecanum base kinematics (core/robot). Fast and pure: also run under the sanitizers.
labmm_add_test(NAME mecanum_kinematics_test SOURCES mecanum_kinematics_test.cpp
  LABELS unit LIBS labmm_robot ARGS --cases 2000 SANITIZE)
