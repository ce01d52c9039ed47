// SPDX-License-Identifier: MIT
#include "fling/opt/collocation/ipopt_options.hpp"

#include <cerrno>
#include <cstdlib>

#include "fling/core/error.hpp"

namespace fling {
namespace ipopt_detail {
namespace {

InputError option_error(const IpoptOption& o, const std::string& message) {
  // A scene's field already names the option (/solver/ipopt/tol); a command-line flag does not.
  const bool named = o.field.size() > o.name.size() && o.field.ends_with("/" + o.name);
  return InputError(o.file, o.field, named ? o.value : o.name + "=" + o.value, message);
}

}  // namespace

void set_option(Ipopt::IpoptApplication& app, const IpoptOption& o) {
  using Ipopt::RegisteredOption;
  const Ipopt::SmartPtr<const RegisteredOption> reg = app.RegOptions()->GetOption(o.name);
  if (Ipopt::IsNull(reg)) throw option_error(o, "unknown Ipopt option \"" + o.name + "\"");
  const char* text = o.value.c_str();
  char* end = nullptr;
  errno = 0;
  bool ok = false;
  switch (reg->Type()) {
    case Ipopt::OT_Number: {
      const double v = std::strtod(text, &end);
      if (end == text || *end != '\0' || errno == ERANGE) throw option_error(o, "Ipopt option \"" + o.name + "\" takes a number");
      if (!reg->IsValidNumberSetting(v)) throw option_error(o, "out of range for Ipopt option \"" + o.name + "\"");
      ok = app.Options()->SetNumericValue(o.name, v);
      break;
    }
    case Ipopt::OT_Integer: {
      const long v = std::strtol(text, &end, 10);
      if (end == text || *end != '\0' || errno == ERANGE) throw option_error(o, "Ipopt option \"" + o.name + "\" takes an integer");
      if (!reg->IsValidIntegerSetting(static_cast<Ipopt::Index>(v)))
        throw option_error(o, "out of range for Ipopt option \"" + o.name + "\"");
      ok = app.Options()->SetIntegerValue(o.name, static_cast<Ipopt::Index>(v));
      break;
    }
    case Ipopt::OT_String: {
      if (!reg->IsValidStringSetting(o.value)) {
        std::string allowed;
        for (const auto& s : reg->GetValidStrings()) allowed += (allowed.empty() ? "" : ", ") + s.value_;
        throw option_error(o, "not a value of Ipopt option \"" + o.name + "\" (allowed: " + allowed + ")");
      }
      ok = app.Options()->SetStringValue(o.name, o.value);
      break;
    }
    default: break;
  }
  if (!ok) throw option_error(o, "Ipopt refused the option");
}

}  // namespace ipopt_detail

void validate_ipopt_options(const std::vector<IpoptOption>& options) {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetIntegerValue("print_level", 0);
  for (const IpoptOption& o : options) ipopt_detail::set_option(*app, o);
}

}  // namespace fling
