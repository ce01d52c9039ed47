// SPDX-License-Identifier: MIT
#include "fling/robot/xml_nesting.hpp"

#include "fling/core/error.hpp"

namespace fling::detail {

void check_xml_nesting(std::string_view text, const std::string& file) {
  const size_t n = text.size();
  int line = 1, depth = 0;
  size_t i = 0;
  // Moves i past the next occurrence of `end` (or to the end of the text), counting lines.
  const auto skip_past = [&](std::string_view end) {
    const size_t at = text.find(end, i);
    const size_t stop = at == std::string_view::npos ? n : at + end.size();
    for (; i < stop; ++i) line += text[i] == '\n';
  };
  while (i < n) {
    if (text[i] != '<') {
      line += text[i++] == '\n';
      continue;
    }
    const std::string_view rest = text.substr(i);
    if (rest.starts_with("<!--")) {
      skip_past("-->");
    } else if (rest.starts_with("<![CDATA[")) {
      skip_past("]]>");
    } else if (rest.starts_with("<?")) {
      skip_past("?>");
    } else if (rest.starts_with("<!")) {  // <!DOCTYPE …>, possibly with an internal subset in [ ]
      int brackets = 0;
      for (++i; i < n; ++i) {
        line += text[i] == '\n';
        if (text[i] == '[') ++brackets;
        if (text[i] == ']') --brackets;
        if (text[i] == '>' && brackets <= 0) break;
      }
      ++i;
    } else {
      const bool closing = rest.starts_with("</");
      const int tag_line = line;
      char quote = '\0', last = '\0';
      for (++i; i < n; ++i) {
        const char c = text[i];
        line += c == '\n';
        if (quote != '\0') {
          if (c == quote) quote = '\0';
        } else if (c == '"' || c == '\'') {
          quote = c;
        } else if (c == '>') {
          break;
        } else if (c != ' ' && c != '\t' && c != '\r' && c != '\n') {
          last = c;
        }
      }
      ++i;
      if (closing) {
        if (depth > 0) --depth;
      } else if (last != '/') {
        FLING_CHECK(++depth <= kMaxXmlDepth, file, concat("line ", tag_line), "",
                    "XML elements nested more than ", kMaxXmlDepth, " levels deep");
      }
    }
  }
}

}  // namespace fling::detail
