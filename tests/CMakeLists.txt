# snapoff tests. Labels:
#   fast   short tests: the default of scripts/test.sh's Sanitize stage (ctest -L fast)
#   unit   C unit tests of the library (tests/unit/*.c, linking snapoffcore)
#   integration  shell tests of the snapoff executable (tests/integration/*.sh)
#   mpi    tests that start several MPI ranks
#   long, matrix  excluded from the default suite (ctest -LE 'long|matrix')
#
# Helpers, so that a further test is one line:
#   snapoff_unit_test(NAME [NP n] [LABELS l...] [TIMEOUT s])   (LABELS default: fast; TIMEOUT 120)
#       builds tests/unit/NAME.c against snapoffcore (once) and runs it, on n
#       MPI ranks if NP > 1 (test name NAME_npN, label mpi added).
#   snapoff_integration_test(NAME SCRIPT [LABELS l...] [NP n] [TIMEOUT s] [ARGS a...])  (same defaults; NP: cores it occupies)
#       runs bash tests/integration/SCRIPT <snapoff binary> <source dir> [a...].

# OpenMPI refuses to run as root (CI containers) and to start more ranks than
# cores unless told; every test gets this environment. XDG_CACHE_HOME: the
# FFTW wisdom of runs planned with MEASURE (-fftw_wisdom's default location)
# goes to the build folder, never to the user's ~/.cache.
set(SNAPOFF_TEST_ENV
    "OMPI_ALLOW_RUN_AS_ROOT=1" "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1" "OMPI_MCA_rmaps_base_oversubscribe=1"
    "MPIEXEC=${MPIEXEC_EXECUTABLE}" "XDG_CACHE_HOME=${CMAKE_BINARY_DIR}/test-cache")
set(SNAPOFF_MPIEXEC_OVERSUBSCRIBE)
if(MPIEXEC_EXECUTABLE)
  execute_process(COMMAND ${MPIEXEC_EXECUTABLE} --version OUTPUT_VARIABLE _mpiv ERROR_VARIABLE _mpiv RESULT_VARIABLE _r)
  if(_mpiv MATCHES "Open MPI|OpenRTE")
    set(SNAPOFF_MPIEXEC_OVERSUBSCRIBE --oversubscribe)
  endif()
endif()

function(snapoff_unit_test name)
  cmake_parse_arguments(PARSE_ARGV 1 T "" "NP;TIMEOUT" "LABELS")
  if(NOT T_NP)
    set(T_NP 1)
  endif()
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 120)
  endif()
  if(NOT T_LABELS)
    set(T_LABELS fast)
  endif()
  if(NOT TARGET ${name})
    add_executable(${name} ${CMAKE_CURRENT_SOURCE_DIR}/unit/${name}.c)
    target_compile_options(${name} PRIVATE ${SNAPOFF_WARN})
    target_link_libraries(${name} PRIVATE snapoffcore)
  endif()
  if(T_NP GREATER 1)
    set(tname ${name}_np${T_NP})
    add_test(NAME ${tname}
             COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${T_NP} ${SNAPOFF_MPIEXEC_OVERSUBSCRIBE} ${MPIEXEC_PREFLAGS}
                     $<TARGET_FILE:${name}> ${MPIEXEC_POSTFLAGS})
    list(APPEND T_LABELS mpi)
    set(env ${SNAPOFF_TEST_ENV})
  else()
    set(tname ${name})
    add_test(NAME ${tname} COMMAND ${name})
    # an MPI singleton, started without mpiexec: the start-up environment
    # snapoff's main() sets for itself (src/startup.c, docs/performance.md)
    set(env ${SNAPOFF_TEST_ENV} "OMPI_MCA_ess_singleton_isolated=1" "OMPI_MCA_pml=ob1" "HWLOC_COMPONENTS=-gl" "OMPI_MCA_orte_create_session_dirs=0")
  endif()
  list(APPEND T_LABELS unit)
  set_tests_properties(${tname} PROPERTIES LABELS "${T_LABELS}" TIMEOUT ${T_TIMEOUT} PROCESSORS ${T_NP}
                                           ENVIRONMENT "${env}")
endfunction()

function(snapoff_integration_test name script)
  cmake_parse_arguments(PARSE_ARGV 2 T "" "TIMEOUT;NP" "LABELS;ARGS")
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 120)
  endif()
  if(NOT T_NP)
    set(T_NP 1)
  endif()
  if(NOT T_LABELS)
    set(T_LABELS fast)
  endif()
  list(APPEND T_LABELS integration)
  add_test(NAME ${name} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/integration/${script} $<TARGET_FILE:snapoff> ${CMAKE_SOURCE_DIR} ${T_ARGS})
  set_tests_properties(${name} PROPERTIES LABELS "${T_LABELS}" TIMEOUT ${T_TIMEOUT} PROCESSORS ${T_NP}
                                          ENVIRONMENT "${SNAPOFF_TEST_ENV}")
endfunction()

# ---------------------------------------------------------------- unit tests
snapoff_unit_test(test_czm)        # Wang CZM: FD of V, V'; continuity at 0; closed-form values
snapoff_unit_test(test_dense)      # dense zone kernels: Gram product in dgemm's order (bit for bit vs a plain loop), LU solve vs getrs
snapoff_unit_test(test_spectral)   # spectral operator on single modes, linearity, counter; model stress
snapoff_unit_test(test_spectral NP 2) # the same on 2 ranks (distributed Vec, gathered transform)
snapoff_unit_test(test_spectral2d)        # 2-D operator (sphere) on single modes cos/sin(q.r): sigma = |q| E/2 u; sphere grid, h, total force
snapoff_unit_test(test_spectral2d NP 2)   # the same on 2 ranks
snapoff_unit_test(test_spectral_dist)      # distributed 2-D transform (FFTW-MPI slabs) against closed form, serial r2c_2d and one rank (bit for bit); gathers
snapoff_unit_test(test_spectral_dist NP 2) # the same on 2 ranks
snapoff_unit_test(test_spectral_dist NP 3) # and on 3 (oversubscribed; n = 4, 6: ranks without rows or mode columns)
snapoff_unit_test(test_spectral_modes)      # mode space (orthonormal coefficients): analytic norms, Parseval, round trip, diagonal operators, one rank bit for bit
snapoff_unit_test(test_spectral_modes NP 2)
snapoff_unit_test(test_spectral_modes NP 3)
snapoff_unit_test(test_reduce)             # rank-independent reductions (src/reduce.c): dot, mdot, norms, sum, split phase, 2 blocks, WRMS vs one-rank copy, bit for bit
snapoff_unit_test(test_reduce NP 2)        # the same on 2 ranks
snapoff_unit_test(test_reduce NP 3)        # and on 3 (oversubscribed)
snapoff_unit_test(test_rheology)   # complex/effective moduli against the spec's closed form
snapoff_unit_test(test_contract)   # issue 13 item 5: every registered czm, rheology, geometry, integrator keeps its header's contract

# ---------------------------------------------------------------- integration tests
snapoff_integration_test(bad_input bad_input.sh)  # refused input: exit != 0, one stderr line, no files touched
snapoff_integration_test(early_refusal early_refusal.sh TIMEOUT 300)  # issue 13: every refusal before anything is written; earlier CSV/summary byte-identical
snapoff_integration_test(atomic_output atomic_output.sh TIMEOUT 300)  # issue 13: atomic outputs; full disk, bad paths, SIGTERM leave earlier files intact
snapoff_integration_test(help help.sh)            # -help lists every option with its unit; -help -mode M lists that mode's PETSc solver options
snapoff_integration_test(provenance provenance.sh ARGS ${CMAKE_COMMAND})  # the commit a binary reports is the one it was built from (version.h written at every build; -dirty)
snapoff_integration_test(fuzz fuzz.sh NP 2 TIMEOUT 300)  # issue 13 item 6: 250 seeded random option sets / options files (seed printed), SIGKILL, capabilities
snapoff_integration_test(fftw_wisdom fftw_wisdom.sh)  # -fftw_wisdom: created, reused (same F_p to 1e-9), none/ESTIMATE write nothing, corrupt/unwritable silent, two runs at once keep both sizes
snapoff_integration_test(reproducible reproducible.sh TIMEOUT 300)  # issue 13 item 4: the same command twice: summaries equal but for the timing keys, CSVs byte-identical (MEASURE with wisdom, ESTIMATE, checkpoints, progress, static)
# 1 vs 2 ranks, static pull-off and pull on a coarse grid (dx = 1/256): the
# same steps, bit-identical summaries (asserted to 1e-10); about 30 s in
# total, Release or Sanitize (2 ranks on 2 cores), so also "fast". Was 20 s +
# 90 s before the static solver was sped up: if it grows past 60 s again, drop
# the label fast here.
snapoff_integration_test(mpi mpi.sh LABELS mpi fast NP 2 TIMEOUT 600)
# The sphere with the distributed 2-D transform on 1, 2 and 3 ranks (64^2):
# bit-identical summaries and CSV rows (asserted to 1e-10), the zone
# preconditioners on 2 ranks, and the replicated r2c_2d path as a second
# method, exact restart on 2 ranks. 14 runs: 28 s wall at load 1, 150 s at
# load 7 on 2 cores (the 3-rank run is oversubscribed): in the default
# suite, not in the Sanitize stage's "fast".
snapoff_integration_test(sphere_mpi sphere_mpi.sh LABELS mpi NP 2 TIMEOUT 900)

# --- static solver tests (owned by the lead)
# Continuum F_p(0) (spec section 7) within the issue's tolerances: R0 = 1 at
# the spec's grid dx = 1/1024; R0 = 8 and 64 at dx = 1/2048 with gc held fixed
# (spec section 1: "same physics, other numerics"). At dx = 1/1024 the
# discretisation error alone is +0.16 % (R0 = 8) and +0.18 % (R0 = 64): the
# cohesive zone is only about 5 cells wide there; it falls 4-7x per halving
# of dx (docs/static-pulloff.md section 4, docs/validation.md section 1).
snapoff_integration_test(static_R1 static_pulloff.sh LABELS static TIMEOUT 600 ARGS 1 0.005)
# R0 = 8, dx = 1/2048 (N = 65536), started near the maximum: about 80 s CPU
# once, 9 s since session 16 (the predictors of the golden section, the scan
# and the first step): in the default suite now
snapoff_integration_test(static_R8 static_pulloff.sh LABELS static TIMEOUT 600 ARGS 8 0.0015 -dx 0.00048828125 -static_start near_max)
# R0 = 64, dx = 1/2048 (N = 524288), near the maximum, a 16-point fine scan
# (the saw-tooth is below 0.02 % there), Newton handed to the trust-region
# minimiser after 3 stalled iterations: 2406 s CPU measured once (+0.043 %),
# 148 s since session 16 (+0.042 %): in the default suite now
snapoff_integration_test(static_R64 static_pulloff.sh LABELS static TIMEOUT 3600 ARGS 64 0.001 -dx 0.00048828125 -static_start near_max -static_start_b 1.04 -static_dz 0.004 -static_stop_drop 0.001 -static_fine_n 16 -static_newton_stall 3)
snapoff_integration_test(static_nearmax static_nearmax.sh LABELS static TIMEOUT 600 ARGS 1)       # near_max start = full continuation within h/4 (h the tooth height), R0 = 1
snapoff_integration_test(static_nearmax_R8 static_nearmax.sh LABELS static TIMEOUT 600 ARGS 8)  # the same at R0 = 8 (~26 s; long before session 16)
# Flat punches (docs/punch.md): -mode theory against the closed forms; the
# line punch's static F_p, d_max, W against the periodic-cell continuum at two
# lattice-rule grids (deviation ~ l_cz/rho0, falls ~4x, Richardson within
# 0.3 %); exact force-free start; refusals. About 10 s CPU.
snapoff_integration_test(punch_static punch_static.sh LABELS static TIMEOUT 600)
# Order of convergence of F_p(0) in dx (gc fixed): convergence study 1/256..1/1024.
snapoff_integration_test(static_convergence static_convergence.sh LABELS static TIMEOUT 900)

# --- Persson-Brener theory (spec section 7)
snapoff_unit_test(test_theory)     # Persson-Brener I(omega), q_c(v), G/G0, q0 fit; static pull-off formulas

# --- dynamic pull-off (-mode pull)
snapoff_unit_test(test_contact)      # contact operator: woodbury exact (1 GMRES iteration) in 1-D and 2-D, SPD surrogate, reuse, fallback, residual
snapoff_unit_test(test_contact NP 2) # the same on 2 ranks (replicated zone solve)
snapoff_unit_test(test_relaxation)  # one mode under step strain through the DAE residual/stress: sigma(t) vs closed-form E(t) (maxwell, kelvin, prony) to 1e-6
snapoff_unit_test(test_quadrature)  # corrected trapezoid rule of the step integrals (-pull_quadrature hermite): exact for cubics, -h^5/720 f'''' for t^4, 4th order composite (analytic)
snapoff_unit_test(test_dae)   # DAE: residual on one mode, J v vs central difference, P^-1 J v = v for uniform V'', FFT counts
snapoff_integration_test(pull_output pull_output.sh)                        # CSV/summary contract, failure path
snapoff_integration_test(pull_forms pull_forms.sh LABELS pull TIMEOUT 600)  # sls_kelvin = sls_maxwell to 1e-6
snapoff_integration_test(pull_eta pull_eta.sh LABELS pull TIMEOUT 600)      # eta/10, eta/100, eta = 0 change Fp, W < 2e-5 (measured <= 7.8e-7)
snapoff_integration_test(pull_elastic pull_elastic.sh LABELS pull long TIMEOUT 1800) # elastic pull vs static Fp within 1e-3
snapoff_integration_test(pull_linear_response pull_linear_response.sh LABELS pull fast TIMEOUT 300) # small v_p: F_p/F_p(0) - 1 vs Persson-Brener with q0 from the paper's a0 (scaled by g_c^2) within 15 % (measured 2.4 %), ~4 s
snapoff_integration_test(pull_elastic_coarse pull_elastic_coarse.sh LABELS pull fast TIMEOUT 300) # the same at dx = 1/256 (~7 s): |Fp - Fp_tooth| <= tooth height (6.6e-3; measured 1.8e-4)
snapoff_integration_test(options_doc options_doc.sh)  # docs/options.md == snapoff -help
snapoff_integration_test(pull_ts pull_ts.sh LABELS pull TIMEOUT 600)  # -integrator ts (bdf, arkimex l2) vs ida: Fp, W to 1e-4 / 1e-3
snapoff_integration_test(pull_monotone pull_monotone.sh LABELS pull TIMEOUT 900)  # F_p(v_p) rises from F_p(0), stays below sigma_c w
snapoff_integration_test(pull_energy pull_energy.sh LABELS pull TIMEOUT 600)  # W = dE_el + dE_int + E_diss within 5e-7 W (measured 1.9e-8; maxwell, kelvin); snapshots
snapoff_integration_test(pull_quadrature pull_quadrature.sh LABELS pull TIMEOUT 300)  # -pull_quadrature hermite against gauss3 on the same steps: W 1e-5, E_diss 1e-4 (measured 3e-7, 2e-6), balance; gfmd + hermite refused
snapoff_integration_test(pull_lean_vec pull_lean_vec.sh LABELS pull)  # -ida_lean_vec true = false: every summary value and CSV row identical
snapoff_integration_test(pull_gmres_lean pull_gmres_lean.sh LABELS pull fast)  # -ida_linsol gmres = spgmr: every summary value and CSV row identical, 3 scenes (converged, reduced-residual, zero-iteration and failure paths)
snapoff_integration_test(pull_pc_refresh pull_pc_refresh.sh LABELS pull)  # preconditioner refresh at Newton iterates vs IDA's set-ups only: as accurate (R0 = 1 against stored references, R0 = 8 on/off 1e-4), fewer Krylov per Newton
snapoff_integration_test(pull_relative_cap pull_relative_cap.sh LABELS pull fast)  # -ida_relative_cap: a cap that never binds = IDA's weights bit for bit; one that binds changes the steps and meets 1e-3; negative refused
snapoff_integration_test(pull_eta_fixed pull_eta_fixed.sh LABELS pull fast)  # -ida_eta_fixed_max 1.2: at least 5 % fewer steps than IDA's 2 (measured -9.5 %), both within 1e-3 of the stored rtol 1e-11 reference
snapoff_integration_test(pull_newton_carry pull_newton_carry.sh LABELS pull fast)  # -ida_newton_test carry (-pull_accuracy's default with eta 1.2): Newton per step <= 0.8x IDA's test (measured 0.61), all runs within 1e-3 of the stored references
# issue 12 items 5, 6: -pull_accuracy EPS meets EPS in F_p and W against the stored rtol 1e-11 references, and
# -pull_error_estimate is within a factor 3 of the true error (floored at EPS/100); the full ladder EPS = 1e-2,
# 1e-3, 1e-4 at v_p = 1e-3 and 1 (~31 s CPU) is long, two rungs of it (~11 s) are fast
snapoff_integration_test(pull_accuracy pull_accuracy.sh LABELS pull fast TIMEOUT 300 ARGS 1:1e-3 1e-3:1e-2)
snapoff_integration_test(pull_accuracy_ladder pull_accuracy.sh LABELS pull long TIMEOUT 1800 ARGS 1e-3:1e-2 1e-3:1e-3 1e-3:1e-4 1:1e-2 1:1e-3 1:1e-4)
snapoff_integration_test(pull_checkpoint pull_checkpoint.sh LABELS pull TIMEOUT 300)  # SIGTERM/SIGINT: exit 128+sig, "interrupted", checkpoint; restart = uninterrupted (gfmd and ida 1e-10, steps and rows equal, measured identical); other scene refused
snapoff_integration_test(pull_restart_ida pull_restart_ida.sh LABELS pull NP 2 TIMEOUT 600)  # issue 13 item 3: IDA restart step for step (-pull_stop_after_steps k): R0 = 1 at 2 points, R0 = 8 nystrom and woodbury, twice, 2 ranks: summary 1e-10 (measured identical), counts and rows equal

# --- robustness matrix (issue 3): R0 = 1, E1/E0 in {10,100,1000}, vp in {1e-3..10}, ida and ts (~5 min on 2 cores)
add_test(NAME matrix COMMAND bash ${CMAKE_SOURCE_DIR}/scripts/matrix.sh -b $<TARGET_FILE:snapoff> -o ${CMAKE_BINARY_DIR}/matrix --no-docs --strict)
set_tests_properties(matrix PROPERTIES LABELS matrix TIMEOUT 3600 PROCESSORS 2 ENVIRONMENT "${SNAPOFF_TEST_ENV}")
snapoff_integration_test(pull_gfmd pull_gfmd.sh LABELS pull TIMEOUT 300)  # explicit GFMD vs IDA 1e-8: step halving, first order, Richardson
snapoff_integration_test(static_state static_state.sh LABELS static TIMEOUT 300)  # -static_state cache: loaded = computed bit for bit; other scenes refused
snapoff_integration_test(static_tao_modes static_tao_modes.sh LABELS static fast TIMEOUT 300)  # trust region on the Fourier coefficients = on the field; one pair per CG iteration
snapoff_integration_test(static_shift static_shift.sh LABELS static fast TIMEOUT 300)  # edge-shift predictor = the old continuation (R0 = 1), fewer trust-region iterations
snapoff_integration_test(static_progress static_progress.sh LABELS static fast TIMEOUT 300)  # -static_progress: lines with the phase and the counts, none with -quiet or 0, the same summary; -1 refused
snapoff_integration_test(static_shortcut_R8 static_shift.sh ARGS R8 LABELS static TIMEOUT 600)  # the same and the final-snap shortcut at R0 = 8 (~45 s)
snapoff_integration_test(static_scan_predict static_scan_predict.sh LABELS static fast TIMEOUT 300)  # the fine scan and golden section with the edge-shift predictor against without: Fp_tooth 1e-9 / h, Fp within h/2, fewer trust-region iterations (R0 = 8, near_max, 8 points)
snapoff_integration_test(static_forcefree static_forcefree.sh LABELS static TIMEOUT 300)  # force-free state by load control = by the bracket in z where both find the same state; F(0) = 0
snapoff_integration_test(pull_cohesive_limit pull_cohesive_limit.sh LABELS pull TIMEOUT 300)  # v_p -> inf, E1 -> inf: F_p -> rigid frozen limit from the t0 gap; F_p/(sigma_c w) -> 1.43
snapoff_integration_test(sweep_resume sweep_resume.sh LABELS sweep NP 2 TIMEOUT 600)  # scripts/sweep.sh: collection = direct run, resume, shared folder, kill -9 mid-run + resume = uninterrupted
snapoff_integration_test(gridrun gridrun.sh)  # scripts/gridrun.py on stand-in commands: -j bound, finished rule, timeout, SIGTERM
snapoff_integration_test(pull_gfmd_agree pull_gfmd_agree.sh LABELS pull long TIMEOUT 1800)  # GFMD vs IDA 1e-8 within 1e-3 on Fp, W at vp 1e-2, 0.1, 1 (cylinder-R1); ~3 min CPU
snapoff_integration_test(sphere_pull sphere_pull.sh LABELS pull TIMEOUT 600)         # sphere pull 128^2/256^2: separates, energy balance, a_0 vs JKR, JKR < Fp <= sigma_c A, grid agreement (~30 s CPU)
snapoff_integration_test(punch_pull punch_pull.sh LABELS pull TIMEOUT 600)          # line punch W(v_p) limits: v_p 1e-6 / 1e3 vs elastic E0 / E1 pulls, elastic pull vs static, W(0.03) >= 2x both (~8 s CPU)
snapoff_integration_test(sphere_scan sphere_scan.sh LABELS pull long TIMEOUT 3600)   # sphere v_p scan: exponents of the Fp, W excess in the 'roughly sqrt' band [0.35, 0.75]
# --- issue 4: adaptive-tolerance regression (stored reference tests/regression/pull_R1_vp0.1.ref) and the extremes
snapoff_integration_test(regression_tol regression_tol.sh LABELS pull regression TIMEOUT 600)  # IDA, TS at rtol 1e-3/1e-5/1e-7: err <= C rtol, shrinking; counts within +10 %
snapoff_integration_test(extremes extremes.sh LABELS long NP 2 TIMEOUT 3600)  # E1/E0 1e4, vp 1e-4/100, rtol 1e-2/1e-10: implicit separate, explicit separate or stop with the stability message
snapoff_integration_test(regression_tol_reference regression_tol.sh LABELS pull long TIMEOUT 1800 ARGS ida reference)  # re-runs the stored reference (IDA 1e-12) and its TSBDF5 check to 1e-8

# --- issue 14 item 4: HDF5 snapshots (-pull_snapshots_format hdf5) and their XDMF index
# snapoff_h5check: reads them back with PetscViewerHDF5 + VecLoad (tests/tools/snapoff_h5check.c)
add_executable(snapoff_h5check ${CMAKE_CURRENT_SOURCE_DIR}/tools/snapoff_h5check.c)
target_compile_options(snapoff_h5check PRIVATE ${SNAPOFF_WARN})
target_link_libraries(snapoff_h5check PRIVATE snapoffcore)
# round trip: snap.h5 read back on 1 and 2 ranks = the CSV snapshots, the -output rows, the summary; snap.xmf well-formed with existing datasets; written on 2 ranks = 1; atomic (refusals, SIGTERM)
snapoff_integration_test(pull_hdf5 pull_hdf5.sh LABELS pull mpi NP 2 TIMEOUT 600 ARGS $<TARGET_FILE:snapoff_h5check>)
