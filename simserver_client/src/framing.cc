#include "nomo/simserver_client/framing.h"

#include "nomo/core/check.h"

namespace nomo::wire {

void AppendFrame(std::string_view payload, std::string& out) {
  NOMO_CHECK(payload.size() <= 0xffffffffu);
  const auto n = static_cast<std::uint32_t>(payload.size());
  out.push_back(static_cast<char>((n >> 24) & 0xff));
  out.push_back(static_cast<char>((n >> 16) & 0xff));
  out.push_back(static_cast<char>((n >> 8) & 0xff));
  out.push_back(static_cast<char>(n & 0xff));
  out.append(payload);
}

void FrameReader::Append(const char* data, std::size_t size) {
  if (error_) return;
  if (consumed_ > 0 && consumed_ == buffer_.size()) {
    buffer_.clear();
    consumed_ = 0;
  } else if (consumed_ > (1u << 16) && consumed_ * 2 > buffer_.size()) {
    buffer_.erase(0, consumed_);  // compact rarely: amortised O(1) per byte
    consumed_ = 0;
  }
  buffer_.append(data, size);
}

std::optional<std::string_view> FrameReader::Next() {
  if (error_) return std::nullopt;
  const std::size_t available = buffer_.size() - consumed_;
  if (available < kFrameHeaderBytes) return std::nullopt;
  const auto* h = reinterpret_cast<const unsigned char*>(buffer_.data() + consumed_);
  const std::size_t length = (std::size_t{h[0]} << 24) | (std::size_t{h[1]} << 16) | (std::size_t{h[2]} << 8) | h[3];
  if (length > max_payload_) {
    error_ = "frame header announces " + std::to_string(length) + " bytes, more than the limit of " +
             std::to_string(max_payload_) + " (missing or bogus length prefix?)";
    return std::nullopt;
  }
  if (available < kFrameHeaderBytes + length) return std::nullopt;
  const std::string_view payload(buffer_.data() + consumed_ + kFrameHeaderBytes, length);
  consumed_ += kFrameHeaderBytes + length;
  return payload;
}

}  // namespace nomo::wire
