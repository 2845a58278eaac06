cmake_minimum_required(VERSION 3.10)
project(twenty_crossing C)

set(CMAKE_C_STANDARD 99)
set(CMAKE_C_STANDARD_REQUIRED ON)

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
target_include_directories(twenty_crossing PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
find_library(MATH_LIBRARY m)
if(MATH_LIBRARY)
    target_link_libraries(twenty_crossing PUBLIC ${MATH_LIBRARY})
endif()

add_executable(twenty_crossing_example main.c)
target_link_libraries(twenty_crossing_example PRIVATE twenty_crossing)
