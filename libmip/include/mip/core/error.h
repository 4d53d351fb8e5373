// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// Errors from the environment (I/O, bad input, colour configuration) are thrown as
// mip::Error, whose message names the file and what went wrong. Broken invariants
// are programming errors and abort through MIP_ASSERT. The library never exits and
// keeps no global state.

#include <stdexcept>
#include <string>

namespace mip {

class Error : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// A request that cannot be carried out as stated (an unknown filter name, an
// impossible size): tools map it to the usage exit status 2.
class UsageError : public Error {
public:
    using Error::Error;
};

[[noreturn]] void assert_fail(const char* expr, const char* file, int line);

}  // namespace mip

#define MIP_ASSERT(expr) ((expr) ? (void)0 : ::mip::assert_fail(#expr, __FILE__, __LINE__))
#define MIP_UNREACHABLE(what) ::mip::assert_fail(what, __FILE__, __LINE__)
