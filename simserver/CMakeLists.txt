# nomo::simserver, layer 1: the embedded rcssserver3d-compatible simulator. Third-party: ODE, Boost.Asio.
find_package(PkgConfig REQUIRED)
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)
find_package(Boost 1.74 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)

nomo_add_library(simserver
  SOURCES
    src/agent_server.cc
    src/charging_rule.cc
    src/experiment.cc
    src/hearing.cc
    src/lockstep_world.cc
    src/monitor_stream.cc
    src/physics_world.cc
    src/referee.cc
    src/sim_ball.cc
    src/self_collision_rule.cc
    src/sim_robot.cc
    src/simulation.cc
    src/vision.cc
  PUBLIC_DEPS nomo::core nomo::simserver_client PkgConfig::ODE
  PRIVATE_DEPS Boost::headers nlohmann_json::nlohmann_json Threads::Threads)
# ODE's headers must see the same precision as the Debian library (double).
target_compile_definitions(nomo_simserver PUBLIC dDOUBLE)
