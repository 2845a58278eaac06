# The turning_observer package: the static library turning_observer (every solver and the station) and, built on
# its own, the example program turning_observer_example (main.c). Needs only a C99 compiler and libm.
#
#   cmake -S . -B build && cmake --build build             the library and the example
#   cmake --install build --prefix PREFIX                  headers, library, CMake package
#
# A robot program links it either way:
#   add_subdirectory(path/to/turning_observer)                   or   find_package(turning_observer REQUIRED)
#   target_link_libraries(robot PRIVATE turning_observer)        (turning_observer::turning_observer works too)
cmake_minimum_required(VERSION 3.10)
project(turning_observer VERSION 1.0 LANGUAGES C)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
    set(turning_observer_top_level ON)
else()
    set(turning_observer_top_level OFF)
endif()
option(TURNING_OBSERVER_BUILD_EXAMPLE "Build turning_observer_example (main.c)" ${turning_observer_top_level})
option(TURNING_OBSERVER_INSTALL "Install the library, headers and CMake package" ${turning_observer_top_level})

add_library(turning_observer STATIC
    turning_observer_A1_ekf.c
    turning_observer_A1_estimator.c
    turning_observer_A1_mhe.c
    turning_observer_A2_ekf.c
    turning_observer_A2_estimator.c
    turning_observer_A2_mhe.c
    turning_observer_G3_ekf.c
    turning_observer_G3_estimator.c
    turning_observer_G3_mhe.c
    turning_observer_H_ekf.c
    turning_observer_H_estimator.c
    turning_observer_H_mhe.c
    turning_observer_N_ekf.c
    turning_observer_N_estimator.c
    turning_observer_N_mhe.c
    turning_observer_nmpc.c
    turning_observer_qp.c
    turning_observer_station.c
    turning_observer_status.c
    turning_observer_timer.c
)
add_library(turning_observer::turning_observer ALIAS turning_observer)
# -std=c99, not gnu99: no floating-point contraction, the same arithmetic as the Makefile's build
set_target_properties(turning_observer PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF
                      POSITION_INDEPENDENT_CODE ON)
target_include_directories(turning_observer PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/turning_observer>)
find_library(TURNING_OBSERVER_MATH_LIBRARY m)
if(TURNING_OBSERVER_MATH_LIBRARY)
    target_link_libraries(turning_observer PUBLIC m)
endif()

if(TURNING_OBSERVER_BUILD_EXAMPLE)
    add_executable(turning_observer_example main.c)
    set_target_properties(turning_observer_example PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON
                          C_EXTENSIONS OFF)
    target_link_libraries(turning_observer_example PRIVATE turning_observer)
endif()

if(TURNING_OBSERVER_INSTALL)
    set(turning_observer_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/turning_observer)
    install(TARGETS turning_observer EXPORT turning_observerTargets
            ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
            LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
            INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/turning_observer)
    install(FILES
        turning_observer_A1_ekf.h
        turning_observer_A1_ekf_functions.h
        turning_observer_A1_estimator.h
        turning_observer_A1_mhe.h
        turning_observer_A1_mhe_functions.h
        turning_observer_A2_ekf.h
        turning_observer_A2_ekf_functions.h
        turning_observer_A2_estimator.h
        turning_observer_A2_mhe.h
        turning_observer_A2_mhe_functions.h
        turning_observer_G3_ekf.h
        turning_observer_G3_ekf_functions.h
        turning_observer_G3_estimator.h
        turning_observer_G3_mhe.h
        turning_observer_G3_mhe_functions.h
        turning_observer_H_ekf.h
        turning_observer_H_ekf_functions.h
        turning_observer_H_estimator.h
        turning_observer_H_mhe.h
        turning_observer_H_mhe_functions.h
        turning_observer_N_ekf.h
        turning_observer_N_ekf_functions.h
        turning_observer_N_estimator.h
        turning_observer_N_mhe.h
        turning_observer_N_mhe_functions.h
        turning_observer_gate.h
        turning_observer_linalg.h
        turning_observer_modes.h
        turning_observer_nmpc.h
        turning_observer_nmpc_functions.h
        turning_observer_qp.h
        turning_observer_station.h
        turning_observer_status.h
        turning_observer_timer.h
        turning_observer_ekf_workspace.inc
        turning_observer_estimator_workspace.inc
        turning_observer_mhe_workspace.inc
        turning_observer_nmpc_workspace.inc
        turning_observer_qps_workspace.inc
        turning_observer_station_workspace.inc
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/turning_observer)
    # the imported target is turning_observer, as in the source tree; turning_observer::turning_observer is its alias
    install(EXPORT turning_observerTargets FILE turning_observerTargets.cmake DESTINATION ${turning_observer_cmake_dir})
    file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/turning_observerConfig.cmake
"# find_package(turning_observer): the imported static library turning_observer (alias turning_observer::turning_observer).
include(\"\${CMAKE_CURRENT_LIST_DIR}/turning_observerTargets.cmake\")
if(NOT TARGET turning_observer::turning_observer)
    add_library(turning_observer::turning_observer INTERFACE IMPORTED)
    set_target_properties(turning_observer::turning_observer PROPERTIES INTERFACE_LINK_LIBRARIES turning_observer)
endif()
")
    write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/turning_observerConfigVersion.cmake
                                     VERSION ${PROJECT_VERSION} COMPATIBILITY ExactVersion)
    install(FILES ${CMAKE_CURRENT_BINARY_DIR}/turning_observerConfig.cmake
                  ${CMAKE_CURRENT_BINARY_DIR}/turning_observerConfigVersion.cmake
            DESTINATION ${turning_observer_cmake_dir})
endif()
