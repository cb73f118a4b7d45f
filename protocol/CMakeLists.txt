# The coupling protocol in three layers, each a library of its own (no physics, no HDF5, no toml++ anywhere):
#   codec/      demfdm_protocol_codec      bytes <-> messages; depends on fmt only
#   transport/  demfdm_protocol_transport  frames over TCP, Unix sockets, MPI; on the codec
#   session/    demfdm_protocol_session    channel, handshake, DEM/FDM sessions, server command line; on both
add_subdirectory(codec)
add_subdirectory(transport)
add_subdirectory(session)

# Benchmark of the whole stack (codec throughput, a cycle's round trip against a raw socket ping-pong).
add_subdirectory(bench)
