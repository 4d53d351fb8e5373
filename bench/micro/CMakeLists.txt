# SPDX-License-Identifier: Apache-2.0
# Copyright the mipkit authors
add_executable(mip_micro bench_kernels.cpp)
target_link_libraries(mip_micro PRIVATE mip::mip benchmark::benchmark_main mip_warnings)
