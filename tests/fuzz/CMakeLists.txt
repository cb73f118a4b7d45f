# libFuzzer target for the frame decoder, built with clang 14 (libFuzzer + AddressSanitizer + UBSan +
# LeakSanitizer) beside the main g++ build. ctest runs it for a bounded time; any crash, leak or sanitizer
# report makes libFuzzer exit non-zero and the test fail.
find_program(DEMFDM_CLANGXX NAMES clang++-14 clang++)
if(NOT DEMFDM_CLANGXX)
  message(WARNING "clang++ not found: the protocol fuzz test is not built")
  return()
endif()

set(fuzz_sources
  ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_frame_decoder.cpp
  ${CMAKE_SOURCE_DIR}/protocol/src/codec.cpp
  ${CMAKE_SOURCE_DIR}/protocol/src/any_message.cpp
  ${CMAKE_SOURCE_DIR}/protocol/src/messages.cpp
  ${CMAKE_SOURCE_DIR}/protocol/src/frame_header.cpp
  ${CMAKE_SOURCE_DIR}/protocol/src/crc32c.cpp
  ${CMAKE_SOURCE_DIR}/protocol/src/error_code.cpp)
file(GLOB fuzz_headers ${CMAKE_SOURCE_DIR}/protocol/include/demfdm/protocol/*.hpp ${CMAKE_SOURCE_DIR}/protocol/src/*.hpp)
set(fuzz_binary ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/protocol_fuzz)
add_custom_command(
  OUTPUT ${fuzz_binary}
  COMMAND ${DEMFDM_CLANGXX} -std=c++20 -O1 -g -march=native -fno-omit-frame-pointer
          -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
          -I${CMAKE_SOURCE_DIR}/protocol/include -I${CMAKE_SOURCE_DIR}/common/include
          ${fuzz_sources} -lfmt -o ${fuzz_binary}
  DEPENDS ${fuzz_sources} ${fuzz_headers}
  COMMENT "Building libFuzzer target protocol_fuzz with clang"
  VERBATIM)
add_custom_target(protocol_fuzz ALL DEPENDS ${fuzz_binary})

# Seed corpus: the golden vectors (valid and invalid). Copied, because libFuzzer writes new inputs into it.
add_test(NAME protocol.fuzz_frame_decoder
  COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1
          sh -c "rm -rf corpus && mkdir -p corpus && cp ${CMAKE_SOURCE_DIR}/protocol/vectors/valid/*.bin ${CMAKE_SOURCE_DIR}/protocol/vectors/invalid/*.bin corpus/ && ${fuzz_binary} -max_total_time=60 -rss_limit_mb=2048 -max_len=65536 -seed=1 -print_final_stats=1 corpus"
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(protocol.fuzz_frame_decoder PROPERTIES LABELS fuzz TIMEOUT 180)
