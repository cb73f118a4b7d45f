#pragma once
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "demfdm/protocol/frame_header.hpp"

namespace demfdm::protocol {

// Settings shared by every transport.
struct TransportOptions {
  // A send that cannot hand its frame to the OS (or to MPI) within this time throws kTimeout: a peer that
  // stops reading must not block the sender for ever.
  std::chrono::milliseconds send_timeout{30000};
  // Largest payload receive_frame accepts; a header declaring more is rejected before anything is allocated.
  std::uint32_t max_payload = kMaxPayloadBytes;
};

// A connection to the one peer, moving whole frames (header + payload, see frame_header.hpp). One virtual
// call per frame; no knowledge of message types, checksums or sessions (that is the codec's job).
// Not thread-safe: one thread sends and receives.
class Transport {
 public:
  virtual ~Transport() = default;
  Transport() = default;
  Transport(const Transport&) = delete;
  Transport& operator=(const Transport&) = delete;

  // Sends one complete encoded frame. The bytes go out as given, unchecked, so the conformance kit can
  // send deliberately broken frames. Throws ProtocolError kPeerClosed when the peer has gone, kTimeout
  // when the frame could not be handed over within TransportOptions::send_timeout.
  virtual void send_frame(std::span<const std::byte> frame) = 0;

  // Receives one frame into `frame` (resized to header + payload; its capacity is reused, so a steady
  // stream of frames of bounded size does not allocate). The header is validated with
  // decode_frame_header() before the payload is read. Throws ProtocolError:
  //   kTimeout      the frame was not complete within `timeout` (if no byte of it had arrived, the
  //                 transport stays usable; otherwise receiving is over, as the stream lost its framing)
  //   kPeerClosed   the peer closed (or reset) the connection at a frame boundary
  //   kTruncated    the peer closed in the middle of a frame
  //   kBadMagic, kMalformed, kFrameTooLarge  from decode_frame_header(), before the buffer grows for the
  //                 payload and before the payload is waited for (a stream transport may already hold bytes up
  //                 to the size of the previous frame: it asks for that many in its first read)
  // After any error but a clean timeout, further receive_frame calls throw again; send_frame still works
  // (so an ERROR frame can be sent).
  virtual void receive_frame(std::vector<std::byte>& frame, std::chrono::milliseconds timeout) = 0;

  // The largest payload receive_frame accepts from now on (a header declaring more is kFrameTooLarge before
  // anything is allocated); starts at TransportOptions::max_payload. The channel lowers it until the
  // handshake is done (SPEC.md section 2.1), so an unauthenticated peer cannot make the receiver allocate.
  virtual void set_max_payload(std::uint32_t bytes) = 0;
  virtual std::uint32_t max_payload() const = 0;

  // Closes the connection; the peer's next receive_frame sees kPeerClosed. Idempotent; the destructor closes.
  virtual void close() = 0;

  // The rendezvous address, e.g. "tcp://127.0.0.1:40123", for messages and logs.
  virtual std::string describe() const = 0;
};

}  // namespace demfdm::protocol
