// SPDX-License-Identifier: MIT
#include "fling/io/c3d_parameters.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iterator>

#include "fling/core/error.hpp"
#include "fling/io/csv_text.hpp"

namespace fling {
namespace {

std::string upper(std::string_view s) {
  std::string out(s);
  for (char& c : out)
    if (c >= 'a' && c <= 'z') c = static_cast<char>(c - 'a' + 'A');
  return out;
}

std::string_view trimmed(std::string_view s) {
  const auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\0'; };
  while (!s.empty() && blank(s.front())) s.remove_prefix(1);
  while (!s.empty() && blank(s.back())) s.remove_suffix(1);
  return s;
}

}  // namespace

C3dParameters read_c3d_parameters(C3dBytes& b, std::uint64_t start) {
  C3dParameters out;
  out.file = b.file();
  b.require(start, 4, "parameters");
  b.set_processor(c3d_processor(b.byte(start + 3, "parameters/processor"), b.file()));
  std::map<int, std::string> groups;  // id → name
  struct Pending {
    int group_id;
    C3dParameter p;
  };
  std::vector<Pending> pending;
  std::uint64_t pos = start + 4;
  for (;;) {
    const std::string at = detail::concat("parameters/record at byte ", pos);
    const int name_length = std::abs(b.signed_byte(pos, at));  // negative: locked, which a reader may ignore
    const int id = b.signed_byte(pos + 1, at);
    if (name_length == 0 || id == 0) break;
    const std::string name = upper(b.text(pos + 2, static_cast<std::uint64_t>(name_length), at));
    const std::string field = "parameters/" + shown_token(name);
    const std::uint64_t next_at = pos + 2 + static_cast<std::uint64_t>(name_length);
    const int next = b.int16(next_at, field + "/next");
    const std::uint64_t body = next_at + 2;
    if (id < 0) {
      FLING_CHECK(groups.emplace(-id, name).second, b.file(), field, std::to_string(-id), "group id ", -id,
                  " is already used by group ", groups[-id]);
    } else {
      C3dParameter p;
      p.name = name;
      p.type = b.signed_byte(body, field + "/type");
      FLING_CHECK(p.type == -1 || p.type == 1 || p.type == 2 || p.type == 4, b.file(), field + "/type",
                  std::to_string(p.type), "expected -1 (char), 1 (byte), 2 (int16) or 4 (float)");
      const int ndims = b.byte(body + 1, field + "/dimensions");
      FLING_CHECK(ndims <= 7, b.file(), field + "/dimensions", std::to_string(ndims), "at most 7 dimensions");
      for (int d = 0; d < ndims; ++d) {
        p.dims.push_back(b.byte(body + 2 + static_cast<std::uint64_t>(d), field + "/dimensions"));
        p.count *= p.dims.back();  // ≤ 255^7: no overflow
      }
      p.data_offset = body + 2 + static_cast<std::uint64_t>(ndims);
      b.require(p.data_offset, static_cast<std::uint64_t>(p.count) * static_cast<std::uint64_t>(std::abs(p.type)),
                field + "/data");
      pending.push_back({id, std::move(p)});
    }
    if (next == 0) break;
    FLING_CHECK(next > 0, b.file(), field + "/next", std::to_string(next),
                "the offset to the next record must point forward (a negative one would loop)");
    pos = next_at + static_cast<std::uint64_t>(next);
    FLING_CHECK(pos < b.size(), b.file(), field + "/next", std::to_string(next), "points past the end of the file (",
                b.size(), " bytes)");
    FLING_CHECK(pos - start < kMaxC3dParameterBytes, b.file(), field + "/next", std::to_string(next),
                "points past the largest parameter section (255 blocks of 512 bytes)");
  }
  for (Pending& q : pending) {
    const auto g = groups.find(q.group_id);
    if (g == groups.end()) continue;  // a parameter of no group cannot be looked up
    q.p.group = g->second;
    out.index.emplace(q.p.field(), out.parameters.size());
    out.parameters.push_back(std::move(q.p));
  }
  return out;
}

const C3dParameter* C3dParameters::find(std::string_view group, std::string_view name) const {
  const std::string key = upper(group) + ":" + upper(name);
  const auto [first, last] = index.equal_range(key);
  if (first == last) return nullptr;
  FLING_CHECK(std::next(first) == last, file, key, "", "defined twice");
  return &parameters[first->second];
}

double c3d_number(const C3dBytes& b, const C3dParameter& p, std::int64_t index) {
  FLING_CHECK(p.type != -1, b.file(), p.field(), "", "expected a number, found text");
  FLING_CHECK(index >= 0 && index < p.count, b.file(), p.field(), detail::concat(p.count, " values"),
              "expected at least ", index + 1, " values");
  const std::uint64_t at = p.data_offset + static_cast<std::uint64_t>(index) * static_cast<std::uint64_t>(p.type);
  if (p.type == 1) return b.byte(at, p.field());
  if (p.type == 2) return b.int16(at, p.field());
  const double v = b.real(at, p.field());
  FLING_CHECK(std::isfinite(v), b.file(), p.field(), std::to_string(v), "not a finite number");
  return v;
}

std::int64_t c3d_count(const C3dBytes& b, const C3dParameter& p, std::int64_t index) {
  if (p.type == 2) {
    c3d_number(b, p, index);  // the type and index checks
    return b.word(p.data_offset + 2 * static_cast<std::uint64_t>(index), p.field());
  }
  const double v = c3d_number(b, p, index);
  FLING_CHECK(v >= 0 && v <= 9.0e15 && v == std::floor(v), b.file(), p.field(), std::to_string(v),
              "expected a whole number >= 0");
  return static_cast<std::int64_t>(v);
}

std::vector<std::string> c3d_strings(const C3dBytes& b, const C3dParameter& p, std::int64_t max_strings) {
  FLING_CHECK(p.type == -1, b.file(), p.field(), "", "expected text");
  const std::int64_t length = p.dims.empty() ? 1 : p.dims[0];
  const std::int64_t strings = std::min(length == 0 ? 0 : p.count / length, max_strings);
  std::vector<std::string> out;
  for (std::int64_t k = 0; k < strings; ++k)
    out.emplace_back(trimmed(b.text(p.data_offset + static_cast<std::uint64_t>(k * length),
                                    static_cast<std::uint64_t>(length), p.field())));
  return out;
}

}  // namespace fling
