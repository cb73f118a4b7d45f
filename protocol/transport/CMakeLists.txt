# demfdm_protocol_transport: whole frames over a connection to the one peer: the Transport interface, TCP and
# Unix domain sockets (Boost.Asio), MPI, rendezvous address parsing and the factory that picks a transport
# from an address. Knows frame headers (from the codec), not message types or sessions.
file(GLOB demfdm_protocol_transport_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(demfdm_protocol_transport ${demfdm_protocol_transport_sources})
target_include_directories(demfdm_protocol_transport PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# C API of MPI only: the deprecated C++ bindings would need libmpi_cxx.
target_compile_definitions(demfdm_protocol_transport PUBLIC OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
# mpi_transport.hpp includes <mpi.h>, so MPI is part of the interface; Boost.Asio stays in the sources.
target_link_libraries(demfdm_protocol_transport PUBLIC demfdm_protocol_codec MPI::MPI_C
                      PRIVATE fmt::fmt Boost::system Threads::Threads)
