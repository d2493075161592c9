# A project outside thinfsi that uses its installed libraries, as a user's project would.
#   cmake -S tests/package/consumer -B consumer-build -DCMAKE_PREFIX_PATH=/opt/thinfsi
cmake_minimum_required(VERSION 3.20)
project(thinfsi_consumer LANGUAGES CXX)

find_package(thinfsi 0.1 REQUIRED)
message(STATUS "thinfsi ${thinfsi_VERSION} from ${thinfsi_DIR} (native: ${thinfsi_NATIVE})")

add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE thinfsi::fluid thinfsi::rod)
