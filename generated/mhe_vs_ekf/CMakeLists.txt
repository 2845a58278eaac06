# The mhe_vs_ekf package: the static library mhe_vs_ekf (every solver and the station) and, built on
# its own, the example program mhe_vs_ekf_example (main.c). Needs only a C99 compiler and libm.
#
#   cmake -S . -B build && cmake --build build             the library and the example
#   cmake --install build --prefix PREFIX                  headers, library, CMake package
#   cmake -S . -B build-TARGET -DCMAKE_TOOLCHAIN_FILE=cmake/TARGET.cmake   another target:
#       aarch64-linux, cortex-m7, cortex-m4f (cmake/: Debian's cross compilers)
#   -DMHE_VS_EKF_TIMER=hosted|systick|external       the solvers' clock (mhe_vs_ekf_timer.h)
#
#   mhe_vs_ekf_node, the station on DDS (node/node.c), is built too when Cyclone DDS's C library is found
#
# A robot program links it either way:
#   add_subdirectory(path/to/mhe_vs_ekf)                   or   find_package(mhe_vs_ekf REQUIRED)
#   target_link_libraries(robot PRIVATE mhe_vs_ekf)        (mhe_vs_ekf::mhe_vs_ekf works too)
cmake_minimum_required(VERSION 3.10)
project(mhe_vs_ekf VERSION 1.0 LANGUAGES C)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
    set(mhe_vs_ekf_top_level ON)
else()
    set(mhe_vs_ekf_top_level OFF)
endif()
option(MHE_VS_EKF_BUILD_EXAMPLE "Build mhe_vs_ekf_example (main.c)" ${mhe_vs_ekf_top_level})
option(MHE_VS_EKF_INSTALL "Install the library, headers and CMake package" ${mhe_vs_ekf_top_level})

add_library(mhe_vs_ekf STATIC
    mhe_vs_ekf_R1_ekf.c
    mhe_vs_ekf_R1_estimator.c
    mhe_vs_ekf_R1_mhe.c
    mhe_vs_ekf_R2_ekf.c
    mhe_vs_ekf_R2_estimator.c
    mhe_vs_ekf_R2_mhe.c
    mhe_vs_ekf_R3_ekf.c
    mhe_vs_ekf_R3_estimator.c
    mhe_vs_ekf_R3_mhe.c
    mhe_vs_ekf_nmpc.c
    mhe_vs_ekf_qp.c
    mhe_vs_ekf_station.c
    mhe_vs_ekf_status.c
    mhe_vs_ekf_timer.c
)
add_library(mhe_vs_ekf::mhe_vs_ekf ALIAS mhe_vs_ekf)
# -std=c99, not gnu99: no floating-point contraction, the same arithmetic as the Makefile's build
set_target_properties(mhe_vs_ekf PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF
                      POSITION_INDEPENDENT_CODE ON)
target_include_directories(mhe_vs_ekf PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/mhe_vs_ekf>)
find_library(MHE_VS_EKF_MATH_LIBRARY m)
if(MHE_VS_EKF_MATH_LIBRARY OR CMAKE_CROSSCOMPILING)
    target_link_libraries(mhe_vs_ekf PUBLIC m)
endif()

# the target: a toolchain file of cmake/ names it (MRSGEN_TARGET) and its machine flags, which
# every object and link of the library's users must share (the CPU and its float ABI)
if(MRSGEN_MACHINE_FLAGS)
    target_compile_options(mhe_vs_ekf PUBLIC ${MRSGEN_MACHINE_FLAGS})
    target_link_libraries(mhe_vs_ekf PUBLIC ${MRSGEN_MACHINE_FLAGS})
endif()
if(MRSGEN_TARGET MATCHES "^cortex-m")
    set(mhe_vs_ekf_bare_metal ON)
    set(mhe_vs_ekf_default_timer systick)
else()
    set(mhe_vs_ekf_bare_metal OFF)
    set(mhe_vs_ekf_default_timer hosted)
endif()
set(MHE_VS_EKF_TIMER ${mhe_vs_ekf_default_timer} CACHE STRING
    "The solvers' clock (mhe_vs_ekf_timer.h): hosted, systick or external")
if(MHE_VS_EKF_TIMER STREQUAL "systick")
    set_source_files_properties(mhe_vs_ekf_timer.c PROPERTIES COMPILE_DEFINITIONS MHE_VS_EKF_TIMER_SYSTICK)
elseif(MHE_VS_EKF_TIMER STREQUAL "external")
    set_source_files_properties(mhe_vs_ekf_timer.c PROPERTIES COMPILE_DEFINITIONS MHE_VS_EKF_TIMER_EXTERNAL)
elseif(NOT MHE_VS_EKF_TIMER STREQUAL "hosted")
    message(FATAL_ERROR "MHE_VS_EKF_TIMER=${MHE_VS_EKF_TIMER}: expected hosted, systick or external")
endif()

if(MHE_VS_EKF_BUILD_EXAMPLE)
    if(mhe_vs_ekf_bare_metal)
        # the board's start-up, console and linker script (board/): mhe_vs_ekf_example.elf
        set(mhe_vs_ekf_linker_script ${CMAKE_CURRENT_SOURCE_DIR}/board/${MRSGEN_TARGET}.ld)
        add_executable(mhe_vs_ekf_example main.c board/board_cortexm.c board/board_semihosting.c board/board_format.c)
        target_compile_definitions(mhe_vs_ekf_example PRIVATE MHE_VS_EKF_EXAMPLE_BARE_METAL)
        set_target_properties(mhe_vs_ekf_example PROPERTIES SUFFIX .elf
                              LINK_DEPENDS ${mhe_vs_ekf_linker_script})
        target_link_libraries(mhe_vs_ekf_example PRIVATE "-nostartfiles" "-Wl,--gc-sections"
                              "-T${mhe_vs_ekf_linker_script}")
    else()
        add_executable(mhe_vs_ekf_example main.c)
    endif()
    set_target_properties(mhe_vs_ekf_example PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON
                          C_EXTENSIONS OFF)
    target_link_libraries(mhe_vs_ekf_example PRIVATE mhe_vs_ekf)
endif()

# mhe_vs_ekf_node (node/node.c): the station as a program on DDS with ROS 2's topics, built when Eclipse
# Cyclone DDS's C library and its IDL compiler are found (Debian: cyclonedds-dev cyclonedds-tools)
option(MHE_VS_EKF_BUILD_NODE "Build mhe_vs_ekf_node when Cyclone DDS is found" ${mhe_vs_ekf_top_level})
if(MHE_VS_EKF_BUILD_NODE AND NOT mhe_vs_ekf_bare_metal)
    find_package(CycloneDDS QUIET)
    find_program(MHE_VS_EKF_IDLC idlc)
    if(CycloneDDS_FOUND AND MHE_VS_EKF_IDLC)
        # ros2_msgs.idl compiled by idlc: the types' CDR and their XTypes information are Cyclone's own
        idlc_generate(TARGET mhe_vs_ekf_msgs FILES node/ros2_msgs.idl)
        add_executable(mhe_vs_ekf_node node/node.c)
        set_target_properties(mhe_vs_ekf_node PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
        target_link_libraries(mhe_vs_ekf_node PRIVATE mhe_vs_ekf mhe_vs_ekf_msgs CycloneDDS::ddsc)
    else()
        message(STATUS "mhe_vs_ekf_node not built: no Eclipse Cyclone DDS C library and idlc (apt-get install cyclonedds-dev cyclonedds-tools)")
    endif()
endif()

if(MHE_VS_EKF_INSTALL)
    set(mhe_vs_ekf_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/mhe_vs_ekf)
    install(TARGETS mhe_vs_ekf EXPORT mhe_vs_ekfTargets
            ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
            LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
            INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/mhe_vs_ekf)
    install(FILES
        mhe_vs_ekf_R1_ekf.h
        mhe_vs_ekf_R1_ekf_functions.h
        mhe_vs_ekf_R1_estimator.h
        mhe_vs_ekf_R1_mhe.h
        mhe_vs_ekf_R1_mhe_functions.h
        mhe_vs_ekf_R2_ekf.h
        mhe_vs_ekf_R2_ekf_functions.h
        mhe_vs_ekf_R2_estimator.h
        mhe_vs_ekf_R2_mhe.h
        mhe_vs_ekf_R2_mhe_functions.h
        mhe_vs_ekf_R3_ekf.h
        mhe_vs_ekf_R3_ekf_functions.h
        mhe_vs_ekf_R3_estimator.h
        mhe_vs_ekf_R3_mhe.h
        mhe_vs_ekf_R3_mhe_functions.h
        mhe_vs_ekf_gate.h
        mhe_vs_ekf_linalg.h
        mhe_vs_ekf_modes.h
        mhe_vs_ekf_nmpc.h
        mhe_vs_ekf_nmpc_functions.h
        mhe_vs_ekf_qp.h
        mhe_vs_ekf_station.h
        mhe_vs_ekf_status.h
        mhe_vs_ekf_timer.h
        mhe_vs_ekf_ekf_workspace.inc
        mhe_vs_ekf_estimator_workspace.inc
        mhe_vs_ekf_mhe_workspace.inc
        mhe_vs_ekf_nmpc_workspace.inc
        mhe_vs_ekf_qps_workspace.inc
        mhe_vs_ekf_station_workspace.inc
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/mhe_vs_ekf)
    # the imported target is mhe_vs_ekf, as in the source tree; mhe_vs_ekf::mhe_vs_ekf is its alias
    install(EXPORT mhe_vs_ekfTargets FILE mhe_vs_ekfTargets.cmake DESTINATION ${mhe_vs_ekf_cmake_dir})
    file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/mhe_vs_ekfConfig.cmake
"# find_package(mhe_vs_ekf): the imported static library mhe_vs_ekf (alias mhe_vs_ekf::mhe_vs_ekf).
include(\"\${CMAKE_CURRENT_LIST_DIR}/mhe_vs_ekfTargets.cmake\")
if(NOT TARGET mhe_vs_ekf::mhe_vs_ekf)
    add_library(mhe_vs_ekf::mhe_vs_ekf INTERFACE IMPORTED)
    set_target_properties(mhe_vs_ekf::mhe_vs_ekf PROPERTIES INTERFACE_LINK_LIBRARIES mhe_vs_ekf)
endif()
")
    write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/mhe_vs_ekfConfigVersion.cmake
                                     VERSION ${PROJECT_VERSION} COMPATIBILITY ExactVersion)
    install(FILES ${CMAKE_CURRENT_BINARY_DIR}/mhe_vs_ekfConfig.cmake
                  ${CMAKE_CURRENT_BINARY_DIR}/mhe_vs_ekfConfigVersion.cmake
            DESTINATION ${mhe_vs_ekf_cmake_dir})
endif()
