# The four_turning package: the static library four_turning (every solver and the station) and, built on
# its own, the example program four_turning_example (main.c). Needs only a C99 compiler and libm.
#
#   cmake -S . -B build && cmake --build build             the library and the example
#   cmake --install build --prefix PREFIX                  headers, library, CMake package
#
# A robot program links it either way:
#   add_subdirectory(path/to/four_turning)                   or   find_package(four_turning REQUIRED)
#   target_link_libraries(robot PRIVATE four_turning)        (four_turning::four_turning works too)
cmake_minimum_required(VERSION 3.10)
project(four_turning VERSION 1.0 LANGUAGES C)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
    set(four_turning_top_level ON)
else()
    set(four_turning_top_level OFF)
endif()
option(FOUR_TURNING_BUILD_EXAMPLE "Build four_turning_example (main.c)" ${four_turning_top_level})
option(FOUR_TURNING_INSTALL "Install the library, headers and CMake package" ${four_turning_top_level})

add_library(four_turning STATIC
    four_turning_A_ekf.c
    four_turning_A_estimator.c
    four_turning_A_mhe.c
    four_turning_B_ekf.c
    four_turning_B_estimator.c
    four_turning_B_mhe.c
    four_turning_C_ekf.c
    four_turning_C_estimator.c
    four_turning_C_mhe.c
    four_turning_D_ekf.c
    four_turning_D_estimator.c
    four_turning_D_mhe.c
    four_turning_nmpc.c
    four_turning_qp.c
    four_turning_station.c
    four_turning_status.c
    four_turning_timer.c
)
add_library(four_turning::four_turning ALIAS four_turning)
# -std=c99, not gnu99: no floating-point contraction, the same arithmetic as the Makefile's build
set_target_properties(four_turning PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF
                      POSITION_INDEPENDENT_CODE ON)
target_include_directories(four_turning PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/four_turning>)
find_library(FOUR_TURNING_MATH_LIBRARY m)
if(FOUR_TURNING_MATH_LIBRARY)
    target_link_libraries(four_turning PUBLIC m)
endif()

if(FOUR_TURNING_BUILD_EXAMPLE)
    add_executable(four_turning_example main.c)
    set_target_properties(four_turning_example PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON
                          C_EXTENSIONS OFF)
    target_link_libraries(four_turning_example PRIVATE four_turning)
endif()

if(FOUR_TURNING_INSTALL)
    set(four_turning_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/four_turning)
    install(TARGETS four_turning EXPORT four_turningTargets
            ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
            LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
            INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/four_turning)
    install(FILES
        four_turning_A_ekf.h
        four_turning_A_ekf_functions.h
        four_turning_A_estimator.h
        four_turning_A_mhe.h
        four_turning_A_mhe_functions.h
        four_turning_B_ekf.h
        four_turning_B_ekf_functions.h
        four_turning_B_estimator.h
        four_turning_B_mhe.h
        four_turning_B_mhe_functions.h
        four_turning_C_ekf.h
        four_turning_C_ekf_functions.h
        four_turning_C_estimator.h
        four_turning_C_mhe.h
        four_turning_C_mhe_functions.h
        four_turning_D_ekf.h
        four_turning_D_ekf_functions.h
        four_turning_D_estimator.h
        four_turning_D_mhe.h
        four_turning_D_mhe_functions.h
        four_turning_gate.h
        four_turning_linalg.h
        four_turning_modes.h
        four_turning_nmpc.h
        four_turning_nmpc_functions.h
        four_turning_qp.h
        four_turning_station.h
        four_turning_status.h
        four_turning_timer.h
        four_turning_ekf_workspace.inc
        four_turning_estimator_workspace.inc
        four_turning_mhe_workspace.inc
        four_turning_nmpc_workspace.inc
        four_turning_qps_workspace.inc
        four_turning_station_workspace.inc
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/four_turning)
    # the imported target is four_turning, as in the source tree; four_turning::four_turning is its alias
    install(EXPORT four_turningTargets FILE four_turningTargets.cmake DESTINATION ${four_turning_cmake_dir})
    file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/four_turningConfig.cmake
"# find_package(four_turning): the imported static library four_turning (alias four_turning::four_turning).
include(\"\${CMAKE_CURRENT_LIST_DIR}/four_turningTargets.cmake\")
if(NOT TARGET four_turning::four_turning)
    add_library(four_turning::four_turning INTERFACE IMPORTED)
    set_target_properties(four_turning::four_turning PROPERTIES INTERFACE_LINK_LIBRARIES four_turning)
endif()
")
    write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/four_turningConfigVersion.cmake
                                     VERSION ${PROJECT_VERSION} COMPATIBILITY ExactVersion)
    install(FILES ${CMAKE_CURRENT_BINARY_DIR}/four_turningConfig.cmake
                  ${CMAKE_CURRENT_BINARY_DIR}/four_turningConfigVersion.cmake
            DESTINATION ${four_turning_cmake_dir})
endif()
