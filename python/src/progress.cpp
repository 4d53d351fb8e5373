// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
#include "progress.h"

#include <nanobind/stl/string.h>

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
    nb::gil_scoped_acquire gil;
    if (m_error)
        return;
    try {
        m_callable(std::forward<Args>(args)...);
    } catch (nb::python_error& e) {
        m_error = std::make_unique<nb::python_error>(std::move(e));
    }
}

std::function<void(double, std::string_view)> PythonProgress::for_job()
{
    if (!m_callable)
        return {};
    return [this](double fraction, std::string_view phase) { call(fraction, std::string(phase)); };
}

std::function<void(double, std::string_view)> PythonProgress::for_job(size_t index)
{
    if (!m_callable)
        return {};
    return [this, index](double fraction, std::string_view phase) { call(index, fraction, std::string(phase)); };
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
