# nomo::bus, layer 1: the ROS-free message bus. Typed Protobuf messages (proto/nomo/bus/*.proto,
# generated here by Debian's protoc) over ZeroMQ publish/subscribe, sim-time stamped; MCAP recordings
# with the schemas embedded (mcap.h: a writer and reader of the public format, no third-party code).
find_package(Protobuf REQUIRED)
find_package(cppzmq REQUIRED)

add_subdirectory(proto)  # nomo_bus_proto: the generated code

nomo_add_library(bus
  SOURCES
    src/bus.cc
    src/convert.cc
    src/mcap.cc
    src/recording.cc
  PUBLIC_DEPS nomo::core nomo_bus_proto cppzmq)
add_dependencies(nomo_bus nomo_bus_proto)  # the generated headers before any file that includes them
