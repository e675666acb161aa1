include(GoogleTest)

# One executable per layer; each links only its layer, so the controller tests also prove that
# the controllers build without DDS.
function(swarmsweep_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  if(NOT ARG_SOURCES)
    message(WARNING "${name}: no test sources yet")
    return()
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 30 PROPERTIES PROCESSORS 2)  # 2 slots: see cpu_heavy below
endfunction()

file(GLOB world_sources CONFIGURE_DEPENDS world/*.cpp)
swarmsweep_test(world_tests SOURCES ${world_sources} LIBS swarmsweep_world)

file(GLOB controller_sources CONFIGURE_DEPENDS controllers/*.cpp)
swarmsweep_test(controller_tests SOURCES ${controller_sources} LIBS swarmsweep_controllers)

file(GLOB config_sources CONFIGURE_DEPENDS config/*.cpp)
swarmsweep_test(config_tests SOURCES ${config_sources} LIBS swarmsweep_config)
target_compile_definitions(config_tests PRIVATE SWARMSWEEP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

file(GLOB record_sources CONFIGURE_DEPENDS record/*.cpp)
swarmsweep_test(record_tests SOURCES ${record_sources} LIBS swarmsweep_record)

file(GLOB monitor_sources CONFIGURE_DEPENDS monitor/*.cpp)
swarmsweep_test(monitor_tests SOURCES ${monitor_sources} LIBS swarmsweep_web PkgConfig::HTTPLIB)

file(GLOB dds_sources CONFIGURE_DEPENDS dds/*.cpp)
swarmsweep_test(dds_tests SOURCES ${dds_sources} LIBS swarmsweep_idl swarmsweep_inproc swarmsweep_report)
if(TARGET dds_tests)
  target_compile_definitions(dds_tests PRIVATE SWARMSWEEP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

file(GLOB local_link_sources CONFIGURE_DEPENDS local_link/*.cpp)
swarmsweep_test(local_link_tests SOURCES ${local_link_sources} LIBS swarmsweep_local_link_server)

file(GLOB link_sources CONFIGURE_DEPENDS link/*.cpp)
swarmsweep_test(link_tests SOURCES ${link_sources} LIBS swarmsweep_dds_link swarmsweep_local_link_server)

file(GLOB server_sources CONFIGURE_DEPENDS server/*.cpp)
swarmsweep_test(server_tests SOURCES ${server_sources} LIBS swarmsweep_agent_processes)

# Same libm results on every x86-64 CPU (test tool, not installed).
add_executable(libm_probe tools/libm_probe.cpp)
target_link_libraries(libm_probe PRIVATE swarmsweep_config)
add_test(NAME libm.same_on_every_cpu COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/support/libm_same.sh $<TARGET_FILE:libm_probe>)
set_tests_properties(libm.same_on_every_cpu PROPERTIES PROCESSORS 2)
# An impostor for the security scenarios (not installed: a test tool).
add_executable(command_injector tools/command_injector.cpp)
target_link_libraries(command_injector PRIVATE swarmsweep_idl swarmsweep_config CLI11::CLI11)

# Whole-system scenarios with real processes over DDS on this machine (label: integration). Those
# that keep the CPU busy (lockstep runs of many agent processes, the experiment runner, the fault
# campaign) run one at a time: they share the lock cpu_heavy and count as 2 of ctest's -j slots
# (deploy/test.sh: cores + 3), as the unit tests and the fuzzer do, so that beside a heavy one at
# most one other CPU-bound test runs and the slots left are the wall-clock flights'.
# Those that wait on the wall clock, flights of real flight stacks and of the fake autopilot, use a
# few percent of a core for a minute or three (4 of them at once: 0.5 core). They run beside the
# heavy ones, beside each other and beside the unit tests (swarmsweep_wall_clock_test), longest
# first (COST), so that they are done before the heavy chain is. Every scenario has a DDS domain of
# its own; the fake autopilot's tests, which pick ports at random from 14600-14999, never run two
# at once.
# Heavy scenarios cost more than any other so that, when one ends, the next takes its two slots
# before the one-slot tests do.
set(cpu_heavy RESOURCE_LOCK cpu_heavy PROCESSORS 2 COST 10000)
function(swarmsweep_wall_clock_test test)
  cmake_parse_arguments(ARG "" "LOCK;COST" "LABELS" ${ARGN})
  set(labels integration wall_clock ${ARG_LABELS})
  set_tests_properties(${test} PROPERTIES LABELS "${labels}" RUN_SERIAL FALSE PROCESSORS 1
                       RESOURCE_LOCK "${ARG_LOCK}" COST "${ARG_COST}")
endfunction()

file(GLOB integration_scripts CONFIGURE_DEPENDS integration/test_*.sh)
foreach(script ${integration_scripts})
  get_filename_component(name ${script} NAME_WE)
  add_test(NAME integration.${name} COMMAND bash ${script} ${CMAKE_BINARY_DIR})
  set_tests_properties(integration.${name} PROPERTIES LABELS integration TIMEOUT 300 ${cpu_heavy})
endforeach()
# Bad input and the SITL check open no DDS and run nothing: they can run beside anything.
set_tests_properties(integration.test_bad_input integration.test_sitl_check PROPERTIES RESOURCE_LOCK "" PROCESSORS 2 COST 0 TIMEOUT 120)
foreach(name test_hil_fake_autopilot test_mavlink_faults test_mavlink_signing test_mavlink_landing test_systemd_stop)  # domains 157, 192-195
  swarmsweep_wall_clock_test(integration.${name} LOCK mavlink_fake_ports COST 100)
endforeach()
# The fake autopilot's own checks, against a client of node-mavlink (ports from the kernel).
add_test(NAME fake_autopilot.selftest COMMAND node ${CMAKE_CURRENT_SOURCE_DIR}/fake_autopilot/selftest.js)
set_tests_properties(fake_autopilot.selftest PROPERTIES TIMEOUT 240 ENVIRONMENT FAKE_SELFTEST_DEADLINE_S=200)
swarmsweep_wall_clock_test(fake_autopilot.selftest COST 60)
# Beyond the paper's swarm: 50 agent processes equal the in-process run; 100 join and run (label
# scale, to leave out with -LE scale).
add_test(NAME integration.scale.equal.50 COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/integration/scale.sh ${CMAKE_BINARY_DIR} equal 50 177)
add_test(NAME integration.scale.join.100 COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/integration/scale.sh ${CMAKE_BINARY_DIR} join 100 178)
set_tests_properties(integration.scale.equal.50 integration.scale.join.100 PROPERTIES
                     LABELS "integration;scale" TIMEOUT 400 ${cpu_heavy})
# 200 agents over emulated hosts with a discovery server: long, skipped unless SWARMSWEEP_LONG_TESTS=1.
add_test(NAME integration.scale.hosts.200 COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/integration/scale_hosts.sh ${CMAKE_BINARY_DIR} 200)
set_tests_properties(integration.scale.hosts.200 PROPERTIES LABELS "integration;scale;long" TIMEOUT 600 ${cpu_heavy}
                     SKIP_RETURN_CODE 77)
set(domain 160)
foreach(approach rb ldr-random ldr-repulsive pm sons-bs sons-rw sons-arw)
  add_test(NAME integration.dds_matches_inprocess.${approach}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/integration/dds_matches_inprocess.sh ${CMAKE_BINARY_DIR} ${approach} 11 ${domain})
  set_tests_properties(integration.dds_matches_inprocess.${approach} PROPERTIES LABELS integration TIMEOUT 300 ${cpu_heavy})
  math(EXPR domain "${domain} + 1")
endforeach()
# sons-arw in an arena other than the square: the suite's triangle (regular-3-1600).
add_test(NAME integration.dds_matches_inprocess.sons-arw.triangle
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/integration/dds_matches_inprocess.sh ${CMAKE_BINARY_DIR} sons-arw 11 197 dds
                 ${PROJECT_SOURCE_DIR}/deploy/configs/arenas/regular-3-1600.yaml)
set_tests_properties(integration.dds_matches_inprocess.sons-arw.triangle PROPERTIES LABELS integration TIMEOUT 300 ${cpu_heavy})
# The same over the local link (lockstep.transport local): RB, and SoNS-RW for the radio inbox.
set(domain 180)
foreach(approach rb sons-rw)
  add_test(NAME integration.local_link_matches_inprocess.${approach}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/integration/dds_matches_inprocess.sh ${CMAKE_BINARY_DIR} ${approach} 11 ${domain} local)
  set_tests_properties(integration.local_link_matches_inprocess.${approach} PROPERTIES LABELS integration TIMEOUT 300 ${cpu_heavy})
  math(EXPR domain "${domain} + 1")
endforeach()
set(domain 167)
foreach(victim 1 0)
  add_test(NAME integration.sons_self_healing.${victim}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/integration/sons_self_healing.sh ${CMAKE_BINARY_DIR} ${victim} ${domain})
  set_tests_properties(integration.sons_self_healing.${victim} PROPERTIES LABELS integration TIMEOUT 300 ${cpu_heavy})
  math(EXPR domain "${domain} + 1")
endforeach()
# sons-arw (beyond the paper) with its supervisor S2 killed.
add_test(NAME integration.sons_self_healing.arw.1
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/integration/sons_self_healing.sh ${CMAKE_BINARY_DIR} 1 179 sons-arw)
set_tests_properties(integration.sons_self_healing.arw.1 PROPERTIES LABELS integration TIMEOUT 300 ${cpu_heavy})
foreach(profile px4 ardupilot)
  add_test(NAME integration.mavlink_backend.${profile}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/integration/mavlink_backend.sh ${CMAKE_BINARY_DIR} ${profile} ${domain})
  set_tests_properties(integration.mavlink_backend.${profile} PROPERTIES TIMEOUT 180)
  swarmsweep_wall_clock_test(integration.mavlink_backend.${profile} LOCK mavlink_fake_ports COST 30)
  math(EXPR domain "${domain} + 1")
endforeach()
# Real flight stacks (ArduCopter SITL, PX4 SITL with SIH; deploy/sitl.sh finds them): skipped,
# with the reason, where they are not installed. Label sitl: `ctest -L sitl` runs them alone.
set(domain 189)
foreach(profile ardupilot px4)
  add_test(NAME integration.sitl_${profile}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/integration/sitl_flight.sh ${CMAKE_BINARY_DIR} ${profile} ${domain})
  set_tests_properties(integration.sitl_${profile} PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77)
  swarmsweep_wall_clock_test(integration.sitl_${profile} LABELS sitl COST 60)
  math(EXPR domain "${domain} + 1")
endforeach()
# Hardware in the loop: ArduCopter SITL vehicles among simulated UAVs (deploy/hil.sh); skipped
# without ArduCopter SITL.
add_test(NAME integration.hil_rb COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/integration/hil_rb.sh ${CMAKE_BINARY_DIR} 175)
add_test(NAME integration.hil_sons COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/integration/hil_sons.sh ${CMAKE_BINARY_DIR} 176)
add_test(NAME integration.sitl_faults COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/integration/sitl_faults.sh ${CMAKE_BINARY_DIR} 191)
set_tests_properties(integration.hil_rb integration.hil_sons PROPERTIES TIMEOUT 480 SKIP_RETURN_CODE 77)
set_tests_properties(integration.sitl_faults PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77)
swarmsweep_wall_clock_test(integration.hil_rb LABELS sitl hil COST 120)
swarmsweep_wall_clock_test(integration.hil_sons LABELS sitl hil COST 180)
swarmsweep_wall_clock_test(integration.sitl_faults LABELS sitl COST 140)

# The experiment runner (deploy/experiment/), tested with Debian's python3 and unittest.
foreach(module test_summary test_figures test_experiment_run test_runner_wait test_launch_manifest_errors test_launch_vehicles test_bench test_ablation test_arena_suite)
  add_test(NAME experiment.${module} COMMAND /usr/bin/python3 -m unittest -v ${module}
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/experiment)
  set_tests_properties(experiment.${module} PROPERTIES ENVIRONMENT SWARMSWEEP_BUILD_DIR=${CMAKE_BINARY_DIR}
                       TIMEOUT 300 ${cpu_heavy})
endforeach()
add_test(NAME integration.experiment_backends_match COMMAND /usr/bin/python3 -m unittest -v test_backends_match
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/experiment)
set_tests_properties(integration.experiment_backends_match PROPERTIES ENVIRONMENT SWARMSWEEP_BUILD_DIR=${CMAKE_BINARY_DIR}
                     LABELS integration TIMEOUT 300 ${cpu_heavy})

file(GLOB mavlink_sources CONFIGURE_DEPENDS mavlink/*.cpp)
swarmsweep_test(mavlink_tests SOURCES ${mavlink_sources} LIBS swarmsweep_mavlink util)

# A libFuzzer target for the MAVLink parser, built with clang (installed by deploy/setup.sh) and run
# for a bounded time from the seed corpus.
find_program(SWARMSWEEP_CLANGXX NAMES clang++-14 clang++)
if(SWARMSWEEP_CLANGXX)
  set(fuzz_bin ${CMAKE_CURRENT_BINARY_DIR}/mavlink_parser_fuzzer)
  set(fuzz_corpus ${CMAKE_CURRENT_BINARY_DIR}/fuzz-corpus)  # new inputs go here, not into the sources
  file(MAKE_DIRECTORY ${fuzz_corpus})
  add_custom_command(OUTPUT ${fuzz_bin}
    COMMAND ${SWARMSWEEP_CLANGXX} -std=c++20 -g -O1 -fsanitize=fuzzer,address,undefined
            -I${PROJECT_SOURCE_DIR}/agent/backends/mavlink/include
            ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/mavlink_parser_fuzz.cpp ${SWARMSWEEP_MAVLINK_CODEC_SOURCES}
            -lcrypto -o ${fuzz_bin}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/mavlink_parser_fuzz.cpp ${SWARMSWEEP_MAVLINK_CODEC_SOURCES}
    COMMENT "Building the MAVLink parser fuzz target with clang")
  add_custom_target(mavlink_parser_fuzz_target ALL DEPENDS ${fuzz_bin})
  add_test(NAME fuzz.mavlink_parser
           COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=1
                   ${fuzz_bin} -max_total_time=30 -seed=1 -max_len=600 -print_final_stats=1
                   ${fuzz_corpus} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus)
  set_tests_properties(fuzz.mavlink_parser PROPERTIES TIMEOUT 120 PROCESSORS 2)
else()
  message(WARNING "clang++ not found: the MAVLink fuzz target is not built (deploy/setup.sh installs clang)")
endif()

file(GLOB autopilot_sources CONFIGURE_DEPENDS autopilot/*.cpp)
swarmsweep_test(autopilot_tests SOURCES ${autopilot_sources} LIBS swarmsweep_autopilot)

file(GLOB vehicle_sources CONFIGURE_DEPENDS vehicle/*.cpp)
swarmsweep_test(vehicle_tests SOURCES ${vehicle_sources} LIBS swarmsweep_vehicle)

# The web view end to end: live page and replay in headless Chromium, a stalled client.
add_test(NAME integration.web_view COMMAND /usr/bin/python3 -m unittest -v test_web_view
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/web)
set_tests_properties(integration.web_view PROPERTIES ENVIRONMENT SWARMSWEEP_BUILD_DIR=${CMAKE_BINARY_DIR}
                     LABELS integration TIMEOUT 300 ${cpu_heavy})

# Fault campaigns (tests/faults/): lockstep runs over DDS, each with one injected fault (agents
# SIGKILLed or SIGSTOPped, the SoNS brain killed, the monitor restarted, a host's link cut, the
# world killed). The short form runs with the integration scenarios; the full campaign and the kill
# loop under CPU load (label faults) take 10-20 minutes and are skipped unless SWARMSWEEP_LONG_TESTS=1:
#   SWARMSWEEP_LONG_TESTS=1 ctest -L faults --output-on-failure
add_test(NAME faults.campaign_short
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/faults/campaign.sh ${CMAKE_BINARY_DIR} --runs 6
                 --kinds kill,stop,brain,monitor,world --out ${CMAKE_BINARY_DIR}/test-output/faults.campaign_short)
set_tests_properties(faults.campaign_short PROPERTIES LABELS "integration;faults" ${cpu_heavy} TIMEOUT 600)
add_test(NAME faults.campaign
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/faults/campaign.sh ${CMAKE_BINARY_DIR} --runs 30 --long
                 --out ${CMAKE_BINARY_DIR}/test-output/faults.campaign)
set_tests_properties(faults.campaign PROPERTIES LABELS faults ${cpu_heavy} TIMEOUT 1800 SKIP_RETURN_CODE 77)
add_test(NAME faults.kill_loop
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/faults/kill_loop.sh ${CMAKE_BINARY_DIR} --runs 20 --long
                 --out ${CMAKE_BINARY_DIR}/test-output/faults.kill_loop)
set_tests_properties(faults.kill_loop PROPERTIES LABELS faults ${cpu_heavy} TIMEOUT 2400 SKIP_RETURN_CODE 77)
# The campaign report's checks against crafted run folders (seconds, no DDS).
add_test(NAME faults.report COMMAND /usr/bin/python3 -m unittest -v test_campaign_report
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/faults)
set_tests_properties(faults.report PROPERTIES LABELS faults TIMEOUT 60)
