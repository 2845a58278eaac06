cmake_minimum_required(VERSION 3.10)
project(four_turning C)

set(CMAKE_C_STANDARD 99)
set(CMAKE_C_STANDARD_REQUIRED ON)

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
target_include_directories(four_turning PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
find_library(MATH_LIBRARY m)
if(MATH_LIBRARY)
    target_link_libraries(four_turning PUBLIC ${MATH_LIBRARY})
endif()

add_executable(four_turning_example main.c)
target_link_libraries(four_turning_example PRIVATE four_turning)
