# bench_protocol: per-cycle round trip of the coupling protocol next to a raw socket ping-pong of the same
# byte counts, and codec throughput. Run: build/bin/bench_protocol (prints a ratio table at the end).
add_executable(bench_protocol bench_protocol.cpp)
target_link_libraries(bench_protocol PRIVATE demfdm_protocol_transport benchmark::benchmark)
