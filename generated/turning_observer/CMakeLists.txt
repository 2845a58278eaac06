# The turning_observer package: the static library turning_observer (every solver and the station) and, built on
# its own, the example program turning_observer_example (main.c). Needs only a C99 compiler and libm.
#
#   cmake -S . -B build && cmake --build build             the library and the example
#   cmake --install build --prefix PREFIX                  headers, library, CMake package
#   cmake -S . -B build-TARGET -DCMAKE_TOOLCHAIN_FILE=cmake/TARGET.cmake   another target:
#       aarch64-linux, cortex-m7, cortex-m4f (cmake/: Debian's cross compilers)
#   -DTURNING_OBSERVER_TIMER=hosted|systick|external       the solvers' clock (turning_observer_timer.h)
#
#   turning_observer_node, the station on DDS (node/node.c), is built too when Cyclone DDS's C library is found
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
if(TURNING_OBSERVER_MATH_LIBRARY OR CMAKE_CROSSCOMPILING)
    target_link_libraries(turning_observer PUBLIC m)
endif()

# the target: a toolchain file of cmake/ names it (MRSGEN_TARGET) and its machine flags, which
# every object and link of the library's users must share (the CPU and its float ABI)
if(MRSGEN_MACHINE_FLAGS)
    target_compile_options(turning_observer PUBLIC ${MRSGEN_MACHINE_FLAGS})
    target_link_libraries(turning_observer PUBLIC ${MRSGEN_MACHINE_FLAGS})
endif()
if(MRSGEN_TARGET MATCHES "^cortex-m")
    set(turning_observer_bare_metal ON)
    set(turning_observer_default_timer systick)
else()
    set(turning_observer_bare_metal OFF)
    set(turning_observer_default_timer hosted)
endif()
set(TURNING_OBSERVER_TIMER ${turning_observer_default_timer} CACHE STRING
    "The solvers' clock (turning_observer_timer.h): hosted, systick or external")
if(TURNING_OBSERVER_TIMER STREQUAL "systick")
    set_source_files_properties(turning_observer_timer.c PROPERTIES COMPILE_DEFINITIONS TURNING_OBSERVER_TIMER_SYSTICK)
elseif(TURNING_OBSERVER_TIMER STREQUAL "external")
    set_source_files_properties(turning_observer_timer.c PROPERTIES COMPILE_DEFINITIONS TURNING_OBSERVER_TIMER_EXTERNAL)
elseif(NOT TURNING_OBSERVER_TIMER STREQUAL "hosted")
    message(FATAL_ERROR "TURNING_OBSERVER_TIMER=${TURNING_OBSERVER_TIMER}: expected hosted, systick or external")
endif()

if(TURNING_OBSERVER_BUILD_EXAMPLE)
    if(turning_observer_bare_metal)
        # the board's start-up, console and linker script (board/): turning_observer_example.elf
        set(turning_observer_linker_script ${CMAKE_CURRENT_SOURCE_DIR}/board/${MRSGEN_TARGET}.ld)
        add_executable(turning_observer_example main.c board/board_cortexm.c board/board_semihosting.c board/board_format.c)
        target_compile_definitions(turning_observer_example PRIVATE TURNING_OBSERVER_EXAMPLE_BARE_METAL)
        set_target_properties(turning_observer_example PROPERTIES SUFFIX .elf
                              LINK_DEPENDS ${turning_observer_linker_script})
        target_link_libraries(turning_observer_example PRIVATE "-nostartfiles" "-Wl,--gc-sections"
                              "-T${turning_observer_linker_script}")
    else()
        add_executable(turning_observer_example main.c)
    endif()
    set_target_properties(turning_observer_example PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON
                          C_EXTENSIONS OFF)
    target_link_libraries(turning_observer_example PRIVATE turning_observer)
endif()

# turning_observer_node (node/node.c): the station as a program on DDS with ROS 2's topics, built when Eclipse
# Cyclone DDS's C library and its IDL compiler are found (Debian: cyclonedds-dev cyclonedds-tools)
option(TURNING_OBSERVER_BUILD_NODE "Build turning_observer_node when Cyclone DDS is found" ${turning_observer_top_level})
if(TURNING_OBSERVER_BUILD_NODE AND NOT turning_observer_bare_metal)
    find_package(CycloneDDS QUIET)
    find_program(TURNING_OBSERVER_IDLC idlc)
    if(CycloneDDS_FOUND AND TURNING_OBSERVER_IDLC)
        # ros2_msgs.idl compiled by idlc: the types' CDR and their XTypes information are Cyclone's own
        idlc_generate(TARGET turning_observer_msgs FILES node/ros2_msgs.idl)
        add_executable(turning_observer_node node/node.c)
        set_target_properties(turning_observer_node PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
        target_link_libraries(turning_observer_node PRIVATE turning_observer turning_observer_msgs CycloneDDS::ddsc)
    else()
        message(STATUS "turning_observer_node not built: no Eclipse Cyclone DDS C library and idlc (apt-get install cyclonedds-dev cyclonedds-tools)")
    endif()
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
