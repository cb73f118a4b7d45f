# The conformance kit, and ctest runs of it against both mocks over TCP and Unix sockets. The runs against
# dem_server and fdm_server are added where those servers are built.
add_executable(protocol_conformance protocol_conformance.cpp peer_process.cpp)
target_link_libraries(protocol_conformance PRIVATE demfdm_protocol)

function(demfdm_add_conformance_test name role transport command)
  add_test(NAME ${name}
    COMMAND protocol_conformance --role ${role} --transport ${transport} --spawn "${command}")
  set_tests_properties(${name} PROPERTIES TIMEOUT 300)
endfunction()

foreach(transport tcp unix)
  demfdm_add_conformance_test(conformance.mock_dem.${transport} dem ${transport} $<TARGET_FILE:mock_dem>)
  demfdm_add_conformance_test(conformance.mock_fdm.${transport} fdm ${transport} $<TARGET_FILE:mock_fdm>)
endforeach()

# The kit must be able to fail: a DEM side whose loads have the wrong sign fails physics_exchange, and a
# peer of the wrong role fails the handshake.
add_test(NAME conformance.kit_catches_reversed_forces
  COMMAND protocol_conformance --role dem --check physics_exchange --spawn "$<TARGET_FILE:mock_dem> --fault reverse-forces")
add_test(NAME conformance.kit_catches_wrong_role
  COMMAND protocol_conformance --role dem --check handshake --kit-io-timeout 5 --spawn "$<TARGET_FILE:mock_fdm>")
set_tests_properties(conformance.kit_catches_reversed_forces conformance.kit_catches_wrong_role PROPERTIES WILL_FAIL TRUE TIMEOUT 60)

# The real servers and the continuum stand-in, over both stream transports (each test its own output folder,
# so parallel ctest runs do not share HDF5 files).
foreach(transport tcp unix)
  if(TARGET fdm_server)
    set(out ${CMAKE_CURRENT_BINARY_DIR}/fdm_server_${transport})
    demfdm_add_conformance_test(conformance.fdm_server.${transport} fdm ${transport} "$<TARGET_FILE:fdm_server> --out ${out}")
  endif()
  if(TARGET dem_server)
    set(out ${CMAKE_CURRENT_BINARY_DIR}/dem_server_${transport})
    demfdm_add_conformance_test(conformance.dem_server.${transport} dem ${transport} "$<TARGET_FILE:dem_server> --out ${out}")
  endif()
  if(TARGET continuum_column)
    demfdm_add_conformance_test(conformance.continuum_column.${transport} dem ${transport} $<TARGET_FILE:continuum_column>)
  endif()
endforeach()
