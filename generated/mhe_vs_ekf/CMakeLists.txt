cmake_minimum_required(VERSION 3.10)
project(mhe_vs_ekf C)

set(CMAKE_C_STANDARD 99)
set(CMAKE_C_STANDARD_REQUIRED ON)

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
target_include_directories(mhe_vs_ekf PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
find_library(MATH_LIBRARY m)
if(MATH_LIBRARY)
    target_link_libraries(mhe_vs_ekf PUBLIC ${MATH_LIBRARY})
endif()

add_executable(mhe_vs_ekf_example main.c)
target_link_libraries(mhe_vs_ekf_example PRIVATE mhe_vs_ekf)
