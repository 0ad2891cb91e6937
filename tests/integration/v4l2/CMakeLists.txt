# v4l2-qemu: the V4L2 16-bit capture (drivers/linux) on a real kernel video driver, vivid, in a
# QEMU guest running Debian's stock kernel (toolchain/qemu/run_qemu_guest.sh v4l2): this
# machine's kernel cannot load modules. The kernel .deb is downloaded once and cached
# (~/.cache/labmm/qemu, or $LABMM_QEMU_CACHE). Not part of the sanitizer trees.
# The guest also runs the colour/depth pairing on vivid's stream. labmm_camera links OpenCV,
# which is not linked statically here, so the pairing's two source files (std, Eigen's headers
# and core/runtime headers only) are compiled into the static guest instead.
if(NOT LABMM_SANITIZE)
  add_executable(v4l2_qemu_guest_test v4l2_qemu_guest_test.cpp v4l2_pairing_guest_test.cpp
    ${PROJECT_SOURCE_DIR}/drivers/camera/src/depth_pairing_source.cpp
    ${PROJECT_SOURCE_DIR}/drivers/camera/src/depth_registration.cpp)
  target_include_directories(v4l2_qemu_guest_test PRIVATE ${PROJECT_SOURCE_DIR}/drivers/camera/include)
  target_link_libraries(v4l2_qemu_guest_test PRIVATE labmm_build labmm_test_support labmm_linux
    Eigen3::Eigen)
  target_link_options(v4l2_qemu_guest_test PRIVATE -static)
  add_test(NAME v4l2_qemu
    COMMAND "${PROJECT_SOURCE_DIR}/toolchain/qemu/run_qemu_guest.sh" v4l2
            $<TARGET_FILE:v4l2_qemu_guest_test> "${CMAKE_CURRENT_BINARY_DIR}/qemu" --cases 60)
  set_tests_properties(v4l2_qemu PROPERTIES LABELS v4l2-qemu TIMEOUT 240 SKIP_RETURN_CODE 77
    SKIP_REGULAR_EXPRESSION "labmm test skipped: ")
endif()
