if(NOMO_BUILD_TESTS)
  include(GoogleTest)
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
endif()

add_subdirectory(core)
add_subdirectory(optim)
add_subdirectory(simserver_client)
add_subdirectory(simserver)
add_subdirectory(locomotion)
add_subdirectory(field2d)
add_subdirectory(bus)
add_subdirectory(coach)
add_subdirectory(strategy)
add_subdirectory(agent)
add_subdirectory(integration)

if(NOMO_BUILD_TESTS)
  # Script checks (Python unittest), run by CTest like every other test.
  add_test(NAME tools.check_layering COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tools/check_layering_test.py)
  add_test(NAME tools.robot_models_match_reference
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tools/robot_models_test.py)
  set_tests_properties(tools.robot_models_match_reference PROPERTIES ENVIRONMENT "NOMO_SHARED_DIR=${NOMO_SHARED_DIR}")
endif()

if(NOMO_BUILD_TESTS)
  add_test(NAME tools.nomo_sim_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/nomo_sim_cli_test.sh
           $<TARGET_FILE:nomo-sim> ${NOMO_SHARED_DIR})
endif()

if(NOMO_BUILD_TESTS)
  nomo_add_test(nomo_tools_test SOURCES tools/gait_tuner_test.cc DEPS nomo::gait_tune)
  nomo_add_test(nomo_soak_test SOURCES tools/soak_test.cc DEPS nomo::soak)
  nomo_add_test(nomo_match_recorder_test SOURCES tools/match_recorder_test.cc DEPS nomo::match_recorder)
  nomo_add_test(nomo_getup_encoding_test SOURCES tools/getup_encoding_test.cc DEPS nomo::getup_encoding)
  nomo_add_test(nomo_tactics_lab_test SOURCES tools/tactics_lab_test.cc DEPS nomo::tactics_lab)
  nomo_add_test(nomo_scenario_test SOURCES tools/scenario_test.cc DEPS nomo::scenario)
  nomo_add_test(nomo_view_test SOURCES tools/view_test.cc DEPS nomo::view nomo::bus)
  nomo_add_test(nomo_kick_search_test SOURCES tools/kick_search_test.cc DEPS nomo::kick_search)
  add_test(NAME tools.nomo_getup_search_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/getup_search_cli_test.sh
           $<TARGET_FILE:nomo-getup-search> ${CMAKE_SOURCE_DIR}/config)
endif()

if(NOMO_BUILD_BENCHMARKS)
  nomo_add_benchmark(nomo-bench-gait-tune SOURCES tools/gait_tune_bench.cc DEPS nomo::gait_tune)
  nomo_add_benchmark(nomo-bench-tactics SOURCES tools/tactics_bench.cc DEPS nomo::tactics_lab)
endif()

if(NOMO_BUILD_TESTS)
  add_test(NAME tools.nomo_gait_tune_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/nomo_gait_tune_cli_test.sh
           $<TARGET_FILE:nomo-gait-tune> ${CMAKE_SOURCE_DIR})
endif()

if(NOMO_BUILD_TESTS)
  add_test(NAME tools.cmaes_vs_python3_cmaes COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tools/cmaes_reference_test.py
           $<TARGET_FILE:nomo-gait-tune>)
endif()

if(NOMO_BUILD_TESTS)
  add_test(NAME tools.gait_grid_small COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tools/gait_grid.py
           --bin $<TARGET_FILE:nomo-gait-tune> --out ${CMAKE_CURRENT_BINARY_DIR}/gait_grid_small --small)
  # The extended box, one run per (mu, lambda): the summary says which box it searched.
  add_test(NAME tools.gait_grid_small_extended COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tools/gait_grid.py
           --bin $<TARGET_FILE:nomo-gait-tune> --out ${CMAKE_CURRENT_BINARY_DIR}/gait_grid_small_extended --small --runs 1
           --ranges extended)
  set_tests_properties(tools.gait_grid_small_extended PROPERTIES PASS_REGULAR_EXPRESSION "extended ranges")
  add_test(NAME tools.gait_grid_resume COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/gait_grid_resume_test.sh
           ${CMAKE_SOURCE_DIR}/tools/gait_grid.py $<TARGET_FILE:nomo-gait-tune>)
endif()

if(NOMO_BUILD_TESTS)
  add_test(NAME tools.nomo_match COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/nomo_match_test.sh
           $<TARGET_FILE_DIR:nomo-match> ${CMAKE_SOURCE_DIR})
  set_tests_properties(tools.nomo_match PROPERTIES TIMEOUT 300)
  add_test(NAME tools.nomo_match_coach COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/nomo_match_coach_test.sh
           $<TARGET_FILE_DIR:nomo-match> ${CMAKE_SOURCE_DIR}/config)
  set_tests_properties(tools.nomo_match_coach PROPERTIES TIMEOUT 300)
endif()

if(NOMO_BUILD_TESTS AND NOMO_WITH_MPI)
  add_test(NAME tools.gait_tune_mpi COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/gait_tune_mpi_test.sh $<TARGET_FILE:nomo-gait-tune>)
  set_tests_properties(tools.gait_tune_mpi PROPERTIES TIMEOUT 300)
  add_test(NAME tools.nomo_tactics_mpi COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/nomo_tactics_mpi_test.sh $<TARGET_FILE:nomo-tactics>)
  set_tests_properties(tools.nomo_tactics_mpi PROPERTIES TIMEOUT 300)
endif()

if(NOMO_BUILD_TESTS)
  # The shipped 2D model is what the calibration measures today (re-run `nomo-tactics calibrate` after
  # a change of the walk, the ball or the physics).
  add_test(NAME tools.nomo_tactics_formation COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/nomo_tactics_formation_test.sh
           $<TARGET_FILE:nomo-tactics> ${CMAKE_SOURCE_DIR})
  add_test(NAME tools.nomo_tactics_lab_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/nomo_tactics_lab_cli_test.sh
           $<TARGET_FILE:nomo-tactics> ${CMAKE_SOURCE_DIR})
  set_tests_properties(tools.nomo_tactics_lab_cli PROPERTIES TIMEOUT 300)
  add_test(NAME tools.field2d_model_is_current
           COMMAND bash -c "$<TARGET_FILE:nomo-tactics> calibrate --config ${CMAKE_SOURCE_DIR}/config --out ${CMAKE_CURRENT_BINARY_DIR}/field2d.toml > /dev/null 2>&1 && diff ${CMAKE_SOURCE_DIR}/config/field2d.toml ${CMAKE_CURRENT_BINARY_DIR}/field2d.toml")
endif()

if(NOMO_BUILD_TESTS)
  add_test(NAME tools.nomo_bus_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/nomo_bus_cli_test.sh
           $<TARGET_FILE:nomo-bus> $<TARGET_FILE:nomo-coach> $<TARGET_FILE:nomo_mcap_sample> ${CMAKE_SOURCE_DIR}/config)
endif()

if(NOMO_BUILD_TESTS)
  # nomo-scenario from the command line (validation, a failing scenario's exit code, JUnit and kept
  # logs, the 2d engine), and the CI suite of scenarios on nomo-sim.
  add_test(NAME tools.nomo_scenario_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/nomo_scenario_cli_test.sh
           $<TARGET_FILE:nomo-scenario> ${CMAKE_SOURCE_DIR})
  set_tests_properties(tools.nomo_scenario_cli PROPERTIES TIMEOUT 300)
  add_test(NAME scenarios.ci COMMAND $<TARGET_FILE:nomo-scenario> run ${CMAKE_SOURCE_DIR}/scenarios/ci --workers 2
           --out ${CMAKE_CURRENT_BINARY_DIR}/scenarios-ci --junit ${CMAKE_CURRENT_BINARY_DIR}/scenarios-ci/junit.xml)
  set_tests_properties(scenarios.ci PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE)
endif()

if(NOMO_BUILD_TESTS)
  # The viewer: a short game recorded on nomo-sim (a fixture), nomo-view from the command line (replay,
  # live with an agent's drawings), and the page in headless Chromium.
  add_test(NAME viewer.record_game COMMAND $<TARGET_FILE:nomo-scenario> run ${CMAKE_CURRENT_SOURCE_DIR}/tools/data/viewer_short_game.toml
           --keep --out ${CMAKE_CURRENT_BINARY_DIR}/viewer-game)
  set_tests_properties(viewer.record_game PROPERTIES FIXTURES_SETUP viewer_game TIMEOUT 120)
  set(NOMO_VIEWER_GAME_LOG ${CMAKE_CURRENT_BINARY_DIR}/viewer-game/viewer_short_game/seed_1/monitor.log)
  add_test(NAME tools.nomo_view_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/nomo_view_cli_test.sh
           $<TARGET_FILE_DIR:nomo-view> ${NOMO_VIEWER_GAME_LOG} ${CMAKE_SOURCE_DIR})
  set_tests_properties(tools.nomo_view_cli PROPERTIES FIXTURES_REQUIRED viewer_game TIMEOUT 180)
  find_program(NOMO_NODE node)
  add_test(NAME viewer.browser COMMAND ${NOMO_NODE} ${CMAKE_SOURCE_DIR}/viewer/test/browser.test.mjs
           $<TARGET_FILE:nomo-view> ${NOMO_VIEWER_GAME_LOG} ${CMAKE_CURRENT_BINARY_DIR}/viewer-browser)
  set_tests_properties(viewer.browser PROPERTIES FIXTURES_REQUIRED viewer_game TIMEOUT 180)
endif()
