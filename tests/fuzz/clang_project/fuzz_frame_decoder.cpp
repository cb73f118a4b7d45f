// libFuzzer target for the frame decoder (open_frame + every payload decoder + the frame description).
// Property checked besides "no crash, no leak, no UB": whatever decodes re-encodes to a frame that decodes
// to the same message.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "demfdm/protocol/any_message.hpp"
#include "demfdm/protocol/protocol_error.hpp"

using namespace demfdm::protocol;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::byte> frame(reinterpret_cast<const std::byte*>(data), size);
  try {
    const FrameView view = open_frame(frame);
    const AnyMessage message = decode_any(view, Version{view.header.version_major, view.header.version_minor});
    std::vector<std::byte> again;
    encode_any(message, FrameMeta{{view.header.version_major, view.header.version_minor}, view.header.sequence, 0},
               again);
    const FrameView view2 = open_frame(again);
    const AnyMessage back = decode_any(view2, Version{view.header.version_major, view.header.version_minor});
    if (!(back == message)) __builtin_trap();
    (void)describe_frame(frame, Version{255, 255});
  } catch (const ProtocolError&) {
    // Rejection is the expected outcome for almost every input.
  }
  return 0;
}
