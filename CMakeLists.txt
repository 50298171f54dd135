cmake_minimum_required(VERSION 3.18)
project(snapoff VERSION 0.1.0 LANGUAGES C)

# snapoff: pull-off dynamics of a rigid indenter from an adhesive viscoelastic
# half-space (Mueser & Persson). See README.md and docs/.

set(CMAKE_C_STANDARD 99)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type: Release, Debug, Sanitize" FORCE)
endif()

option(SNAPOFF_WERROR "Treat warnings as errors" ON)
set(SNAPOFF_WARN -Wall -Wextra)
if(SNAPOFF_WERROR)
  list(APPEND SNAPOFF_WARN -Werror)
endif()

# Sanitizer build: cmake -DCMAKE_BUILD_TYPE=Sanitize (ASan + UBSan).
set(CMAKE_C_FLAGS_SANITIZE "-O1 -g -fno-omit-frame-pointer -fsanitize=address,undefined -fno-sanitize-recover=undefined"
    CACHE STRING "C flags of the Sanitize build type" FORCE)
set(CMAKE_EXE_LINKER_FLAGS_SANITIZE "-fsanitize=address,undefined" CACHE STRING "" FORCE)
set(CMAKE_SHARED_LINKER_FLAGS_SANITIZE "-fsanitize=address,undefined" CACHE STRING "" FORCE)

# ---------------------------------------------------------------- dependencies
# Each missing dependency stops configuration with one line naming the Debian
# package to install (scripts/install-deps.sh installs them all).
find_package(PkgConfig QUIET)
if(NOT PkgConfig_FOUND)
  message(FATAL_ERROR "pkg-config not found: install the Debian package 'pkg-config' (or run scripts/install-deps.sh)")
endif()
pkg_check_modules(PETSC QUIET IMPORTED_TARGET PETSc>=3.18)
if(NOT PETSC_FOUND)
  message(FATAL_ERROR "PETSc >= 3.18 not found: install the Debian package 'petsc-dev' (or run scripts/install-deps.sh)")
endif()
pkg_check_modules(FFTW QUIET IMPORTED_TARGET fftw3)
if(NOT FFTW_FOUND)
  message(FATAL_ERROR "FFTW3 not found: install the Debian package 'libfftw3-dev' (or run scripts/install-deps.sh)")
endif()
# FFTW's MPI interface (the distributed 2-D transform, src/spectral.c): no
# pkg-config file in Debian's libfftw3-mpi-dev, so header and library directly
find_path(FFTW_MPI_INCLUDE_DIR fftw3-mpi.h HINTS ${FFTW_INCLUDE_DIRS})
find_library(FFTW_MPI_LIB fftw3_mpi HINTS ${FFTW_LIBRARY_DIRS})
if(NOT FFTW_MPI_INCLUDE_DIR OR NOT FFTW_MPI_LIB)
  message(FATAL_ERROR "FFTW3 MPI interface (fftw3-mpi.h, libfftw3_mpi) not found: install the Debian package 'libfftw3-mpi-dev' (or run scripts/install-deps.sh)")
endif()
# PETSc's HDF5 viewer header (petscviewerhdf5.h, the hdf5 snapshots) includes
# hdf5.h of the MPI build of HDF5 that Debian's PETSc is linked with
pkg_search_module(HDF5 QUIET IMPORTED_TARGET hdf5-openmpi hdf5-mpi)
if(NOT HDF5_FOUND)
  message(FATAL_ERROR "HDF5 (MPI build) not found: install the Debian package 'libhdf5-mpi-dev' (pulled in by 'petsc-dev', or run scripts/install-deps.sh)")
endif()
find_package(MPI QUIET COMPONENTS C)
if(NOT MPI_C_FOUND)
  message(FATAL_ERROR "MPI (C) not found: install the Debian package 'libopenmpi-dev' (pulled in by 'petsc-dev')")
endif()
find_path(SUNDIALS_INCLUDE_DIR ida/ida.h)
set(SUNDIALS_LIBS)
foreach(_c ida nvecpetsc sunlinsolspgmr sunlinsolspfgmr sunnonlinsolnewton sunnonlinsolpetscsnes generic)
  find_library(SUNDIALS_${_c}_LIB sundials_${_c})
  if(NOT SUNDIALS_${_c}_LIB)
    message(FATAL_ERROR "SUNDIALS library sundials_${_c} not found: install the Debian package 'libsundials-dev' (or run scripts/install-deps.sh)")
  endif()
  list(APPEND SUNDIALS_LIBS ${SUNDIALS_${_c}_LIB})
endforeach()
if(NOT SUNDIALS_INCLUDE_DIR OR NOT EXISTS ${SUNDIALS_INCLUDE_DIR}/nvector/nvector_petsc.h)
  message(FATAL_ERROR "SUNDIALS headers (ida/ida.h, nvector/nvector_petsc.h) not found: install the Debian package 'libsundials-dev'")
endif()
find_library(LAPACK_LIB lapack)
if(NOT LAPACK_LIB)
  message(FATAL_ERROR "LAPACK not found: install the Debian package 'liblapack-dev' (pulled in by 'petsc-dev')")
endif()
find_library(BLAS_LIB blas)
if(NOT BLAS_LIB)
  message(FATAL_ERROR "BLAS not found: install the Debian package 'libblas-dev' (pulled in by 'petsc-dev')")
endif()
find_library(MATH_LIB m)

# ---------------------------------------------------------------- provenance
# The commit in every summary, CSV header and snapshot: written at each build
# (cmake/git_hash.cmake), not once at configure time, which left an
# incrementally rebuilt binary reporting the commit CMake was configured at.
find_package(Git QUIET)
set(SNAPOFF_VERSION_ARGS -DSRC=${CMAKE_SOURCE_DIR} -DIN=${CMAKE_SOURCE_DIR}/include/snapoff/version.h.in
    -DOUT=${CMAKE_BINARY_DIR}/include/snapoff/version.h -DGIT=${GIT_EXECUTABLE} -DPROJECT_VERSION=${PROJECT_VERSION})
execute_process(COMMAND ${CMAKE_COMMAND} ${SNAPOFF_VERSION_ARGS} -P ${CMAKE_SOURCE_DIR}/cmake/git_hash.cmake)
add_custom_target(snapoff_version ALL COMMAND ${CMAKE_COMMAND} ${SNAPOFF_VERSION_ARGS} -P ${CMAKE_SOURCE_DIR}/cmake/git_hash.cmake
                  BYPRODUCTS ${CMAKE_BINARY_DIR}/include/snapoff/version.h
                  COMMENT "snapoff: commit of this build" VERBATIM)

# ---------------------------------------------------------------- library
file(GLOB_RECURSE SNAPOFF_LIB_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/*.c)
list(REMOVE_ITEM SNAPOFF_LIB_SOURCES ${CMAKE_SOURCE_DIR}/src/main.c)
add_library(snapoffcore STATIC ${SNAPOFF_LIB_SOURCES})
add_dependencies(snapoffcore snapoff_version)
target_include_directories(snapoffcore PUBLIC ${CMAKE_SOURCE_DIR}/include ${CMAKE_BINARY_DIR}/include
                           ${SUNDIALS_INCLUDE_DIR} ${FFTW_MPI_INCLUDE_DIR})
target_compile_options(snapoffcore PRIVATE ${SNAPOFF_WARN})
target_link_libraries(snapoffcore PUBLIC PkgConfig::PETSC ${FFTW_MPI_LIB} PkgConfig::FFTW PkgConfig::HDF5 ${SUNDIALS_LIBS} MPI::MPI_C ${LAPACK_LIB} ${BLAS_LIB} ${MATH_LIB})

add_executable(snapoff src/main.c)
target_compile_options(snapoff PRIVATE ${SNAPOFF_WARN})
target_link_libraries(snapoff PRIVATE snapoffcore)

# ---------------------------------------------------------------- tests, bench
enable_testing()
add_subdirectory(tests)
add_subdirectory(bench)
