# Benchmarks (not tests). `make bench` builds and runs them.
add_executable(bench_spectral bench_spectral.c)
target_compile_options(bench_spectral PRIVATE ${SNAPOFF_WARN})
target_link_libraries(bench_spectral PRIVATE snapoffcore)

add_custom_target(bench
                  COMMAND ${CMAKE_COMMAND} -E env OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 $<TARGET_FILE:bench_spectral>
                  DEPENDS bench_spectral
                  COMMENT "Running bench_spectral"
                  USES_TERMINAL)

# `make bench_pull`: wall time, steps, residuals and FFT pairs per step of
# -mode pull for R0 = 1, 8 at v_p = 0.01, 1 (docs/performance.md; several minutes).
add_custom_target(bench_pull
                  COMMAND ${CMAKE_COMMAND} -E env OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 bash ${CMAKE_SOURCE_DIR}/bench/bench_pull.sh $<TARGET_FILE:snapoff> ${CMAKE_SOURCE_DIR}
                  DEPENDS snapoff
                  COMMENT "Running bench/bench_pull.sh"
                  USES_TERMINAL)
