#include "geometry/core/json_format.h"

#include <cctype>
#include <stdexcept>
#include <utility>

namespace rotpatch {

FormatVersion formatVersionOf(std::string_view name) {
  // docs/formats.md, "Versions": one row per format.
  static const std::pair<std::string_view, FormatVersion> kVersions[] = {
      {"report", {1, 0}}, {"layout", {1, 0}}, {"patches", {1, 0}},  {"config", {1, 0}},
      {"parts", {1, 0}},  {"model", {1, 0}},  {"schedule", {1, 0}}, {"checks", {1, 0}}};
  for (const auto& [n, v] : kVersions)
    if (n == name) return v;
  throw std::logic_error("formatVersionOf: no format '" + std::string(name) + "'");
}

std::string formatName(std::string_view name) { return "rotpatch." + std::string(name); }

std::string formatVersion(std::string_view name) {
  const FormatVersion v = formatVersionOf(name);
  return std::to_string(v.major) + "." + std::to_string(v.minor);
}

namespace {

/// The major of "MAJOR.MINOR" (digits only), or -1.
int majorOf(const std::string& v) {
  const size_t dot = v.find('.');
  if (dot == std::string::npos || dot == 0 || dot + 1 == v.size() || dot > 6) return -1;
  for (size_t i = 0; i < v.size(); ++i)
    if (i != dot && !std::isdigit(static_cast<unsigned char>(v[i]))) return -1;
  return std::stoi(v.substr(0, dot));
}

}  // namespace

Status checkFormatKeys(const std::optional<std::string>& format,
                       const std::optional<std::string>& version, std::string_view name,
                       const std::string& file) {
  const std::string expected = formatName(name);
  const int written = formatVersionOf(name).major;
  if (format && *format != expected) {
    if (!format->empty() && (*format)[0] == '\0')
      return Status::invalidInput(file + ": format is not a string, expected " + expected);
    return Status::invalidInput(file + ": format is " + *format + ", expected " + expected);
  }
  if (!version) return Status::ok();
  const int major = majorOf(*version);
  if (major < 0) {
    const bool str = version->empty() || (*version)[0] != '\0';
    return Status::invalidInput(file + ": format_version " + (str ? *version : "(not a string)") +
                                " is not MAJOR.MINOR");
  }
  if (major > written)
    return Status::invalidInput(file + ": format_version " + *version +
                                " is newer than this rotpatch reads (" + std::to_string(written) +
                                ".x)");
  return Status::ok();
}

}  // namespace rotpatch
