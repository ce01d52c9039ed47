// SPDX-License-Identifier: MIT
#pragma once
/// A scan of JSON text before it is parsed, for what nlohmann::json accepts silently or reports without a line:
/// nesting deeper than kMaxJsonDepth (the serializer that formats error values, and copies, recurse per
/// level: 100k levels overflow the stack), duplicate keys (the parser keeps the last one) and numbers beyond
/// the range of a double (nlohmann throws out_of_range without a position). Internal to scene/.
#include <string>
#include <string_view>

namespace fling::scene_detail {

/// Deepest nesting of objects and arrays a scene file may have (the scenes need about 6).
inline constexpr int kMaxJsonDepth = 100;

/// Throws InputError(path, JSON pointer, value, "… (line N)") for the first of: nesting deeper than
/// kMaxJsonDepth, a key given twice in one object, a number whose magnitude exceeds the largest double.
/// Syntax errors are left to the parser (the scan only needs to find its way through valid JSON, with the
/// // and /* */ comments the scene files may have).
void check_json_structure(std::string_view text, const std::string& path);

}  // namespace fling::scene_detail
