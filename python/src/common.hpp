#pragma once
/// Shared pieces of the `_dwell` bindings: numpy <-> Vec/Mat converters, the
/// JSON -> Python converter, keyword constructors and reprs for config
/// structs, and the per-layer Init functions module.cpp calls.
///
/// Vec and Mat are fixed-capacity Eigen types (MaxRows = kMaxStateDim), which
/// pybind11/eigen.h does not size-check; the casters below accept any array
/// like (list, tuple, numpy array of any real dtype) of the right number of
/// dimensions, reject more than kMaxStateDim entries per dimension with a
/// ValueError, and always hand back a fresh float64 numpy array (a copy: the
/// C++ object never aliases Python memory). This header must be included,
/// and pybind11/eigen.h must not be, by every binding file (one definition
/// of each caster across the module).

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <initializer_list>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "dwell/math/vector.hpp"

namespace pybind11::detail {

template <>
struct type_caster<dwell::Vec> {
  PYBIND11_TYPE_CASTER(dwell::Vec, const_name("numpy.ndarray[float64[n]]"));

  bool load(handle src, bool /*convert*/) {
    if (!src || src.is_none() || isinstance<str>(src) || isinstance<bytes>(src)) return false;
    auto a = array_t<double, array::c_style | array::forcecast>::ensure(src);
    if (!a || a.ndim() != 1) return false;
    const auto n = a.shape(0);
    if (n > dwell::kMaxStateDim) {
      throw value_error("expected a vector of at most " + std::to_string(dwell::kMaxStateDim) +
                        " entries (dwell's largest state dimension), got " + std::to_string(n));
    }
    value.resize(static_cast<Eigen::Index>(n));
    for (ssize_t i = 0; i < n; ++i) value[static_cast<Eigen::Index>(i)] = a.at(i);
    return true;
  }

  static handle cast(const dwell::Vec& v, return_value_policy /*policy*/, handle /*parent*/) {
    array_t<double> out(static_cast<ssize_t>(v.size()));
    auto w = out.mutable_unchecked<1>();
    for (Eigen::Index i = 0; i < v.size(); ++i) w(i) = v[i];
    return out.release();
  }
};

template <>
struct type_caster<dwell::Mat> {
  PYBIND11_TYPE_CASTER(dwell::Mat, const_name("numpy.ndarray[float64[n, n]]"));

  bool load(handle src, bool /*convert*/) {
    if (!src || src.is_none() || isinstance<str>(src) || isinstance<bytes>(src)) return false;
    auto a = array_t<double, array::c_style | array::forcecast>::ensure(src);
    if (!a || a.ndim() != 2) return false;
    const auto rows = a.shape(0), cols = a.shape(1);
    if (rows > dwell::kMaxStateDim || cols > dwell::kMaxStateDim) {
      throw value_error("expected a matrix of at most " + std::to_string(dwell::kMaxStateDim) + "x" +
                        std::to_string(dwell::kMaxStateDim) + " entries, got " + std::to_string(rows) + "x" +
                        std::to_string(cols));
    }
    value.resize(static_cast<Eigen::Index>(rows), static_cast<Eigen::Index>(cols));
    for (ssize_t i = 0; i < rows; ++i) {
      for (ssize_t j = 0; j < cols; ++j) value(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = a.at(i, j);
    }
    return true;
  }

  static handle cast(const dwell::Mat& m, return_value_policy /*policy*/, handle /*parent*/) {
    array_t<double> out({static_cast<ssize_t>(m.rows()), static_cast<ssize_t>(m.cols())});
    auto w = out.mutable_unchecked<2>();
    for (Eigen::Index i = 0; i < m.rows(); ++i) {
      for (Eigen::Index j = 0; j < m.cols(); ++j) w(i, j) = m(i, j);
    }
    return out.release();
  }
};

}  // namespace pybind11::detail

namespace dwell::python {

namespace py = pybind11;

/// A JSON value as plain Python objects (dict, list, str, int, float, bool, None).
inline py::object JsonToPython(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::null: return py::none();
    case nlohmann::json::value_t::boolean: return py::bool_(j.get<bool>());
    case nlohmann::json::value_t::number_integer: return py::int_(j.get<std::int64_t>());
    case nlohmann::json::value_t::number_unsigned: return py::int_(j.get<std::uint64_t>());
    case nlohmann::json::value_t::number_float: return py::float_(j.get<double>());
    case nlohmann::json::value_t::string: return py::str(j.get<std::string>());
    case nlohmann::json::value_t::array: {
      py::list out;
      for (const auto& item : j) out.append(JsonToPython(item));
      return out;
    }
    case nlohmann::json::value_t::object: {
      py::dict out;
      for (const auto& [key, item] : j.items()) out[py::str(key)] = JsonToPython(item);
      return out;
    }
    default: return py::none();  // binary, discarded
  }
}

/// Adds `T(**fields)`: a default T whose named fields are then set, so
/// `CirclePathOptions(radius_m=1.5)` works like C++'s designated fields. An
/// unknown name is a TypeError listing the fields.
template <class T, class... Options>
void DefKeywordInit(py::class_<T, Options...>& cls, const std::vector<std::string>& fields) {
  std::string names;
  for (const std::string& f : fields) names += (names.empty() ? "" : ", ") + f;
  const std::string type_name = py::str(cls.attr("__name__"));
  cls.def(py::init([names, type_name](const py::kwargs& kwargs) {
            py::object self = py::cast(T{});
            for (const auto& [key, value] : kwargs) {
              const std::string k = py::str(key);
              if (k.empty() || k[0] == '_' || !py::hasattr(self, k.c_str()) ||
                  (", " + names + ", ").find(", " + k + ", ") == std::string::npos) {
                throw py::type_error(type_name + ": unknown field '" + k + "'; fields: " + names);
              }
              self.attr(key) = value;
            }
            return self.cast<T>();
          }),
          ("Keyword fields, all optional (C++ defaults otherwise): " + names + ".").c_str());
}

/// `__repr__` as "Name(field=repr, ...)" for the listed attributes.
template <class T, class... Options>
void DefFieldRepr(py::class_<T, Options...>& cls, const std::vector<std::string>& fields) {
  std::vector<std::string> names = fields;
  cls.def("__repr__", [names](const py::object& self) {
    std::string out = py::str(self.get_type().attr("__name__"));
    out += "(";
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (i) out += ", ";
      out += names[i] + "=" + std::string(py::repr(self.attr(names[i].c_str())));
    }
    return out + ")";
  });
}

// One per layer of include/dwell/, bottom to top (module.cpp calls them in this order).
/// ValueError "<what> has k entries; expected dim" (with " (the <whose> state
/// dimension)" when `whose` is given) unless v has dim entries.
inline void RequireDim(const char* what, const Vec& v, int dim, const char* whose = nullptr) {
  if (v.size() == dim) return;
  std::string message = std::string(what) + " has " + std::to_string(v.size()) + " entries; expected " +
                        std::to_string(dim);
  if (whose != nullptr) message += std::string(" (the ") + whose + " state dimension)";
  throw py::value_error(message);
}

void InitTheory(py::module_& m);
void InitModels(py::module_& m);
void InitRegions(py::module_& m);
void InitLearning(py::module_& m);
void InitEstimation(py::module_& m);
void InitControl(py::module_& m);
void InitPlanning(py::module_& m);
void InitSupervisor(py::module_& m);
void InitSim(py::module_& m);
void InitScenario(py::module_& m);
void InitSweep(py::module_& m);

}  // namespace dwell::python

namespace dwell::python {

/// Enum <-> text (the strings YAML and the CLI use): `E("text")` constructs,
/// a str is accepted wherever an E is expected, `str(e)` and `e.text` give
/// the text. An unknown text is a ValueError listing the known ones.
template <class E>
void DefEnumText(py::enum_<E>& e, std::vector<std::pair<std::string, E>> texts) {
  std::string known;
  for (const auto& [t, v] : texts) known += (known.empty() ? "" : ", ") + t;
  const std::string type_name = py::str(e.attr("__name__"));
  e.def(py::init([texts, known, type_name](const std::string& text) {
          for (const auto& [t, v] : texts) {
            if (t == text) return v;
          }
          throw py::value_error(type_name + ": '" + text + "' is not one of: " + known);
        }),
        py::arg("text"));
  const auto text_of = [texts](E value) {
    for (const auto& [t, v] : texts) {
      if (v == value) return t;
    }
    return std::string("?");
  };
  e.def_property_readonly("text", text_of, "The value's name in YAML and on the command line.");
  e.attr("__str__") = py::cpp_function(text_of, py::is_method(e), py::name("__str__"));
  py::implicitly_convertible<py::str, E>();
}

}  // namespace dwell::python
