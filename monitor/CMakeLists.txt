# The monitor: shows a run's progress and writes its run folder from what the world publishes;
# serves the live web view (--http) and replays of recorded runs (--replay).
find_package(Threads REQUIRED)
# Debian's cpp-httplib is a compiled library; its pkg-config flags must match the header's build.
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET GLOBAL cpp-httplib)
add_library(swarmsweep_web STATIC event_hub.cpp web_server.cpp view_json.cpp replay.cpp)
target_include_directories(swarmsweep_web PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(swarmsweep_web PUBLIC swarmsweep_record nlohmann_json::nlohmann_json spdlog::spdlog Threads::Threads
                      PRIVATE PkgConfig::HTTPLIB)
target_compile_definitions(swarmsweep_web PRIVATE SWARMSWEEP_WEB_DIR="${CMAKE_CURRENT_SOURCE_DIR}/web")

add_executable(monitor monitor_main.cpp run_monitor.cpp live_view.cpp vehicle_view.cpp)
target_link_libraries(monitor PRIVATE swarmsweep_web swarmsweep_result_wire swarmsweep_config CLI11::CLI11)
