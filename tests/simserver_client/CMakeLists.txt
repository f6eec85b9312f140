if(NOMO_BUILD_TESTS)
nomo_add_test(nomo_simserver_client_test
  SOURCES
    action_codec_test.cc
    foul_incidents_test.cc
    framing_test.cc
    monitor_scene_test.cc
    perception_codec_test.cc
    replay_channel_test.cc
    roboviz_draw_test.cc
    sexp_test.cc
    tcp_connection_test.cc
    trainer_command_test.cc
  DEPS nomo::simserver_client)
endif()

if(NOMO_BUILD_BENCHMARKS)
  nomo_add_benchmark(nomo-bench-protocol SOURCES protocol_bench.cc DEPS nomo::simserver_client)
endif()
