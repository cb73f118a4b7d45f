# The protocol library: codec (bytes <-> messages) and transports (TCP, Unix, MPI). No physics here.
file(GLOB demfdm_protocol_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(demfdm_protocol ${demfdm_protocol_sources})
target_include_directories(demfdm_protocol PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# C API of MPI only: the deprecated C++ bindings would need libmpi_cxx.
target_compile_definitions(demfdm_protocol PUBLIC OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
target_link_libraries(demfdm_protocol PUBLIC demfdm_common fmt::fmt CLI11::CLI11 Boost::system MPI::MPI_C Threads::Threads)

# Tools and benchmarks built on the library (each folder owns its CMakeLists.txt).
file(GLOB demfdm_protocol_parts RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*/CMakeLists.txt)
list(SORT demfdm_protocol_parts)
foreach(part_file IN LISTS demfdm_protocol_parts)
  get_filename_component(part ${part_file} DIRECTORY)
  add_subdirectory(${part})
endforeach()
