// libFuzzer target for every wire decoder: perception, agent actions, monitor stream and framing.
// Built with clang by the `fuzz` preset; tools/run-fuzz.sh runs it for a bounded time.

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "nomo/simserver_client/action_codec.h"
#include "nomo/simserver_client/framing.h"
#include "nomo/simserver_client/monitor_scene.h"
#include "nomo/simserver_client/perception_codec.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  static nomo::wire::PerceptionDecoder perception_decoder;
  static nomo::Perception perception;
  (void)perception_decoder.Decode(input, perception);

  static nomo::wire::ActionDecoder action_decoder;
  static nomo::wire::DecodedActions actions;
  action_decoder.Decode(input, actions);

  nomo::wire::MonitorScene scene;  // fresh: a full state, then the same bytes as a partial update
  (void)scene.Apply(input);
  (void)scene.Apply(input);
  (void)scene.Truth();

  nomo::wire::FrameReader reader(1u << 16);
  for (std::size_t i = 0; i < size; i += 7) {
    reader.Append(input.data() + i, std::min<std::size_t>(7, size - i));
    while (reader.Next()) {
    }
  }
  return 0;
}
