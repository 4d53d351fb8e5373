// SPDX-License-Identifier: Apache-2.0
// Copyright the mipkit authors
//
// mipkit._core: libmip's jobs for Python, as thin as the tools' main.cpp.
// The Python functions in mipkit/__init__.py give these their keywords and
// docstrings; results come back as the tools' JSON text (parsed there) or as
// NumPy arrays that own libmip's images (no copy). The GIL is released while
// libmip works.

#include "arrays.h"
#include "options.h"
#include "progress.h"

#include "mip/color/color.h"
#include "mip/core/error.h"
#include "mip/core/filter.h"
#include "mip/core/nonfinite.h"
#include "mip/core/pixel_type.h"
#include "mip/core/wrap.h"
#include "mip/io/image_io.h"
#include "mip/io/memory_cap.h"
#include "mip/jobs/batch.h"
#include "mip/jobs/make_texture.h"
#include "mip/jobs/texture_options.h"
#include "mip/jobs/udim_set.h"
#include "mip/jobs/resize.h"
#include "mip/texture/memory.h"
#include "mip/texture/pyramid.h"
#include "mip/texture/texture_writer.h"
#include "mip/version.h"

#include <nanobind/nanobind.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/pair.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace nb = nanobind;

namespace {

PyObject* error_type = nullptr;
PyObject* usage_error_type = nullptr;

void register_errors(nb::module_& m)
{
    error_type = PyErr_NewExceptionWithDoc(
        "mipkit.Error", "A job failed: a missing, unreadable or bad file, or one that cannot be written. "
        "str(e) is the line the tools print after their name: 'FILE: what went wrong'.", nullptr, nullptr);
    PyObject* bases = PyTuple_Pack(2, error_type, PyExc_ValueError);
    usage_error_type = PyErr_NewExceptionWithDoc(
        "mipkit.UsageError", "A bad option: an unknown name, a value out of range, options that do not go "
        "together (the tools' exit status 2). A mipkit.Error and a ValueError.", bases, nullptr);
    Py_DECREF(bases);
    m.attr("Error") = nb::handle(error_type);
    m.attr("UsageError") = nb::handle(usage_error_type);
    nb::register_exception_translator([](const std::exception_ptr& p, void*) {
        try {
            std::rethrow_exception(p);
        } catch (const mip::UsageError& e) {
            PyErr_SetString(usage_error_type, e.what());
        } catch (const mip::Error& e) {
            PyErr_SetString(error_type, e.what());
        }
    });
}

// One job; the dict of mkmip --json's "files" entry, as JSON text.
// With a depfile, writes it as mkmip --depfile does.
std::string make_texture(const std::string& input, const std::string& output, const std::string& depfile,
                         const nb::dict& options, nb::handle progress)
{
    mip::MakeTextureOptions job = mipkit::texture_options(options);
    job.input = input;
    job.output = output;
    mip::validate(job, mip::OptionSpelling::Python);
    mipkit::PythonProgress calls(progress);
    job.progress = calls.for_job();
    std::string entry;
    calls.run([&] {
        const mip::MakeTextureResult result = mip::make_texture(job);
        if (!depfile.empty())
            mip::write_depfile(depfile, {{result.output, result.dependencies}});
        entry = mip::describe(result).dump();
    });
    calls.raise_if_failed();  // the callback's exception, or KeyboardInterrupt
    return entry;
}

// The batch: DIR/NAME.tx per input; failed jobs as {"input", "output", "error"}.
// A UDIM set (udim, or an input with <UDIM>) is made as one surface.
std::string make_textures(const std::vector<std::string>& inputs, const std::string& dir, const std::string& format,
                          bool udim, const std::string& depfile, const nb::dict& options, nb::handle progress)
{
    const mip::MakeTextureOptions base = mipkit::texture_options(options);
    udim = udim || std::any_of(inputs.begin(), inputs.end(), [](const std::string& i) { return mip::names_udim_set(i); });
    std::vector<mip::MakeTextureOptions> jobs =
        udim ? mip::udim_set_jobs(inputs, dir, format, base, "", mip::OptionSpelling::Python)
             : mip::batch_jobs(inputs, dir, format, base, "", mip::OptionSpelling::Python);
    mipkit::PythonProgress calls(progress);
    for (size_t i = 0; i < jobs.size(); ++i)
        jobs[i].progress = calls.for_job(i);
    mip::Json files = mip::Json::array();
    calls.run([&] {
        mip::make_output_directory(dir);
        const mip::BatchResult batch =
            udim ? mip::make_udim_set(jobs, base.threads) : mip::make_textures(jobs, base.threads);
        std::vector<std::pair<std::string, std::vector<std::string>>> rules;
        for (size_t i = 0; i < jobs.size(); ++i) {
            if (!batch.errors[i].empty()) {
                files.push_back(mip::describe_failure(jobs[i], batch.errors[i]));
                continue;
            }
            files.push_back(mip::describe(batch.results[i]));
            rules.emplace_back(batch.results[i].output, batch.results[i].dependencies);
        }
        if (!depfile.empty() && !rules.empty())
            mip::write_depfile(depfile, rules);
    });
    calls.raise_if_failed();  // a batch cancelled by its callback or Ctrl-C raises why
    return files.dump();
}

// One job of a batch, run where a scheduler put it: its entry, the error in it
// when the job failed (never raised). What an earlier attempt at the same
// output left when its process was killed is removed first.
std::string batch_entry(const std::string& input, const std::string& output, const nb::dict& options)
{
    mip::MakeTextureOptions job = mipkit::texture_options(options);
    job.input = input;
    job.output = output;
    nb::gil_scoped_release release;
    try {
        mip::validate(job, mip::OptionSpelling::Python);
        mip::remove_abandoned_temporaries(output);
        return mip::describe(mip::make_texture(job)).dump();
    } catch (const std::exception& e) {
        return mip::describe_failure(job, e.what()).dump();
    }
}

// The entry of a job whose task the scheduler gave up on (its workers died):
// nobody writes its output now, so what the killed attempts left goes.
std::string lost_task_entry(const std::string& input, const std::string& output, const std::string& error)
{
    mip::MakeTextureOptions job;
    job.input = input;
    job.output = output;
    nb::gil_scoped_release release;
    mip::remove_abandoned_temporaries(output);
    return mip::describe_failure(job, error).dump();
}

// The outputs a batch would write, validated, without writing anything.
std::vector<std::string> batch_outputs(const std::vector<std::string>& inputs, const std::string& dir,
                                       const std::string& format, const nb::dict& options)
{
    std::vector<std::string> outputs;
    for (const mip::MakeTextureOptions& job :
         mip::batch_jobs(inputs, dir, format, mipkit::texture_options(options), "", mip::OptionSpelling::Python))
        outputs.push_back(job.output);
    return outputs;
}

void make_output_directory(const std::string& dir)
{
    nb::gil_scoped_release release;
    mip::make_output_directory(dir);
}

// mipmem --size WxH --json.
std::string memory(uint64_t width, uint64_t height, int channels, const std::string& data_type,
                   std::optional<std::pair<int64_t, int64_t>> tile, const std::string& block, bool ripmap, int levels)
{
    mip::TextureShape shape{width, height, channels,
                            mipkit::parse_named(mip::parse_pixel_type, data_type, mip::pixel_type_names(), "data type"),
                            ripmap, levels};
    if (levels < 0)
        throw mip::UsageError("levels: a positive number (0 or None: down to 1x1)");
    mip::StorageOptions storage;
    std::string blocks;
    for (const mip::BlockFormatInfo& b : mip::block_format_table)
        blocks += (blocks.empty() ? "" : ", ") + std::string(b.name);
    storage.block = mipkit::parse_named(mip::parse_block_format, block, blocks, "block format");
    if (tile) {
        if (tile->first < 0 || tile->second < 0)
            throw mip::UsageError("tile: sizes must be positive ((0, 0) for untiled)");
        storage.tile_width = uint64_t(tile->first);
        storage.tile_height = uint64_t(tile->second);
    }
    return mip::to_json(mip::account(shape, storage), ripmap).dump();
}

// The texts --help builds from libmip's tables, for the docstrings.
nb::dict tables()
{
    nb::dict t;
    t["filters"] = mip::filter_list_text();
    t["wraps"] = mip::wrap_names();
    return t;
}

}  // namespace

NB_MODULE(_core, m)
{
    m.doc() = "libmip's jobs (the mipkit package's native part; use the functions of mipkit itself)";
    m.attr("__version__") = MIP_VERSION_STRING;
    register_errors(m);
    m.def("make_texture", &make_texture, nb::arg("input"), nb::arg("output"), nb::arg("depfile"),
          nb::arg("options"), nb::arg("progress").none());
    m.def("make_textures", &make_textures, nb::arg("inputs"), nb::arg("output_dir"), nb::arg("format"),
          nb::arg("udim"), nb::arg("depfile"), nb::arg("options"), nb::arg("progress").none());
    m.def("batch_outputs", &batch_outputs);
    m.def("batch_entry", &batch_entry);
    m.def("lost_task_entry", &lost_task_entry);
    m.def("make_output_directory", &make_output_directory);
    m.def("memory", &memory);
    m.def("tables", &tables);
    m.def("texture_option_table", &mipkit::texture_option_rows);
    m.def("resize_option_table", &mipkit::resize_option_rows);
    mipkit::bind_arrays(m);
}
