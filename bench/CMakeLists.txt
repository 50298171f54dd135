# Benchmarks (not tests). `make bench` builds and runs them.
add_executable(bench_spectral bench_spectral.c)
target_compile_options(bench_spectral PRIVATE ${SNAPOFF_WARN})
target_link_libraries(bench_spectral PRIVATE snapoffcore)

# 2-D transform, distributed against replicated (docs/performance.md, the crossover):
# build/bench/bench_spectral2d, or mpiexec -n 2 build/bench/bench_spectral2d
add_executable(bench_spectral2d bench_spectral2d.c)
target_compile_options(bench_spectral2d PRIVATE ${SNAPOFF_WARN})
target_link_libraries(bench_spectral2d PRIVATE snapoffcore)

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

# `make convergence_study`: work-precision study of IDA, TS and GFMD on the R0 = 1
# cylinder (options/cylinder-R1.opts, E1/E0 = 100) at v_p = 1e-3, 0.1 and 10, and the
# speed-accuracy trade at equal error 1e-3 (docs/convergence.md). Long: about 27 min of
# CPU, two runs at a time (v_p = 1e-3 dominates; 18 min for the _agree target).
# Resumable: results in ${CMAKE_BINARY_DIR}/convergence/vp*/ (workprecision.csv,
# best.csv, reference.csv, report.md, wp_vp*.png), the trade table in
# ${CMAKE_BINARY_DIR}/convergence/trade.csv. `make convergence_study_agree`
# runs the other two velocities of docs/convergence.md (v_p = 1e-2 and 1).
find_program(SNAPOFF_PYTHON3 python3)
set(CONV_TOOL ${CMAKE_SOURCE_DIR}/bench/convergence_study.py)
set(CONV_OUT ${CMAKE_BINARY_DIR}/convergence)
set(CONV_COMMON --opts ${CMAKE_SOURCE_DIR}/options/cylinder-R1.opts --E1 100 -j 2 --plot
    --ida-rtol 1e-3,3e-4,1e-4,3e-5,1e-5,3e-6,1e-6,1e-7,1e-8 --ida-atol default,1e-8
    --ts-rtol 1e-4,3e-5,1e-5,3e-6,1e-6,3e-7,1e-7,1e-8
    --gfmd-variant paper:0.5,exponential:0.5 "--gfmd-extra=-gfmd_growth 1000")
# GFMD step ladders per v_p (inside the stable range, coarse to fine; docs/convergence.md)
set(CONV_DT_0.001 8e-3,4e-3,2e-3,1e-3,5e-4,2.5e-4)
set(CONV_DT_0.01 1e-3,5e-4,2.5e-4,1.25e-4,6.25e-5,3.125e-5)
set(CONV_DT_0.1 4e-4,2e-4,1e-4,5e-5,2.5e-5)
set(CONV_DT_1 2e-4,1e-4,5e-5,2.5e-5,1.25e-5,6.25e-6)
set(CONV_DT_10 1.6e-5,8e-6,4e-6,2e-6,1e-6,5e-7,2.5e-7,1.25e-7,6.25e-8)
foreach(_set trade agree)
  if(_set STREQUAL trade)
    set(_vps 0.001 0.1 10)
    set(_target convergence_study)
  else()
    set(_vps 0.01 1)
    set(_target convergence_study_agree)
  endif()
  set(_cmds)
  set(_dirs)
  foreach(_vp ${_vps})
    list(APPEND _cmds COMMAND ${CMAKE_COMMAND} -E env OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
         ${SNAPOFF_PYTHON3} ${CONV_TOOL} -b $<TARGET_FILE:snapoff> -o ${CONV_OUT}/vp${_vp} --vp ${_vp}
         --gfmd-dt ${CONV_DT_${_vp}} ${CONV_COMMON})
    list(APPEND _dirs ${CONV_OUT}/vp${_vp})
  endforeach()
  add_custom_target(${_target}
                    ${_cmds}
                    COMMAND ${SNAPOFF_PYTHON3} ${CONV_TOOL} trade ${_dirs} -o ${CONV_OUT}/${_set}.csv --time 3
                    DEPENDS snapoff
                    COMMENT "Running bench/convergence_study.py at v_p = ${_vps} (long)"
                    USES_TERMINAL VERBATIM)
endforeach()

# `make bench_sweep`: wall and CPU time of the whole R0 = 1, E1/E0 = 100 v_p sweep
# (19 points 1e-4 ... 1e2, -j 2, fresh folder; target < 5 min on 2 cores; docs/sweeps.md).
add_custom_target(bench_sweep
                  COMMAND ${CMAKE_COMMAND} -E env OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 bash ${CMAKE_SOURCE_DIR}/bench/bench_sweep.sh $<TARGET_FILE:snapoff> ${CMAKE_SOURCE_DIR}
                  DEPENDS snapoff
                  COMMENT "Running bench/bench_sweep.sh"
                  USES_TERMINAL)

# `make bench_scaling`: the contact solver's scaling table (issue 11;
# docs/performance.md): R0 = 1, 8, 64 x {force-free state, -mode static,
# pull at v_p = 0.01, 0.1, 1} and the sphere at 256^2, 512^2, preconditioners
# fourier and nystrom side by side. Hours with every row (R0 = 64 under
# fourier); resumable, results in build/bench_scaling/. Subsets:
# bash bench/bench_scaling.sh build/snapoff . -r "1 8" -s 256
add_custom_target(bench_scaling
                  COMMAND bash ${CMAKE_SOURCE_DIR}/bench/bench_scaling.sh $<TARGET_FILE:snapoff> ${CMAKE_SOURCE_DIR} -o ${CMAKE_BINARY_DIR}/bench_scaling
                  DEPENDS snapoff
                  COMMENT "Running bench/bench_scaling.sh (long)"
                  USES_TERMINAL)

# `make bench_dist`: strong scaling (1 and 2 ranks) and memory per rank of the
# sphere pull with the distributed 2-D transform at 512^2 and 1024^2, a short
# pull segment from a cached force-free state (docs/performance.md,
# "Distributed 2-D fields"; a few minutes, one run at a time).
add_custom_target(bench_dist
                  COMMAND bash ${CMAKE_SOURCE_DIR}/bench/bench_dist.sh $<TARGET_FILE:snapoff> ${CMAKE_SOURCE_DIR} -o ${CMAKE_BINARY_DIR}/bench_dist
                  DEPENDS snapoff
                  COMMENT "Running bench/bench_dist.sh"
                  USES_TERMINAL)

# `make bench_accuracy`: the target table of issue 12 (docs/performance.md, "Accuracy on
# request"): whole-process wall and CPU of -pull_accuracy 1e-3 at v_p = 1e-3, 1e-2, 0.1, 1
# against -integrator gfmd at the step that meets 1e-3 (about 2 min of CPU, one process at
# a time), with the ratios.
add_custom_target(bench_accuracy
                  COMMAND ${SNAPOFF_PYTHON3} ${CMAKE_SOURCE_DIR}/bench/accuracy_table.py -b $<TARGET_FILE:snapoff> --src ${CMAKE_SOURCE_DIR}
                          --out ${CMAKE_BINARY_DIR}/accuracy_table.md
                  DEPENDS snapoff
                  COMMENT "Running bench/accuracy_table.py"
                  USES_TERMINAL)
