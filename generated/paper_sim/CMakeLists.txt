cmake_minimum_required(VERSION 3.10)
project(paper_sim C)

set(CMAKE_C_STANDARD 99)
set(CMAKE_C_STANDARD_REQUIRED ON)

add_library(paper_sim STATIC
    paper_sim_R1_ekf.c
    paper_sim_R1_estimator.c
    paper_sim_R1_mhe.c
    paper_sim_R2_ekf.c
    paper_sim_R2_estimator.c
    paper_sim_R2_mhe.c
    paper_sim_R3_ekf.c
    paper_sim_R3_estimator.c
    paper_sim_R3_mhe.c
    paper_sim_nmpc.c
    paper_sim_qp.c
    paper_sim_station.c
    paper_sim_status.c
    paper_sim_timer.c
)
target_include_directories(paper_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
find_library(MATH_LIBRARY m)
if(MATH_LIBRARY)
    target_link_libraries(paper_sim PUBLIC ${MATH_LIBRARY})
endif()

add_executable(paper_sim_example main.c)
target_link_libraries(paper_sim_example PRIVATE paper_sim)
