# The paper_experiment package: the static library paper_experiment (every solver and the station) and, built on
# its own, the example program paper_experiment_example (main.c). Needs only a C99 compiler and libm.
#
#   cmake -S . -B build && cmake --build build             the library and the example
#   cmake --install build --prefix PREFIX                  headers, library, CMake package
#
# A robot program links it either way:
#   add_subdirectory(path/to/paper_experiment)                   or   find_package(paper_experiment REQUIRED)
#   target_link_libraries(robot PRIVATE paper_experiment)        (paper_experiment::paper_experiment works too)
cmake_minimum_required(VERSION 3.10)
project(paper_experiment VERSION 1.0 LANGUAGES C)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
    set(paper_experiment_top_level ON)
else()
    set(paper_experiment_top_level OFF)
endif()
option(PAPER_EXPERIMENT_BUILD_EXAMPLE "Build paper_experiment_example (main.c)" ${paper_experiment_top_level})
option(PAPER_EXPERIMENT_INSTALL "Install the library, headers and CMake package" ${paper_experiment_top_level})

add_library(paper_experiment STATIC
    paper_experiment_R1_ekf.c
    paper_experiment_R1_estimator.c
    paper_experiment_R1_mhe.c
    paper_experiment_R2_ekf.c
    paper_experiment_R2_estimator.c
    paper_experiment_R2_mhe.c
    paper_experiment_nmpc.c
    paper_experiment_qp.c
    paper_experiment_station.c
    paper_experiment_status.c
    paper_experiment_timer.c
)
add_library(paper_experiment::paper_experiment ALIAS paper_experiment)
# -std=c99, not gnu99: no floating-point contraction, the same arithmetic as the Makefile's build
set_target_properties(paper_experiment PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF
                      POSITION_INDEPENDENT_CODE ON)
target_include_directories(paper_experiment PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/paper_experiment>)
find_library(PAPER_EXPERIMENT_MATH_LIBRARY m)
if(PAPER_EXPERIMENT_MATH_LIBRARY)
    target_link_libraries(paper_experiment PUBLIC m)
endif()

if(PAPER_EXPERIMENT_BUILD_EXAMPLE)
    add_executable(paper_experiment_example main.c)
    set_target_properties(paper_experiment_example PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON
                          C_EXTENSIONS OFF)
    target_link_libraries(paper_experiment_example PRIVATE paper_experiment)
endif()

if(PAPER_EXPERIMENT_INSTALL)
    set(paper_experiment_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/paper_experiment)
    install(TARGETS paper_experiment EXPORT paper_experimentTargets
            ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
            LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
            INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/paper_experiment)
    install(FILES
        paper_experiment_R1_ekf.h
        paper_experiment_R1_ekf_functions.h
        paper_experiment_R1_estimator.h
        paper_experiment_R1_mhe.h
        paper_experiment_R1_mhe_functions.h
        paper_experiment_R2_ekf.h
        paper_experiment_R2_ekf_functions.h
        paper_experiment_R2_estimator.h
        paper_experiment_R2_mhe.h
        paper_experiment_R2_mhe_functions.h
        paper_experiment_gate.h
        paper_experiment_linalg.h
        paper_experiment_modes.h
        paper_experiment_nmpc.h
        paper_experiment_nmpc_functions.h
        paper_experiment_qp.h
        paper_experiment_station.h
        paper_experiment_status.h
        paper_experiment_timer.h
        paper_experiment_ekf_workspace.inc
        paper_experiment_estimator_workspace.inc
        paper_experiment_mhe_workspace.inc
        paper_experiment_nmpc_workspace.inc
        paper_experiment_qps_workspace.inc
        paper_experiment_station_workspace.inc
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/paper_experiment)
    # the imported target is paper_experiment, as in the source tree; paper_experiment::paper_experiment is its alias
    install(EXPORT paper_experimentTargets FILE paper_experimentTargets.cmake DESTINATION ${paper_experiment_cmake_dir})
    file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/paper_experimentConfig.cmake
"# find_package(paper_experiment): the imported static library paper_experiment (alias paper_experiment::paper_experiment).
include(\"\${CMAKE_CURRENT_LIST_DIR}/paper_experimentTargets.cmake\")
if(NOT TARGET paper_experiment::paper_experiment)
    add_library(paper_experiment::paper_experiment INTERFACE IMPORTED)
    set_target_properties(paper_experiment::paper_experiment PROPERTIES INTERFACE_LINK_LIBRARIES paper_experiment)
endif()
")
    write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/paper_experimentConfigVersion.cmake
                                     VERSION ${PROJECT_VERSION} COMPATIBILITY ExactVersion)
    install(FILES ${CMAKE_CURRENT_BINARY_DIR}/paper_experimentConfig.cmake
                  ${CMAKE_CURRENT_BINARY_DIR}/paper_experimentConfigVersion.cmake
            DESTINATION ${paper_experiment_cmake_dir})
endif()
