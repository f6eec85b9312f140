#include "nomo/simserver_client/monitor_client.h"

namespace nomo::wire {

Status MonitorClient::Poll(std::chrono::milliseconds timeout) {
  const Received r = channel_->Receive(timeout);
  if (r.status != ReceiveStatus::kMessage) return Error{r.error};
  const Status applied = scene_.Apply(r.payload);
  if (scene_.needs_full_state() && !requested_full_state_) {
    requested_full_state_ = true;
    if (auto s = channel_->Send(trainer::RequestFullState()); !s) return s;
  }
  if (!scene_.needs_full_state()) requested_full_state_ = false;
  return applied;
}

}  // namespace nomo::wire
