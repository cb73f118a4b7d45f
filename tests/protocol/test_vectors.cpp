// Golden frames: every committed vector decodes to its canonical value, re-encodes byte for byte, and its
// readable twin matches; every invalid vector is rejected with the error its twin names.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include "canonical_messages.hpp"
#include "demfdm/protocol/protocol_error.hpp"

namespace fs = std::filesystem;
using namespace demfdm::protocol;

namespace {

std::vector<std::byte> read_bytes(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::vector<char> raw((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  std::vector<std::byte> out(raw.size());
  std::memcpy(out.data(), raw.data(), raw.size());
  return out;
}

std::string read_text(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

const fs::path kVectors = DEMFDM_VECTORS_DIR;

}  // namespace

TEST(ProtocolVectors, EveryCanonicalFrameHasAVector) {
  for (const auto& c : vectors::canonical_frames()) {
    EXPECT_TRUE(fs::exists(kVectors / "valid" / (c.name + ".bin"))) << c.name;
    EXPECT_TRUE(fs::exists(kVectors / "valid" / (c.name + ".txt"))) << c.name;
  }
  for (const auto& c : vectors::invalid_frames()) {
    EXPECT_TRUE(fs::exists(kVectors / "invalid" / (c.name + ".bin"))) << c.name;
  }
}

TEST(ProtocolVectors, ValidVectorsDecodeToCanonicalValuesAndReencodeExactly) {
  const auto canon = vectors::canonical_frames();
  int checked = 0;
  for (const auto& entry : fs::directory_iterator(kVectors / "valid")) {
    if (entry.path().extension() != ".bin") continue;
    const auto bytes = read_bytes(entry.path());
    const FrameView view = open_frame(bytes);
    const AnyMessage decoded = decode_any(view);
    // Re-encode with the header's own meta: must be identical byte for byte.
    FrameMeta meta{{view.header.version_major, view.header.version_minor}, view.header.sequence,
                   static_cast<std::uint16_t>(view.header.flags & ~kFlagOptional)};
    std::vector<std::byte> again;
    encode_any(decoded, meta, again);
    EXPECT_EQ(again, bytes) << entry.path().filename();
    // And equal to the canonical value of the same name.
    const auto stem = entry.path().stem().string();
    auto it = std::find_if(canon.begin(), canon.end(), [&](const auto& c) { return c.name == stem; });
    ASSERT_NE(it, canon.end()) << "vector without canonical value: " << stem;
    EXPECT_TRUE(decoded == it->message) << stem;
    // The readable twin describes exactly these bytes.
    EXPECT_EQ(describe_frame(bytes), read_text(fs::path(entry.path()).replace_extension(".txt"))) << stem;
    ++checked;
  }
  EXPECT_EQ(checked, static_cast<int>(canon.size()));
}

TEST(ProtocolVectors, InvalidVectorsAreRejectedWithTheNamedError) {
  int checked = 0;
  for (const auto& entry : fs::directory_iterator(kVectors / "invalid")) {
    if (entry.path().extension() != ".bin") continue;
    const auto bytes = read_bytes(entry.path());
    const std::string twin = read_text(fs::path(entry.path()).replace_extension(".txt"));
    const std::string expected = twin.substr(8, twin.find('\n') - 8);  // "expect: NAME"
    try {
      const FrameView view = open_frame(bytes);
      (void)decode_any(view);
      ADD_FAILURE() << entry.path().filename() << " was accepted";
    } catch (const ProtocolError& e) {
      EXPECT_EQ(error_code_name(e.code()), expected) << entry.path().filename() << ": " << e.what();
    }
    ++checked;
  }
  EXPECT_EQ(checked, static_cast<int>(vectors::invalid_frames().size()));
}
