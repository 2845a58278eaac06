# The C runtime's unit tests (tests/c/test_*.c) for humans; pytest runs the same programs
# (tests/test_c_runtime.py). From the repository root:
#     cmake -S tests/c -B build/ctests && cmake --build build/ctests && ctest --test-dir build/ctests
cmake_minimum_required(VERSION 3.13)
project(mrs_c_runtime_tests C)

set(CMAKE_C_STANDARD 99)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
    set(CMAKE_BUILD_TYPE Release)
endif()

set(RUNTIME ${CMAKE_CURRENT_SOURCE_DIR}/../../c_runtime)
add_library(mrs_runtime STATIC ${RUNTIME}/mrs_status.c ${RUNTIME}/mrs_timer.c ${RUNTIME}/mrs_qp.c)
target_include_directories(mrs_runtime PUBLIC ${RUNTIME} ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(mrs_runtime PUBLIC -Wall -Wextra -pedantic -Werror)
if(UNIX)
    target_link_libraries(mrs_runtime PUBLIC m)
endif()

enable_testing()
file(GLOB TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.c)
foreach(src ${TEST_SOURCES})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_link_libraries(${name} mrs_runtime)
    add_test(NAME ${name} COMMAND ${name})
endforeach()
