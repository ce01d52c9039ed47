// SPDX-License-Identifier: MIT
#include "support/xml_peek.hpp"

#include <gtest/gtest.h>

#include <cctype>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace fling::testing {
namespace {

bool is_name_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == ':'; }

/// Attributes of the element whose '<' is at `at`; `end` receives the position of its '>'.
Attributes parse_attributes(const std::string& xml, size_t at, size_t& end) {
  Attributes attributes;
  size_t i = at + 1;
  while (i < xml.size() && is_name_char(xml[i])) ++i;
  for (;;) {
    while (i < xml.size() && std::isspace(static_cast<unsigned char>(xml[i]))) ++i;
    if (i >= xml.size() || xml[i] == '>' || xml[i] == '/') break;
    const size_t name_start = i;
    while (i < xml.size() && is_name_char(xml[i])) ++i;
    const std::string name = xml.substr(name_start, i - name_start);
    if (i + 1 >= xml.size() || xml[i] != '=' || xml[i + 1] != '"') break;
    const size_t value_end = xml.find('"', i + 2);
    if (value_end == std::string::npos) break;
    attributes[name] = xml.substr(i + 2, value_end - i - 2);
    i = value_end + 1;
  }
  end = xml.find('>', i);
  return attributes;
}

/// Position of the next `<tag` followed by a blank, '>' or '/', from `from`.
size_t find_element(const std::string& xml, const std::string& tag, size_t from) {
  for (size_t at = xml.find("<" + tag, from); at != std::string::npos; at = xml.find("<" + tag, at + 1)) {
    const char next = at + 1 + tag.size() < xml.size() ? xml[at + 1 + tag.size()] : '\0';
    if (next == ' ' || next == '>' || next == '/' || next == '\n') return at;
  }
  return std::string::npos;
}

}  // namespace

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  EXPECT_TRUE(in.is_open()) << "cannot read " << path;
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string xml_structure_error(const std::string& xml) {
  std::vector<std::string> open;
  for (size_t at = xml.find('<'); at != std::string::npos; at = xml.find('<', at + 1)) {
    if (xml.compare(at, 2, "<?") == 0) {
      at = xml.find("?>", at);
    } else if (xml.compare(at, 4, "<!--") == 0) {
      at = xml.find("-->", at);
    } else if (xml.compare(at, 2, "</") == 0) {
      const size_t end = xml.find('>', at);
      if (end == std::string::npos) return "unterminated closing tag";
      const std::string name = xml.substr(at + 2, end - at - 2);
      if (open.empty() || open.back() != name) return "unexpected </" + name + ">";
      open.pop_back();
      at = end;
    } else {
      size_t i = at + 1;
      while (i < xml.size() && is_name_char(xml[i])) ++i;
      const std::string name = xml.substr(at + 1, i - at - 1);
      if (name.empty()) return "'<' without an element name";
      size_t end = 0;
      parse_attributes(xml, at, end);
      if (end == std::string::npos) return "unterminated <" + name;
      if (xml[end - 1] != '/') open.push_back(name);
      at = end;
    }
    if (at == std::string::npos) return "unterminated declaration or comment";
  }
  return open.empty() ? "" : "<" + open.back() + "> is never closed";
}

std::vector<Attributes> elements(const std::string& xml, const std::string& tag) {
  std::vector<Attributes> result;
  for (size_t at = find_element(xml, tag, 0); at != std::string::npos; at = find_element(xml, tag, at + 1)) {
    size_t end = 0;
    result.push_back(parse_attributes(xml, at, end));
  }
  return result;
}

std::vector<double> data_array(const std::string& xml, const std::string& name, const std::string& within) {
  size_t from = within.empty() ? 0 : find_element(xml, within, 0);
  if (from == std::string::npos) {
    ADD_FAILURE() << "no <" << within << "> element";
    return {};
  }
  for (size_t at = find_element(xml, "DataArray", from); at != std::string::npos;
       at = find_element(xml, "DataArray", at + 1)) {
    size_t end = 0;
    const Attributes attributes = parse_attributes(xml, at, end);
    const auto it = attributes.find("Name");
    if (it == attributes.end() || it->second != name) continue;
    const size_t close = xml.find("</DataArray>", end);
    std::istringstream in(xml.substr(end + 1, close - end - 1));
    std::vector<double> values;
    for (std::string token; in >> token;) values.push_back(std::strtod(token.c_str(), nullptr));
    return values;
  }
  ADD_FAILURE() << "no DataArray named '" << name << "'";
  return {};
}

std::vector<std::vector<std::string>> csv_rows(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> fields;
    std::istringstream fields_in(line);
    for (std::string field; std::getline(fields_in, field, ',');) fields.push_back(field);
    if (!line.empty() && line.back() == ',') fields.emplace_back();
    rows.push_back(fields);
  }
  return rows;
}

}  // namespace fling::testing
