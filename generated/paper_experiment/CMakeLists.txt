cmake_minimum_required(VERSION 3.10)
project(paper_experiment C)

set(CMAKE_C_STANDARD 99)
set(CMAKE_C_STANDARD_REQUIRED ON)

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
target_include_directories(paper_experiment PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
find_library(MATH_LIBRARY m)
if(MATH_LIBRARY)
    target_link_libraries(paper_experiment PUBLIC ${MATH_LIBRARY})
endif()

add_executable(paper_experiment_example main.c)
target_link_libraries(paper_experiment_example PRIVATE paper_experiment)
