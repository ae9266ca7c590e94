# A program of one's own against the installed thicken package (scripts/package.sh builds and
# runs it in CI):
#   cmake -S examples/consumer -B build-consumer -DCMAKE_PREFIX_PATH=PREFIX && cmake --build build-consumer
cmake_minimum_required(VERSION 3.25)
project(thicken_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(thicken 0.1 REQUIRED)
add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE thicken::thicken)
