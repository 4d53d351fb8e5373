// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#pragma once

// A Python callable as a job's progress callback (MakeTextureOptions::progress).
// libmip calls it from its worker threads while the GIL is released: each call
// takes the GIL. The first exception it raises stops its calls and is raised
// once the jobs end (raise_if_failed, with the GIL held).

#include <nanobind/nanobind.h>

#include <functional>
#include <memory>
#include <string_view>

namespace mipkit {

class PythonProgress {
public:
    // None: no calls. The caller keeps `callable` alive while the jobs run.
    explicit PythonProgress(nanobind::handle callable);
    // callable(fraction, phase)
    std::function<void(double, std::string_view)> for_job();
    // callable(index, fraction, phase): job `index` of a batch
    std::function<void(double, std::string_view)> for_job(size_t index);
    void raise_if_failed();

private:
    template <class... Args>
    void call(Args&&... args);
    nanobind::handle m_callable;
    std::unique_ptr<nanobind::python_error> m_error;  // touched with the GIL held only
};

}  // namespace mipkit
