# The monitor: shows a run's progress and writes its run folder from what the world publishes.
add_executable(monitor monitor_main.cpp run_monitor.cpp)
target_link_libraries(monitor PRIVATE swarmsweep_result_wire swarmsweep_config CLI11::CLI11)
