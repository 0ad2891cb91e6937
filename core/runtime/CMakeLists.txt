# core/runtime: executive, topics (Ring, Latest), clocks, hal interfaces, messages. Std only.
labmm_add_library(NAME labmm_runtime)
