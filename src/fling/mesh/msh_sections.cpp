// SPDX-License-Identifier: MIT
#include "fling/mesh/msh_sections.hpp"

#include <cmath>
#include <string_view>

#include "fling/core/error.hpp"
#include "fling/core/limits.hpp"

namespace fling::detail {
namespace {

using Tokens = std::vector<std::string_view>;

std::string at(const LineReader& in, const std::string& section) { return concat(section, " line ", in.line_number()); }

/// The next line of `section`; throws if the file or the section ends first.
std::string record(LineReader& in, const std::string& section, const std::string& expecting) {
  std::string line;
  if (!in.next(line))
    throw InputError(in.path(), at(in, section), "",
                     concat("file ends inside ", section, " while expecting ", expecting, " (truncated file?)"));
  FLING_CHECK(line[0] != '$', in.path(), at(in, section), shown(line), "section ends early: expected ", expecting);
  return line;
}

void expect_end(LineReader& in, const std::string& section, const std::string& after) {
  const std::string end = "$End" + section.substr(1);
  std::string line;
  if (!in.next(line)) throw InputError(in.path(), at(in, section), "", concat("file ends before ", end));
  FLING_CHECK(line == end, in.path(), at(in, section), shown(line), "expected ", end, " after ", after);
}

void expect_tokens(const Tokens& tok, size_t count, const LineReader& in, const std::string& section,
                   const std::string& layout) {
  FLING_CHECK(tok.size() == count, in.path(), at(in, section), std::to_string(tok.size()) + " values", "expected ",
              count, " values: ", layout);
}

/// Volume elements other than the 4-node tet; ignoring them would leave holes, so they are an error.
const char* unsupported_volume_element(long long type) {
  switch (type) {
    case 5:
      return "8-node hexahedron";
    case 6:
      return "6-node prism";
    case 7:
      return "5-node pyramid";
    case 11:
      return "10-node tetrahedron";
    case 12:
      return "27-node hexahedron";
    case 13:
      return "18-node prism";
    case 14:
      return "14-node pyramid";
    case 17:
      return "20-node hexahedron";
    case 18:
      return "15-node prism";
    case 19:
      return "13-node pyramid";
    case 29:
      return "20-node tetrahedron";
    case 30:
      return "35-node tetrahedron";
    case 31:
      return "56-node tetrahedron";
    default:
      return nullptr;
  }
}

void check_element_type(long long type, const LineReader& in) {
  const char* name = unsupported_volume_element(type);
  FLING_CHECK(name == nullptr, in.path(), at(in, "$Elements"), std::to_string(type), "element type ", type, " (",
              name ? name : "", ") is not supported: only 4-node tetrahedra (type 4) are; re-export the mesh with ",
              "first-order tetrahedra");
}

long long parse_count(std::string_view token, const LineReader& in, const std::string& section,
                      const std::string& what) {
  const long long n = parse_integer(token, in.path(), at(in, section), what);
  FLING_CHECK(n >= 0, in.path(), at(in, section), std::string(token), what, " must not be negative");
  return n;
}

/// A header's count of records (lines of at least `min_bytes` bytes each), checked against the int range
/// and against what the file can hold, before it bounds any loop.
long long parse_header_count(std::string_view token, const LineReader& in, const std::string& section,
                             const std::string& what, std::size_t min_bytes) {
  const long long n = parse_count(token, in, section, what);
  check_count(n, kMaxNodes, in.path(), at(in, section), std::string(token), what);
  FLING_CHECK(static_cast<std::size_t>(n) <= in.size() / min_bytes, in.path(), at(in, section), std::string(token),
              what, " is more than the file's ", in.size(), " bytes can hold (truncated file or a wrong header?)");
  return n;
}

long long parse_tag(std::string_view token, const LineReader& in, const std::string& section, const char* what) {
  const long long tag = parse_integer(token, in.path(), at(in, section), what);
  FLING_CHECK(tag > 0, in.path(), at(in, section), std::string(token), what, " must be positive");
  return tag;
}

Vec3 parse_point(const Tokens& tok, size_t first, const LineReader& in) {
  Vec3 x;
  for (int k = 0; k < 3; ++k) x[k] = parse_real(tok[first + k], in.path(), at(in, "$Nodes"), "a coordinate");
  return x;
}

void read_nodes_v2(LineReader& in, MshContent& c) {
  const std::string s = "$Nodes";
  const std::string header = record(in, s, "the number of nodes");
  const Tokens head = split_tokens(header);
  expect_tokens(head, 1, in, s, "the number of nodes");
  const long long n = parse_header_count(head[0], in, s, "the number of nodes", 8);
  for (long long i = 0; i < n; ++i) {
    const std::string line = record(in, s, concat("node ", i + 1, " of ", n));
    const Tokens tok = split_tokens(line);
    expect_tokens(tok, 4, in, s, "'tag x y z'");
    const long long tag = parse_tag(tok[0], in, s, "a node tag");
    c.nodes.push_back({tag, parse_point(tok, 1, in), in.line_number()});
  }
  expect_end(in, s, concat(n, " nodes"));
}

void read_nodes_v4(LineReader& in, MshContent& c) {
  const std::string s = "$Nodes";
  const std::string header = record(in, s, "'numEntityBlocks numNodes minNodeTag maxNodeTag'");
  const Tokens head = split_tokens(header);
  expect_tokens(head, 4, in, s, "'numEntityBlocks numNodes minNodeTag maxNodeTag'");
  const int header_line = in.line_number();
  const long long blocks = parse_count(head[0], in, s, "the number of entity blocks");
  const long long total = parse_header_count(head[1], in, s, "the number of nodes", 8);
  long long read = 0;
  for (long long b = 0; b < blocks; ++b) {
    const std::string block = record(in, s, concat("entity block ", b + 1, " of ", blocks));
    const Tokens bt = split_tokens(block);
    expect_tokens(bt, 4, in, s, "'entityDim entityTag parametric numNodesInBlock'");
    const long long parametric = parse_integer(bt[2], in.path(), at(in, s), "0 or 1 (parametric)");
    FLING_CHECK(parametric == 0 || parametric == 1, in.path(), at(in, s), std::string(bt[2]),
                "parametric must be 0 or 1");
    const long long k = parse_count(bt[3], in, s, "the number of nodes in the block");
    // Tags first (Gmsh writes one per line), then one coordinate line per node (parametric u, v, w follow x y z).
    std::vector<std::pair<long long, int>> tags;  // (tag, line)
    while (static_cast<long long>(tags.size()) < k) {
      const std::string line = record(in, s, concat("node tag ", tags.size() + 1, " of block ", b + 1));
      for (std::string_view t : split_tokens(line)) {
        FLING_CHECK(static_cast<long long>(tags.size()) < k, in.path(), at(in, s), std::string(t),
                    "more node tags than the block's ", k);
        tags.emplace_back(parse_tag(t, in, s, "a node tag"), in.line_number());
      }
    }
    for (long long i = 0; i < k; ++i) {
      const std::string line = record(in, s, concat("coordinates of node tag ", tags[i].first));
      const Tokens tok = split_tokens(line);
      FLING_CHECK(tok.size() >= 3 && tok.size() <= 6, in.path(), at(in, s), std::to_string(tok.size()) + " values",
                  "expected 'x y z' (and parametric coordinates) for node tag ", tags[i].first);
      c.nodes.push_back({tags[i].first, parse_point(tok, 0, in), tags[i].second});
    }
    read += k;
  }
  FLING_CHECK(read == total, in.path(), concat(s, " line ", header_line), std::to_string(total),
              "the header's node count differs from the ", read, " nodes in its blocks");
  expect_end(in, s, concat(blocks, " entity blocks"));
}

void read_elements_v2(LineReader& in, MshContent& c) {
  const std::string s = "$Elements";
  const std::string header = record(in, s, "the number of elements");
  const Tokens head = split_tokens(header);
  expect_tokens(head, 1, in, s, "the number of elements");
  const long long n = parse_header_count(head[0], in, s, "the number of elements", 6);
  for (long long i = 0; i < n; ++i) {
    const std::string line = record(in, s, concat("element ", i + 1, " of ", n));
    const Tokens tok = split_tokens(line);
    FLING_CHECK(tok.size() >= 3, in.path(), at(in, s), shown(line),
                "expected 'tag type number-of-tags tags… node-tags…'");
    const long long type = parse_integer(tok[1], in.path(), at(in, s), "an element type");
    const long long num_tags = parse_count(tok[2], in, s, "the number of tags");
    FLING_CHECK(num_tags <= static_cast<long long>(tok.size()) - 3, in.path(), at(in, s), shown(line),
                "the line has fewer than the ", num_tags, " tags it declares");
    check_element_type(type, in);
    if (type != kMshTet4) {
      ++c.ignored[type];
      continue;
    }
    const size_t first = 3 + static_cast<size_t>(num_tags);
    FLING_CHECK(tok.size() - first == 4, in.path(), at(in, s), std::to_string(tok.size() - first) + " nodes",
                "a 4-node tetrahedron needs 4 node tags after its ", num_tags, " tags");
    MshTet tet{{}, in.line_number()};
    for (int k = 0; k < 4; ++k) tet.tags[k] = parse_tag(tok[first + k], in, s, "a node tag");
    c.tets.push_back(tet);
  }
  expect_end(in, s, concat(n, " elements"));
}

void read_elements_v4(LineReader& in, MshContent& c) {
  const std::string s = "$Elements";
  const std::string header = record(in, s, "'numEntityBlocks numElements minElementTag maxElementTag'");
  const Tokens head = split_tokens(header);
  expect_tokens(head, 4, in, s, "'numEntityBlocks numElements minElementTag maxElementTag'");
  const int header_line = in.line_number();
  const long long blocks = parse_count(head[0], in, s, "the number of entity blocks");
  const long long total = parse_header_count(head[1], in, s, "the number of elements", 2);
  long long read = 0;
  for (long long b = 0; b < blocks; ++b) {
    const std::string block = record(in, s, concat("entity block ", b + 1, " of ", blocks));
    const Tokens bt = split_tokens(block);
    expect_tokens(bt, 4, in, s, "'entityDim entityTag elementType numElementsInBlock'");
    const long long type = parse_integer(bt[2], in.path(), at(in, s), "an element type");
    check_element_type(type, in);
    const long long k = parse_count(bt[3], in, s, "the number of elements in the block");
    for (long long i = 0; i < k; ++i) {
      const std::string line = record(in, s, concat("element ", i + 1, " of block ", b + 1));
      if (type != kMshTet4) continue;
      const Tokens tok = split_tokens(line);
      expect_tokens(tok, 5, in, s, "'elementTag nodeTag nodeTag nodeTag nodeTag' for a 4-node tetrahedron");
      MshTet tet{{}, in.line_number()};
      for (int j = 0; j < 4; ++j) tet.tags[j] = parse_tag(tok[1 + j], in, s, "a node tag");
      c.tets.push_back(tet);
    }
    if (type != kMshTet4) c.ignored[type] += k;
    read += k;
  }
  FLING_CHECK(read == total, in.path(), concat(s, " line ", header_line), std::to_string(total),
              "the header's element count differs from the ", read, " elements in its blocks");
  expect_end(in, s, concat(blocks, " entity blocks"));
}

}  // namespace

void read_msh_format(LineReader& in, MshContent& c) {
  const std::string s = "$MeshFormat";
  const std::string line = record(in, s, "'version file-type data-size'");
  const Tokens tok = split_tokens(line);
  FLING_CHECK(tok.size() >= 3, in.path(), at(in, s), shown(line), "expected 'version file-type data-size'");
  const long long file_type = parse_integer(tok[1], in.path(), at(in, s), "the file type (0 = ASCII)");
  FLING_CHECK(file_type != 1, in.path(), at(in, s), "file-type 1", "binary .msh is not supported; re-export as ASCII");
  FLING_CHECK(file_type == 0, in.path(), at(in, s), std::string(tok[1]), "unknown file type (0 = ASCII)");
  const double version = parse_real(tok[0], in.path(), at(in, s), "a version number");
  if (version >= 2.0 && version < 3.0)
    c.major = 2;
  else if (std::abs(version - 4.1) < 1e-9)
    c.major = 4;
  else
    throw InputError(in.path(), at(in, s), std::string(tok[0]),
                     "unsupported .msh version; re-export as ASCII version 4.1 or 2.2");
  expect_end(in, s, "the format line");
}

void read_msh_nodes(LineReader& in, MshContent& c) { c.major == 2 ? read_nodes_v2(in, c) : read_nodes_v4(in, c); }

void read_msh_elements(LineReader& in, MshContent& c) {
  c.major == 2 ? read_elements_v2(in, c) : read_elements_v4(in, c);
}

void skip_msh_section(LineReader& in, const std::string& name) {
  const std::string end = "$End" + name.substr(1);
  std::string line;
  while (in.next(line))
    if (line == end) return;
  throw InputError(in.path(), at(in, name), "", concat("file ends before ", end));
}

}  // namespace fling::detail
