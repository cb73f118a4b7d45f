// What the protocol costs per coupling cycle. One cycle is an FDM->DEM CYCLE_VELOCITIES frame (vx, vy per
// interface node) and a DEM->FDM CYCLE_FORCES reply (fx, fy, moment per segment, segments = nodes - 1, plus
// the DEM summary), the peer in a second thread. "protocol" encodes, sends through the Transport, receives,
// verifies (header, length, CRC-32C) and decodes on both sides; "raw" moves exactly the same byte counts
// with blocking Asio reads and writes and nothing else. Their ratio is the price of framing, checksum and
// the deadline machinery; "transport" sends the same frames, encoded once, through the Transport without
// verifying or decoding them, which separates the transport's share from the codec's. A table of ratios
// is printed after the usual benchmark output.
#include <benchmark/benchmark.h>
#include <fmt/format.h>
#include <unistd.h>

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/local/stream_protocol.hpp>
#include <boost/asio/read.hpp>
#include <boost/asio/write.hpp>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <map>
#include <thread>

#include "demfdm/protocol/codec.hpp"
#include "demfdm/protocol/crc32c.hpp"
#include "demfdm/protocol/transport_factory.hpp"

namespace demfdm::protocol {
namespace {

namespace asio = boost::asio;
using namespace std::chrono_literals;

enum class Kind { kTcp, kUnix };

const char* kind_name(Kind kind) { return kind == Kind::kTcp ? "tcp" : "unix"; }

std::string unix_socket_path() {
  static int counter = 0;
  return (std::filesystem::temp_directory_path() / fmt::format("demfdm-bench-{}-{}.sock", ::getpid(), counter++))
      .string();
}

Address listen_address(Kind kind) {
  return kind == Kind::kTcp ? Address::parse("tcp://127.0.0.1:0") : Address::unix_socket(unix_socket_path());
}

CycleVelocities make_velocities(std::size_t nodes) {
  CycleVelocities v;
  v.time_step = 1e-3;
  v.vx.resize(nodes);
  v.vy.resize(nodes);
  for (std::size_t i = 0; i < nodes; ++i) {
    v.vx[i] = 1e-4 * std::sin(0.01 * static_cast<double>(i));
    v.vy[i] = -2e-5 * std::cos(0.02 * static_cast<double>(i));
  }
  return v;
}

CycleForces make_forces(std::size_t segments) {
  CycleForces f;
  f.fx.resize(segments);
  f.fy.resize(segments);
  f.moment.resize(segments);
  for (std::size_t i = 0; i < segments; ++i) {
    f.fx[i] = 1e3 + static_cast<double>(i);
    f.fy[i] = -5e2 + 0.5 * static_cast<double>(i);
    f.moment[i] = 1e-2 * static_cast<double>(i);
  }
  f.summary.particle_count = 5000;
  f.summary.contact_count = 12000;
  return f;
}

// Encoded sizes of one cycle's frames, which the raw ping-pong copies.
std::pair<std::size_t, std::size_t> cycle_frame_bytes(std::size_t nodes) {
  std::vector<std::byte> out;
  encode_frame(make_velocities(nodes), FrameMeta{}, out);
  const std::size_t request = out.size();
  encode_frame(make_forces(nodes - 1), FrameMeta{}, out);
  return {request, out.size()};
}

template <typename Body>
std::thread peer_thread(Body body) {
  return std::thread([body = std::move(body)]() mutable {
    try {
      body();
    } catch (const std::exception& e) {
      std::fprintf(stderr, "bench peer failed: %s\n", e.what());
      std::abort();
    }
  });
}

void protocol_round_trip(benchmark::State& state, Kind kind) {
  const auto nodes = static_cast<std::size_t>(state.range(0));
  auto listener = listen_on(listen_address(kind));
  auto fdm = connect_to(listener->bound_address(), 5s);
  auto dem = listener->accept(5s);

  auto peer = peer_thread([&dem, nodes] {
    std::vector<std::byte> in;
    std::vector<std::byte> out;
    CycleVelocities velocities;
    CycleForces forces = make_forces(nodes - 1);
    std::uint32_t sequence = 0;
    while (true) {
      dem->receive_frame(in, 10s);
      const FrameView view = open_frame(in);
      if (view.header.message_type == static_cast<std::uint16_t>(MessageType::kShutdown)) return;
      decode_payload(view, velocities);
      forces.cycle = velocities.cycle;
      encode_frame(forces, FrameMeta{kProtocolVersion, sequence++, 0}, out);
      dem->send_frame(out);
    }
  });

  CycleVelocities velocities = make_velocities(nodes);
  CycleForces forces;
  std::vector<std::byte> out;
  std::vector<std::byte> in;
  std::uint32_t sequence = 0;
  for (auto _ : state) {
    ++velocities.cycle;
    encode_frame(velocities, FrameMeta{kProtocolVersion, sequence++, 0}, out);
    fdm->send_frame(out);
    fdm->receive_frame(in, 10s);
    decode_payload(open_frame(in), forces);
    benchmark::DoNotOptimize(forces.fx.data());
  }
  encode_frame(Shutdown{}, FrameMeta{kProtocolVersion, sequence, 0}, out);
  fdm->send_frame(out);
  peer.join();
  const auto [request, reply] = cycle_frame_bytes(nodes);
  state.counters["bytes_out"] = static_cast<double>(request);
  state.counters["bytes_back"] = static_cast<double>(reply);
}

// The transport alone: the same frames, encoded once before the loop, sent and received through the
// Transport (header read and validated, payload read) but neither verified nor decoded.
void transport_round_trip(benchmark::State& state, Kind kind) {
  const auto nodes = static_cast<std::size_t>(state.range(0));
  auto listener = listen_on(listen_address(kind));
  auto fdm = connect_to(listener->bound_address(), 5s);
  auto dem = listener->accept(5s);
  std::vector<std::byte> request;
  std::vector<std::byte> reply;
  std::vector<std::byte> stop;
  encode_frame(make_velocities(nodes), FrameMeta{}, request);
  encode_frame(make_forces(nodes - 1), FrameMeta{}, reply);
  encode_frame(Shutdown{}, FrameMeta{}, stop);

  auto peer = peer_thread([&dem, &reply, &stop] {
    std::vector<std::byte> in;
    while (true) {
      dem->receive_frame(in, 10s);
      if (in.size() == stop.size()) return;
      dem->send_frame(reply);
    }
  });
  std::vector<std::byte> in;
  for (auto _ : state) {
    fdm->send_frame(request);
    fdm->receive_frame(in, 10s);
    benchmark::DoNotOptimize(in.data());
  }
  fdm->send_frame(stop);
  peer.join();
  state.counters["bytes_out"] = static_cast<double>(request.size());
  state.counters["bytes_back"] = static_cast<double>(reply.size());
}

// A connected pair of plain blocking sockets of the given protocol, TCP_NODELAY as in the transport.
template <typename Protocol>
struct RawPair {
  asio::io_context io;
  typename Protocol::socket a{io};
  typename Protocol::socket b{io};
};

void connect_raw(RawPair<asio::ip::tcp>& pair) {
  asio::ip::tcp::acceptor acceptor(pair.io, asio::ip::tcp::endpoint(asio::ip::address_v4::loopback(), 0));
  pair.a.connect(acceptor.local_endpoint());
  acceptor.accept(pair.b);
  pair.a.set_option(asio::ip::tcp::no_delay(true));
  pair.b.set_option(asio::ip::tcp::no_delay(true));
}

void connect_raw(RawPair<asio::local::stream_protocol>& pair) {
  const auto path = unix_socket_path();
  std::filesystem::remove(path);
  asio::local::stream_protocol::acceptor acceptor(pair.io, asio::local::stream_protocol::endpoint(path));
  pair.a.connect(acceptor.local_endpoint());
  acceptor.accept(pair.b);
  std::filesystem::remove(path);
}

template <typename Protocol>
void raw_round_trip_of(benchmark::State& state) {
  const auto nodes = static_cast<std::size_t>(state.range(0));
  const auto [request_bytes, reply_bytes] = cycle_frame_bytes(nodes);
  RawPair<Protocol> pair;
  connect_raw(pair);
  auto peer = peer_thread([&pair, request_bytes = request_bytes, reply_bytes = reply_bytes] {
    std::vector<std::byte> in(request_bytes);
    std::vector<std::byte> out(reply_bytes, std::byte{1});
    while (true) {
      asio::read(pair.b, asio::buffer(in));
      if (in[0] == std::byte{0}) return;  // stop
      asio::write(pair.b, asio::buffer(out));
    }
  });
  std::vector<std::byte> request(request_bytes, std::byte{1});
  std::vector<std::byte> reply(reply_bytes);
  for (auto _ : state) {
    asio::write(pair.a, asio::buffer(request));
    asio::read(pair.a, asio::buffer(reply));
    benchmark::DoNotOptimize(reply.data());
  }
  request[0] = std::byte{0};
  asio::write(pair.a, asio::buffer(request));
  peer.join();
  state.counters["bytes_out"] = static_cast<double>(request_bytes);
  state.counters["bytes_back"] = static_cast<double>(reply_bytes);
}

void raw_round_trip(benchmark::State& state, Kind kind) {
  if (kind == Kind::kTcp) {
    raw_round_trip_of<asio::ip::tcp>(state);
  } else {
    raw_round_trip_of<asio::local::stream_protocol>(state);
  }
}

// Encode + verify + decode of one cycle's frame, as both sides do it, in bytes of frame per second.
void codec_velocities(benchmark::State& state) {
  const auto nodes = static_cast<std::size_t>(state.range(0));
  const CycleVelocities velocities = make_velocities(nodes);
  CycleVelocities decoded;
  std::vector<std::byte> frame;
  for (auto _ : state) {
    encode_frame(velocities, FrameMeta{}, frame);
    decode_payload(open_frame(frame), decoded);
    benchmark::DoNotOptimize(decoded.vx.data());
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * frame.size()));
}

void codec_forces(benchmark::State& state) {
  const auto nodes = static_cast<std::size_t>(state.range(0));
  const CycleForces forces = make_forces(nodes - 1);
  CycleForces decoded;
  std::vector<std::byte> frame;
  for (auto _ : state) {
    encode_frame(forces, FrameMeta{}, frame);
    decode_payload(open_frame(frame), decoded);
    benchmark::DoNotOptimize(decoded.fx.data());
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * frame.size()));
}

// The checksum alone over a CYCLE_FORCES frame's bytes: each frame is summed twice (sender, receiver).
void checksum_forces(benchmark::State& state) {
  const auto nodes = static_cast<std::size_t>(state.range(0));
  std::vector<std::byte> frame;
  encode_frame(make_forces(nodes - 1), FrameMeta{}, frame);
  for (auto _ : state) {
    benchmark::DoNotOptimize(crc32c(frame));
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * frame.size()));
}

constexpr int kNodeCounts[] = {100, 400, 1600};

std::string round_trip_name(const char* variant, Kind kind, int nodes) {
  return fmt::format("roundtrip/{}/{}/{}", variant, kind_name(kind), nodes);
}

// Keeps every round-trip time and prints protocol / raw per transport and size after the run.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const auto& run : runs) {
      const bool aggregate = run.run_type == Run::RT_Aggregate;
      if (aggregate && run.aggregate_name != "median") continue;
      const auto name = run.run_name.function_name + "/" + run.run_name.args;
      if (aggregate || !saw_aggregate_) {
        microseconds_[name] = run.GetAdjustedRealTime();
        cpu_microseconds_[name] = run.GetAdjustedCPUTime();
      }
      if (aggregate) saw_aggregate_ = true;
    }
    ConsoleReporter::ReportRuns(runs);
  }

  // Real time is what a coupled run waits; the calling thread's CPU time is steadier on a shared machine.
  void print_ratios() const {
    for (const bool cpu : {false, true}) {
      std::printf("\nround trip per coupling cycle, %s [us]; ratios against raw\n",
                  cpu ? "CPU time of the calling (FDM) thread" : "real time");
      std::printf("%-6s %6s %10s %10s %10s %10s %10s\n", "kind", "nodes", "protocol", "transport", "raw",
                  "prot/raw", "trans/raw");
      const auto& table = cpu ? cpu_microseconds_ : microseconds_;
      for (const Kind kind : {Kind::kTcp, Kind::kUnix}) {
        for (const int nodes : kNodeCounts) {
          const double p = lookup(table, round_trip_name("protocol", kind, nodes));
          const double t = lookup(table, round_trip_name("transport", kind, nodes));
          const double r = lookup(table, round_trip_name("raw", kind, nodes));
          if (!(r > 0.0)) continue;
          std::printf("%-6s %6d %10.2f %10.2f %10.2f %10.3f %10.3f\n", kind_name(kind), nodes, p, t, r, p / r,
                      t / r);
        }
      }
    }
  }

 private:
  static double lookup(const std::map<std::string, double>& table, const std::string& name) {
    const auto it = table.find(name);
    return it == table.end() ? std::nan("") : it->second;
  }

 private:
  std::map<std::string, double> microseconds_;
  std::map<std::string, double> cpu_microseconds_;
  bool saw_aggregate_ = false;
};

void register_benchmarks() {
  // Protocol and raw of one size run back to back, so slow drifts of a shared machine hit both alike.
  for (const int nodes : kNodeCounts) {
    for (const Kind kind : {Kind::kTcp, Kind::kUnix}) {
      benchmark::RegisterBenchmark(fmt::format("roundtrip/protocol/{}", kind_name(kind)).c_str(),
                                   [kind](benchmark::State& s) { protocol_round_trip(s, kind); })
          ->Arg(nodes)
          ->UseRealTime()
          ->Unit(benchmark::kMicrosecond);
      benchmark::RegisterBenchmark(fmt::format("roundtrip/transport/{}", kind_name(kind)).c_str(),
                                   [kind](benchmark::State& s) { transport_round_trip(s, kind); })
          ->Arg(nodes)
          ->UseRealTime()
          ->Unit(benchmark::kMicrosecond);
      benchmark::RegisterBenchmark(fmt::format("roundtrip/raw/{}", kind_name(kind)).c_str(),
                                   [kind](benchmark::State& s) { raw_round_trip(s, kind); })
          ->Arg(nodes)
          ->UseRealTime()
          ->Unit(benchmark::kMicrosecond);
    }
  }
  for (const int nodes : kNodeCounts) {
    benchmark::RegisterBenchmark("codec/velocities", codec_velocities)->Arg(nodes)->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark("codec/forces", codec_forces)->Arg(nodes)->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark("codec/crc32c_forces", checksum_forces)->Arg(nodes)->Unit(benchmark::kMicrosecond);
  }
}

}  // namespace
}  // namespace demfdm::protocol

int main(int argc, char** argv) {
  demfdm::protocol::register_benchmarks();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  demfdm::protocol::RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  reporter.print_ratios();
  benchmark::Shutdown();
  return 0;
}
