#pragma once
// rcssserver3d framing: every message is a 4-byte big-endian payload length, then the payload, with no
// terminator, in both directions and on both ports (reference section 4a).

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace nomo::wire {

inline constexpr std::size_t kFrameHeaderBytes = 4;
inline constexpr std::size_t kDefaultMaxFrameBytes = 1u << 20;  // 1 MiB

void AppendFrame(std::string_view payload, std::string& out);

// Reassembles frames from a byte stream that arrives in arbitrary pieces.
class FrameReader {
 public:
  explicit FrameReader(std::size_t max_payload_bytes = kDefaultMaxFrameBytes) : max_payload_(max_payload_bytes) {}

  void Append(const char* data, std::size_t size);
  // The next complete payload, valid until the next call to Append or Next; nullopt if more bytes are
  // needed or after an error.
  std::optional<std::string_view> Next();
  // Set once a header announces more than the limit (a bogus or missing prefix: "(sce" reads as
  // 678,650,725 bytes). The stream cannot be resynchronised after that; the caller closes it.
  const std::optional<std::string>& error() const { return error_; }
  std::size_t buffered_bytes() const { return buffer_.size() - consumed_; }

 private:
  std::size_t max_payload_;
  std::string buffer_;
  std::size_t consumed_ = 0;
  std::optional<std::string> error_;
};

}  // namespace nomo::wire
