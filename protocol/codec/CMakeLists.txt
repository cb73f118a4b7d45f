# demfdm_protocol_codec: bytes <-> messages (SPEC.md sections 2-7): message structs (the handshake's HELLO and
# WELCOME included), frame header, payload encoding, CRC-32C, byte order, error codes. No sockets, no MPI, no
# HDF5, no toml++, no physics: fmt is its only dependency, so an implementer of the protocol in another code can
# take this folder alone (tests/fuzz builds it that way, with clang).
file(GLOB demfdm_protocol_codec_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(demfdm_protocol_codec ${demfdm_protocol_codec_sources})
target_include_directories(demfdm_protocol_codec PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(demfdm_protocol_codec PRIVATE fmt::fmt)
