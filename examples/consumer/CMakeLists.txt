# A project of a team that uses kickdyn. Built in CI twice: against an installed kickdyn (find_package) and with
# kickdyn as a subdirectory (-DKICKDYN_CONSUMER_SOURCE_DIR=/path/to/kickdyn).
cmake_minimum_required(VERSION 3.16)
project(kickdyn_consumer LANGUAGES CXX)

set(KICKDYN_CONSUMER_SOURCE_DIR "" CACHE PATH "kickdyn source tree to add as a subdirectory (empty: find_package)")
if(KICKDYN_CONSUMER_SOURCE_DIR)
  add_subdirectory(${KICKDYN_CONSUMER_SOURCE_DIR} kickdyn)
else()
  find_package(kickdyn 0.1 REQUIRED)
endif()

add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE kickdyn::kickdyn)
