# The test main and the helpers every test shares (case count and seed from the command line).
add_library(labmm_test_support STATIC src/test_main.cpp src/test_options.cpp)
target_include_directories(labmm_test_support PUBLIC include)
target_link_libraries(labmm_test_support PUBLIC GTest::gtest PRIVATE labmm_build)
