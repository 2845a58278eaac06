# The mixed_team package: the static library mixed_team (every solver and the station) and, built on
# its own, the example program mixed_team_example (main.c). Needs only a C99 compiler and libm.
#
#   cmake -S . -B build && cmake --build build             the library and the example
#   cmake --install build --prefix PREFIX                  headers, library, CMake package
#   cmake -S . -B build-TARGET -DCMAKE_TOOLCHAIN_FILE=cmake/TARGET.cmake   another target:
#       aarch64-linux, cortex-m7, cortex-m4f (cmake/: Debian's cross compilers)
#   -DMIXED_TEAM_TIMER=hosted|systick|external       the solvers' clock (mixed_team_timer.h)
#
#   mixed_team_node, the station on DDS (node/node.c), is built too when Cyclone DDS's C library is found
#
# A robot program links it either way:
#   add_subdirectory(path/to/mixed_team)                   or   find_package(mixed_team REQUIRED)
#   target_link_libraries(robot PRIVATE mixed_team)        (mixed_team::mixed_team works too)
cmake_minimum_required(VERSION 3.10)
project(mixed_team VERSION 1.0 LANGUAGES C)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
    set(mixed_team_top_level ON)
else()
    set(mixed_team_top_level OFF)
endif()
option(MIXED_TEAM_BUILD_EXAMPLE "Build mixed_team_example (main.c)" ${mixed_team_top_level})
option(MIXED_TEAM_INSTALL "Install the library, headers and CMake package" ${mixed_team_top_level})

add_library(mixed_team STATIC
    mixed_team_A1_ekf.c
    mixed_team_A1_estimator.c
    mixed_team_A1_mhe.c
    mixed_team_A2_ekf.c
    mixed_team_A2_estimator.c
    mixed_team_A2_mhe.c
    mixed_team_G1_ekf.c
    mixed_team_G1_estimator.c
    mixed_team_G1_mhe.c
    mixed_team_G2_ekf.c
    mixed_team_G2_estimator.c
    mixed_team_G2_mhe.c
    mixed_team_nmpc.c
    mixed_team_qp.c
    mixed_team_station.c
    mixed_team_status.c
    mixed_team_timer.c
)
add_library(mixed_team::mixed_team ALIAS mixed_team)
# -std=c99, not gnu99: no floating-point contraction, the same arithmetic as the Makefile's build
set_target_properties(mixed_team PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF
                      POSITION_INDEPENDENT_CODE ON)
target_include_directories(mixed_team PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/mixed_team>)
find_library(MIXED_TEAM_MATH_LIBRARY m)
if(MIXED_TEAM_MATH_LIBRARY OR CMAKE_CROSSCOMPILING)
    target_link_libraries(mixed_team PUBLIC m)
endif()

# the target: a toolchain file of cmake/ names it (MRSGEN_TARGET) and its machine flags, which
# every object and link of the library's users must share (the CPU and its float ABI)
if(MRSGEN_MACHINE_FLAGS)
    target_compile_options(mixed_team PUBLIC ${MRSGEN_MACHINE_FLAGS})
    target_link_libraries(mixed_team PUBLIC ${MRSGEN_MACHINE_FLAGS})
endif()
if(MRSGEN_TARGET MATCHES "^cortex-m")
    set(mixed_team_bare_metal ON)
    set(mixed_team_default_timer systick)
else()
    set(mixed_team_bare_metal OFF)
    set(mixed_team_default_timer hosted)
endif()
set(MIXED_TEAM_TIMER ${mixed_team_default_timer} CACHE STRING
    "The solvers' clock (mixed_team_timer.h): hosted, systick or external")
if(MIXED_TEAM_TIMER STREQUAL "systick")
    set_source_files_properties(mixed_team_timer.c PROPERTIES COMPILE_DEFINITIONS MIXED_TEAM_TIMER_SYSTICK)
elseif(MIXED_TEAM_TIMER STREQUAL "external")
    set_source_files_properties(mixed_team_timer.c PROPERTIES COMPILE_DEFINITIONS MIXED_TEAM_TIMER_EXTERNAL)
elseif(NOT MIXED_TEAM_TIMER STREQUAL "hosted")
    message(FATAL_ERROR "MIXED_TEAM_TIMER=${MIXED_TEAM_TIMER}: expected hosted, systick or external")
endif()

if(MIXED_TEAM_BUILD_EXAMPLE)
    if(mixed_team_bare_metal)
        # the board's start-up, console and linker script (board/): mixed_team_example.elf
        set(mixed_team_linker_script ${CMAKE_CURRENT_SOURCE_DIR}/board/${MRSGEN_TARGET}.ld)
        add_executable(mixed_team_example main.c board/board_cortexm.c board/board_semihosting.c board/board_format.c)
        target_compile_definitions(mixed_team_example PRIVATE MIXED_TEAM_EXAMPLE_BARE_METAL)
        set_target_properties(mixed_team_example PROPERTIES SUFFIX .elf
                              LINK_DEPENDS ${mixed_team_linker_script})
        target_link_libraries(mixed_team_example PRIVATE "-nostartfiles" "-Wl,--gc-sections"
                              "-T${mixed_team_linker_script}")
    else()
        add_executable(mixed_team_example main.c)
    endif()
    set_target_properties(mixed_team_example PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON
                          C_EXTENSIONS OFF)
    target_link_libraries(mixed_team_example PRIVATE mixed_team)
endif()

# mixed_team_node (node/node.c): the station as a program on DDS with ROS 2's topics, built when Eclipse
# Cyclone DDS's C library and its IDL compiler are found (Debian: cyclonedds-dev cyclonedds-tools)
option(MIXED_TEAM_BUILD_NODE "Build mixed_team_node when Cyclone DDS is found" ${mixed_team_top_level})
if(MIXED_TEAM_BUILD_NODE AND NOT mixed_team_bare_metal)
    find_package(CycloneDDS QUIET)
    find_program(MIXED_TEAM_IDLC idlc)
    if(CycloneDDS_FOUND AND MIXED_TEAM_IDLC)
        # ros2_msgs.idl compiled by idlc: the types' CDR and their XTypes information are Cyclone's own
        idlc_generate(TARGET mixed_team_msgs FILES node/ros2_msgs.idl)
        add_executable(mixed_team_node node/node.c)
        set_target_properties(mixed_team_node PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
        target_link_libraries(mixed_team_node PRIVATE mixed_team mixed_team_msgs CycloneDDS::ddsc)
    else()
        message(STATUS "mixed_team_node not built: no Eclipse Cyclone DDS C library and idlc (apt-get install cyclonedds-dev cyclonedds-tools)")
    endif()
endif()

if(MIXED_TEAM_INSTALL)
    set(mixed_team_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/mixed_team)
    install(TARGETS mixed_team EXPORT mixed_teamTargets
            ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
            LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
            INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/mixed_team)
    install(FILES
        mixed_team_A1_ekf.h
        mixed_team_A1_ekf_functions.h
        mixed_team_A1_estimator.h
        mixed_team_A1_mhe.h
        mixed_team_A1_mhe_functions.h
        mixed_team_A2_ekf.h
        mixed_team_A2_ekf_functions.h
        mixed_team_A2_estimator.h
        mixed_team_A2_mhe.h
        mixed_team_A2_mhe_functions.h
        mixed_team_G1_ekf.h
        mixed_team_G1_ekf_functions.h
        mixed_team_G1_estimator.h
        mixed_team_G1_mhe.h
        mixed_team_G1_mhe_functions.h
        mixed_team_G2_ekf.h
        mixed_team_G2_ekf_functions.h
        mixed_team_G2_estimator.h
        mixed_team_G2_mhe.h
        mixed_team_G2_mhe_functions.h
        mixed_team_gate.h
        mixed_team_linalg.h
        mixed_team_modes.h
        mixed_team_nmpc.h
        mixed_team_nmpc_functions.h
        mixed_team_qp.h
        mixed_team_station.h
        mixed_team_status.h
        mixed_team_timer.h
        mixed_team_ekf_workspace.inc
        mixed_team_estimator_workspace.inc
        mixed_team_mhe_workspace.inc
        mixed_team_nmpc_workspace.inc
        mixed_team_qps_workspace.inc
        mixed_team_station_workspace.inc
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/mixed_team)
    # the imported target is mixed_team, as in the source tree; mixed_team::mixed_team is its alias
    install(EXPORT mixed_teamTargets FILE mixed_teamTargets.cmake DESTINATION ${mixed_team_cmake_dir})
    file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/mixed_teamConfig.cmake
"# find_package(mixed_team): the imported static library mixed_team (alias mixed_team::mixed_team).
include(\"\${CMAKE_CURRENT_LIST_DIR}/mixed_teamTargets.cmake\")
if(NOT TARGET mixed_team::mixed_team)
    add_library(mixed_team::mixed_team INTERFACE IMPORTED)
    set_target_properties(mixed_team::mixed_team PROPERTIES INTERFACE_LINK_LIBRARIES mixed_team)
endif()
")
    write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/mixed_teamConfigVersion.cmake
                                     VERSION ${PROJECT_VERSION} COMPATIBILITY ExactVersion)
    install(FILES ${CMAKE_CURRENT_BINARY_DIR}/mixed_teamConfig.cmake
                  ${CMAKE_CURRENT_BINARY_DIR}/mixed_teamConfigVersion.cmake
            DESTINATION ${mixed_team_cmake_dir})
endif()
