# core/runtime: executive, topics (Ring, Latest), clocks, hal interfaces, messages. Std only:
# no threads, no OS clock (the wall-clock executive and the monotonic clock are in drivers/linux).
labmm_add_library(NAME labmm_runtime)
# Every user of the runtime needs C++20 (std::span, std::bit_width). Stated on the target, so it
# holds even where a dependency's config file lowers CMAKE_CXX_STANDARD (ViSP's sets 17).
target_compile_features(labmm_runtime PUBLIC cxx_std_20)
