# SPDX-License-Identifier: Apache-2.0
# Copyright the mipkit authors
#
# A program that uses an installed mipkit as any user's project would
# (tests/consumer_test.sh builds it against a fresh install prefix).
cmake_minimum_required(VERSION 3.22)
project(mipkit_consumer LANGUAGES CXX)
find_package(mipkit CONFIG REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE mip::mip)
