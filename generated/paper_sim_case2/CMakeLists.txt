# The paper_sim_case2 package: the static library paper_sim_case2 (every solver and the station) and, built on
# its own, the example program paper_sim_case2_example (main.c). Needs only a C99 compiler and libm.
#
#   cmake -S . -B build && cmake --build build             the library and the example
#   cmake --install build --prefix PREFIX                  headers, library, CMake package
#
# A robot program links it either way:
#   add_subdirectory(path/to/paper_sim_case2)                   or   find_package(paper_sim_case2 REQUIRED)
#   target_link_libraries(robot PRIVATE paper_sim_case2)        (paper_sim_case2::paper_sim_case2 works too)
cmake_minimum_required(VERSION 3.10)
project(paper_sim_case2 VERSION 1.0 LANGUAGES C)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
    set(paper_sim_case2_top_level ON)
else()
    set(paper_sim_case2_top_level OFF)
endif()
option(PAPER_SIM_CASE2_BUILD_EXAMPLE "Build paper_sim_case2_example (main.c)" ${paper_sim_case2_top_level})
option(PAPER_SIM_CASE2_INSTALL "Install the library, headers and CMake package" ${paper_sim_case2_top_level})

add_library(paper_sim_case2 STATIC
    paper_sim_case2_R1_ekf.c
    paper_sim_case2_R1_estimator.c
    paper_sim_case2_R1_mhe.c
    paper_sim_case2_R2_ekf.c
    paper_sim_case2_R2_estimator.c
    paper_sim_case2_R2_mhe.c
    paper_sim_case2_R3_ekf.c
    paper_sim_case2_R3_estimator.c
    paper_sim_case2_R3_mhe.c
    paper_sim_case2_nmpc.c
    paper_sim_case2_qp.c
    paper_sim_case2_station.c
    paper_sim_case2_status.c
    paper_sim_case2_timer.c
)
add_library(paper_sim_case2::paper_sim_case2 ALIAS paper_sim_case2)
# -std=c99, not gnu99: no floating-point contraction, the same arithmetic as the Makefile's build
set_target_properties(paper_sim_case2 PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF
                      POSITION_INDEPENDENT_CODE ON)
target_include_directories(paper_sim_case2 PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/paper_sim_case2>)
find_library(PAPER_SIM_CASE2_MATH_LIBRARY m)
if(PAPER_SIM_CASE2_MATH_LIBRARY)
    target_link_libraries(paper_sim_case2 PUBLIC m)
endif()

if(PAPER_SIM_CASE2_BUILD_EXAMPLE)
    add_executable(paper_sim_case2_example main.c)
    set_target_properties(paper_sim_case2_example PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON
                          C_EXTENSIONS OFF)
    target_link_libraries(paper_sim_case2_example PRIVATE paper_sim_case2)
endif()

if(PAPER_SIM_CASE2_INSTALL)
    set(paper_sim_case2_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/paper_sim_case2)
    install(TARGETS paper_sim_case2 EXPORT paper_sim_case2Targets
            ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
            LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
            INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/paper_sim_case2)
    install(FILES
        paper_sim_case2_R1_ekf.h
        paper_sim_case2_R1_ekf_functions.h
        paper_sim_case2_R1_estimator.h
        paper_sim_case2_R1_mhe.h
        paper_sim_case2_R1_mhe_functions.h
        paper_sim_case2_R2_ekf.h
        paper_sim_case2_R2_ekf_functions.h
        paper_sim_case2_R2_estimator.h
        paper_sim_case2_R2_mhe.h
        paper_sim_case2_R2_mhe_functions.h
        paper_sim_case2_R3_ekf.h
        paper_sim_case2_R3_ekf_functions.h
        paper_sim_case2_R3_estimator.h
        paper_sim_case2_R3_mhe.h
        paper_sim_case2_R3_mhe_functions.h
        paper_sim_case2_gate.h
        paper_sim_case2_linalg.h
        paper_sim_case2_modes.h
        paper_sim_case2_nmpc.h
        paper_sim_case2_nmpc_functions.h
        paper_sim_case2_qp.h
        paper_sim_case2_station.h
        paper_sim_case2_status.h
        paper_sim_case2_timer.h
        paper_sim_case2_ekf_workspace.inc
        paper_sim_case2_estimator_workspace.inc
        paper_sim_case2_mhe_workspace.inc
        paper_sim_case2_nmpc_workspace.inc
        paper_sim_case2_qps_workspace.inc
        paper_sim_case2_station_workspace.inc
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/paper_sim_case2)
    # the imported target is paper_sim_case2, as in the source tree; paper_sim_case2::paper_sim_case2 is its alias
    install(EXPORT paper_sim_case2Targets FILE paper_sim_case2Targets.cmake DESTINATION ${paper_sim_case2_cmake_dir})
    file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/paper_sim_case2Config.cmake
"# find_package(paper_sim_case2): the imported static library paper_sim_case2 (alias paper_sim_case2::paper_sim_case2).
include(\"\${CMAKE_CURRENT_LIST_DIR}/paper_sim_case2Targets.cmake\")
if(NOT TARGET paper_sim_case2::paper_sim_case2)
    add_library(paper_sim_case2::paper_sim_case2 INTERFACE IMPORTED)
    set_target_properties(paper_sim_case2::paper_sim_case2 PROPERTIES INTERFACE_LINK_LIBRARIES paper_sim_case2)
endif()
")
    write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/paper_sim_case2ConfigVersion.cmake
                                     VERSION ${PROJECT_VERSION} COMPATIBILITY ExactVersion)
    install(FILES ${CMAKE_CURRENT_BINARY_DIR}/paper_sim_case2Config.cmake
                  ${CMAKE_CURRENT_BINARY_DIR}/paper_sim_case2ConfigVersion.cmake
            DESTINATION ${paper_sim_case2_cmake_dir})
endif()
