#include "demfdm/protocol/transport_factory.hpp"

#include "demfdm/protocol/mpi_transport.hpp"
#include "demfdm/protocol/stream_transport.hpp"

namespace demfdm::protocol {
namespace {

// MPI needs no rendezvous: the launcher already paired the ranks, so "accepting" hands out the transport.
class MpiListener final : public Listener {
 public:
  MpiListener(const Address& address, const TransportOptions& options) : address_(address), options_(options) {}

  Address bound_address() const override { return address_; }

  std::unique_ptr<Transport> accept_connection(std::chrono::milliseconds) override {
    if (accepted_) {
      throw ProtocolError(ErrorCode::kInternal,
                          address_.to_string() + ": accept on a listener that already has its peer");
    }
    accepted_ = true;
    return open_mpi_transport(address_, options_);
  }

  void close() override { accepted_ = true; }

 private:
  Address address_;
  TransportOptions options_;
  bool accepted_ = false;
};

}  // namespace

std::unique_ptr<Listener> listen_on(const Address& address, const TransportOptions& options) {
  if (address.kind() == TransportKind::kMpi) return std::make_unique<MpiListener>(address, options);
  return listen_stream(address, options);
}

std::unique_ptr<Transport> connect_to(const Address& address, std::chrono::milliseconds timeout,
                                      const TransportOptions& options) {
  if (address.kind() == TransportKind::kMpi) return open_mpi_transport(address, options);
  return connect_stream(address, timeout, options);
}

std::unique_ptr<Transport> accept_one(const Address& address, std::chrono::milliseconds timeout,
                                      const TransportOptions& options) {
  return listen_on(address, options)->accept(timeout);
}

}  // namespace demfdm::protocol
