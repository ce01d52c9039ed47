// SPDX-License-Identifier: MIT
#pragma once
/// A scan of XML text for element nesting, before it reaches urdfdom: its parser (TinyXML 2.6) recurses once per
/// level without a bound, so a file nested ~100k deep overflows the stack. Internal to robot/.
#include <string>
#include <string_view>

namespace fling::detail {

/// Deepest element nesting a URDF may have (a URDF needs 4: robot, joint, limit).
inline constexpr int kMaxXmlDepth = 100;

/// Throws InputError(file, "line N", …) when elements nest deeper than kMaxXmlDepth. Comments, CDATA,
/// processing instructions, declarations and quoted attribute values are skipped; everything else (including
/// malformed XML) is left to the parser.
void check_xml_nesting(std::string_view text, const std::string& file);

}  // namespace fling::detail
