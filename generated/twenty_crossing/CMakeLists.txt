# The twenty_crossing package: the static library twenty_crossing (every solver and the station) and, built on
# its own, the example program twenty_crossing_example (main.c). Needs only a C99 compiler and libm.
#
#   cmake -S . -B build && cmake --build build             the library and the example
#   cmake --install build --prefix PREFIX                  headers, library, CMake package
#   cmake -S . -B build-TARGET -DCMAKE_TOOLCHAIN_FILE=cmake/TARGET.cmake   another target:
#       aarch64-linux, cortex-m7, cortex-m4f (cmake/: Debian's cross compilers)
#   -DTWENTY_CROSSING_TIMER=hosted|systick|external       the solvers' clock (twenty_crossing_timer.h)
#
#   twenty_crossing_node, the station on DDS (node/node.c), is built too when Cyclone DDS's C library is found
#
# A robot program links it either way:
#   add_subdirectory(path/to/twenty_crossing)                   or   find_package(twenty_crossing REQUIRED)
#   target_link_libraries(robot PRIVATE twenty_crossing)        (twenty_crossing::twenty_crossing works too)
cmake_minimum_required(VERSION 3.10)
project(twenty_crossing VERSION 1.0 LANGUAGES C)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
    set(twenty_crossing_top_level ON)
else()
    set(twenty_crossing_top_level OFF)
endif()
option(TWENTY_CROSSING_BUILD_EXAMPLE "Build twenty_crossing_example (main.c)" ${twenty_crossing_top_level})
option(TWENTY_CROSSING_INSTALL "Install the library, headers and CMake package" ${twenty_crossing_top_level})

add_library(twenty_crossing STATIC
    twenty_crossing_R10_ekf.c
    twenty_crossing_R10_estimator.c
    twenty_crossing_R10_mhe.c
    twenty_crossing_R11_ekf.c
    twenty_crossing_R11_estimator.c
    twenty_crossing_R11_mhe.c
    twenty_crossing_R12_ekf.c
    twenty_crossing_R12_estimator.c
    twenty_crossing_R12_mhe.c
    twenty_crossing_R13_ekf.c
    twenty_crossing_R13_estimator.c
    twenty_crossing_R13_mhe.c
    twenty_crossing_R14_ekf.c
    twenty_crossing_R14_estimator.c
    twenty_crossing_R14_mhe.c
    twenty_crossing_R15_ekf.c
    twenty_crossing_R15_estimator.c
    twenty_crossing_R15_mhe.c
    twenty_crossing_R16_ekf.c
    twenty_crossing_R16_estimator.c
    twenty_crossing_R16_mhe.c
    twenty_crossing_R17_ekf.c
    twenty_crossing_R17_estimator.c
    twenty_crossing_R17_mhe.c
    twenty_crossing_R18_ekf.c
    twenty_crossing_R18_estimator.c
    twenty_crossing_R18_mhe.c
    twenty_crossing_R19_ekf.c
    twenty_crossing_R19_estimator.c
    twenty_crossing_R19_mhe.c
    twenty_crossing_R1_ekf.c
    twenty_crossing_R1_estimator.c
    twenty_crossing_R1_mhe.c
    twenty_crossing_R20_ekf.c
    twenty_crossing_R20_estimator.c
    twenty_crossing_R20_mhe.c
    twenty_crossing_R2_ekf.c
    twenty_crossing_R2_estimator.c
    twenty_crossing_R2_mhe.c
    twenty_crossing_R3_ekf.c
    twenty_crossing_R3_estimator.c
    twenty_crossing_R3_mhe.c
    twenty_crossing_R4_ekf.c
    twenty_crossing_R4_estimator.c
    twenty_crossing_R4_mhe.c
    twenty_crossing_R5_ekf.c
    twenty_crossing_R5_estimator.c
    twenty_crossing_R5_mhe.c
    twenty_crossing_R6_ekf.c
    twenty_crossing_R6_estimator.c
    twenty_crossing_R6_mhe.c
    twenty_crossing_R7_ekf.c
    twenty_crossing_R7_estimator.c
    twenty_crossing_R7_mhe.c
    twenty_crossing_R8_ekf.c
    twenty_crossing_R8_estimator.c
    twenty_crossing_R8_mhe.c
    twenty_crossing_R9_ekf.c
    twenty_crossing_R9_estimator.c
    twenty_crossing_R9_mhe.c
    twenty_crossing_nmpc.c
    twenty_crossing_qp.c
    twenty_crossing_station.c
    twenty_crossing_status.c
    twenty_crossing_timer.c
)
add_library(twenty_crossing::twenty_crossing ALIAS twenty_crossing)
# -std=c99, not gnu99: no floating-point contraction, the same arithmetic as the Makefile's build
set_target_properties(twenty_crossing PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF
                      POSITION_INDEPENDENT_CODE ON)
target_include_directories(twenty_crossing PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/twenty_crossing>)
find_library(TWENTY_CROSSING_MATH_LIBRARY m)
if(TWENTY_CROSSING_MATH_LIBRARY OR CMAKE_CROSSCOMPILING)
    target_link_libraries(twenty_crossing PUBLIC m)
endif()

# the target: a toolchain file of cmake/ names it (MRSGEN_TARGET) and its machine flags, which
# every object and link of the library's users must share (the CPU and its float ABI)
if(MRSGEN_MACHINE_FLAGS)
    target_compile_options(twenty_crossing PUBLIC ${MRSGEN_MACHINE_FLAGS})
    target_link_libraries(twenty_crossing PUBLIC ${MRSGEN_MACHINE_FLAGS})
endif()
if(MRSGEN_TARGET MATCHES "^cortex-m")
    set(twenty_crossing_bare_metal ON)
    set(twenty_crossing_default_timer systick)
else()
    set(twenty_crossing_bare_metal OFF)
    set(twenty_crossing_default_timer hosted)
endif()
set(TWENTY_CROSSING_TIMER ${twenty_crossing_default_timer} CACHE STRING
    "The solvers' clock (twenty_crossing_timer.h): hosted, systick or external")
if(TWENTY_CROSSING_TIMER STREQUAL "systick")
    set_source_files_properties(twenty_crossing_timer.c PROPERTIES COMPILE_DEFINITIONS TWENTY_CROSSING_TIMER_SYSTICK)
elseif(TWENTY_CROSSING_TIMER STREQUAL "external")
    set_source_files_properties(twenty_crossing_timer.c PROPERTIES COMPILE_DEFINITIONS TWENTY_CROSSING_TIMER_EXTERNAL)
elseif(NOT TWENTY_CROSSING_TIMER STREQUAL "hosted")
    message(FATAL_ERROR "TWENTY_CROSSING_TIMER=${TWENTY_CROSSING_TIMER}: expected hosted, systick or external")
endif()

if(TWENTY_CROSSING_BUILD_EXAMPLE)
    if(twenty_crossing_bare_metal)
        # the board's start-up, console and linker script (board/): twenty_crossing_example.elf
        set(twenty_crossing_linker_script ${CMAKE_CURRENT_SOURCE_DIR}/board/${MRSGEN_TARGET}.ld)
        add_executable(twenty_crossing_example main.c board/board_cortexm.c board/board_semihosting.c board/board_format.c)
        target_compile_definitions(twenty_crossing_example PRIVATE TWENTY_CROSSING_EXAMPLE_BARE_METAL)
        set_target_properties(twenty_crossing_example PROPERTIES SUFFIX .elf
                              LINK_DEPENDS ${twenty_crossing_linker_script})
        target_link_libraries(twenty_crossing_example PRIVATE "-nostartfiles" "-Wl,--gc-sections"
                              "-T${twenty_crossing_linker_script}")
    else()
        add_executable(twenty_crossing_example main.c)
    endif()
    set_target_properties(twenty_crossing_example PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON
                          C_EXTENSIONS OFF)
    target_link_libraries(twenty_crossing_example PRIVATE twenty_crossing)
endif()

# twenty_crossing_node (node/node.c): the station as a program on DDS with ROS 2's topics, built when Eclipse
# Cyclone DDS's C library and its IDL compiler are found (Debian: cyclonedds-dev cyclonedds-tools)
option(TWENTY_CROSSING_BUILD_NODE "Build twenty_crossing_node when Cyclone DDS is found" ${twenty_crossing_top_level})
if(TWENTY_CROSSING_BUILD_NODE AND NOT twenty_crossing_bare_metal)
    find_package(CycloneDDS QUIET)
    find_program(TWENTY_CROSSING_IDLC idlc)
    if(CycloneDDS_FOUND AND TWENTY_CROSSING_IDLC)
        # ros2_msgs.idl compiled by idlc: the types' CDR and their XTypes information are Cyclone's own
        idlc_generate(TARGET twenty_crossing_msgs FILES node/ros2_msgs.idl)
        add_executable(twenty_crossing_node node/node.c)
        set_target_properties(twenty_crossing_node PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
        target_link_libraries(twenty_crossing_node PRIVATE twenty_crossing twenty_crossing_msgs CycloneDDS::ddsc)
    else()
        message(STATUS "twenty_crossing_node not built: no Eclipse Cyclone DDS C library and idlc (apt-get install cyclonedds-dev cyclonedds-tools)")
    endif()
endif()

if(TWENTY_CROSSING_INSTALL)
    set(twenty_crossing_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/twenty_crossing)
    install(TARGETS twenty_crossing EXPORT twenty_crossingTargets
            ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
            LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
            INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/twenty_crossing)
    install(FILES
        twenty_crossing_R10_ekf.h
        twenty_crossing_R10_ekf_functions.h
        twenty_crossing_R10_estimator.h
        twenty_crossing_R10_mhe.h
        twenty_crossing_R10_mhe_functions.h
        twenty_crossing_R11_ekf.h
        twenty_crossing_R11_ekf_functions.h
        twenty_crossing_R11_estimator.h
        twenty_crossing_R11_mhe.h
        twenty_crossing_R11_mhe_functions.h
        twenty_crossing_R12_ekf.h
        twenty_crossing_R12_ekf_functions.h
        twenty_crossing_R12_estimator.h
        twenty_crossing_R12_mhe.h
        twenty_crossing_R12_mhe_functions.h
        twenty_crossing_R13_ekf.h
        twenty_crossing_R13_ekf_functions.h
        twenty_crossing_R13_estimator.h
        twenty_crossing_R13_mhe.h
        twenty_crossing_R13_mhe_functions.h
        twenty_crossing_R14_ekf.h
        twenty_crossing_R14_ekf_functions.h
        twenty_crossing_R14_estimator.h
        twenty_crossing_R14_mhe.h
        twenty_crossing_R14_mhe_functions.h
        twenty_crossing_R15_ekf.h
        twenty_crossing_R15_ekf_functions.h
        twenty_crossing_R15_estimator.h
        twenty_crossing_R15_mhe.h
        twenty_crossing_R15_mhe_functions.h
        twenty_crossing_R16_ekf.h
        twenty_crossing_R16_ekf_functions.h
        twenty_crossing_R16_estimator.h
        twenty_crossing_R16_mhe.h
        twenty_crossing_R16_mhe_functions.h
        twenty_crossing_R17_ekf.h
        twenty_crossing_R17_ekf_functions.h
        twenty_crossing_R17_estimator.h
        twenty_crossing_R17_mhe.h
        twenty_crossing_R17_mhe_functions.h
        twenty_crossing_R18_ekf.h
        twenty_crossing_R18_ekf_functions.h
        twenty_crossing_R18_estimator.h
        twenty_crossing_R18_mhe.h
        twenty_crossing_R18_mhe_functions.h
        twenty_crossing_R19_ekf.h
        twenty_crossing_R19_ekf_functions.h
        twenty_crossing_R19_estimator.h
        twenty_crossing_R19_mhe.h
        twenty_crossing_R19_mhe_functions.h
        twenty_crossing_R1_ekf.h
        twenty_crossing_R1_ekf_functions.h
        twenty_crossing_R1_estimator.h
        twenty_crossing_R1_mhe.h
        twenty_crossing_R1_mhe_functions.h
        twenty_crossing_R20_ekf.h
        twenty_crossing_R20_ekf_functions.h
        twenty_crossing_R20_estimator.h
        twenty_crossing_R20_mhe.h
        twenty_crossing_R20_mhe_functions.h
        twenty_crossing_R2_ekf.h
        twenty_crossing_R2_ekf_functions.h
        twenty_crossing_R2_estimator.h
        twenty_crossing_R2_mhe.h
        twenty_crossing_R2_mhe_functions.h
        twenty_crossing_R3_ekf.h
        twenty_crossing_R3_ekf_functions.h
        twenty_crossing_R3_estimator.h
        twenty_crossing_R3_mhe.h
        twenty_crossing_R3_mhe_functions.h
        twenty_crossing_R4_ekf.h
        twenty_crossing_R4_ekf_functions.h
        twenty_crossing_R4_estimator.h
        twenty_crossing_R4_mhe.h
        twenty_crossing_R4_mhe_functions.h
        twenty_crossing_R5_ekf.h
        twenty_crossing_R5_ekf_functions.h
        twenty_crossing_R5_estimator.h
        twenty_crossing_R5_mhe.h
        twenty_crossing_R5_mhe_functions.h
        twenty_crossing_R6_ekf.h
        twenty_crossing_R6_ekf_functions.h
        twenty_crossing_R6_estimator.h
        twenty_crossing_R6_mhe.h
        twenty_crossing_R6_mhe_functions.h
        twenty_crossing_R7_ekf.h
        twenty_crossing_R7_ekf_functions.h
        twenty_crossing_R7_estimator.h
        twenty_crossing_R7_mhe.h
        twenty_crossing_R7_mhe_functions.h
        twenty_crossing_R8_ekf.h
        twenty_crossing_R8_ekf_functions.h
        twenty_crossing_R8_estimator.h
        twenty_crossing_R8_mhe.h
        twenty_crossing_R8_mhe_functions.h
        twenty_crossing_R9_ekf.h
        twenty_crossing_R9_ekf_functions.h
        twenty_crossing_R9_estimator.h
        twenty_crossing_R9_mhe.h
        twenty_crossing_R9_mhe_functions.h
        twenty_crossing_gate.h
        twenty_crossing_linalg.h
        twenty_crossing_modes.h
        twenty_crossing_nmpc.h
        twenty_crossing_nmpc_functions.h
        twenty_crossing_qp.h
        twenty_crossing_station.h
        twenty_crossing_status.h
        twenty_crossing_timer.h
        twenty_crossing_ekf_workspace.inc
        twenty_crossing_estimator_workspace.inc
        twenty_crossing_mhe_workspace.inc
        twenty_crossing_nmpc_workspace.inc
        twenty_crossing_qps_workspace.inc
        twenty_crossing_station_workspace.inc
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/twenty_crossing)
    # the imported target is twenty_crossing, as in the source tree; twenty_crossing::twenty_crossing is its alias
    install(EXPORT twenty_crossingTargets FILE twenty_crossingTargets.cmake DESTINATION ${twenty_crossing_cmake_dir})
    file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/twenty_crossingConfig.cmake
"# find_package(twenty_crossing): the imported static library twenty_crossing (alias twenty_crossing::twenty_crossing).
include(\"\${CMAKE_CURRENT_LIST_DIR}/twenty_crossingTargets.cmake\")
if(NOT TARGET twenty_crossing::twenty_crossing)
    add_library(twenty_crossing::twenty_crossing INTERFACE IMPORTED)
    set_target_properties(twenty_crossing::twenty_crossing PROPERTIES INTERFACE_LINK_LIBRARIES twenty_crossing)
endif()
")
    write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/twenty_crossingConfigVersion.cmake
                                     VERSION ${PROJECT_VERSION} COMPATIBILITY ExactVersion)
    install(FILES ${CMAKE_CURRENT_BINARY_DIR}/twenty_crossingConfig.cmake
                  ${CMAKE_CURRENT_BINARY_DIR}/twenty_crossingConfigVersion.cmake
            DESTINATION ${twenty_crossing_cmake_dir})
endif()
