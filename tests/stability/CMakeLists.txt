# The stability map (scripts/stability_map --quick) on the small coupled cell, its run classifier, and its
# runner against stand-in servers that hang, crash or print NaN.
set(stability_env
  DEMFDM_SOURCE_DIR=${CMAKE_SOURCE_DIR}
  DEMFDM_BIN_DIR=${CMAKE_RUNTIME_OUTPUT_DIRECTORY}
  DEMFDM_WORK_DIR=${CMAKE_CURRENT_BINARY_DIR})
foreach(suite QuickMap Classifier Runner)
  add_test(NAME stability.${suite}
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/stability_map_test.py -v ${suite}
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(stability.${suite} PROPERTIES ENVIRONMENT "${stability_env}" LABELS system TIMEOUT 60)
endforeach()
# The run classifier on made-up run folders, in process: nothing started.
set_tests_properties(stability.Classifier PROPERTIES LABELS unit)
# 16 short coupled runs: about 90 s under load.
set_tests_properties(stability.QuickMap PROPERTIES TIMEOUT 300)
