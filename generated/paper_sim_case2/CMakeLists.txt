# The paper_sim_case2 package: the static library paper_sim_case2 (every solver and the station) and, built on
# its own, the example program paper_sim_case2_example (main.c). Needs only a C99 compiler and libm.
#
#   cmake -S . -B build && cmake --build build             the library and the example
#   cmake --install build --prefix PREFIX                  headers, library, CMake package
#   cmake -S . -B build-TARGET -DCMAKE_TOOLCHAIN_FILE=cmake/TARGET.cmake   another target:
#       aarch64-linux, cortex-m7, cortex-m4f (cmake/: Debian's cross compilers)
#   -DPAPER_SIM_CASE2_TIMER=hosted|systick|external       the solvers' clock (paper_sim_case2_timer.h)
#
#   paper_sim_case2_node, the station on DDS (node/node.c), is built too when Cyclone DDS's C library is found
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
if(PAPER_SIM_CASE2_MATH_LIBRARY OR CMAKE_CROSSCOMPILING)
    target_link_libraries(paper_sim_case2 PUBLIC m)
endif()

# the target: a toolchain file of cmake/ names it (MRSGEN_TARGET) and its machine flags, which
# every object and link of the library's users must share (the CPU and its float ABI)
if(MRSGEN_MACHINE_FLAGS)
    target_compile_options(paper_sim_case2 PUBLIC ${MRSGEN_MACHINE_FLAGS})
    target_link_libraries(paper_sim_case2 PUBLIC ${MRSGEN_MACHINE_FLAGS})
endif()
if(MRSGEN_TARGET MATCHES "^cortex-m")
    set(paper_sim_case2_bare_metal ON)
    set(paper_sim_case2_default_timer systick)
else()
    set(paper_sim_case2_bare_metal OFF)
    set(paper_sim_case2_default_timer hosted)
endif()
set(PAPER_SIM_CASE2_TIMER ${paper_sim_case2_default_timer} CACHE STRING
    "The solvers' clock (paper_sim_case2_timer.h): hosted, systick or external")
if(PAPER_SIM_CASE2_TIMER STREQUAL "systick")
    set_source_files_properties(paper_sim_case2_timer.c PROPERTIES COMPILE_DEFINITIONS PAPER_SIM_CASE2_TIMER_SYSTICK)
elseif(PAPER_SIM_CASE2_TIMER STREQUAL "external")
    set_source_files_properties(paper_sim_case2_timer.c PROPERTIES COMPILE_DEFINITIONS PAPER_SIM_CASE2_TIMER_EXTERNAL)
elseif(NOT PAPER_SIM_CASE2_TIMER STREQUAL "hosted")
    message(FATAL_ERROR "PAPER_SIM_CASE2_TIMER=${PAPER_SIM_CASE2_TIMER}: expected hosted, systick or external")
endif()

if(PAPER_SIM_CASE2_BUILD_EXAMPLE)
    if(paper_sim_case2_bare_metal)
        # the board's start-up, console and linker script (board/): paper_sim_case2_example.elf
        set(paper_sim_case2_linker_script ${CMAKE_CURRENT_SOURCE_DIR}/board/${MRSGEN_TARGET}.ld)
        add_executable(paper_sim_case2_example main.c board/board_cortexm.c board/board_semihosting.c board/board_format.c)
        target_compile_definitions(paper_sim_case2_example PRIVATE PAPER_SIM_CASE2_EXAMPLE_BARE_METAL)
        set_target_properties(paper_sim_case2_example PROPERTIES SUFFIX .elf
                              LINK_DEPENDS ${paper_sim_case2_linker_script})
        target_link_libraries(paper_sim_case2_example PRIVATE "-nostartfiles" "-Wl,--gc-sections"
                              "-T${paper_sim_case2_linker_script}")
    else()
        add_executable(paper_sim_case2_example main.c)
    endif()
    set_target_properties(paper_sim_case2_example PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON
                          C_EXTENSIONS OFF)
    target_link_libraries(paper_sim_case2_example PRIVATE paper_sim_case2)
endif()

# paper_sim_case2_node (node/node.c): the station as a program on DDS with ROS 2's topics, built when Eclipse
# Cyclone DDS's C library and its IDL compiler are found (Debian: cyclonedds-dev cyclonedds-tools)
option(PAPER_SIM_CASE2_BUILD_NODE "Build paper_sim_case2_node when Cyclone DDS is found" ${paper_sim_case2_top_level})
if(PAPER_SIM_CASE2_BUILD_NODE AND NOT paper_sim_case2_bare_metal)
    find_package(CycloneDDS QUIET)
    find_program(PAPER_SIM_CASE2_IDLC idlc)
    if(CycloneDDS_FOUND AND PAPER_SIM_CASE2_IDLC)
        # ros2_msgs.idl compiled by idlc: the types' CDR and their XTypes information are Cyclone's own
        idlc_generate(TARGET paper_sim_case2_msgs FILES node/ros2_msgs.idl)
        add_executable(paper_sim_case2_node node/node.c)
        set_target_properties(paper_sim_case2_node PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
        target_link_libraries(paper_sim_case2_node PRIVATE paper_sim_case2 paper_sim_case2_msgs CycloneDDS::ddsc)
    else()
        message(STATUS "paper_sim_case2_node not built: no Eclipse Cyclone DDS C library and idlc (apt-get install cyclonedds-dev cyclonedds-tools)")
    endif()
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
