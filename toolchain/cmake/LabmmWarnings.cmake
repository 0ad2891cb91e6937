# labmm_build: every project target links it. Warnings are errors on our code only.
add_library(labmm_build INTERFACE)
target_compile_features(labmm_build INTERFACE cxx_std_20)
target_compile_options(labmm_build INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast -Wcast-align
  -Woverloaded-virtual -Wnull-dereference -Wdouble-promotion -Wformat=2 -Wimplicit-fallthrough
  -Werror
  # Determinism: no fused multiply-add contraction, so sim and hardware builds, and two
  # compilers, round the same way (shared/ARCHITECTURE.md, determinism rules).
  -ffp-contract=off)

if(LABMM_SANITIZE)
  target_compile_options(labmm_build INTERFACE -fsanitize=${LABMM_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  target_link_options(labmm_build INTERFACE -fsanitize=${LABMM_SANITIZE})
  target_compile_definitions(labmm_build INTERFACE LABMM_SANITIZER_BUILD=1)
endif()
