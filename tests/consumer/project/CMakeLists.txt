cmake_minimum_required(VERSION 3.20)
project(vdem_consumer LANGUAGES CXX)
find_package(vdem CONFIG REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE vdem::vdem)
# A consumer's own strict flags, no -march: the headers must compile cleanly as they are.
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(consumer PRIVATE -Wall -Wextra -Wpedantic -Werror)
endif()
