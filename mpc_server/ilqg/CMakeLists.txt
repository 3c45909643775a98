# iLQG
add_library(hbmpc_ilqg box_qp.cc)
target_include_directories(hbmpc_ilqg PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hbmpc_ilqg PUBLIC Eigen3::Eigen)
hbmpc_strict(hbmpc_ilqg)
