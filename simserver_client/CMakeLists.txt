# nomo::simserver_client, layer 1: the rcssserver3d wire protocol both ways. Third-party: Boost.Asio.
find_package(Boost 1.74 REQUIRED)
find_package(Threads REQUIRED)

nomo_add_library(simserver_client
  SOURCES
    src/action_codec.cc
    src/agent_link.cc
    src/foul_incidents.cc
    src/framing.cc
    src/monitor_client.cc
    src/monitor_scene.cc
    src/number_format.cc
    src/perception_decoder.cc
    src/perception_formatter.cc
    src/replay_channel.cc
    src/roboviz_draw.cc
    src/sexp.cc
    src/trainer_command.cc
    src/tcp_connection.cc
  PUBLIC_DEPS nomo::core
  PRIVATE_DEPS Boost::headers Threads::Threads)
