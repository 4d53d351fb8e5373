// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// A Python callable as a job's progress callback (MakeTextureOptions::progress).
// libmip calls it from its worker threads while the GIL is released: each call
// takes the GIL. The first exception it raises cancels the jobs: that call and
// every later one throw Cancelled through libmip, which removes what the
// jobs were writing, and the exception is raised once the jobs end
// (raise_if_failed, with the GIL held). A signal (Ctrl-C) does the same: run()
// does the work on a thread of its own while the calling thread, which Python
// lets handle signals, looks for one every 20 ms.

#include <nanobind/nanobind.h>

#include <atomic>
#include <cstdint>
#include <exception>
#include <functional>
#include <memory>
#include <string_view>

namespace mipkit {

// Thrown through libmip to stop a job.
struct Cancelled : std::exception {
    const char* what() const noexcept override { return "cancelled"; }
};

class PythonProgress {
public:
    // None: only the signal checks. The caller keeps `callable` alive while the jobs run.
    explicit PythonProgress(nanobind::handle callable);
    // callable(fraction, phase)
    std::function<void(double, std::string_view)> for_job();
    // callable(index, fraction, phase): job `index` of a batch
    std::function<void(double, std::string_view)> for_job(size_t index);
    void raise_if_failed();
    // Runs work (with the GIL released) to its end; a signal meanwhile cancels
    // it. What work throws is rethrown, but Cancelled (raise_if_failed then
    // raises why). Called with the GIL held.
    void run(const std::function<void()>& work);

private:
    template <class... Args>
    void call(Args&&... args);
    nanobind::handle m_callable;
    std::unique_ptr<nanobind::python_error> m_error;  // touched with the GIL held only
    std::atomic<bool> m_failed{false};
};

}  // namespace mipkit
