# World model: ground truth, sensors, coverage and metrics. Plain C++: no DDS in here.
add_library(swarmsweep_world STATIC
  model/src/arena.cpp model/src/arena_start.cpp model/src/coverage_grid.cpp model/src/metrics.cpp model/src/uav_model.cpp
  model/src/sensors.cpp model/src/radio_medium.cpp model/src/start_placement.cpp model/src/world.cpp
  model/src/coverage_run.cpp model/src/pheromone_field.cpp model/src/hil_frame.cpp
  model/src/spatial_grid.cpp model/src/norm_bound.cpp)
target_include_directories(swarmsweep_world PUBLIC model/include)
target_link_libraries(swarmsweep_world PUBLIC swarmsweep_protocol swarmsweep_hal swarmsweep_config)
swarmsweep_hot_code(swarmsweep_world)
swarmsweep_forbid_includes(TARGET swarmsweep_world DIRS ${CMAKE_CURRENT_SOURCE_DIR}/model
  PATTERN "fastdds|fastrtps|fastcdr|swarmsweep/dds" REASON "the world model is transport-free")

# Recordings of runs (every UAV, every step) for replay: quantised, delta-coded, gzip.
find_package(ZLIB REQUIRED)
add_library(swarmsweep_record STATIC record/src/recording.cpp record/src/world_frames.cpp)
target_include_directories(swarmsweep_record PUBLIC record/include)
target_link_libraries(swarmsweep_record PUBLIC swarmsweep_world nlohmann_json::nlohmann_json ZLIB::ZLIB)
swarmsweep_hot_code(swarmsweep_record)

# Run folders: metrics.json, visits.csv, coverage.csv, heatmap.png.
add_library(swarmsweep_report STATIC report/src/run_folder.cpp)
target_include_directories(swarmsweep_report PUBLIC report/include)
target_link_libraries(swarmsweep_report PUBLIC swarmsweep_world swarmsweep_record nlohmann_json::nlohmann_json spdlog::spdlog)
target_compile_definitions(swarmsweep_report PRIVATE
  SWARMSWEEP_PLOT_SCRIPT="${PROJECT_SOURCE_DIR}/monitor/plot_run.py")

# The lockstep world simulator over DDS.
# The world's end of the local lockstep link (a library of its own for its tests).
add_library(swarmsweep_local_link_server STATIC server/local_link_server.cpp)
target_include_directories(swarmsweep_local_link_server PUBLIC server)
target_link_libraries(swarmsweep_local_link_server PUBLIC swarmsweep_local_link spdlog::spdlog)
# Which processes speak for each agent id (plain C++, for its tests).
add_library(swarmsweep_agent_processes STATIC server/agent_processes.cpp)
target_include_directories(swarmsweep_agent_processes PUBLIC server)
add_executable(worldsim server/lockstep_server.cpp server/hil_bridge.cpp server/view_publisher.cpp server/worldsim_main.cpp)
target_link_libraries(worldsim PRIVATE swarmsweep_world swarmsweep_record swarmsweep_result_wire
  swarmsweep_local_link_server swarmsweep_agent_processes CLI11::CLI11)

# The same world and controllers stepped in one process, no DDS.
add_library(swarmsweep_inproc STATIC inproc/inprocess_runner.cpp)
target_include_directories(swarmsweep_inproc PUBLIC inproc)
target_link_libraries(swarmsweep_inproc PUBLIC swarmsweep_world swarmsweep_record swarmsweep_sim_backend)
swarmsweep_hot_code(swarmsweep_inproc)
add_executable(inproc_run inproc/inproc_main.cpp)
target_link_libraries(inproc_run PRIVATE swarmsweep_inproc swarmsweep_report CLI11::CLI11)
swarmsweep_hot_code(inproc_run)

# The result topic <-> run records (world server and monitor).
add_library(swarmsweep_result_wire STATIC report/src/result_wire.cpp)
target_link_libraries(swarmsweep_result_wire PUBLIC swarmsweep_report swarmsweep_idl)


# The OS floor of a one-process-per-agent lockstep (plain pipes), for deploy/bench.sh.
add_executable(pipe_floor bench/pipe_floor.cpp)
target_link_libraries(pipe_floor PRIVATE swarmsweep_config)
