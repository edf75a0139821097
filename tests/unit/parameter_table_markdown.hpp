// The markdown table of docs/parameters.md, generated from kParameterTable (host side: it
// builds a std::string). parameter_table_markdown prints it; its ctest checks that the
// document holds exactly this table, so the document cannot drift from the registry.
#pragma once

#include <cstdio>
#include <string>

#include "firmware/parameters/parameter_table.hpp"

namespace params_doc {

inline std::string number(float v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", static_cast<double>(v));
  return buf;
}

inline std::string parameter_table_markdown() {
  std::string s = "| # | name | type | units | default | min | max | what it is |\n|---|---|---|---|---|---|---|---|\n";
  for (std::size_t i = 0; i < fc::params::kParameterCount; ++i) {
    const fc::params::ParameterDescriptor& d = fc::params::kParameterTable[i];
    const bool boolean = d.type == fc::params::ParameterType::kBoolean;
    s += "| " + std::to_string(i) + " | `" + std::string(d.name) + "` | " +
         std::string(fc::params::parameter_type_name(d.type)) + " | " + (d.units.empty() ? "" : std::string(d.units)) +
         " | " + (boolean ? (d.default_value != 0.0F ? "true" : "false") : number(d.default_value)) + " | " +
         (boolean ? "" : number(d.min_value)) + " | " + (boolean ? "" : number(d.max_value)) + " | " +
         std::string(d.description) + " |\n";
  }
  return s;
}

}  // namespace params_doc
