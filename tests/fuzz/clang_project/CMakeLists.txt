# The libFuzzer build of the frame decoder: a project of its own because it needs clang (libFuzzer +
# AddressSanitizer + UBSan + LeakSanitizer) while the main build uses g++. It takes the codec folder exactly as
# an outside implementer would (protocol/codec needs fmt and nothing else) and links its target.
# Configured by tests/fuzz/CMakeLists.txt, which passes DEMFDM_PROTOCOL_CODEC_DIR.
cmake_minimum_required(VERSION 3.25)
project(demfdm_protocol_fuzz LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
find_package(fmt REQUIRED)

# Every object gets coverage and sanitizer instrumentation; the fuzzer's main is linked into the executable only.
add_compile_options(-Wall -Wextra -O1 -g -march=native -fno-omit-frame-pointer
                    -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined)
add_link_options(-fsanitize=address,undefined)

add_subdirectory(${DEMFDM_PROTOCOL_CODEC_DIR} protocol_codec)

add_executable(protocol_fuzz fuzz_frame_decoder.cpp)
target_link_libraries(protocol_fuzz PRIVATE demfdm_protocol_codec)
target_link_options(protocol_fuzz PRIVATE -fsanitize=fuzzer)
