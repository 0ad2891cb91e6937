# Helpers that give every project target the same shape.
#
# labmm_add_library(NAME <target> [INCLUDE <dir>] [DEPS <targets...>] [PRIVATE_DEPS <targets...>])
#   A static library from src/*.cpp of the calling folder (globbed, so that modules developed in
#   parallel never edit a shared list). It exports only its own include root (default: include/),
#   so a header of a module it does not depend on does not compile.
# labmm_add_test(NAME <exe> SOURCES <files...> LABELS <labels...> [LIBS <targets...>]
#                [ARGS <args...>] [TIMEOUT <s>] [SERIAL] [SANITIZE])
#   A GoogleTest executable (main from tests/support, which takes --cases N and --seed N) and
#   one CTest test. SERIAL: RUN_SERIAL (timing tests). SANITIZE: also built and run in the
#   ASan+UBSan and TSan trees. Timing tests are never run in sanitizer trees.
# labmm_add_benchmark(NAME <bench_x> SOURCES <files...> [LIBS <targets...>])
#   build/bin/bench_x; it prints `RESULT <name> <value> <unit>` lines last.

function(labmm_add_library)
  cmake_parse_arguments(A "" "NAME;INCLUDE" "DEPS;PRIVATE_DEPS" ${ARGN})
  if(NOT A_INCLUDE)
    set(A_INCLUDE "${CMAKE_CURRENT_SOURCE_DIR}/include")
  endif()
  file(GLOB_RECURSE _srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")
  if(_srcs)
    add_library(${A_NAME} STATIC ${_srcs})
    target_include_directories(${A_NAME} PUBLIC "${A_INCLUDE}")
    target_link_libraries(${A_NAME} PUBLIC ${A_DEPS} PRIVATE labmm_build ${A_PRIVATE_DEPS})
    set_target_properties(${A_NAME} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  else()
    add_library(${A_NAME} INTERFACE)
    target_include_directories(${A_NAME} INTERFACE "${A_INCLUDE}")
    target_link_libraries(${A_NAME} INTERFACE ${A_DEPS})
  endif()
endfunction()

add_custom_target(labmm_sanitize_tests)
# The benchmarks that compile only beside a peer (LABMM_WITH_PEERS): `./toolchain/dev test`
# builds this target in a tree of its own, so peer-only code keeps compiling.
add_custom_target(labmm_peer_benchmarks)

function(labmm_add_test)
  cmake_parse_arguments(A "SERIAL;SANITIZE" "NAME;TIMEOUT" "SOURCES;LABELS;LIBS;ARGS" ${ARGN})
  if(LABMM_SANITIZE)
    if(NOT A_SANITIZE OR "timing" IN_LIST A_LABELS)
      return()
    endif()
  endif()
  add_executable(${A_NAME} ${A_SOURCES})
  target_link_libraries(${A_NAME} PRIVATE labmm_build labmm_test_support ${A_LIBS})
  add_test(NAME ${A_NAME} COMMAND ${A_NAME} ${A_ARGS})
  if(NOT A_TIMEOUT)
    set(A_TIMEOUT 300)
  endif()
  set(_labels ${A_LABELS})
  if(A_SANITIZE)
    list(APPEND _labels sanitize)
    add_dependencies(labmm_sanitize_tests ${A_NAME})
  endif()
  # The shared test main prints this line when a test skipped and none failed, so CTest (and
  # `./toolchain/dev test`'s summary) count the binary as skipped, never as passed.
  set_tests_properties(${A_NAME} PROPERTIES LABELS "${_labels}" TIMEOUT ${A_TIMEOUT}
                       SKIP_REGULAR_EXPRESSION "labmm test skipped: ")
  if(A_SERIAL)
    set_tests_properties(${A_NAME} PROPERTIES RUN_SERIAL TRUE)
  endif()
endfunction()

function(labmm_add_benchmark)
  cmake_parse_arguments(A "" "NAME" "SOURCES;LIBS" ${ARGN})
  if(NOT LABMM_BENCHMARKS OR LABMM_SANITIZE)
    return()
  endif()
  add_executable(${A_NAME} ${A_SOURCES})
  target_link_libraries(${A_NAME} PRIVATE labmm_build ${A_LIBS})
endfunction()
