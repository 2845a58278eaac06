# The four_turning package: the static library four_turning (every solver and the station) and, built on
# its own, the example program four_turning_example (main.c). Needs only a C99 compiler and libm.
#
#   cmake -S . -B build && cmake --build build             the library and the example
#   cmake --install build --prefix PREFIX                  headers, library, CMake package
#   cmake -S . -B build-TARGET -DCMAKE_TOOLCHAIN_FILE=cmake/TARGET.cmake   another target:
#       aarch64-linux, cortex-m7, cortex-m4f (cmake/: Debian's cross compilers)
#   -DFOUR_TURNING_TIMER=hosted|systick|external       the solvers' clock (four_turning_timer.h)
#
#   four_turning_node, the station on DDS (node/node.c), is built too when Cyclone DDS's C library is found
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
if(FOUR_TURNING_MATH_LIBRARY OR CMAKE_CROSSCOMPILING)
    target_link_libraries(four_turning PUBLIC m)
endif()

# the target: a toolchain file of cmake/ names it (MRSGEN_TARGET) and its machine flags, which
# every object and link of the library's users must share (the CPU and its float ABI)
if(MRSGEN_MACHINE_FLAGS)
    target_compile_options(four_turning PUBLIC ${MRSGEN_MACHINE_FLAGS})
    target_link_libraries(four_turning PUBLIC ${MRSGEN_MACHINE_FLAGS})
endif()
if(MRSGEN_TARGET MATCHES "^cortex-m")
    set(four_turning_bare_metal ON)
    set(four_turning_default_timer systick)
else()
    set(four_turning_bare_metal OFF)
    set(four_turning_default_timer hosted)
endif()
set(FOUR_TURNING_TIMER ${four_turning_default_timer} CACHE STRING
    "The solvers' clock (four_turning_timer.h): hosted, systick or external")
if(FOUR_TURNING_TIMER STREQUAL "systick")
    set_source_files_properties(four_turning_timer.c PROPERTIES COMPILE_DEFINITIONS FOUR_TURNING_TIMER_SYSTICK)
elseif(FOUR_TURNING_TIMER STREQUAL "external")
    set_source_files_properties(four_turning_timer.c PROPERTIES COMPILE_DEFINITIONS FOUR_TURNING_TIMER_EXTERNAL)
elseif(NOT FOUR_TURNING_TIMER STREQUAL "hosted")
    message(FATAL_ERROR "FOUR_TURNING_TIMER=${FOUR_TURNING_TIMER}: expected hosted, systick or external")
endif()

if(FOUR_TURNING_BUILD_EXAMPLE)
    if(four_turning_bare_metal)
        # the board's start-up, console and linker script (board/): four_turning_example.elf
        set(four_turning_linker_script ${CMAKE_CURRENT_SOURCE_DIR}/board/${MRSGEN_TARGET}.ld)
        add_executable(four_turning_example main.c board/board_cortexm.c board/board_semihosting.c board/board_format.c)
        target_compile_definitions(four_turning_example PRIVATE FOUR_TURNING_EXAMPLE_BARE_METAL)
        set_target_properties(four_turning_example PROPERTIES SUFFIX .elf
                              LINK_DEPENDS ${four_turning_linker_script})
        target_link_libraries(four_turning_example PRIVATE "-nostartfiles" "-Wl,--gc-sections"
                              "-T${four_turning_linker_script}")
    else()
        add_executable(four_turning_example main.c)
    endif()
    set_target_properties(four_turning_example PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON
                          C_EXTENSIONS OFF)
    target_link_libraries(four_turning_example PRIVATE four_turning)
endif()

# four_turning_node (node/node.c): the station as a program on DDS with ROS 2's topics, built when Eclipse
# Cyclone DDS's C library and its IDL compiler are found (Debian: cyclonedds-dev cyclonedds-tools)
option(FOUR_TURNING_BUILD_NODE "Build four_turning_node when Cyclone DDS is found" ${four_turning_top_level})
if(FOUR_TURNING_BUILD_NODE AND NOT four_turning_bare_metal)
    find_package(CycloneDDS QUIET)
    find_program(FOUR_TURNING_IDLC idlc)
    if(CycloneDDS_FOUND AND FOUR_TURNING_IDLC)
        # ros2_msgs.idl compiled by idlc: the types' CDR and their XTypes information are Cyclone's own
        idlc_generate(TARGET four_turning_msgs FILES node/ros2_msgs.idl)
        add_executable(four_turning_node node/node.c)
        set_target_properties(four_turning_node PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
        target_link_libraries(four_turning_node PRIVATE four_turning four_turning_msgs CycloneDDS::ddsc)
    else()
        message(STATUS "four_turning_node not built: no Eclipse Cyclone DDS C library and idlc (apt-get install cyclonedds-dev cyclonedds-tools)")
    endif()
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
