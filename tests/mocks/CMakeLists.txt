# Mock peers: small but honest implementations of each role over the same session code the servers use.
foreach(mock mock_dem mock_fdm)
  add_executable(${mock} ${mock}.cpp)
  target_link_libraries(${mock} PRIVATE demfdm_protocol_session demfdm_common)
endforeach()
