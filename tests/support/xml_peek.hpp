// SPDX-License-Identifier: MIT
#pragma once
/// A tiny reader for the VTK XML files fling writes, for tests: is the file well formed, what are an element's
/// attributes, what numbers does a DataArray hold. Not a general XML parser (no CDATA, no entities beyond
/// reading attribute values as written).
#include <map>
#include <string>
#include <vector>

namespace fling::testing {

/// The whole file; a test failure and "" when it cannot be read.
std::string read_text(const std::string& path);

/// Empty when every element is closed in order (skipping <?…?> and <!--…-->); otherwise what went wrong.
std::string xml_structure_error(const std::string& xml);

using Attributes = std::map<std::string, std::string>;

/// The attributes of every element `<tag …>` in document order.
std::vector<Attributes> elements(const std::string& xml, const std::string& tag);

/// The numbers inside the first `<DataArray … Name="name" …>…</DataArray>` at or after the first `<within`
/// element (within = "" searches the whole file); a test failure and {} when there is none. Read with strtod,
/// so 17-digit values come back bit for bit.
std::vector<double> data_array(const std::string& xml, const std::string& name, const std::string& within = "");

/// Comma-separated fields of each line of `text` (no trimming).
std::vector<std::vector<std::string>> csv_rows(const std::string& text);

}  // namespace fling::testing
