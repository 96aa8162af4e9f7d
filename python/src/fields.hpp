#pragma once
/// Python attributes of a config struct from its field descriptions
/// (dwell/config_field.hpp): one read-write property per described field,
/// named after the C++ member and documented by its meaning, rule and YAML
/// key; then the keyword constructor and the repr over the same fields. The
/// list of attributes is the struct's Serialize, never a second list here.

#include <cstddef>
#include <string>
#include <vector>

#include "common.hpp"
#include "dwell/config_field.hpp"

namespace dwell::python {

namespace detail {

/// Visits a prototype T and defines one property per field, at the field's
/// offset in T (as Drake's DefAttributesUsingSerialize does).
template <class T, class Class>
struct AttributeArchive {
  const T* prototype;
  Class* cls;
  std::vector<std::string> names;

  template <class F>
  void Visit(const Field<F>& f) {
    const std::ptrdiff_t offset =
        reinterpret_cast<const char*>(f.value) - reinterpret_cast<const char*>(prototype);
    std::string doc(f.meaning);
    if (!f.rule.empty()) doc += " (" + std::string(f.rule) + ")";
    doc += "; scenario key " + std::string(f.key);
    const std::string name(f.name);
    cls->def_property(
        name.c_str(),
        [offset](const T& self) -> F { return *reinterpret_cast<const F*>(reinterpret_cast<const char*>(&self) + offset); },
        [offset](T& self, const F& value) { *reinterpret_cast<F*>(reinterpret_cast<char*>(&self) + offset) = value; },
        doc.c_str());
    names.push_back(name);
  }
};

}  // namespace detail

/// Properties, `T(**fields)` and `__repr__` from T::Serialize. Returns the field names.
template <class T, class... Options>
std::vector<std::string> DefFields(py::class_<T, Options...>& cls) {
  T visited{};
  detail::AttributeArchive<T, py::class_<T, Options...>> archive{&visited, &cls, {}};
  visited.Serialize(&archive);
  DefKeywordInit(cls, archive.names);
  DefFieldRepr(cls, archive.names);
  return archive.names;
}

}  // namespace dwell::python
