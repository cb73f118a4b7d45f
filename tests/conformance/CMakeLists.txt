# The conformance kit, and ctest runs of it against both mocks over TCP and Unix sockets. The runs against
# dem_server and fdm_server are added where those servers are built.
add_executable(protocol_conformance protocol_conformance.cpp peer_process.cpp)
target_link_libraries(protocol_conformance PRIVATE demfdm_protocol_session demfdm_common demfdm_core)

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
endforeach()

# Over MPI: the kit and the side under test as the two ranks of one MPMD job (one session per job, so only the
# checks that end in order: both ranks must exit 0 for mpiexec to succeed).
function(demfdm_add_mpi_conformance_test name role check)
  set(demfdm_conformance_mpi_environment
    OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
    OMPI_MCA_btl=self,vader OMPI_MCA_btl_vader_single_copy_mechanism=none OMPI_MCA_plm=isolated)
  add_test(NAME ${name}
    COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} 1 $<TARGET_FILE:protocol_conformance> --role ${role}
            --connect mpi:// --check ${check} : ${MPIEXEC_NUMPROC_FLAG} 1 ${ARGN} --listen mpi://)
  set_tests_properties(${name} PROPERTIES TIMEOUT 120 ENVIRONMENT "${demfdm_conformance_mpi_environment}")
endfunction()
foreach(check handshake orderly_shutdown physics_exchange)
  demfdm_add_mpi_conformance_test(conformance.mock_dem.mpi.${check} dem ${check} $<TARGET_FILE:mock_dem>)
  if(TARGET dem_server)
    demfdm_add_mpi_conformance_test(conformance.dem_server.mpi.${check} dem ${check} $<TARGET_FILE:dem_server>
                                    --out ${CMAKE_CURRENT_BINARY_DIR}/dem_server_mpi_${check})
  endif()
endforeach()
demfdm_add_mpi_conformance_test(conformance.mock_fdm.mpi.orderly_shutdown fdm orderly_shutdown $<TARGET_FILE:mock_fdm>)
if(TARGET fdm_server)
  demfdm_add_mpi_conformance_test(conformance.fdm_server.mpi.orderly_shutdown fdm orderly_shutdown
                                  $<TARGET_FILE:fdm_server> --out ${CMAKE_CURRENT_BINARY_DIR}/fdm_server_mpi)
endif()
