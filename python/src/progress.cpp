// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "progress.h"

#include <nanobind/stl/string.h>

#include "mip/core/parallel.h"

#include <chrono>
#include <thread>
#include <string>
#include <utility>

namespace nb = nanobind;

namespace mipkit {

PythonProgress::PythonProgress(nb::handle callable) : m_callable(callable.is_none() ? nb::handle() : callable)
{
    if (m_callable && !PyCallable_Check(m_callable.ptr()))
        throw nb::type_error("progress: expected a callable or None");
}

template <class... Args>
void PythonProgress::call(Args&&... args)
{
    if (m_failed)
        throw Cancelled();
    if (!m_callable)
        return;
    nb::gil_scoped_acquire gil;
    if (m_error)
        throw Cancelled();
    try {
        m_callable(std::forward<Args>(args)...);
    } catch (nb::python_error& e) {
        m_error = std::make_unique<nb::python_error>(std::move(e));
        m_failed = true;
        throw Cancelled();
    }
}

std::function<void(double, std::string_view)> PythonProgress::for_job()
{
    return [this](double fraction, std::string_view phase) { call(fraction, std::string(phase)); };
}

std::function<void(double, std::string_view)> PythonProgress::for_job(size_t index)
{
    return [this, index](double fraction, std::string_view phase) { call(index, fraction, std::string(phase)); };
}

void PythonProgress::run(const std::function<void()>& work)
{
    std::atomic<bool> done{false};
    mip::Task task([&] {
        struct Done {
            std::atomic<bool>& flag;
            ~Done() { flag = true; }
        } mark{done};
        work();
    });
    while (!done) {
        {
            nb::gil_scoped_release release;
            for (int i = 0; i < 20 && !done; ++i)
                std::this_thread::sleep_for(std::chrono::milliseconds(1));
        }
        if (!m_error && PyErr_CheckSignals() != 0) {
            m_error = std::make_unique<nb::python_error>();
            m_failed = true;
        }
    }
    nb::gil_scoped_release release;
    try {
        task.wait();
    } catch (const Cancelled&) {
    }
}

void PythonProgress::raise_if_failed()
{
    if (m_error) {
        nb::python_error error = std::move(*m_error);
        m_error.reset();
        throw error;
    }
}

}  // namespace mipkit
