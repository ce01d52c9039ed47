// SPDX-License-Identifier: MIT
#include "fling/scene/json_structure.hpp"

#include <cmath>
#include <cstdlib>
#include <map>
#include <vector>

#include "fling/core/error.hpp"

namespace fling::scene_detail {
namespace {

struct Frame {
  bool object;
  bool expect_key;          // objects: the next string is a key
  std::string key;          // objects: the last key read
  long long index = 0;      // arrays: the element being read
  std::map<std::string, int> keys;  // objects: key -> line it is on
};

/// JSON pointer escaping of one reference token (RFC 6901).
std::string escaped(const std::string& token) {
  std::string s;
  for (char c : token) {
    if (c == '~')
      s += "~0";
    else if (c == '/')
      s += "~1";
    else
      s += c;
  }
  return s;
}

std::string pointer(const std::vector<Frame>& stack, bool include_last) {
  std::string p;
  for (size_t i = 0; i < stack.size(); ++i) {
    if (i + 1 == stack.size() && !include_last) break;
    const Frame& f = stack[i];
    p += "/" + (f.object ? escaped(f.key) : std::to_string(f.index));
    if (p.size() > 80) return p.substr(0, 77) + "...";  // a deep pointer in a one-line message
  }
  return p;
}

void append_utf8(std::string& out, unsigned code) {
  if (code < 0x80) {
    out += static_cast<char>(code);
  } else if (code < 0x800) {
    out += static_cast<char>(0xC0 | (code >> 6));
    out += static_cast<char>(0x80 | (code & 0x3F));
  } else if (code < 0x10000) {
    out += static_cast<char>(0xE0 | (code >> 12));
    out += static_cast<char>(0x80 | ((code >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (code & 0x3F));
  } else {
    out += static_cast<char>(0xF0 | (code >> 18));
    out += static_cast<char>(0x80 | ((code >> 12) & 0x3F));
    out += static_cast<char>(0x80 | ((code >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (code & 0x3F));
  }
}

int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

/// Four hex digits at text[i..i+4), or -1.
long hex4(std::string_view text, size_t i) {
  if (i + 4 > text.size()) return -1;
  long v = 0;
  for (size_t k = 0; k < 4; ++k) {
    const int d = hex_digit(text[i + k]);
    if (d < 0) return -1;
    v = v * 16 + d;
  }
  return v;
}

/// `text` as it reads once the escapes are decoded (so "\u0061" and "a" are the same key). Malformed escapes
/// are kept as written; the parser rejects them later.
std::string decoded(std::string_view text) {
  std::string out;
  for (size_t i = 0; i < text.size(); ++i) {
    if (text[i] != '\\' || i + 1 >= text.size()) {
      out += text[i];
      continue;
    }
    const char e = text[++i];
    switch (e) {
      case 'b': out += '\b'; break;
      case 'f': out += '\f'; break;
      case 'n': out += '\n'; break;
      case 'r': out += '\r'; break;
      case 't': out += '\t'; break;
      case 'u': {
        long code = hex4(text, i + 1);
        if (code < 0) {
          out += "\\u";
          break;
        }
        i += 4;
        if (code >= 0xD800 && code < 0xDC00 && i + 2 < text.size() && text[i + 1] == '\\' && text[i + 2] == 'u') {
          const long low = hex4(text, i + 3);
          if (low >= 0xDC00 && low < 0xE000) {
            code = 0x10000 + ((code - 0xD800) << 10) + (low - 0xDC00);
            i += 6;
          }
        }
        append_utf8(out, static_cast<unsigned>(code));
        break;
      }
      default: out += e;  // " \ / and anything the parser will reject
    }
  }
  return out;
}

std::string shown(std::string_view text) {
  std::string s;
  for (char c : text.substr(0, 40)) s += (static_cast<unsigned char>(c) >= 32 && c != 127) ? c : '?';
  if (text.size() > 40) s += "...";
  return s;
}

}  // namespace

void check_json_structure(std::string_view text, const std::string& path) {
  std::vector<Frame> stack;
  int line = 1;
  const size_t n = text.size();
  size_t i = 0;
  auto where = [&](int at) { return " (line " + std::to_string(at) + ")"; };
  while (i < n) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
      ++i;
    } else if (c == '/' && i + 1 < n && text[i + 1] == '/') {
      while (i < n && text[i] != '\n') ++i;
    } else if (c == '/' && i + 1 < n && text[i + 1] == '*') {
      i += 2;
      while (i < n && !(text[i] == '*' && i + 1 < n && text[i + 1] == '/')) line += text[i++] == '\n';
      i += 2;
    } else if (c == '"') {
      const size_t start = ++i;
      const int start_line = line;
      while (i < n && text[i] != '"') {
        if (text[i] == '\\') ++i;
        else if (text[i] == '\n') ++line;
        ++i;
      }
      const std::string_view raw = text.substr(start, std::min(i, n) - start);
      ++i;
      if (!stack.empty() && stack.back().object && stack.back().expect_key) {
        Frame& f = stack.back();
        f.expect_key = false;
        f.key = decoded(raw);
        const auto [it, inserted] = f.keys.emplace(f.key, start_line);
        if (!inserted)
          throw InputError(path, pointer(stack, true), "",
                           "duplicate key \"" + shown(f.key) + "\" on line " + std::to_string(start_line) +
                               ", first on line " + std::to_string(it->second) + " (JSON would keep only the last)");
      }
    } else if (c == '{' || c == '[') {
      if (static_cast<int>(stack.size()) >= kMaxJsonDepth)
        throw InputError(path, pointer(stack, true), "",
                         "JSON nested more than " + std::to_string(kMaxJsonDepth) + " levels deep" + where(line));
      stack.push_back(Frame{c == '{', c == '{', "", 0, {}});
      ++i;
    } else if (c == '}' || c == ']') {
      if (!stack.empty()) stack.pop_back();
      ++i;
    } else if (c == ',') {
      if (!stack.empty()) {
        if (stack.back().object)
          stack.back().expect_key = true;
        else
          ++stack.back().index;
      }
      ++i;
    } else if (c == '-' || (c >= '0' && c <= '9')) {
      const size_t start = i;
      while (i < n && (text[i] == '-' || text[i] == '+' || text[i] == '.' || text[i] == 'e' || text[i] == 'E' ||
                       (text[i] >= '0' && text[i] <= '9')))
        ++i;
      const std::string token(text.substr(start, i - start));
      const double value = std::strtod(token.c_str(), nullptr);
      if (std::isinf(value))
        throw InputError(path, pointer(stack, true), shown(token),
                         "number beyond the range of a double (about ±1.8e308)" + where(line));
    } else {
      ++i;
    }
  }
}

}  // namespace fling::scene_detail
