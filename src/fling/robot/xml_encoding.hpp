// SPDX-License-Identifier: MIT
#pragma once
/// A scan of XML text for valid UTF-8, before it reaches TinyXML 2.6 (fling's tree check and urdfdom): its
/// GetChar advances by the length a UTF-8 lead byte announces even when the text ends sooner, so a truncated
/// sequence at the end makes it read past the terminating NUL into whatever memory follows (found by
/// fuzz_urdf under AddressSanitizer). Internal to robot/.
#include <string>
#include <string_view>

namespace fling::detail {

/// Throws InputError(file, "line N", "byte 0x…", …) at the first byte that does not belong to a well-formed
/// UTF-8 sequence (RFC 3629: no overlong forms, no surrogates, nothing above U+10FFFF).
void check_xml_utf8(std::string_view text, const std::string& file);

}  // namespace fling::detail
