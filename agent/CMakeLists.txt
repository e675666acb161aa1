# HAL: what a controller may touch. Standard library, Eigen and spdlog only.
add_library(swarmsweep_hal STATIC hal/src/random.cpp hal/src/geometry.cpp)
target_include_directories(swarmsweep_hal PUBLIC hal/include)
target_link_libraries(swarmsweep_hal PUBLIC Eigen3::Eigen spdlog::spdlog)
swarmsweep_hot_code(swarmsweep_hal)
swarmsweep_forbid_includes(TARGET swarmsweep_hal DIRS ${CMAKE_CURRENT_SOURCE_DIR}/hal
  PATTERN "fastdds|fastrtps|fastcdr|mavlink|swarmsweep/(world|dds|sim|protocol|config)"
  REASON "the HAL depends on nothing but the standard library, Eigen and spdlog")

# Controllers: the same code on every backend, so they see the HAL and nothing else.
add_library(swarmsweep_controllers STATIC
  controllers/src/random_billiards.cpp
  controllers/src/density_reduction.cpp
  controllers/src/pheromone_mobility.cpp
  controllers/src/formation.cpp
  controllers/src/sons_message.cpp
  controllers/src/sons_node.cpp
  controllers/src/sons_sweep.cpp
  controllers/src/edge_memory.cpp
  controllers/src/swept_memory.cpp
  controllers/src/adaptive_walk.cpp
  controllers/src/controller_factory.cpp)
target_include_directories(swarmsweep_controllers PUBLIC controllers/include)
target_link_libraries(swarmsweep_controllers PUBLIC swarmsweep_hal)
swarmsweep_hot_code(swarmsweep_controllers)
swarmsweep_forbid_includes(TARGET swarmsweep_controllers DIRS ${CMAKE_CURRENT_SOURCE_DIR}/controllers
  PATTERN "fastdds|fastrtps|fastcdr|mavlink|yaml|swarmsweep/(world|dds|sim|protocol|config)"
  REASON "controllers may include only the HAL, Eigen, spdlog and the standard library")

# Scenario configuration (YAML) shared by every executable.
add_library(swarmsweep_config STATIC config/src/scenario.cpp config/src/yaml_reader.cpp config/src/app.cpp config/src/file_check.cpp
            config/src/same_libm.cpp)
target_include_directories(swarmsweep_config PUBLIC config/include)
target_link_libraries(swarmsweep_config PUBLIC swarmsweep_controllers yaml-cpp CLI11::CLI11 spdlog::spdlog)

# Sim backend: the HAL implemented from one SensorBundle, collecting one Command.
add_library(swarmsweep_sim_backend STATIC backends/sim/src/sim_robot.cpp backends/sim/src/sim_agent.cpp)
target_include_directories(swarmsweep_sim_backend PUBLIC backends/sim/include)
target_link_libraries(swarmsweep_sim_backend PUBLIC swarmsweep_hal swarmsweep_protocol swarmsweep_controllers)
swarmsweep_hot_code(swarmsweep_sim_backend)

# MAVLink v2 codec and links (UDP, serial): plain C++ and OpenSSL's SHA-256, no HAL.
set(SWARMSWEEP_MAVLINK_CODEC_SOURCES
  ${CMAKE_CURRENT_SOURCE_DIR}/backends/mavlink/src/messages.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/backends/mavlink/src/crc_extra_table.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/backends/mavlink/src/frame.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/backends/mavlink/src/signing.cpp
  CACHE INTERNAL "the parser's sources, also built into the fuzz target")
add_library(swarmsweep_mavlink STATIC ${SWARMSWEEP_MAVLINK_CODEC_SOURCES} backends/mavlink/src/link.cpp)
target_include_directories(swarmsweep_mavlink PUBLIC backends/mavlink/include)
target_link_libraries(swarmsweep_mavlink PUBLIC OpenSSL::Crypto)

# The autopilot backend: a MAVLink session that takes control of a PX4 or ArduPilot vehicle and
# turns controller commands into setpoints (no controller code here, and no DDS).
add_library(swarmsweep_autopilot STATIC
  backends/autopilot/src/telemetry.cpp backends/autopilot/src/setpoint.cpp
  backends/autopilot/src/profile.cpp backends/autopilot/src/session.cpp backends/autopilot/src/session_landing.cpp
  backends/autopilot/src/streams.cpp backends/autopilot/src/readiness.cpp)
target_include_directories(swarmsweep_autopilot PUBLIC backends/autopilot/include)
target_link_libraries(swarmsweep_autopilot PUBLIC swarmsweep_mavlink swarmsweep_hal swarmsweep_protocol spdlog::spdlog)

# The agent process: one UAV, one controller, one backend chosen at run time.
# The real vehicle: the autopilot session plus perception and radio over DDS, free-running; the
# world model only for the arena geometry of hardware-in-the-loop runs (HilLink).
add_library(swarmsweep_vehicle STATIC backends/vehicle/perception_link.cpp backends/vehicle/step_log.cpp
  backends/vehicle/vehicle_run.cpp backends/vehicle/vehicle_status.cpp backends/vehicle/hil_link.cpp)
target_include_directories(swarmsweep_vehicle PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/backends/vehicle)
target_link_libraries(swarmsweep_vehicle PUBLIC swarmsweep_autopilot swarmsweep_sim_backend swarmsweep_config swarmsweep_world
  swarmsweep_idl nlohmann_json::nlohmann_json)

# The simulated backend's lockstep link over DDS (a library of its own for its tests).
add_library(swarmsweep_dds_link STATIC backends/dds/dds_sim_link.cpp)
target_include_directories(swarmsweep_dds_link PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(swarmsweep_dds_link PUBLIC swarmsweep_idl swarmsweep_local_link spdlog::spdlog)

add_executable(agent agent_main.cpp)
target_include_directories(agent PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(agent PRIVATE swarmsweep_dds_link swarmsweep_sim_backend swarmsweep_vehicle swarmsweep_config
  swarmsweep_idl CLI11::CLI11)

add_executable(perception_publish tools/perception_publish.cpp)
target_link_libraries(perception_publish PRIVATE swarmsweep_vehicle swarmsweep_config swarmsweep_idl yaml-cpp CLI11::CLI11)

add_executable(agent_replay tools/agent_replay.cpp)
target_link_libraries(agent_replay PRIVATE swarmsweep_vehicle swarmsweep_config CLI11::CLI11)
