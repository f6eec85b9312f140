# Executables (layer 4). Binary names are part of the interface.
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
find_package(Boost 1.74 REQUIRED)

# The simulator's stability run: the agent server driven by agents over TCP (it uses the client's
# connection classes, so it lives here and not in simserver/).
add_library(nomo_soak STATIC soak/soak.cc)
add_library(nomo::soak ALIAS nomo_soak)
target_include_directories(nomo_soak PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(nomo_soak PUBLIC nomo::simserver nomo::simserver_client PRIVATE Threads::Threads)
nomo_target_options(nomo_soak)

nomo_add_executable(nomo-sim SOURCES nomo-sim/main.cc DEPS nomo::simserver nomo::soak nomo::locomotion CLI11::CLI11)
target_compile_definitions(nomo-sim PRIVATE NOMO_DEFAULT_CONFIG_DIR="${NOMO_CONFIG_DIR}")
set_target_properties(nomo-sim PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# The gait tuner: walk fitness, the flat-foot stride bound and the CMA-ES loop around them.
add_library(nomo_gait_tune STATIC gait_tune/flat_foot_stride.cc gait_tune/gait_tuner.cc gait_tune/walk_fitness.cc)
add_library(nomo::gait_tune ALIAS nomo_gait_tune)
target_include_directories(nomo_gait_tune PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(nomo_gait_tune PUBLIC nomo::core nomo::optim nomo::locomotion PRIVATE nomo::simserver Threads::Threads)
nomo_target_options(nomo_gait_tune)

nomo_add_executable(nomo-gait-tune SOURCES nomo-gait-tune/main.cc nomo-gait-tune/tune.cc nomo-gait-tune/evaluate.cc
                    nomo-gait-tune/benchmark.cc nomo-gait-tune/stride.cc DEPS nomo::gait_tune CLI11::CLI11)
target_include_directories(nomo-gait-tune PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

# Distributed evaluation under Open MPI: optional, on when Open MPI and Boost.MPI are installed
# (tools/install-deps.sh installs them).
option(NOMO_MPI "Build nomo-gait-tune with Open MPI (Boost.MPI) evaluation" ON)
set(NOMO_WITH_MPI OFF)
if(NOMO_MPI)
  find_package(MPI COMPONENTS CXX QUIET)
  find_package(Boost 1.74 QUIET COMPONENTS mpi serialization)
  if(MPI_CXX_FOUND AND Boost_MPI_FOUND)
    set(NOMO_WITH_MPI ON)
    add_library(nomo_gait_tune_mpi STATIC gait_tune/mpi_evaluator.cc)
    target_include_directories(nomo_gait_tune_mpi PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(nomo_gait_tune_mpi PUBLIC nomo::gait_tune PRIVATE Boost::mpi MPI::MPI_CXX)
    nomo_target_options(nomo_gait_tune_mpi)
    target_link_libraries(nomo-gait-tune PRIVATE nomo_gait_tune_mpi)
    target_compile_definitions(nomo-gait-tune PRIVATE NOMO_WITH_MPI)
  else()
    message(STATUS "nomo-gait-tune: Open MPI or Boost.MPI not found, building without --mpi")
  endif()
endif()
set(NOMO_WITH_MPI ${NOMO_WITH_MPI} PARENT_SCOPE)
target_compile_definitions(nomo-gait-tune PRIVATE NOMO_DEFAULT_CONFIG_DIR="${NOMO_CONFIG_DIR}")
set_target_properties(nomo-gait-tune PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# nomo-agent --draw: the belief and plan as RoboViz drawings.
add_library(nomo_agent_drawing STATIC nomo-agent/debug_drawing.cc)
add_library(nomo::agent_drawing ALIAS nomo_agent_drawing)
target_include_directories(nomo_agent_drawing PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(nomo_agent_drawing PUBLIC nomo::agent nomo::simserver_client PRIVATE Boost::headers)
nomo_target_options(nomo_agent_drawing)
nomo_add_executable(nomo-agent SOURCES nomo-agent/main.cc DEPS nomo::agent nomo::agent_drawing nomo::bus nomo::simserver_client CLI11::CLI11)
target_compile_definitions(nomo-agent PRIVATE NOMO_DEFAULT_CONFIG_DIR="${NOMO_CONFIG_DIR}")
set_target_properties(nomo-agent PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

find_package(nlohmann_json 3 REQUIRED)
# nomo-match's parts: the match recorder (monitor stream -> the game's events, live and from a monitor
# log), the process supervisor and the monitor link.
add_library(nomo_match_recorder STATIC match/match_recorder.cc match/match_report.cc match/process_supervisor.cc match/monitor_link.cc)
add_library(nomo::match_recorder ALIAS nomo_match_recorder)
target_include_directories(nomo_match_recorder PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(nomo_match_recorder PUBLIC nomo::simserver_client nlohmann_json::nlohmann_json)
nomo_target_options(nomo_match_recorder)

nomo_add_executable(nomo-match SOURCES nomo-match/main.cc DEPS nomo::match_recorder nomo::simserver_client nomo::bus CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(nomo-match PRIVATE NOMO_DEFAULT_CONFIG_DIR="${NOMO_CONFIG_DIR}")
set_target_properties(nomo-match PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
add_dependencies(nomo-match nomo-sim nomo-agent nomo-coach)

# The bus's tools: nomo-bus (proxy, echo, record, replay) and the coach.
nomo_add_executable(nomo-bus SOURCES nomo-bus/main.cc DEPS nomo::bus CLI11::CLI11)
target_compile_definitions(nomo-bus PRIVATE NOMO_DEFAULT_CONFIG_DIR="${NOMO_CONFIG_DIR}")
set_target_properties(nomo-bus PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
nomo_add_executable(nomo-coach SOURCES nomo-coach/main.cc DEPS nomo::coach CLI11::CLI11)
target_compile_definitions(nomo-coach PRIVATE NOMO_DEFAULT_CONFIG_DIR="${NOMO_CONFIG_DIR}")
set_target_properties(nomo-coach PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# The get-up search's motion encoding (a unit-box point <-> a keyframe motion).
add_library(nomo_getup_encoding STATIC getup_search/motion_encoding.cc)
add_library(nomo::getup_encoding ALIAS nomo_getup_encoding)
target_include_directories(nomo_getup_encoding PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(nomo_getup_encoding PUBLIC nomo::locomotion)
nomo_target_options(nomo_getup_encoding)

nomo_add_executable(nomo-getup-search SOURCES getup-search/main.cc DEPS nomo::getup_encoding nomo::gait_tune nomo::simserver nomo::locomotion CLI11::CLI11)
target_compile_definitions(nomo-getup-search PRIVATE NOMO_DEFAULT_CONFIG_DIR="${NOMO_CONFIG_DIR}")
set_target_properties(nomo-getup-search PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# The tactics lab: whole 2D games of the real strategy, tournaments and tactic tuning.
add_library(nomo_tactics_lab STATIC nomo-tactics/lab/team_spec.cc nomo-tactics/lab/game2d.cc nomo-tactics/lab/tournament.cc
            nomo-tactics/lab/tuning.cc)
add_library(nomo::tactics_lab ALIAS nomo_tactics_lab)
target_include_directories(nomo_tactics_lab PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/nomo-tactics)
target_link_libraries(nomo_tactics_lab PUBLIC nomo::field2d nomo::strategy nomo::optim nomo::gait_tune nlohmann_json::nlohmann_json PRIVATE Threads::Threads)
nomo_target_options(nomo_tactics_lab)

nomo_add_executable(nomo-tactics SOURCES nomo-tactics/main.cc nomo-tactics/skill_trials.cc nomo-tactics/lab_commands.cc
                    DEPS nomo::tactics_lab nomo::field2d nomo::simserver nomo::locomotion nomo::strategy nomo::agent CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(nomo-tactics PRIVATE NOMO_TOOLS_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
target_compile_definitions(nomo-tactics PRIVATE NOMO_DEFAULT_CONFIG_DIR="${NOMO_CONFIG_DIR}")
set_target_properties(nomo-tactics PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
if(NOMO_WITH_MPI)
  target_link_libraries(nomo-tactics PRIVATE nomo_gait_tune_mpi)
  target_compile_definitions(nomo-tactics PRIVATE NOMO_WITH_MPI)
endif()

# Scripted match scenarios: the file format, the predicates, the runs on a server and in field2d,
# JUnit output.
add_library(nomo_scenario STATIC scenario/scenario.cc scenario/predicates.cc scenario/frames.cc scenario/run_server.cc
            scenario/run_2d.cc scenario/junit.cc)
add_library(nomo::scenario ALIAS nomo_scenario)
target_include_directories(nomo_scenario PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(nomo_scenario PUBLIC nomo::match_recorder nomo::tactics_lab nomo::field2d nomo::simserver_client nomo::bus
                      nlohmann_json::nlohmann_json)
nomo_target_options(nomo_scenario)

nomo_add_executable(nomo-scenario SOURCES nomo-scenario/main.cc DEPS nomo::scenario CLI11::CLI11)
target_compile_definitions(nomo-scenario PRIVATE NOMO_DEFAULT_CONFIG_DIR="${NOMO_CONFIG_DIR}")
set_target_properties(nomo-scenario PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
add_dependencies(nomo-scenario nomo-sim nomo-agent nomo-coach)

# nomo-view: the browser viewer's server (Boost.Beast HTTP + WebSocket), its frame sources (monitor
# logs, tactics-lab logs, a live monitor stream) and the agents' RoboViz drawings. The web app itself
# is viewer/ (npm), built into ${CMAKE_BINARY_DIR}/viewer.
add_library(nomo_view STATIC view/frames.cc view/sources.cc view/drawings.cc view/beliefs.cc view/server.cc)
add_library(nomo::view ALIAS nomo_view)
target_include_directories(nomo_view PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(nomo_view PUBLIC nomo::simserver_client nlohmann_json::nlohmann_json PRIVATE nomo::match_recorder nomo::bus Boost::headers Threads::Threads)
nomo_target_options(nomo_view)
nomo_add_executable(nomo-view SOURCES nomo-view/main.cc DEPS nomo::view nomo::match_recorder CLI11::CLI11 Threads::Threads)
target_compile_definitions(nomo-view PRIVATE NOMO_VIEWER_DIR="${CMAKE_BINARY_DIR}/viewer" NOMO_DEFAULT_CONFIG_DIR="${NOMO_CONFIG_DIR}")
set_target_properties(nomo-view PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
add_dependencies(nomo-view nomo-viewer-web)

# The long-kick search: the kick's encoding and one trial (a library, for tests), and the tool.
add_library(nomo_kick_search STATIC kick_search/kick_encoding.cc)
add_library(nomo::kick_search ALIAS nomo_kick_search)
target_include_directories(nomo_kick_search PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(nomo_kick_search PUBLIC nomo::locomotion PRIVATE nomo::simserver)
nomo_target_options(nomo_kick_search)
nomo_add_executable(nomo-kick-search SOURCES kick-search/main.cc DEPS nomo::kick_search nomo::optim nomo::locomotion CLI11::CLI11 nlohmann_json::nlohmann_json Threads::Threads)
target_compile_definitions(nomo-kick-search PRIVATE NOMO_DEFAULT_CONFIG_DIR="${NOMO_CONFIG_DIR}")
set_target_properties(nomo-kick-search PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
