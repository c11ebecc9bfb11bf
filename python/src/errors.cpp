// errors.cpp - jibsim.InputError: the library's InputError as a ValueError subclass that
// keeps its source, key, value and reason as attributes.
#include "bindings.hpp"

#include <string>

#include "jibsim/util/error.hpp"

namespace jibsim::python {

namespace {

// most worker threads a study takes, as `--threads` of the command line (cli/commands.hpp)
constexpr int kMaxThreads = 1024;

}  // namespace

int checked_threads(int threads, const std::string& source) {
  if (threads < 0 || threads > kMaxThreads)
    throw InputError(source, "threads", std::to_string(threads),
                     "must be a whole number in [0, " + std::to_string(kMaxThreads) + "] (0: one per hardware thread)");
  return threads;
}

void bind_errors(py::module_& m) {
  // the exception type, made once and kept alive by the module
  static py::handle type;
  const std::string doc =
      "Bad input (a scenario value, a key, a time): a ValueError naming where the value came\n"
      "from (.source: a file path, \"override\" for an item assignment, \"simulator\"), the\n"
      "dotted key (.key, e.g. \"crane.m1\"), the value as given (.value) and what is wrong\n"
      "(.reason).";
  type = PyErr_NewExceptionWithDoc("jibsim.InputError", doc.c_str(), PyExc_ValueError, nullptr);
  if (!type) throw py::error_already_set();
  m.attr("InputError") = py::handle(type);

  // a C++ InputError becomes an instance carrying its fields
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      py::object error = py::reinterpret_borrow<py::object>(type)(e.what());
      error.attr("source") = e.source();
      error.attr("key") = e.key();
      error.attr("value") = e.value();
      error.attr("reason") = e.problem();
      PyErr_SetObject(type.ptr(), error.ptr());
    }
  });
}

}  // namespace jibsim::python
