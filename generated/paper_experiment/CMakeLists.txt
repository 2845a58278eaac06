# The paper_experiment package: the static library paper_experiment (every solver and the station) and, built on
# its own, the example program paper_experiment_example (main.c). Needs only a C99 compiler and libm.
#
#   cmake -S . -B build && cmake --build build             the library and the example
#   cmake --install build --prefix PREFIX                  headers, library, CMake package
#   cmake -S . -B build-TARGET -DCMAKE_TOOLCHAIN_FILE=cmake/TARGET.cmake   another target:
#       aarch64-linux, cortex-m7, cortex-m4f (cmake/: Debian's cross compilers)
#   -DPAPER_EXPERIMENT_TIMER=hosted|systick|external       the solvers' clock (paper_experiment_timer.h)
#
#   paper_experiment_node, the station on DDS (node/node.c), is built too when Cyclone DDS's C library is found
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
if(PAPER_EXPERIMENT_MATH_LIBRARY OR CMAKE_CROSSCOMPILING)
    target_link_libraries(paper_experiment PUBLIC m)
endif()

# the target: a toolchain file of cmake/ names it (MRSGEN_TARGET) and its machine flags, which
# every object and link of the library's users must share (the CPU and its float ABI)
if(MRSGEN_MACHINE_FLAGS)
    target_compile_options(paper_experiment PUBLIC ${MRSGEN_MACHINE_FLAGS})
    target_link_libraries(paper_experiment PUBLIC ${MRSGEN_MACHINE_FLAGS})
endif()
if(MRSGEN_TARGET MATCHES "^cortex-m")
    set(paper_experiment_bare_metal ON)
    set(paper_experiment_default_timer systick)
else()
    set(paper_experiment_bare_metal OFF)
    set(paper_experiment_default_timer hosted)
endif()
set(PAPER_EXPERIMENT_TIMER ${paper_experiment_default_timer} CACHE STRING
    "The solvers' clock (paper_experiment_timer.h): hosted, systick or external")
if(PAPER_EXPERIMENT_TIMER STREQUAL "systick")
    set_source_files_properties(paper_experiment_timer.c PROPERTIES COMPILE_DEFINITIONS PAPER_EXPERIMENT_TIMER_SYSTICK)
elseif(PAPER_EXPERIMENT_TIMER STREQUAL "external")
    set_source_files_properties(paper_experiment_timer.c PROPERTIES COMPILE_DEFINITIONS PAPER_EXPERIMENT_TIMER_EXTERNAL)
elseif(NOT PAPER_EXPERIMENT_TIMER STREQUAL "hosted")
    message(FATAL_ERROR "PAPER_EXPERIMENT_TIMER=${PAPER_EXPERIMENT_TIMER}: expected hosted, systick or external")
endif()

if(PAPER_EXPERIMENT_BUILD_EXAMPLE)
    if(paper_experiment_bare_metal)
        # the board's start-up, console and linker script (board/): paper_experiment_example.elf
        set(paper_experiment_linker_script ${CMAKE_CURRENT_SOURCE_DIR}/board/${MRSGEN_TARGET}.ld)
        add_executable(paper_experiment_example main.c board/board_cortexm.c board/board_semihosting.c board/board_format.c)
        target_compile_definitions(paper_experiment_example PRIVATE PAPER_EXPERIMENT_EXAMPLE_BARE_METAL)
        set_target_properties(paper_experiment_example PROPERTIES SUFFIX .elf
                              LINK_DEPENDS ${paper_experiment_linker_script})
        target_link_libraries(paper_experiment_example PRIVATE "-nostartfiles" "-Wl,--gc-sections"
                              "-T${paper_experiment_linker_script}")
    else()
        add_executable(paper_experiment_example main.c)
    endif()
    set_target_properties(paper_experiment_example PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON
                          C_EXTENSIONS OFF)
    target_link_libraries(paper_experiment_example PRIVATE paper_experiment)
endif()

# paper_experiment_node (node/node.c): the station as a program on DDS with ROS 2's topics, built when Eclipse
# Cyclone DDS's C library and its IDL compiler are found (Debian: cyclonedds-dev cyclonedds-tools)
option(PAPER_EXPERIMENT_BUILD_NODE "Build paper_experiment_node when Cyclone DDS is found" ${paper_experiment_top_level})
if(PAPER_EXPERIMENT_BUILD_NODE AND NOT paper_experiment_bare_metal)
    find_package(CycloneDDS QUIET)
    find_program(PAPER_EXPERIMENT_IDLC idlc)
    if(CycloneDDS_FOUND AND PAPER_EXPERIMENT_IDLC)
        # ros2_msgs.idl compiled by idlc: the types' CDR and their XTypes information are Cyclone's own
        idlc_generate(TARGET paper_experiment_msgs FILES node/ros2_msgs.idl)
        add_executable(paper_experiment_node node/node.c)
        set_target_properties(paper_experiment_node PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
        target_link_libraries(paper_experiment_node PRIVATE paper_experiment paper_experiment_msgs CycloneDDS::ddsc)
    else()
        message(STATUS "paper_experiment_node not built: no Eclipse Cyclone DDS C library and idlc (apt-get install cyclonedds-dev cyclonedds-tools)")
    endif()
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
